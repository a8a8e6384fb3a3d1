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

pub use crate::robot::pgm::MAX_MAP_CELLS;
pub use crate::robot::scans::{MAX_BEAMS_PER_SCAN, MAX_SCAN_ROWS, MAX_TOTAL_READINGS};
pub use crate::robot::yaml::MAX_YAML_BYTES;

use super::error::GradeResult;
use crate::robot::map::{build_map, parse_map_yaml, OccupancyRule};
use crate::robot::{parse_pgm, ErrorKind, Field, RobotFileError, Warning};
use crate::world::OccGrid;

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
        let grid = map.occupancy_grid().map_err(|e| {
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
