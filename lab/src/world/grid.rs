//! The occupancy grid `m` of the chapter: square cells, each occupied or free.
//!
//! The map's origin is the corner `(0, 0)` of cell `(0, 0)`; cell `(ix, iy)` covers
//! `[ix r, (ix + 1) r) x [iy r, (iy + 1) r)` for resolution `r`. Everything outside the
//! grid is treated as occupied by the ray caster and as an obstacle by the free-space
//! sampler, so nothing can see or stand beyond the map's edge.

use alloc::format;
use alloc::vec;
use alloc::vec::Vec;

use inloop_core::error::{check_range, Error, Result};

/// The resolution the Apartment is rasterized at: 5 cm cells.
pub const RESOLUTION: f64 = 0.05;

/// A binary occupancy grid, row-major (`index = iy * width + ix`).
#[derive(Debug, Clone, PartialEq)]
pub struct OccGrid {
    width: usize,
    height: usize,
    resolution: f64,
    occupied: Vec<bool>,
}

/// Largest number of cells a grid may hold (keeps a typo from allocating gigabytes).
pub const MAX_CELLS: usize = 16_000_000;

/// Checks a grid's dimensions and resolution; returns its number of cells.
fn check_shape(width: usize, height: usize, resolution: f64) -> Result<usize> {
    if width == 0 {
        return Err(Error::Empty { what: "grid width" });
    }
    if height == 0 {
        return Err(Error::Empty {
            what: "grid height",
        });
    }
    let cells = width
        .checked_mul(height)
        .filter(|&n| n <= MAX_CELLS)
        .ok_or_else(|| Error::Invalid {
            what: "grid size",
            why: format!("{width} x {height} cells exceeds the limit of {MAX_CELLS}"),
        })?;
    check_range("grid resolution", resolution, 1e-4, 10.0)?;
    Ok(cells)
}

impl OccGrid {
    /// An all-free grid of `width x height` cells of side `resolution` metres.
    pub fn new(width: usize, height: usize, resolution: f64) -> Result<OccGrid> {
        // Validate before allocating: an absurd size must be an error, not an abort.
        let cells = check_shape(width, height, resolution)?;
        OccGrid::from_cells(width, height, resolution, vec![false; cells])
    }

    /// A grid from explicit row-major occupancy flags (`occupied[iy * width + ix]`).
    pub fn from_cells(
        width: usize,
        height: usize,
        resolution: f64,
        occupied: Vec<bool>,
    ) -> Result<OccGrid> {
        let cells = check_shape(width, height, resolution)?;
        if occupied.len() != cells {
            return Err(Error::Shape {
                what: "occupancy flags",
                expected: cells,
                found: occupied.len(),
            });
        }
        Ok(OccGrid {
            width,
            height,
            resolution,
            occupied,
        })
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

    /// Extent of the map along x, metres.
    pub fn size_x(&self) -> f64 {
        self.width as f64 * self.resolution
    }

    /// Extent of the map along y, metres.
    pub fn size_y(&self) -> f64 {
        self.height as f64 * self.resolution
    }

    /// The row-major occupancy flags, `occupied[iy * width + ix]` (for drawing the map).
    pub fn cells(&self) -> &[bool] {
        &self.occupied
    }

    /// Number of occupied cells.
    pub fn occupied_count(&self) -> usize {
        self.occupied.iter().filter(|&&o| o).count()
    }

    /// Row-major index of cell `(ix, iy)`, or `None` outside the grid.
    pub fn index(&self, ix: i64, iy: i64) -> Option<usize> {
        if ix < 0 || iy < 0 || ix as u64 >= self.width as u64 || iy as u64 >= self.height as u64 {
            None
        } else {
            Some(iy as usize * self.width + ix as usize)
        }
    }

    /// Whether cell `(ix, iy)` is occupied; cells outside the grid count as occupied.
    pub fn is_occupied(&self, ix: i64, iy: i64) -> bool {
        match self.index(ix, iy) {
            Some(i) => self.occupied[i],
            None => true,
        }
    }

    /// Marks cell `(ix, iy)`; a cell outside the grid is ignored.
    pub fn set_occupied(&mut self, ix: i64, iy: i64, occupied: bool) {
        if let Some(i) = self.index(ix, iy) {
            self.occupied[i] = occupied;
        }
    }

    /// The cell containing the world point `(x, y)`, or `None` if it lies outside
    /// the grid (or is not finite).
    pub fn world_to_cell(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        let ix = libm::floor(x / self.resolution);
        let iy = libm::floor(y / self.resolution);
        if ix < 0.0 || iy < 0.0 || ix >= self.width as f64 || iy >= self.height as f64 {
            None
        } else {
            Some((ix as usize, iy as usize))
        }
    }

    /// World coordinates of the centre of cell `(ix, iy)`.
    pub fn cell_center(&self, ix: usize, iy: usize) -> (f64, f64) {
        (
            (ix as f64 + 0.5) * self.resolution,
            (iy as f64 + 0.5) * self.resolution,
        )
    }

    /// "Is this point free?": inside the grid and in a free cell.
    pub fn is_free_point(&self, x: f64, y: f64) -> bool {
        match self.world_to_cell(x, y) {
            Some((ix, iy)) => !self.occupied[iy * self.width + ix],
            None => false,
        }
    }

    /// Marks occupied every cell whose centre lies in the axis-aligned rectangle
    /// `[x0, x1] x [y0, y1]` (metres). With corners on multiples of the resolution,
    /// the filled cells are exactly those the rectangle covers.
    pub fn fill_rect(&mut self, x0: f64, y0: f64, x1: f64, y1: f64) -> Result<()> {
        for (what, v) in [
            ("rectangle x0", x0),
            ("rectangle y0", y0),
            ("rectangle x1", x1),
            ("rectangle y1", y1),
        ] {
            inloop_core::error::check_finite(what, v)?;
        }
        let (xa, xb) = if x0 <= x1 { (x0, x1) } else { (x1, x0) };
        let (ya, yb) = if y0 <= y1 { (y0, y1) } else { (y1, y0) };
        let r = self.resolution;
        // Centre (i + 0.5) r lies in [a, b]  <=>  a / r - 0.5 <= i <= b / r - 0.5.
        let ix_lo = libm::ceil(xa / r - 0.5).max(0.0);
        let ix_hi = libm::floor(xb / r - 0.5).min(self.width as f64 - 1.0);
        let iy_lo = libm::ceil(ya / r - 0.5).max(0.0);
        let iy_hi = libm::floor(yb / r - 0.5).min(self.height as f64 - 1.0);
        if ix_lo > ix_hi || iy_lo > iy_hi {
            return Ok(());
        }
        for iy in iy_lo as usize..=iy_hi as usize {
            for ix in ix_lo as usize..=ix_hi as usize {
                self.occupied[iy * self.width + ix] = true;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn rejects_bad_shapes() {
        assert!(OccGrid::new(0, 3, 0.05).is_err());
        assert!(OccGrid::new(3, 3, f64::NAN).is_err());
        assert!(OccGrid::new(100_000, 100_000, 0.05).is_err());
        assert_eq!(
            OccGrid::from_cells(2, 2, 0.05, vec![false; 3]),
            Err(Error::Shape {
                what: "occupancy flags",
                expected: 4,
                found: 3
            })
        );
    }

    #[test]
    fn world_cell_round_trip_and_fill() {
        let mut g = OccGrid::new(20, 10, 0.05).unwrap();
        assert_eq!(g.world_to_cell(0.0, 0.0), Some((0, 0)));
        assert_eq!(g.world_to_cell(0.999, 0.499), Some((19, 9)));
        assert_eq!(g.world_to_cell(1.0, 0.2), None);
        assert_eq!(g.world_to_cell(-0.001, 0.2), None);
        let (cx, cy) = g.cell_center(3, 4);
        assert_eq!(g.world_to_cell(cx, cy), Some((3, 4)));
        // A 10 cm x 15 cm block at (0.20, 0.10) covers exactly 2 x 3 cells.
        g.fill_rect(0.20, 0.10, 0.30, 0.25).unwrap();
        assert_eq!(g.occupied_count(), 6);
        for iy in 2..5 {
            for ix in 4..6 {
                assert!(g.is_occupied(ix, iy));
            }
        }
        assert!(!g.is_free_point(0.21, 0.11));
        assert!(g.is_free_point(0.19, 0.11));
        assert!(g.is_occupied(-1, 0) && g.is_occupied(0, 10));
    }
}
