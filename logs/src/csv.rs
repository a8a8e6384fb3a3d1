//! The grade's scan log written from a recording: one CSV row per scan, in the format
//! `inloop_files::scans` reads, so a bag, a CARMEN log and a hand-written CSV reach
//! the grade through the same reader (one path for every input).
//!
//! Numbers are written in Rust's shortest round-trip form (`{:?}`), which the CSV reader
//! parses back to the same bits: the CSV is the recording, not an approximation of it.

use crate::error::{LogError, Place};
use inloop_files::json::write_f64;

/// The CSV header this module writes: the laser's pose, the beam geometry, the ranges.
pub const HEADER: &str = "x,y,theta,angle_min,angle_increment,range_min,range_max,ranges\n";

/// One scan as the grade reads it: the laser's pose in the map frame and its readings.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanRow {
    /// The scan's stamp (s), for ordering and messages; not written.
    pub stamp: f64,
    /// Where in the recording the scan came from (a CARMEN line, a bag message), so a
    /// fault the grade finds in the row is reported there; not written.
    pub origin: Place,
    /// The laser's pose in the map frame: x (m), y (m), theta (rad).
    pub pose: [f64; 3],
    /// Beam 0's bearing relative to the laser (rad).
    pub angle_min: f64,
    /// The step between beams (rad).
    pub angle_increment: f64,
    /// The sensor's minimum valid range (m).
    pub range_min: f64,
    /// The sensor's maximum range (m).
    pub range_max: f64,
    /// One reading per beam; REP 117's `+inf` (no return), `-inf` (too close) and `nan`
    /// (erroneous) as they are.
    pub ranges: Vec<f64>,
}

/// Appends `x` in the files crate's one shortest round-trip form ([`write_f64`]), REP 117's
/// specials as `inf`, `-inf`, `nan`.
fn number(out: &mut String, x: f64) {
    if x.is_nan() {
        out.push_str("nan");
    } else if x == f64::INFINITY {
        out.push_str("inf");
    } else if x == f64::NEG_INFINITY {
        out.push_str("-inf");
    } else {
        write_f64(out, x);
    }
}

impl ScanRow {
    /// A fault found in this row downstream (by the grade's reader), reported at the row's
    /// origin in the recording: `rec.clf line 74, field 'x': ...`.
    pub fn fault(&self, file: &str, field: Option<&str>, message: impl Into<String>) -> LogError {
        LogError::new(file, self.origin.clone(), field, message)
    }

    /// Appends the row's CSV line (with its `\n`) to `out`.
    pub fn write_csv(&self, out: &mut String) {
        let fixed = [
            self.pose[0],
            self.pose[1],
            self.pose[2],
            self.angle_min,
            self.angle_increment,
            self.range_min,
            self.range_max,
        ];
        for (i, v) in fixed.iter().chain(self.ranges.iter()).enumerate() {
            if i > 0 {
                out.push(',');
            }
            number(out, *v);
        }
        out.push('\n');
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_round_trip_through_text() {
        let row = ScanRow {
            stamp: 0.0,
            origin: Place::File,
            pose: [0.1 + 0.2, -1e-7, 3.0],
            angle_min: -0.5,
            angle_increment: f64::from(std::f32::consts::FRAC_PI_4),
            range_min: 0.0,
            range_max: 8.0,
            ranges: vec![1.5, f64::INFINITY, f64::NEG_INFINITY, f64::NAN],
        };
        let mut s = String::new();
        row.write_csv(&mut s);
        assert_eq!(
            s,
            "0.30000000000000004,-1e-7,3.0,-0.5,0.7853981852531433,0.0,8.0,1.5,inf,-inf,nan\n"
        );
        let cells: Vec<f64> = s.trim().split(',').map(|c| c.parse().unwrap()).collect();
        assert_eq!(cells[0].to_bits(), (0.1f64 + 0.2).to_bits());
        assert_eq!(
            cells[4].to_bits(),
            f64::from(std::f32::consts::FRAC_PI_4).to_bits()
        );
    }
}
