//! Uniform poses in free space: where a kidnapped robot lands, where augmented MCL
//! injects its random particles, and line 3 of `learn_observation_model`
//! ("sample a pose over the free space of m").
//!
//! A cell qualifies when it is free and its centre is at least `clearance` metres from
//! every occupied cell centre and from the grid's edge (everything outside the map
//! counts as an obstacle). A pose is then uniform over qualifying cells, uniform inside
//! the chosen cell, with a uniform heading in `[-pi, pi)`. Because the edge counts as an
//! obstacle and the Apartment's border is wall, no pose can land outside its walls.

use alloc::vec::Vec;
use core::f64::consts::PI;

use super::edt::DistanceField;
use super::grid::OccGrid;
use super::se2::Se2;
use inloop_core::error::{check_range, Error, Result};
use inloop_core::Rng;

/// Distance from the centre of cell `(ix, iy)` to the nearest cell centre outside the
/// grid (the virtual ring of obstacles around the map), metres.
fn border_clearance(grid: &OccGrid, ix: usize, iy: usize) -> f64 {
    let cells = (ix + 1)
        .min(grid.width() - ix)
        .min(iy + 1)
        .min(grid.height() - iy);
    cells as f64 * grid.resolution()
}

/// Clearance of cell `(ix, iy)`: the smaller of its distance-field value and its
/// distance to the grid's edge. Zero for an occupied cell.
pub fn cell_clearance(grid: &OccGrid, field: &DistanceField, ix: usize, iy: usize) -> f64 {
    match field.at_cell(ix, iy) {
        Some(d) => d.min(border_clearance(grid, ix, iy)),
        None => 0.0,
    }
}

/// The cells a free pose may be drawn from, for one clearance (computed once, sampled
/// cheaply many times).
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSpace {
    cells: Vec<(u32, u32)>,
    resolution: f64,
    clearance: f64,
}

impl FreeSpace {
    /// All free cells of `grid` with at least `clearance` metres of clearance.
    /// Fails if `clearance` is negative or not finite, or if no cell qualifies.
    pub fn new(grid: &OccGrid, clearance: f64) -> Result<FreeSpace> {
        FreeSpace::with_field(grid, &DistanceField::new(grid), clearance)
    }

    /// As [`FreeSpace::new`], reusing an already computed distance field of `grid`.
    pub fn with_field(grid: &OccGrid, field: &DistanceField, clearance: f64) -> Result<FreeSpace> {
        check_range("clearance", clearance, 0.0, 1e6)?;
        if field.width() != grid.width() || field.height() != grid.height() {
            return Err(Error::Shape {
                what: "distance field cells",
                expected: grid.width() * grid.height(),
                found: field.width() * field.height(),
            });
        }
        let mut cells = Vec::new();
        for iy in 0..grid.height() {
            for ix in 0..grid.width() {
                let free = !grid.cells()[iy * grid.width() + ix];
                if free && cell_clearance(grid, field, ix, iy) >= clearance {
                    cells.push((ix as u32, iy as u32));
                }
            }
        }
        if cells.is_empty() {
            return Err(Error::Empty {
                what: "free space with the requested clearance",
            });
        }
        Ok(FreeSpace {
            cells,
            resolution: grid.resolution(),
            clearance,
        })
    }

    /// Number of qualifying cells (never zero).
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Always false: construction fails rather than produce an empty set.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Free area covered by the qualifying cells, square metres.
    pub fn area(&self) -> f64 {
        self.cells.len() as f64 * self.resolution * self.resolution
    }

    /// The clearance this set was built for, metres.
    pub fn clearance(&self) -> f64 {
        self.clearance
    }

    /// A uniform pose: uniform cell, uniform point in it, uniform heading.
    pub fn sample(&self, rng: &mut Rng) -> Se2 {
        let (ix, iy) = self.cells[rng.below(self.cells.len())];
        pose_in_cell(ix as usize, iy as usize, self.resolution, rng)
    }
}

/// Uniform point inside cell `(ix, iy)` with a uniform heading.
fn pose_in_cell(ix: usize, iy: usize, resolution: f64, rng: &mut Rng) -> Se2 {
    let x = (ix as f64 + rng.next_f64()) * resolution;
    let y = (iy as f64 + rng.next_f64()) * resolution;
    Se2::new(x, y, rng.uniform(-PI, PI))
}

/// Whether cell `(ix, iy)` is free with at least `clearance`, checked directly over the
/// window of cells that could be closer (same arithmetic as the distance transform).
fn qualifies_by_window(grid: &OccGrid, ix: usize, iy: usize, clearance: f64, radius: i64) -> bool {
    if grid.cells()[iy * grid.width() + ix] || border_clearance(grid, ix, iy) < clearance {
        return false;
    }
    let r = grid.resolution();
    let (cx, cy) = (ix as i64, iy as i64);
    for oy in (cy - radius).max(0)..=(cy + radius).min(grid.height() as i64 - 1) {
        for ox in (cx - radius).max(0)..=(cx + radius).min(grid.width() as i64 - 1) {
            if grid.is_occupied(ox, oy) {
                let (dx, dy) = ((ox - cx) as f64, (oy - cy) as f64);
                if libm::sqrt(dx * dx + dy * dy) * r < clearance {
                    return false;
                }
            }
        }
    }
    true
}

/// A uniform free pose of `grid` with at least `clearance` metres to any obstacle and
/// to the map's edge (see the module doc for the exact distribution).
///
/// Cheap for the clearances robots use: it draws cells at random and checks each one's
/// neighbourhood, and only builds a [`FreeSpace`] when that keeps failing or the
/// clearance is large. It never fails: a clearance that is negative or NaN is
/// treated as 0; if no cell has the requested clearance, the pose is drawn in the
/// free cell of greatest clearance; a grid with no free cell at all gives its centre.
/// Use [`FreeSpace::new`] to be told instead.
pub fn sample_free_pose(grid: &OccGrid, clearance: f64, rng: &mut Rng) -> Se2 {
    // NaN and negative clearances mean "no clearance"; +infinity falls through to
    // the roomiest cell below.
    let clearance = if clearance > 0.0 { clearance } else { 0.0 };
    let radius_cells = libm::ceil(clearance / grid.resolution());
    const MAX_WINDOW_RADIUS: f64 = 12.0;
    const MAX_TRIES: usize = 4096;
    if radius_cells <= MAX_WINDOW_RADIUS {
        let n = grid.width() * grid.height();
        for _ in 0..MAX_TRIES {
            let i = rng.below(n);
            let (ix, iy) = (i % grid.width(), i / grid.width());
            if qualifies_by_window(grid, ix, iy, clearance, radius_cells as i64) {
                return pose_in_cell(ix, iy, grid.resolution(), rng);
            }
        }
    }
    let field = DistanceField::new(grid);
    if let Ok(space) = FreeSpace::with_field(grid, &field, clearance.min(1e6)) {
        return space.sample(rng);
    }
    // Nothing has that much room: take the roomiest free cell (first in row-major order).
    let mut best: Option<(usize, usize, f64)> = None;
    for iy in 0..grid.height() {
        for ix in 0..grid.width() {
            if grid.cells()[iy * grid.width() + ix] {
                continue;
            }
            let c = cell_clearance(grid, &field, ix, iy);
            if best.is_none_or(|(_, _, b)| c > b) {
                best = Some((ix, iy, c));
            }
        }
    }
    match best {
        Some((ix, iy, _)) => pose_in_cell(ix, iy, grid.resolution(), rng),
        None => Se2::new(
            grid.size_x() / 2.0,
            grid.size_y() / 2.0,
            rng.uniform(-PI, PI),
        ),
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::world::apartment::apartment;
    use alloc::vec;

    /// Cells reachable from `(sx, sy)` through free cells with the given clearance
    /// (4-connected flood fill), as a row-major mask.
    fn reachable(
        grid: &OccGrid,
        field: &DistanceField,
        clearance: f64,
        sx: usize,
        sy: usize,
    ) -> Vec<bool> {
        let (w, h) = (grid.width(), grid.height());
        let ok = |ix: usize, iy: usize| {
            !grid.cells()[iy * w + ix] && cell_clearance(grid, field, ix, iy) >= clearance
        };
        let mut seen = vec![false; w * h];
        let mut stack = vec![(sx, sy)];
        seen[sy * w + sx] = true;
        while let Some((ix, iy)) = stack.pop() {
            let mut push = |nx: usize, ny: usize| {
                if ok(nx, ny) && !seen[ny * w + nx] {
                    seen[ny * w + nx] = true;
                    stack.push((nx, ny));
                }
            };
            if ix > 0 {
                push(ix - 1, iy);
            }
            if ix + 1 < w {
                push(ix + 1, iy);
            }
            if iy > 0 {
                push(ix, iy - 1);
            }
            if iy + 1 < h {
                push(ix, iy + 1);
            }
        }
        seen
    }

    #[test]
    fn sampled_poses_are_free_clear_and_inside_the_walls() {
        let g = apartment();
        let field = DistanceField::new(&g);
        let clearance = 0.3;
        // Everything with that clearance is one connected region around the hall.
        let inside = reachable(&g, &field, clearance, 100, 89); // (5.0, 4.45): the hall
        let space = FreeSpace::with_field(&g, &field, clearance).unwrap();
        let mut rng = Rng::seed_from_u64(3);
        for k in 0..2000 {
            let pose = if k % 2 == 0 {
                sample_free_pose(&g, clearance, &mut rng)
            } else {
                space.sample(&mut rng)
            };
            assert!(g.is_free_point(pose.x, pose.y), "{pose:?}");
            let (ix, iy) = g.world_to_cell(pose.x, pose.y).unwrap();
            assert!(cell_clearance(&g, &field, ix, iy) >= clearance);
            assert!(
                inside[iy * g.width() + ix],
                "{pose:?} is not connected to the hall"
            );
            assert!(pose.x > 0.2 && pose.x < 9.8 && pose.y > 0.2 && pose.y < 7.8);
            assert!((-PI..PI).contains(&pose.theta));
        }
        // The flood fill from the hall reaches every qualifying cell: no pocket of
        // free space is cut off from the rest of the flat.
        assert_eq!(inside.iter().filter(|&&b| b).count(), space.len());
    }

    #[test]
    fn window_check_and_distance_field_agree() {
        let g = apartment();
        let field = DistanceField::new(&g);
        for clearance in [0.0, 0.1, 0.27, 0.5] {
            let radius = libm::ceil(clearance / g.resolution()) as i64;
            for iy in (0..g.height()).step_by(3) {
                for ix in (0..g.width()).step_by(3) {
                    let by_field = !g.cells()[iy * g.width() + ix]
                        && cell_clearance(&g, &field, ix, iy) >= clearance;
                    assert_eq!(
                        qualifies_by_window(&g, ix, iy, clearance, radius),
                        by_field,
                        "({ix}, {iy}) @ {clearance}"
                    );
                }
            }
        }
    }

    #[test]
    fn degenerate_requests_do_not_panic() {
        let g = apartment();
        let mut rng = Rng::seed_from_u64(1);
        // Far more clearance than the flat has: the roomiest cell instead.
        let p = sample_free_pose(&g, 50.0, &mut rng);
        assert!(g.is_free_point(p.x, p.y));
        let p = sample_free_pose(&g, f64::NAN, &mut rng);
        assert!(g.is_free_point(p.x, p.y));
        assert!(FreeSpace::new(&g, 50.0).is_err());
        assert!(FreeSpace::new(&g, -1.0).is_err());
        let full = OccGrid::from_cells(3, 3, 0.05, vec![true; 9]).unwrap();
        let p = sample_free_pose(&full, 0.1, &mut rng);
        assert!(p.is_finite());
    }
}
