//! A robot's readings as a grade needs them: `(z*, z)` pairs grouped by scan, with the
//! expected range `z*` ray-cast on the user's map (learn_observation_model, line 4, on a
//! real robot's log: the transfer test of §9.3.4), read in one streaming pass.
//!
//! **Scans.** Beam `k` of a scan taken at the laser pose `(x, y, theta)` points along
//! `theta + wrap(angle_min + k · angle_increment)` (the beam's bearing wrapped into
//! `[-pi, pi)`, as the lab's own beam layouts are); `z*` is the exact grid traversal of
//! [`cast_ray`] from `(x − ox, y − oy)` on the map's grid, capped at the grade's maximum
//! range. A pose outside the map is an error; a pose inside an occupied or unknown cell
//! (a localization or map fault: every beam would expect range 0) sets its scan aside,
//! counted.
//!
//! **Readings** follow the LaserScan conventions (REP 117): a finite range in
//! `[range_min, range_max]` is graded (at or beyond the maximum range it is a max-range
//! reading, Chapter 10's atom); `+inf`, "no return within range", is graded as a
//! max-range reading; `-inf` (too close), `nan` (erroneous) and finite values outside
//! the sensor's interval are set aside and counted, never silently dropped.
//!
//! **One maximum range.** A beam model has one `max_range`: every scan must report the
//! same `range_max` (after an AMCL file's `laser_max_range` cap), else the scan that
//! differs is refused.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::borrow::Borrow;

use super::error::GradeResult;
use super::input::GradeMap;
use crate::world::{cast_ray, wrap_angle};
use inloop_files::pairs::{Pair, PairStream};
use inloop_files::scans::{InvalidReason, Progress, Reading, Scan, ScanStream, SplitTag};
use inloop_files::{ErrorKind, Field, RobotFileError, Warning};

/// The range window a grade reads readings in, beyond what each file states: an AMCL
/// file's `laser_max_range` and `laser_min_range`, when positive (as `AmclNode` applies
/// them).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RangeWindow {
    /// Readings and expected ranges are capped here when it is below the file's maximum.
    pub max_cap: Option<f64>,
    /// Readings below this (when above the file's minimum) are set aside.
    pub min_floor: Option<f64>,
}

impl RangeWindow {
    fn max(&self, stated: f64) -> f64 {
        match self.max_cap {
            Some(cap) if cap > 0.0 && cap < stated => cap,
            _ => stated,
        }
    }

    fn min(&self, stated: f64) -> f64 {
        match self.min_floor {
            Some(floor) if floor > stated => floor,
            _ => stated,
        }
    }
}

/// One scan's readings in [`Readings::pairs`]: where it came from and where it goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScanSpan {
    /// The 1-based line of the scan (of its first reading, for pair files).
    pub line: usize,
    /// Index of its first graded reading in [`Readings::pairs`].
    pub start: usize,
    /// How many of its readings are graded.
    pub len: usize,
    /// The split the file assigns it, if the file has a `split` column.
    pub tag: Option<SplitTag>,
}

/// How many readings of each kind were read, graded or set aside.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ReadingTally {
    /// Finite readings in range, graded as they are.
    pub ranges: u64,
    /// `+inf` readings, graded as max-range readings.
    pub no_returns: u64,
    /// `-inf` readings, set aside.
    pub too_close: u64,
    /// `nan` readings, set aside.
    pub not_a_number: u64,
    /// Finite readings below the minimum range, set aside.
    pub below_min: u64,
    /// Finite readings above the file's maximum range, set aside.
    pub above_max: u64,
    /// Readings of scans whose pose lies in an occupied or unknown cell, set aside.
    pub in_obstacle: u64,
    /// Scans set aside because their pose lies in an occupied or unknown cell.
    pub scans_in_obstacle: u64,
}

impl ReadingTally {
    /// Readings graded.
    pub fn graded(&self) -> u64 {
        self.ranges + self.no_returns
    }

    /// Readings set aside.
    pub fn skipped(&self) -> u64 {
        self.too_close + self.not_a_number + self.below_min + self.above_max + self.in_obstacle
    }

    /// Every kind with its count and the reason, in report order.
    pub fn kinds(&self) -> [(&'static str, u64, &'static str); 8] {
        [
            ("ranges", self.ranges, "finite, in range: graded"),
            (
                "no_returns",
                self.no_returns,
                "+inf, no return within range: graded as max-range readings",
            ),
            (
                "too_close",
                self.too_close,
                "-inf, too close to measure: set aside",
            ),
            (
                "not_a_number",
                self.not_a_number,
                "nan, erroneous: set aside",
            ),
            (
                "below_min",
                self.below_min,
                "below the minimum range: set aside",
            ),
            (
                "above_max",
                self.above_max,
                "above the sensor's maximum range: set aside",
            ),
            (
                "in_obstacle",
                self.in_obstacle,
                "of scans taken from inside an occupied or unknown cell: set aside",
            ),
            (
                "scans_in_obstacle",
                self.scans_in_obstacle,
                "scans taken from inside an occupied or unknown cell: set aside",
            ),
        ]
    }

    /// One warning per kind of reading set aside, with its count and reason.
    pub fn warnings(&self, file: &str) -> Vec<Warning> {
        let mut out = Vec::new();
        let skipped = [
            (self.too_close, "-inf (too close to measure)"),
            (self.not_a_number, "nan (erroneous)"),
            (self.below_min, "below the minimum range"),
            (self.above_max, "above the sensor's maximum range"),
        ];
        for (n, why) in skipped {
            if n > 0 {
                out.push(Warning::new(
                    file,
                    None,
                    None,
                    format!("{n} reading{} set aside: {why}", plural(n)),
                ));
            }
        }
        if self.scans_in_obstacle > 0 {
            out.push(Warning::new(
                file,
                None,
                None,
                format!(
                    "{} scan{} ({} readings) set aside: the pose lies in an occupied or unknown map cell",
                    self.scans_in_obstacle,
                    plural(self.scans_in_obstacle),
                    self.in_obstacle
                ),
            ));
        }
        out
    }
}

fn plural(n: u64) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

/// Where the readings came from.
#[derive(Debug, Clone, PartialEq)]
pub enum ReadingSource {
    /// A scan CSV, ray cast on a map.
    Scans {
        /// The scan file's label.
        file: String,
        /// The map YAML's label.
        map_yaml: String,
        /// The map image's label.
        map_pgm: String,
        /// Data rows read.
        rows: usize,
    },
    /// A `z_star, z` pair CSV.
    Pairs {
        /// The pair file's label.
        file: String,
        /// Data rows read.
        rows: usize,
    },
}

impl ReadingSource {
    /// The label of the file the readings were read from.
    pub fn file(&self) -> &str {
        match self {
            ReadingSource::Scans { file, .. } | ReadingSource::Pairs { file, .. } => file,
        }
    }
}

/// A robot's graded readings, grouped by scan, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Readings {
    /// Where they came from.
    pub source: ReadingSource,
    /// The maximum range every reading and expected range is measured against (m).
    pub max_range: f64,
    /// `(z*, z)` of every graded reading, scan after scan.
    pub pairs: Vec<(f64, f64)>,
    /// The scans, in file order.
    pub scans: Vec<ScanSpan>,
    /// What was read, graded and set aside.
    pub tally: ReadingTally,
    /// Ignored columns, readings set aside, and the map's notes.
    pub warnings: Vec<Warning>,
}

/// Sorts a classified reading into the tally; returns the value to grade, if any.
fn graded_value(
    reading: &Reading,
    min_range: f64,
    max_range: f64,
    tally: &mut ReadingTally,
) -> Option<f64> {
    match *reading {
        Reading::Range(z) if z < min_range => {
            tally.below_min += 1;
            None
        }
        Reading::Range(z) => {
            tally.ranges += 1;
            Some(z.min(max_range))
        }
        Reading::NoReturn => {
            tally.no_returns += 1;
            Some(max_range)
        }
        Reading::TooClose => {
            tally.too_close += 1;
            None
        }
        Reading::Invalid(InvalidReason::NotANumber) => {
            tally.not_a_number += 1;
            None
        }
        Reading::Invalid(InvalidReason::BelowMin(_)) => {
            tally.below_min += 1;
            None
        }
        Reading::Invalid(InvalidReason::AboveMax(_)) => {
            tally.above_max += 1;
            None
        }
    }
}

/// The maximum range fixed by the first scan or the header, and where.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FixedMax {
    value: f64,
    line: usize,
}

/// Reads a scan CSV in chunks, ray casting each scan on the map as it completes (one
/// streaming pass: only the graded `(z*, z)` pairs are kept).
///
/// The map is held as any `M: Borrow<GradeMap>`: a reference on the command line, the map
/// itself where the reader must own it (the page's worker).
#[derive(Debug)]
pub struct ScanReader<M: Borrow<GradeMap>> {
    map: M,
    window: RangeWindow,
    stream: ScanStream,
    file: String,
    max: Option<FixedMax>,
    pairs: Vec<(f64, f64)>,
    scans: Vec<ScanSpan>,
    tally: ReadingTally,
    failed: Option<RobotFileError>,
}

impl<M: Borrow<GradeMap>> ScanReader<M> {
    /// A reader of the scan file labelled `file`, casting on `map` within `window`.
    pub fn new(file: &str, map: M, window: RangeWindow) -> ScanReader<M> {
        ScanReader {
            map,
            window,
            stream: ScanStream::new(file),
            file: file.to_string(),
            max: None,
            pairs: Vec::new(),
            scans: Vec::new(),
            tally: ReadingTally::default(),
            failed: None,
        }
    }

    /// Feeds the next chunk of the file; every scan it completes is cast at once.
    pub fn push(&mut self, bytes: &[u8]) -> Result<(), RobotFileError> {
        if let Some(e) = &self.failed {
            return Err(e.clone());
        }
        let r = self.stream.push(bytes).and_then(|()| self.cast_waiting());
        if let Err(e) = &r {
            self.failed = Some(e.clone());
        }
        r
    }

    /// Bytes, lines, rows and readings read so far (for a progress bar).
    pub fn progress(&self) -> Progress {
        self.stream.progress()
    }

    fn cast_waiting(&mut self) -> Result<(), RobotFileError> {
        while let Some(scan) = self.stream.next_scan() {
            self.cast(&scan)?;
        }
        Ok(())
    }

    fn cast(&mut self, scan: &Scan) -> Result<(), RobotFileError> {
        let max_range = self.window.max(scan.range_max);
        let min_range = self.window.min(scan.range_min);
        match self.max {
            None => {
                self.max = Some(FixedMax {
                    value: max_range,
                    line: scan.line,
                })
            }
            Some(fixed) if fixed.value.to_bits() != max_range.to_bits() => {
                return Err(RobotFileError::new(
                    ErrorKind::Value,
                    &self.file,
                    Some(scan.line),
                    Some(Field::Column("range_max".to_string())),
                    format!(
                        "the maximum range {max_range} m differs from the {} m of line {}: one grade needs one maximum range (one sensor)",
                        fixed.value, fixed.line
                    ),
                ));
            }
            Some(_) => {}
        }
        let map: &GradeMap = self.map.borrow();
        let (ox, oy) = map.origin;
        let pose = scan.pose;
        let (gx, gy) = (pose.x - ox, pose.y - oy);
        let grid = &map.grid;
        let Some((ix, iy)) = grid.world_to_cell(gx, gy) else {
            let (x0, x1, y0, y1) = map.extent();
            let column = if (x0..x1).contains(&pose.x) { "y" } else { "x" };
            return Err(RobotFileError::new(
                ErrorKind::Value,
                &self.file,
                Some(scan.line),
                Some(Field::Column(column.to_string())),
                format!(
                    "the pose ({}, {}) lies outside the map {}, which covers x in [{x0}, {x1}) and y in [{y0}, {y1}) m",
                    pose.x, pose.y, map.yaml_file
                ),
            ));
        };
        if grid.is_occupied(ix as i64, iy as i64) {
            self.tally.scans_in_obstacle += 1;
            self.tally.in_obstacle += scan.readings.len() as u64;
            return Ok(());
        }
        let start = self.pairs.len();
        for (k, reading) in scan.readings.iter().enumerate() {
            let Some(z) = graded_value(reading, min_range, max_range, &mut self.tally) else {
                continue;
            };
            let bearing = wrap_angle(scan.beam_angle(k));
            let z_star = cast_ray(grid, gx, gy, pose.theta + bearing, max_range);
            self.pairs.push((z_star, z));
        }
        self.scans.push(ScanSpan {
            line: scan.line,
            start,
            len: self.pairs.len() - start,
            tag: scan.split,
        });
        Ok(())
    }

    /// Ends the file: the graded readings, their scans, the tally and every warning.
    pub fn finish(mut self) -> GradeResult<Readings> {
        if let Some(e) = self.failed.take() {
            return Err(e.into());
        }
        let summary = self.stream.finish()?;
        self.cast_waiting()?;
        let Some(max) = self.max else {
            return Err(RobotFileError::new(
                ErrorKind::Missing,
                &self.file,
                None,
                None,
                "the file holds no scans".to_string(),
            )
            .into());
        };
        self.scans.retain(|s| s.len > 0);
        let map: &GradeMap = self.map.borrow();
        let mut warnings = map.warnings.clone();
        // The parser's own counts restate the tally; keep its column notes only.
        warnings.extend(summary.warnings.into_iter().filter(|w| w.field.is_some()));
        warnings.extend(self.tally.warnings(&self.file));
        Ok(Readings {
            source: ReadingSource::Scans {
                file: self.file,
                map_yaml: map.yaml_file.clone(),
                map_pgm: map.pgm_file.clone(),
                rows: summary.rows,
            },
            max_range: max.value,
            pairs: self.pairs,
            scans: self.scans,
            tally: self.tally,
            warnings,
        })
    }
}

/// Reads a `z_star, z` pair CSV in chunks. Rows sharing a `scan` number (consecutive)
/// form one scan; without that column every row is a scan of its own.
#[derive(Debug)]
pub struct PairReader {
    window: RangeWindow,
    stream: PairStream,
    file: String,
    pairs: Vec<(f64, f64)>,
    scans: Vec<ScanSpan>,
    /// The scan number of the open span.
    open: Option<u64>,
    tally: ReadingTally,
    failed: Option<RobotFileError>,
}

impl PairReader {
    /// A reader of the pair file labelled `file`; `max_range` is the caller's statement
    /// of it, if any (the file may state it itself, `# max_range: 8`).
    pub fn new(file: &str, max_range: Option<f64>, window: RangeWindow) -> PairReader {
        PairReader {
            window,
            stream: PairStream::new(file, max_range),
            file: file.to_string(),
            pairs: Vec::new(),
            scans: Vec::new(),
            open: None,
            tally: ReadingTally::default(),
            failed: None,
        }
    }

    /// Feeds the next chunk of the file.
    pub fn push(&mut self, bytes: &[u8]) -> Result<(), RobotFileError> {
        if let Some(e) = &self.failed {
            return Err(e.clone());
        }
        let r = self.stream.push(bytes).and_then(|()| self.take_waiting());
        if let Err(e) = &r {
            self.failed = Some(e.clone());
        }
        r
    }

    /// Bytes, lines and rows read so far.
    pub fn progress(&self) -> Progress {
        self.stream.progress()
    }

    fn take_waiting(&mut self) -> Result<(), RobotFileError> {
        while let Some(pair) = self.stream.next_pair() {
            self.take(&pair)?;
        }
        Ok(())
    }

    fn take(&mut self, pair: &Pair) -> Result<(), RobotFileError> {
        let continues = pair.scan.is_some() && pair.scan == self.open;
        if continues {
            if let Some(last) = self.scans.last() {
                if last.tag != pair.split {
                    return Err(RobotFileError::new(
                        ErrorKind::Value,
                        &self.file,
                        Some(pair.line),
                        Some(Field::Column("split".to_string())),
                        format!(
                            "scan {} began on line {} in another split: a scan's readings stay together",
                            pair.scan.unwrap_or(0),
                            last.line
                        ),
                    ));
                }
            }
        } else {
            self.scans.push(ScanSpan {
                line: pair.line,
                start: self.pairs.len(),
                len: 0,
                tag: pair.split,
            });
            self.open = pair.scan;
        }
        // The file's own max range is known once its header is read.
        let stated = self.stream.max_range().unwrap_or(f64::INFINITY);
        let max_range = self.window.max(stated);
        let min_range = self.window.min(0.0);
        if let Some(z) = graded_value(&pair.z, min_range, max_range, &mut self.tally) {
            self.pairs.push((pair.z_star.min(max_range), z));
            if let Some(last) = self.scans.last_mut() {
                last.len += 1;
            }
        }
        Ok(())
    }

    /// Ends the file: the graded readings, their scans, the tally and every warning.
    pub fn finish(mut self) -> GradeResult<Readings> {
        if let Some(e) = self.failed.take() {
            return Err(e.into());
        }
        let summary = self.stream.finish()?;
        self.take_waiting()?;
        let mut warnings: Vec<Warning> = summary
            .warnings
            .into_iter()
            .filter(|w| w.field.is_some())
            .collect();
        warnings.extend(self.tally.warnings(&self.file));
        self.scans.retain(|s| s.len > 0);
        Ok(Readings {
            source: ReadingSource::Pairs {
                file: self.file,
                rows: summary.rows,
            },
            max_range: self.window.max(summary.max_range),
            pairs: self.pairs,
            scans: self.scans,
            tally: self.tally,
            warnings,
        })
    }
}
