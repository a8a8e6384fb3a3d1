//! The Apartment as drawable rectangles: each row's runs of occupied cells merged.
//!
//! A canvas call per cell would cost tens of thousands of calls per frame; merging
//! the runs of a row leaves a few hundred rectangles, computed once per widget.

use inloop_lab::world::OccGrid;

/// An occupancy grid reduced to world-frame rectangles `(x0, y0, x1, y1)` in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct MapRects {
    /// Width of the map (m).
    pub size_x: f64,
    /// Height of the map (m).
    pub size_y: f64,
    /// Occupied runs, one rectangle each.
    pub rects: Vec<(f64, f64, f64, f64)>,
}

impl MapRects {
    /// Merges each row's consecutive occupied cells of `grid` into one rectangle.
    pub fn from_grid(grid: &OccGrid) -> MapRects {
        let (w, h, r) = (grid.width(), grid.height(), grid.resolution());
        let cells = grid.cells();
        let mut rects = Vec::new();
        for iy in 0..h {
            let row = &cells[iy * w..(iy + 1) * w];
            let mut ix = 0;
            while ix < w {
                if row[ix] {
                    let start = ix;
                    while ix < w && row[ix] {
                        ix += 1;
                    }
                    rects.push((
                        start as f64 * r,
                        iy as f64 * r,
                        ix as f64 * r,
                        (iy + 1) as f64 * r,
                    ));
                } else {
                    ix += 1;
                }
            }
        }
        MapRects {
            size_x: grid.size_x(),
            size_y: grid.size_y(),
            rects,
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    /// The rectangles cover exactly the occupied cells: their total area equals the
    /// occupied count times the cell area, and every occupied cell centre is inside one.
    #[test]
    fn runs_cover_exactly_the_occupied_cells() {
        let grid = inloop_lab::world::apartment();
        let map = MapRects::from_grid(&grid);
        let r = grid.resolution();
        let area: f64 = map
            .rects
            .iter()
            .map(|(x0, y0, x1, y1)| (x1 - x0) * (y1 - y0))
            .sum();
        let expected = grid.occupied_count() as f64 * r * r;
        assert!(
            (area - expected).abs() < 1e-6 * expected.max(1.0),
            "{area} vs {expected}"
        );
        assert!(map.rects.len() < grid.occupied_count());
        for iy in (0..grid.height()).step_by(7) {
            for ix in (0..grid.width()).step_by(7) {
                let (cx, cy) = grid.cell_center(ix, iy);
                let inside = map
                    .rects
                    .iter()
                    .any(|&(x0, y0, x1, y1)| x0 <= cx && cx < x1 && y0 <= cy && cy < y1);
                assert_eq!(
                    inside,
                    grid.is_occupied(ix as i64, iy as i64),
                    "cell {ix},{iy}"
                );
            }
        }
    }
}
