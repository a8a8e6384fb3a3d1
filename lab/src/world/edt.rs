//! The exact Euclidean distance transform of an occupancy grid, in linear time.
//!
//! The likelihood field needs, at every beam endpoint, the distance to the nearest
//! occupied cell. Computing it once for the whole map is the Felzenszwalb-Huttenlocher
//! algorithm: the squared distance transform is separable, so a 1-D pass down every
//! column followed by a 1-D pass along every row gives the exact 2-D result, and each
//! 1-D pass is the lower envelope of the parabolas `(q - p)^2 + f(p)`, built in O(n).

use alloc::vec;
use alloc::vec::Vec;

use super::grid::OccGrid;

/// Distance from every cell centre to the nearest occupied cell centre, in metres.
///
/// An occupied cell has distance 0. A grid with no occupied cell gives infinity
/// everywhere.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceField {
    width: usize,
    height: usize,
    resolution: f64,
    /// Metres, row-major like the grid.
    metres: Vec<f64>,
}

/// Abscissa where parabola `q` (with `q > p`) overtakes parabola `p`.
fn intersection(f: &[f64], q: usize, p: usize) -> f64 {
    let (qf, pf) = (q as f64, p as f64);
    ((f[q] + qf * qf) - (f[p] + pf * pf)) / (2.0 * (qf - pf))
}

/// One 1-D squared distance transform: `out[q] = min_p (q - p)^2 + f[p]` over the
/// finite entries of `f` (infinite entries are sites that do not exist).
///
/// `sites` and `bounds` are scratch space of length `f.len()` and `f.len() + 1`.
/// All arithmetic is on integers held exactly in `f64`, so the result is exact.
fn squared_edt_1d(f: &[f64], out: &mut [f64], sites: &mut [usize], bounds: &mut [f64]) {
    let n = f.len();
    // Lower envelope: sites[0..=k] are the parabolas on it, parabola k rules on
    // [bounds[k], bounds[k + 1]).
    let mut k: usize = 0;
    let mut any = false;
    for q in 0..n {
        if !f[q].is_finite() {
            continue;
        }
        if !any {
            any = true;
            sites[0] = q;
            bounds[0] = f64::NEG_INFINITY;
            bounds[1] = f64::INFINITY;
            continue;
        }
        // bounds[0] is -inf, so the walk back stops at k = 0 at the latest.
        let mut s = intersection(f, q, sites[k]);
        while k > 0 && s <= bounds[k] {
            k -= 1;
            s = intersection(f, q, sites[k]);
        }
        k += 1;
        sites[k] = q;
        bounds[k] = s;
        bounds[k + 1] = f64::INFINITY;
    }
    if !any {
        out.iter_mut().for_each(|o| *o = f64::INFINITY);
        return;
    }
    let mut k = 0;
    for (q, o) in out.iter_mut().enumerate() {
        let qf = q as f64;
        while bounds[k + 1] < qf {
            k += 1;
        }
        let p = sites[k] as f64;
        *o = (qf - p) * (qf - p) + f[sites[k]];
    }
}

impl DistanceField {
    /// The exact distance transform of `grid` (two separable passes, O(cells)).
    pub fn new(grid: &OccGrid) -> DistanceField {
        let (w, h) = (grid.width(), grid.height());
        let cells = grid.cells();
        let n = w.max(h);
        let mut sites = vec![0usize; n];
        let mut bounds = vec![0.0f64; n + 1];
        let mut column_in = vec![0.0f64; h];
        let mut column_out = vec![0.0f64; h];
        // Pass 1, down each column: squared distance (in cells) to the nearest
        // occupied cell in the same column.
        let mut partial = vec![f64::INFINITY; w * h];
        for ix in 0..w {
            for iy in 0..h {
                column_in[iy] = if cells[iy * w + ix] {
                    0.0
                } else {
                    f64::INFINITY
                };
            }
            squared_edt_1d(&column_in, &mut column_out, &mut sites, &mut bounds);
            for iy in 0..h {
                partial[iy * w + ix] = column_out[iy];
            }
        }
        // Pass 2, along each row, over the column results.
        let mut metres = vec![0.0f64; w * h];
        let mut row_out = vec![0.0f64; w];
        for iy in 0..h {
            let row = &partial[iy * w..(iy + 1) * w];
            squared_edt_1d(row, &mut row_out, &mut sites, &mut bounds);
            for ix in 0..w {
                metres[iy * w + ix] = libm::sqrt(row_out[ix]) * grid.resolution();
            }
        }
        DistanceField {
            width: w,
            height: h,
            resolution: grid.resolution(),
            metres,
        }
    }

    /// Number of cells along x.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of cells along y.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Side of one cell, metres.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// The row-major distances in metres (for drawing or precomputed tables).
    pub fn values(&self) -> &[f64] {
        &self.metres
    }

    /// Distance at cell `(ix, iy)`, or `None` outside the grid.
    pub fn at_cell(&self, ix: usize, iy: usize) -> Option<f64> {
        if ix < self.width && iy < self.height {
            Some(self.metres[iy * self.width + ix])
        } else {
            None
        }
    }

    /// Distance to the nearest occupied cell centre from the world point `(x, y)`,
    /// using the value of the cell containing the point.
    ///
    /// Outside the grid, the point is mapped to the nearest border cell and the
    /// distance from the point to the grid's edge is added: by the triangle
    /// inequality this bounds the true distance from above, and in a map walled at
    /// its border (like the Apartment) it is close to exact. A non-finite point gives
    /// infinity (it is nowhere near anything).
    pub fn distance_at(&self, x: f64, y: f64) -> f64 {
        if !(x.is_finite() && y.is_finite()) {
            return f64::INFINITY;
        }
        let (size_x, size_y) = (
            self.width as f64 * self.resolution,
            self.height as f64 * self.resolution,
        );
        let fx = libm::floor(x / self.resolution);
        let fy = libm::floor(y / self.resolution);
        if fx >= 0.0 && fy >= 0.0 && fx < self.width as f64 && fy < self.height as f64 {
            return self.metres[fy as usize * self.width + fx as usize];
        }
        let ix = fx.clamp(0.0, self.width as f64 - 1.0) as usize;
        let iy = fy.clamp(0.0, self.height as f64 - 1.0) as usize;
        let outside_x = if x < 0.0 {
            -x
        } else if x > size_x {
            x - size_x
        } else {
            0.0
        };
        let outside_y = if y < 0.0 {
            -y
        } else if y > size_y {
            y - size_y
        } else {
            0.0
        };
        self.metres[iy * self.width + ix] + libm::hypot(outside_x, outside_y)
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use inloop_core::Rng;

    /// The definition itself: the minimum over all occupied cells, O(cells^2).
    fn brute_force(grid: &OccGrid) -> Vec<f64> {
        let (w, h) = (grid.width(), grid.height());
        let mut out = vec![f64::INFINITY; w * h];
        for iy in 0..h {
            for ix in 0..w {
                let mut best = f64::INFINITY;
                for oy in 0..h {
                    for ox in 0..w {
                        if grid.cells()[oy * w + ox] {
                            let dx = ix as f64 - ox as f64;
                            let dy = iy as f64 - oy as f64;
                            best = best.min(dx * dx + dy * dy);
                        }
                    }
                }
                out[iy * w + ix] = libm::sqrt(best) * grid.resolution();
            }
        }
        out
    }

    #[test]
    fn matches_brute_force_exactly_on_random_grids() {
        let mut rng = Rng::seed_from_u64(11);
        for trial in 0..60 {
            let w = 1 + rng.below(17);
            let h = 1 + rng.below(13);
            // From almost empty to almost full, including no obstacle at all.
            let density = [0.0, 0.02, 0.1, 0.3, 0.7, 0.97][trial % 6];
            let cells = (0..w * h).map(|_| rng.next_f64() < density).collect();
            let grid = OccGrid::from_cells(w, h, 0.05, cells).unwrap();
            let field = DistanceField::new(&grid);
            let expected = brute_force(&grid);
            assert_eq!(field.values(), &expected[..], "trial {trial}: {w} x {h}");
        }
    }

    #[test]
    fn lookup_inside_and_outside_the_grid() {
        let mut grid = OccGrid::new(10, 10, 0.1).unwrap();
        grid.set_occupied(0, 5, true);
        let field = DistanceField::new(&grid);
        // Cell (3, 5) is three cells from (0, 5).
        assert!((field.distance_at(0.35, 0.55) - 0.3).abs() < 1e-12);
        // Left of the grid next to the occupied border cell: just the gap to the edge.
        assert!((field.distance_at(-0.2, 0.55) - 0.2).abs() < 1e-12);
        // Beyond the right edge: the border cell's distance plus the gap.
        let border = field.at_cell(9, 5).unwrap();
        assert!((field.distance_at(1.5, 0.55) - (border + 0.5)).abs() < 1e-12);
        assert_eq!(field.distance_at(f64::NAN, 0.0), f64::INFINITY);
    }
}
