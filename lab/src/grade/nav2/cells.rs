//! nav2 AMCL's own map: `convertMap`'s cells and `MAP_GXWX`'s world-to-cell rule.
//!
//! AMCL keeps the OccupancyGrid's cells (occupancy 0 free, 100 occupied, anything else
//! unknown) but moves its origin to the map's middle cell, `origin + (size / 2) · scale`
//! (integer division), and finds a point's cell by rounding, `floor((x − origin) / scale
//! + 0.5) + size / 2`. So AMCL's cell `i` is centred where map_server's cell `i` begins:
//! every cell sits half a cell towards the map's corner from where map_server draws it.
//! The scale is the OccupancyGrid's `resolution`, a float32 (see [`Nav2Map::from_cells`]).

use alloc::vec::Vec;

use inloop_files::map::{Cell, RosMap};

/// AMCL's occupancy state of an unknown cell (`occ_state` 0).
pub const UNKNOWN: i8 = 0;
/// AMCL's occupancy state of a free cell.
pub const FREE: i8 = -1;
/// AMCL's occupancy state of an occupied cell.
pub const OCCUPIED: i8 = 1;

/// The map as nav2's AMCL holds it (`map_t`): sizes, scale, the shifted origin and each
/// cell's occupancy state (−1 free, 0 unknown, +1 occupied), cell `(i, j)` at `i + j · size_x`.
#[derive(Debug, Clone, PartialEq)]
pub struct Nav2Map {
    /// Cells per row (`info.width`).
    pub size_x: i64,
    /// Rows (`info.height`).
    pub size_y: i64,
    /// Metres per cell: the float32 `info.resolution`, widened.
    pub scale: f64,
    /// `info.origin.x + (size_x / 2) · scale`.
    pub origin_x: f64,
    /// `info.origin.y + (size_y / 2) · scale`.
    pub origin_y: f64,
    /// Occupancy state per cell, row 0 at the bottom.
    pub occ_state: Vec<i8>,
}

impl Nav2Map {
    /// `convertMap` of an OccupancyGrid of `width × height` cells (row 0 at the bottom)
    /// whose corner is at `origin` (float64 in the message). `resolution` is rounded to
    /// float32, as the message carries it (map_server parses the YAML's value into a
    /// float32 field), then widened: nav2 computes with that value.
    pub fn from_cells(
        width: u32,
        height: u32,
        resolution: f64,
        origin: (f64, f64),
        cells: impl IntoIterator<Item = Cell>,
    ) -> Nav2Map {
        let size_x = i64::from(width);
        let size_y = i64::from(height);
        let scale = resolution as f32 as f64;
        let occ_state = cells
            .into_iter()
            .map(|c| match c {
                Cell::Free => FREE,
                Cell::Occupied => OCCUPIED,
                Cell::Unknown => UNKNOWN,
            })
            .collect();
        Nav2Map {
            size_x,
            size_y,
            scale,
            origin_x: origin.0 + (size_x / 2) as f64 * scale,
            origin_y: origin.1 + (size_y / 2) as f64 * scale,
            occ_state,
        }
    }

    /// AMCL's map of a map_server map.
    pub fn from_ros(map: &RosMap) -> Nav2Map {
        Nav2Map::from_cells(
            map.width,
            map.height,
            map.resolution,
            (map.origin.0, map.origin.1),
            map.cells.iter().copied(),
        )
    }

    /// `MAP_GXWX`: the column of world x (unbounded; off-map columns are returned as they
    /// are, saturated far beyond any map).
    pub fn gxwx(&self, x: f64) -> i64 {
        grid_coord(x, self.origin_x, self.scale, self.size_x)
    }

    /// `MAP_GYWY`: the row of world y.
    pub fn gywy(&self, y: f64) -> i64 {
        grid_coord(y, self.origin_y, self.scale, self.size_y)
    }

    /// `MAP_VALID`: whether `(i, j)` lies on the map.
    pub fn valid(&self, i: i64, j: i64) -> bool {
        i >= 0 && i < self.size_x && j >= 0 && j < self.size_y
    }

    /// `MAP_INDEX` of an on-map cell.
    pub fn index(&self, i: i64, j: i64) -> usize {
        (i + j * self.size_x) as usize
    }

    /// The occupancy state of `(i, j)`, `None` off the map.
    pub fn state(&self, i: i64, j: i64) -> Option<i8> {
        if self.valid(i, j) {
            self.occ_state.get(self.index(i, j)).copied()
        } else {
            None
        }
    }

    /// `MAP_WXGX`: the world x of column `i`'s centre (AMCL's convention).
    pub fn wxgx(&self, i: i64) -> f64 {
        self.origin_x + (i - self.size_x / 2) as f64 * self.scale
    }

    /// `MAP_WYGY`: the world y of row `j`'s centre.
    pub fn wygy(&self, j: i64) -> f64 {
        self.origin_y + (j - self.size_y / 2) as f64 * self.scale
    }
}

/// `floor((v − origin) / scale + 0.5) + size / 2`, as an integer (C converts the double
/// to int; far-off values saturate here instead of being undefined).
fn grid_coord(v: f64, origin: f64, scale: f64, size: i64) -> i64 {
    let f = libm::floor((v - origin) / scale + 0.5) + (size / 2) as f64;
    // `as` saturates and sends NaN to 0; no finite pose reaches either.
    f as i64
}

impl Nav2Map {
    /// AMCL's map of a map_server map given as its YAML's text and image's bytes, read
    /// with nav2 jazzy's occupancy rule: the same checks as [`GradeMap::load`] (which
    /// the caller has passed), then the cells as `convertMap` holds them.
    ///
    /// [`GradeMap::load`]: crate::grade::GradeMap::load
    pub fn load(
        yaml_text: &str,
        yaml_file: &str,
        pgm_bytes: &[u8],
        pgm_file: &str,
    ) -> Result<Nav2Map, inloop_files::RobotFileError> {
        let (map, _) = inloop_files::map::load_map(
            yaml_text,
            yaml_file,
            pgm_bytes,
            pgm_file,
            inloop_files::map::OccupancyRule::Nav2Jazzy,
        )?;
        Ok(Nav2Map::from_ros(&map))
    }
}
