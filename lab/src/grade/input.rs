//! The limits a grade keeps, checked before anything is read or allocated, and the map
//! as the ray caster needs it.
//!
//! | what | limit | why |
//! |---|---|---|
//! | map pixels | [`MAX_MAP_CELLS`] = 16 000 000 (4000 × 4000, 200 m square at 5 cm) | the grid is held whole |
//! | map image file | [`MAX_PGM_BYTES`] (16-bit samples of the largest map, plus a header) | read whole |
//! | YAML file (map or AMCL) | [`MAX_YAML_BYTES`] = 4 MiB | read whole; nav2's full params file is 30 kB |
//! | scan or pair file | [`MAX_LOG_BYTES`] = 2 GiB | streamed, never held whole |
//! | scans | [`MAX_SCAN_ROWS`] = 1 000 000 | one span each |
//! | readings | [`MAX_TOTAL_READINGS`] = 10 000 000 | 16 bytes each once graded |
//! | beams per scan | [`MAX_BEAMS_PER_SCAN`] = 100 000 | a 0.1° LiDAR has 3600 |

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

pub use inloop_files::pgm::MAX_MAP_CELLS;
pub use inloop_files::scans::{MAX_BEAMS_PER_SCAN, MAX_SCAN_ROWS, MAX_TOTAL_READINGS};
pub use inloop_files::yaml::MAX_YAML_BYTES;

use super::error::GradeResult;
use crate::world::OccGrid;
use inloop_files::map::{build_map, parse_map_yaml, OccupancyRule};
use inloop_files::{parse_pgm, Cell, ErrorKind, Field, RobotFileError, RosMap, Warning};

/// The largest map image read: 16-bit samples for [`MAX_MAP_CELLS`] pixels, plus 64 KiB
/// of header and comments.
pub const MAX_PGM_BYTES: u64 = 2 * MAX_MAP_CELLS as u64 + 65_536;
/// The largest scan or pair file read (streamed in chunks).
pub const MAX_LOG_BYTES: u64 = 2 << 30;

/// What a file is to a grade, for its size limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A map YAML or an AMCL parameter file (or a model JSON, which the YAML reader reads).
    Yaml,
    /// The map's PGM image.
    Pgm,
    /// A scan or pair CSV.
    Log,
}

impl FileKind {
    /// The most bytes a file of this kind may have.
    pub fn max_bytes(self) -> u64 {
        match self {
            FileKind::Yaml => MAX_YAML_BYTES as u64,
            FileKind::Pgm => MAX_PGM_BYTES,
            FileKind::Log => MAX_LOG_BYTES,
        }
    }
}

/// Refuses a file larger than its kind's limit, from its size alone (call it before
/// reading the file).
pub fn check_file_size(file: &str, kind: FileKind, bytes: u64) -> Result<(), RobotFileError> {
    let max = kind.max_bytes();
    if bytes > max {
        return Err(RobotFileError::new(
            ErrorKind::Limit,
            file,
            None,
            None,
            format!("the file has {bytes} bytes, more than the {max} a grade reads"),
        ));
    }
    Ok(())
}

/// The last path component of `path` (`/` or `\` separated): the label a file goes by in
/// messages and reports, the same on the command line and in the page.
pub fn file_label(path: &str) -> &str {
    path.rsplit(['/', '\\']).next().unwrap_or(path)
}

/// A map ready for ray casting: the grid, where its corner sits in the map frame, and
/// where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct GradeMap {
    /// Occupied unless free (unknown cells stop rays, as in AMCL).
    pub grid: OccGrid,
    /// Map-frame position of the grid's lower-left corner (the YAML's `origin` x, y).
    pub origin: (f64, f64),
    /// The map YAML's label.
    pub yaml_file: String,
    /// The image's label.
    pub pgm_file: String,
    /// Notes from reading the YAML (ignored keys).
    pub warnings: Vec<Warning>,
}

impl GradeMap {
    /// Reads a map_server map from the YAML's text and the image's bytes, with nav2
    /// jazzy's occupancy rule. `pgm_file` must be the file the YAML's `image` names (its
    /// last path component is compared), so a map is never graded against another's image.
    pub fn load(
        yaml_text: &str,
        yaml_file: &str,
        pgm_bytes: &[u8],
        pgm_file: &str,
    ) -> GradeResult<GradeMap> {
        check_file_size(yaml_file, FileKind::Yaml, yaml_text.len() as u64)?;
        check_file_size(pgm_file, FileKind::Pgm, pgm_bytes.len() as u64)?;
        let meta = parse_map_yaml(yaml_text, yaml_file)?;
        if file_label(&meta.image) != file_label(pgm_file) {
            return Err(RobotFileError::new(
                ErrorKind::Value,
                yaml_file,
                image_line(yaml_text),
                Some(Field::Key("image".to_string())),
                format!(
                    "'image' names {}, but the image given is {}",
                    file_label(&meta.image),
                    file_label(pgm_file)
                ),
            )
            .into());
        }
        let pgm = parse_pgm(pgm_bytes, pgm_file)?;
        let map = build_map(&meta, &pgm, OccupancyRule::Nav2Jazzy);
        let grid = occupancy_grid(&map).map_err(|e| {
            RobotFileError::new(
                ErrorKind::Value,
                yaml_file,
                None,
                None,
                format!("the map cannot be ray cast: {e}"),
            )
        })?;
        Ok(GradeMap {
            grid,
            origin: (meta.origin.0, meta.origin.1),
            yaml_file: yaml_file.to_string(),
            pgm_file: pgm_file.to_string(),
            warnings: meta.warnings,
        })
    }

    /// Map-frame extent `(x_min, x_max, y_min, y_max)`, metres.
    pub fn extent(&self) -> (f64, f64, f64, f64) {
        let (ox, oy) = self.origin;
        (ox, ox + self.grid.size_x(), oy, oy + self.grid.size_y())
    }
}

/// The 1-based line of the YAML's `image` key, for a message about it.
fn image_line(text: &str) -> Option<usize> {
    text.lines()
        .position(|l| l.trim_start().starts_with("image"))
        .map(|i| i + 1)
}

/// The map as the lab's ray caster sees it, AMCL's way (`map_calc_range` treats unknown
/// and off-map cells as occupied): an [`OccGrid`] whose cell `(col, row)` is occupied
/// unless it is [`Cell::Free`]. The grid's corner is the map's origin, so a world point
/// `(x, y)` is the grid point `(x − ox, y − oy)`. Here, not in `inloop_files`, so the
/// files crate knows no world.
pub fn occupancy_grid(map: &RosMap) -> inloop_core::Result<OccGrid> {
    let occupied = map.cells.iter().map(|&c| c != Cell::Free).collect();
    OccGrid::from_cells(
        map.width as usize,
        map.height as usize,
        map.resolution,
        occupied,
    )
}

/// A map of `grid`'s cells (occupied or free, none unknown) with its corner at
/// `(origin_x, origin_y)`: what `inloop_files::write_map_yaml` and `write_pgm` turn into
/// files.
pub fn ros_map(grid: &OccGrid, origin_x: f64, origin_y: f64) -> RosMap {
    RosMap {
        width: grid.width() as u32,
        height: grid.height() as u32,
        resolution: grid.resolution(),
        origin: (origin_x, origin_y, 0.0),
        cells: grid
            .cells()
            .iter()
            .map(|&o| if o { Cell::Occupied } else { Cell::Free })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::{occupancy_grid, ros_map};
    use crate::world::{apartment, cast_ray};
    use alloc::vec;
    use alloc::vec::Vec;
    use inloop_files::{load_map, write_map_yaml, write_pgm, Cell, OccupancyRule, RosMap};

    /// The Apartment written as map_saver would and read back is the same grid, cell for
    /// cell; unknown cells become occupied for the ray caster, as in AMCL.
    #[test]
    fn grids_round_trip_and_unknown_stops_rays() {
        let grid = apartment();
        let map = ros_map(&grid, 0.0, 0.0);
        let (back, _) = load_map(
            &write_map_yaml(&map, "apartment.pgm"),
            "apartment.yaml",
            &write_pgm(&map),
            "apartment.pgm",
            OccupancyRule::Nav2Jazzy,
        )
        .unwrap();
        assert_eq!(occupancy_grid(&back).unwrap(), grid);
        let odd = RosMap {
            width: 3,
            height: 1,
            resolution: 0.5,
            origin: (0.0, 0.0, 0.0),
            cells: vec![Cell::Free, Cell::Unknown, Cell::Occupied],
        };
        let g = occupancy_grid(&odd).unwrap();
        assert_eq!(g.cells(), &[false, true, true]);
        assert_eq!(cast_ray(&g, 0.25, 0.25, 0.0, 10.0), 0.25);
    }

    /// A hand-made map whose cells do not fill it, or whose resolution is not a number,
    /// is refused by the grid, not a panic.
    #[test]
    fn inconsistent_maps_are_refused() {
        let odd = RosMap {
            width: 3,
            height: 3,
            resolution: f64::NAN,
            origin: (0.0, 0.0, 0.0),
            cells: Vec::new(),
        };
        assert!(occupancy_grid(&odd).is_err());
        let short = RosMap {
            resolution: 0.5,
            ..odd
        };
        assert!(occupancy_grid(&short).is_err());
    }
}
