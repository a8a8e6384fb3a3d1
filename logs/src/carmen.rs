//! CARMEN logs (`.log`, `.clf`; gzip or not): the laser lines, with their poses, as the
//! grade's scans, read line by line (never held whole).
//!
//! Lines read (everything else, `ODOM`, `TRUEPOS`, `NMEA`, comments, is counted and
//! skipped):
//!
//! - `FLASER n r1 … rn x y theta odom_x odom_y odom_theta [ipc_timestamp host logger_timestamp]`
//!   (the front laser; `RLASER` the rear one). The beam geometry is GMapping's for these
//!   old lines: beam 0 at −90°, a step of 1° for 180 or 181 beams, 0.5° for 360 or 361,
//!   else the log's `PARAM laser_front_laser_resolution` (degrees). The maximum range is
//!   `PARAM robot_front_laser_max` (or the caller's). The pose is `x y theta`: a
//!   corrected log's laser pose, taken as it is ([`PoseOf::Laser`]); [`PoseOf::Robot`]
//!   adds `PARAM robot_frontlaser_offset` (and `_side_offset`, `_angular_offset`).
//! - `ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode n r1 … rn
//!   m e1 … em laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv fsd ssd
//!   turn_axis [timestamp host logger_timestamp]` (`ROBOTLASER2` the rear one): the
//!   geometry as the line states it, the pose the line's laser pose.
//!
//! A line's stamp is its `ipc_timestamp` (`timestamp` for `ROBOTLASER`); an old line
//! without one is stamped with its line number, which keeps the log's order. `RAWLASER`
//! lines carry no pose and are skipped, counted.
//!
//! No-return codes: a reading at or above the maximum range (a SICK's "no echo" value)
//! is written as `+inf` (REP 117's no return, graded as a max-range reading), and a
//! reading at or below 0 as `nan` (erroneous, set aside and counted).
//!
//! Every malformed line is refused with its number and the field at fault.

use std::collections::BTreeMap;
use std::io::{BufRead, Read};
use std::path::Path;

use crate::csv::ScanRow;
use crate::error::{LogError, LogResult, Place};

/// Which laser of the log is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Laser {
    /// `FLASER` and `ROBOTLASER1`.
    #[default]
    Front,
    /// `RLASER` and `ROBOTLASER2`.
    Rear,
}

/// What an `FLASER` / `RLASER` line's `x y theta` is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PoseOf {
    /// The laser's pose (a corrected log): taken as it is.
    #[default]
    Laser,
    /// The robot's: the log's laser offset is added.
    Robot,
}

/// How a CARMEN log is read.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CarmenOptions {
    /// Which laser.
    pub laser: Laser,
    /// What `FLASER`'s pose is.
    pub pose_of: PoseOf,
    /// The maximum range (m), over the log's `PARAM`.
    pub max_range: Option<f64>,
}

/// What a CARMEN log held.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CarmenSummary {
    /// Lines read.
    pub lines: usize,
    /// Laser lines turned into scans.
    pub scans: usize,
    /// Other lines skipped, by their first word.
    pub skipped: BTreeMap<String, usize>,
    /// The `PARAM`s the reading used, `name value`.
    pub params_used: Vec<String>,
    /// The line kind the scans came from (`FLASER`, `ROBOTLASER1`, ...).
    pub kind: Option<String>,
}

/// The most bytes one line may have (a 1,000-beam line is ~10 kB).
pub const MAX_CARMEN_LINE: usize = 1 << 20;
/// The most beams one line may state.
pub const MAX_CARMEN_BEAMS: usize = 100_000;

struct Line<'a> {
    file: &'a str,
    number: usize,
    words: std::iter::Peekable<std::str::SplitWhitespace<'a>>,
}

impl<'a> Line<'a> {
    fn err(&self, field: &str, msg: String) -> LogError {
        LogError::new(self.file, Place::Line(self.number), Some(field), msg)
    }

    fn word(&mut self, field: &str) -> LogResult<&'a str> {
        self.words
            .next()
            .ok_or_else(|| self.err(field, "the line ends before this field".to_string()))
    }

    fn number(&mut self, field: &str) -> LogResult<f64> {
        let w = self.word(field)?;
        match inloop_files::decimal::parse_decimal(w) {
            Some(v) if v.is_finite() => Ok(v),
            _ => Err(self.err(field, format!("'{w}' is not a finite number"))),
        }
    }

    fn count(&mut self, field: &str) -> LogResult<usize> {
        let w = self.word(field)?;
        let n: usize = w
            .parse()
            .map_err(|_| self.err(field, format!("'{w}' is not a count")))?;
        if n > MAX_CARMEN_BEAMS {
            return Err(self.err(
                field,
                format!("{n} beams, more than the {MAX_CARMEN_BEAMS} a line may hold"),
            ));
        }
        Ok(n)
    }

    fn ranges(&mut self, n: usize) -> LogResult<Vec<f64>> {
        (0..n)
            .map(|k| self.number(&format!("range[{k}]")))
            .collect()
    }
}

/// The log's `PARAM`s as read so far.
#[derive(Debug, Default)]
struct Params(BTreeMap<String, (String, usize)>);

impl Params {
    fn number(&self, file: &str, name: &str) -> LogResult<Option<f64>> {
        let Some((v, line)) = self.0.get(name) else {
            return Ok(None);
        };
        match v.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(Some(x)),
            _ => Err(LogError::new(
                file,
                Place::Line(*line),
                Some(name),
                format!("PARAM {name} is '{v}', not a finite number"),
            )),
        }
    }
}

/// Opens a log for [`read_carmen`], un-gzipping it when it starts with gzip's magic bytes
/// (`.log.gz`, `.clf.gz`, or a gzipped file under any name).
pub fn open_log(path: &Path) -> LogResult<Box<dyn BufRead>> {
    let label = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let file = std::fs::File::open(path).map_err(|e| LogError::file(&label, e.to_string()))?;
    let mut reader = std::io::BufReader::new(file);
    let head = reader
        .fill_buf()
        .map_err(|e| LogError::file(&label, e.to_string()))?;
    if head.starts_with(&[0x1f, 0x8b]) {
        let gz = flate2::bufread::MultiGzDecoder::new(reader);
        Ok(Box::new(std::io::BufReader::new(gz)))
    } else {
        Ok(Box::new(reader))
    }
}

/// Reads the log from `input` (already un-gzipped: [`open_log`]), handing each scan to `sink` as it is
/// read.
pub fn read_carmen(
    file: &str,
    mut input: impl BufRead,
    options: &CarmenOptions,
    mut sink: impl FnMut(ScanRow) -> LogResult<()>,
) -> LogResult<CarmenSummary> {
    let (flaser, robotlaser, side) = match options.laser {
        Laser::Front => ("FLASER", "ROBOTLASER1", "front"),
        Laser::Rear => ("RLASER", "ROBOTLASER2", "rear"),
    };
    let mut summary = CarmenSummary::default();
    let mut params = Params::default();
    let mut buf = Vec::new();
    let mut number = 0usize;
    loop {
        buf.clear();
        let n = input
            .by_ref()
            .take(MAX_CARMEN_LINE as u64 + 1)
            .read_until(b'\n', &mut buf)
            .map_err(|e| LogError::new(file, Place::Line(number + 1), None, e.to_string()))?;
        if n == 0 {
            break;
        }
        number += 1;
        if buf.len() > MAX_CARMEN_LINE {
            return Err(LogError::new(
                file,
                Place::Line(number),
                None,
                format!("the line is longer than {MAX_CARMEN_LINE} bytes"),
            ));
        }
        let text = std::str::from_utf8(&buf).map_err(|_| {
            LogError::new(
                file,
                Place::Line(number),
                None,
                "the line is not UTF-8 text",
            )
        })?;
        let mut line = Line {
            file,
            number,
            words: text.split_whitespace().peekable(),
        };
        let Some(kind) = line.words.next() else {
            continue;
        };
        if kind == "PARAM" {
            let name = line.word("name")?.to_string();
            let value = line.word("value")?.to_string();
            params.0.insert(name, (value, number));
        } else if kind == flaser {
            let row = old_laser(&mut line, &params, options, side)?;
            summary.kind.get_or_insert_with(|| kind.to_string());
            summary.scans += 1;
            sink(row)?;
        } else if kind == robotlaser {
            let row = robot_laser(&mut line, options)?;
            summary.kind.get_or_insert_with(|| kind.to_string());
            summary.scans += 1;
            sink(row)?;
        } else {
            *summary.skipped.entry(kind.to_string()).or_insert(0) += 1;
        }
    }
    summary.lines = number;
    if summary.scans == 0 {
        return Err(LogError::file(
            file,
            format!("the log has no {flaser} or {robotlaser} line ({number} lines read)"),
        ));
    }
    for name in [
        format!("robot_{side}laser_offset"),
        format!("robot_{side}laser_side_offset"),
        format!("robot_{side}laser_angular_offset"),
        format!("robot_{side}_laser_max"),
        format!("laser_{side}_laser_resolution"),
    ] {
        if let Some((v, _)) = params.0.get(&name) {
            summary.params_used.push(format!("{name} {v}"));
        }
    }
    Ok(summary)
}

/// The readings with CARMEN's codes made REP 117's: at or past the maximum, no return;
/// at or below zero, erroneous.
fn rep117(ranges: Vec<f64>, max: f64) -> Vec<f64> {
    ranges
        .into_iter()
        .map(|r| {
            if r >= max {
                f64::INFINITY
            } else if r <= 0.0 {
                f64::NAN
            } else {
                r
            }
        })
        .collect()
}

fn old_laser(
    line: &mut Line<'_>,
    params: &Params,
    options: &CarmenOptions,
    side: &str,
) -> LogResult<ScanRow> {
    let n = line.count("num_readings")?;
    let ranges = line.ranges(n)?;
    let x = line.number("x")?;
    let y = line.number("y")?;
    let theta = line.number("theta")?;
    for f in ["odom_x", "odom_y", "odom_theta"] {
        line.number(f)?;
    }
    let stamp = match line.words.peek() {
        Some(_) => line.number("ipc_timestamp")?,
        None => line.number as f64,
    };
    let step_deg = match n {
        180 | 181 => 1.0,
        360 | 361 => 0.5,
        _ => match params.number(line.file, &format!("laser_{side}_laser_resolution"))? {
            Some(r) if r > 0.0 => r,
            _ => {
                return Err(line.err(
                    "num_readings",
                    format!(
                        "{n} beams: the beam step is known for 180, 181, 360 or 361 beams; give it with PARAM laser_{side}_laser_resolution (degrees)"
                    ),
                ))
            }
        },
    };
    let max_name = format!("robot_{side}_laser_max");
    let range_max = match options.max_range {
        Some(m) => m,
        None => params.number(line.file, &max_name)?.ok_or_else(|| {
            line.err(
                "num_readings",
                format!("the maximum range is not in the log (PARAM {max_name}): give it with --max-range"),
            )
        })?,
    };
    let mut pose = [x, y, theta];
    if options.pose_of == PoseOf::Robot {
        let dx = params
            .number(line.file, &format!("robot_{side}laser_offset"))?
            .unwrap_or(0.0);
        let dy = params
            .number(line.file, &format!("robot_{side}laser_side_offset"))?
            .unwrap_or(0.0);
        let dt = params
            .number(line.file, &format!("robot_{side}laser_angular_offset"))?
            .unwrap_or(0.0);
        let (s, c) = theta.sin_cos();
        pose = [x + c * dx - s * dy, y + s * dx + c * dy, theta + dt];
    }
    Ok(ScanRow {
        stamp,
        origin: Place::Line(line.number),
        pose,
        angle_min: -std::f64::consts::FRAC_PI_2,
        angle_increment: step_deg.to_radians(),
        range_min: 0.0,
        range_max,
        ranges: rep117(ranges, range_max),
    })
}

fn robot_laser(line: &mut Line<'_>, options: &CarmenOptions) -> LogResult<ScanRow> {
    line.word("laser_type")?;
    let start = line.number("start_angle")?;
    line.number("field_of_view")?;
    let step = line.number("angular_resolution")?;
    if step == 0.0 {
        return Err(line.err("angular_resolution", "the beam step is 0".to_string()));
    }
    let stated_max = line.number("maximum_range")?;
    line.number("accuracy")?;
    line.word("remission_mode")?;
    let n = line.count("num_readings")?;
    let ranges = line.ranges(n)?;
    let m = line.count("num_remissions")?;
    for k in 0..m {
        line.number(&format!("remission[{k}]"))?;
    }
    let x = line.number("laser_pose_x")?;
    let y = line.number("laser_pose_y")?;
    let theta = line.number("laser_pose_theta")?;
    for f in [
        "robot_pose_x",
        "robot_pose_y",
        "robot_pose_theta",
        "laser_tv",
        "laser_rv",
        "forward_safety_dist",
        "side_safety_dist",
        "turn_axis",
    ] {
        line.number(f)?;
    }
    let stamp = match line.words.peek() {
        Some(_) => line.number("timestamp")?,
        None => line.number as f64,
    };
    let range_max = options.max_range.unwrap_or(stated_max);
    if range_max.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return Err(line.err(
            "maximum_range",
            format!("{range_max} is not a positive range"),
        ));
    }
    Ok(ScanRow {
        stamp,
        origin: Place::Line(line.number),
        pose: [x, y, theta],
        angle_min: start,
        angle_increment: step,
        range_min: 0.0,
        range_max,
        ranges: rep117(ranges, range_max),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str, options: &CarmenOptions) -> LogResult<(Vec<ScanRow>, CarmenSummary)> {
        let mut rows = Vec::new();
        let s = read_carmen("t.log", text.as_bytes(), options, |r| {
            rows.push(r);
            Ok(())
        })?;
        Ok((rows, s))
    }

    fn flaser(n: usize, tail: &str) -> String {
        let ranges: Vec<String> = (0..n)
            .map(|k| format!("{}", 1.0 + k as f64 * 0.01))
            .collect();
        format!("FLASER {n} {} {tail}\n", ranges.join(" "))
    }

    #[test]
    fn an_old_180_beam_line_has_gmappings_geometry() {
        let text = format!(
            "# a comment\nPARAM robot_front_laser_max 50.0\nPARAM robot_frontlaser_offset 0.2\nODOM 0 0 0 0 0 0 1 h 1\n{}",
            flaser(181, "1.0 2.0 0.5 1.1 2.1 0.6 100.25 host 100.3")
        );
        let (rows, s) = read(&text, &CarmenOptions::default()).unwrap();
        assert_eq!(rows.len(), 1);
        let r = &rows[0];
        assert_eq!(r.angle_min, -std::f64::consts::FRAC_PI_2);
        assert_eq!(r.angle_increment, 1f64.to_radians());
        assert_eq!(r.range_max, 50.0);
        assert_eq!(r.pose, [1.0, 2.0, 0.5]);
        assert_eq!(r.stamp, 100.25);
        assert_eq!(s.skipped.get("ODOM"), Some(&1));
        // As the robot's pose: the laser 0.2 m ahead.
        let robot = CarmenOptions {
            pose_of: PoseOf::Robot,
            ..CarmenOptions::default()
        };
        let (rows, _) = read(&text, &robot).unwrap();
        assert!((rows[0].pose[0] - (1.0 + 0.2 * 0.5f64.cos())).abs() < 1e-15);
    }

    #[test]
    fn no_return_codes_become_rep_117() {
        let text = "ROBOTLASER1 0 -1.5 3.0 1.0 8.0 0.01 0 4 1.0 8.0 9.5 0.0 0 0.5 0.5 0.1 0 0 0 0 0 0 0 0 7.5 h 7.6\n";
        let (rows, _) = read(text, &CarmenOptions::default()).unwrap();
        let r = &rows[0].ranges;
        assert_eq!(r[0], 1.0);
        assert_eq!(r[1], f64::INFINITY);
        assert_eq!(r[2], f64::INFINITY);
        assert!(r[3].is_nan());
        assert_eq!(rows[0].pose, [0.5, 0.5, 0.1]);
        assert_eq!(rows[0].angle_min, -1.5);
    }

    #[test]
    fn a_malformed_line_is_named_by_number_and_field() {
        let text = format!(
            "PARAM robot_front_laser_max 50\n{}",
            flaser(180, "1.0 abc 0.5 0 0 0")
        );
        let e = read(&text, &CarmenOptions::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.log line 2, field 'y': 'abc' is not a finite number"
        );
        let text = "FLASER 3 1.0 2.0\n";
        let e = read(text, &CarmenOptions::default()).unwrap_err();
        assert_eq!(e.place, Place::Line(1));
        assert_eq!(e.field.as_deref(), Some("range[2]"));
        let e = read(&flaser(180, "1 2 0.5 0 0 0"), &CarmenOptions::default()).unwrap_err();
        assert!(e.to_string().contains("PARAM robot_front_laser_max"), "{e}");
        let e = read(&flaser(90, "1 2 0.5 0 0 0"), &CarmenOptions::default()).unwrap_err();
        assert!(
            e.to_string().contains("laser_front_laser_resolution"),
            "{e}"
        );
        let e = read("FLASER 99999999 1\n", &CarmenOptions::default()).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("num_readings"));
        let e = read("ODOM 1 2 3\n", &CarmenOptions::default()).unwrap_err();
        assert!(
            e.to_string().contains("no FLASER or ROBOTLASER1 line"),
            "{e}"
        );
    }
}
