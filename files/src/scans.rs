//! Logged laser scans with the laser's pose, one scan per CSV row, parsed in one go or
//! streamed in chunks of any size.
//!
//! # Format
//!
//! Comma-separated, UTF-8 (a byte-order mark is skipped), `\n` or `\r\n` line ends. Blank
//! lines and lines whose first non-blank character is `#` are skipped anywhere. Cells are
//! trimmed; a cell may be wrapped in double quotes, RFC 4180's way (commas inside are the
//! cell's own, so an ignored `note` column may hold `"left, then right"`).
//!
//! The first other line is the header. It must name, in any order:
//!
//! - `x`, `y`, `theta`: the laser's pose in the map frame (m, m, rad);
//! - `angle_min`, `angle_increment`: the first beam's bearing and the step (rad, ≠ 0);
//! - `range_min`, `range_max`: the sensor's valid interval (m, `0 ≤ range_min < range_max`);
//! - optionally `angle_max`: if present, each row's ray count must equal
//!   `round((angle_max − angle_min) / angle_increment) + 1`;
//! - optionally `split`: `fit`, `validation` or `held_out` on every row, the part of a
//!   grade the scan belongs to ([`SplitTag`]), in place of a seeded random split;
//! - other columns (a `stamp`, say) are ignored with a warning;
//!
//! and then the ranges, last, in one of two ways:
//!
//! - **named**: `r0, r1, …, r{N−1}`, consecutive, every row then has exactly N ranges;
//! - **trailing**: a final column named `ranges`, meaning "this cell and every cell after
//!   it": rows may differ in length (errors still call range k `r{k}`).
//!
//! Pose and scan cells must be finite decimals (`1`, `-0.5`, `1e-3`). Range cells may also
//! be REP 117's special values: `inf`/`+inf` (no return within range: a max-range
//! reading), `-inf` (too close to measure) and `nan` (erroneous); finite readings below
//! `range_min` or above `range_max` are invalid too. Every reading is handed over
//! classified as a [`Reading`] and counted in [`ReadingCounts`]; none is dropped.
//!
//! # Limits
//!
//! [`ScanLimits::DEFAULT`]: [`MAX_SCAN_ROWS`] rows, [`MAX_TOTAL_READINGS`] readings in all,
//! [`MAX_BEAMS_PER_SCAN`] per row and [`MAX_LINE_BYTES`] per line, each checked as the
//! input grows, before anything larger is stored.

use alloc::collections::VecDeque;
use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use super::error::{ErrorKind, Field, RobotFileError, Warning};
use super::stream::{check_row_limit, end_warnings, no_header, RowSink, RowStream};
use super::text::{csv_cells, fmt_f64, parse_csv_number, show};

/// Most beams one scan row may hold (100,000; a 0.1° lidar has 3,600).
pub const MAX_BEAMS_PER_SCAN: usize = 100_000;
/// Most scan rows one file may hold (1,000,000).
pub const MAX_SCAN_ROWS: usize = 1_000_000;
/// Most readings one file may hold in all (10,000,000: ten times the largest logs expected).
pub const MAX_TOTAL_READINGS: usize = 10_000_000;
/// Longest line accepted (4 MiB), which bounds the buffer for a line split across chunks.
pub const MAX_LINE_BYTES: usize = 4 << 20;

/// The size limits a parse enforces; lower them to bound memory further.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScanLimits {
    /// Most data rows.
    pub max_rows: usize,
    /// Most readings over all rows.
    pub max_readings: usize,
    /// Most readings in one row.
    pub max_beams_per_scan: usize,
    /// Longest line in bytes.
    pub max_line_bytes: usize,
}

impl ScanLimits {
    /// The documented defaults.
    pub const DEFAULT: ScanLimits = ScanLimits {
        max_rows: MAX_SCAN_ROWS,
        max_readings: MAX_TOTAL_READINGS,
        max_beams_per_scan: MAX_BEAMS_PER_SCAN,
        max_line_bytes: MAX_LINE_BYTES,
    };
}

impl Default for ScanLimits {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Why a reading is unusable as a range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InvalidReason {
    /// `nan`: the driver flagged the reading erroneous.
    NotANumber,
    /// A finite value below `range_min` (the value).
    BelowMin(f64),
    /// A finite value above `range_max` (the value).
    AboveMax(f64),
}

/// One beam's reading, classified by REP 117; the caller decides what to do with each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reading {
    /// A finite range within `[range_min, range_max]` (m).
    Range(f64),
    /// `+inf`: nothing returned within range (graders treat it as a max-range reading).
    NoReturn,
    /// `-inf`: an object too close to measure.
    TooClose,
    /// Not usable: `nan` or out of the sensor's interval.
    Invalid(InvalidReason),
}

/// Classifies a reading `z` against the sensor's `[range_min, range_max]` per REP 117.
pub fn classify(z: f64, range_min: f64, range_max: f64) -> Reading {
    if z.is_nan() {
        Reading::Invalid(InvalidReason::NotANumber)
    } else if z == f64::INFINITY {
        Reading::NoReturn
    } else if z == f64::NEG_INFINITY {
        Reading::TooClose
    } else if z < range_min {
        Reading::Invalid(InvalidReason::BelowMin(z))
    } else if z > range_max {
        Reading::Invalid(InvalidReason::AboveMax(z))
    } else {
        Reading::Range(z)
    }
}

/// How many readings of each kind a file held.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ReadingCounts {
    /// Finite, within range.
    pub range: u64,
    /// `+inf`.
    pub no_return: u64,
    /// `-inf`.
    pub too_close: u64,
    /// `nan`.
    pub not_a_number: u64,
    /// Finite, below `range_min`.
    pub below_min: u64,
    /// Finite, above `range_max`.
    pub above_max: u64,
}

impl ReadingCounts {
    /// Counts one reading.
    pub fn add(&mut self, r: &Reading) {
        let slot = match r {
            Reading::Range(_) => &mut self.range,
            Reading::NoReturn => &mut self.no_return,
            Reading::TooClose => &mut self.too_close,
            Reading::Invalid(InvalidReason::NotANumber) => &mut self.not_a_number,
            Reading::Invalid(InvalidReason::BelowMin(_)) => &mut self.below_min,
            Reading::Invalid(InvalidReason::AboveMax(_)) => &mut self.above_max,
        };
        *slot = slot.saturating_add(1);
    }

    /// All readings counted.
    pub fn total(&self) -> u64 {
        self.range
            + self.no_return
            + self.too_close
            + self.not_a_number
            + self.below_min
            + self.above_max
    }

    /// One warning per kind of reading that is neither a range nor a no-return.
    pub fn warnings(&self, file: &str) -> Vec<Warning> {
        let kinds = [
            (self.too_close, "are -inf (too close to measure, REP 117)"),
            (self.not_a_number, "are nan (erroneous, REP 117)"),
            (
                self.below_min,
                "are finite but below their row's range_min (invalid, REP 117)",
            ),
            (
                self.above_max,
                "are finite but above their row's range_max (invalid, REP 117)",
            ),
        ];
        kinds
            .iter()
            .filter(|(n, _)| *n > 0)
            .map(|(n, why)| {
                let what = if *n == 1 {
                    "1 reading is".to_string()
                } else {
                    format!("{n} readings")
                };
                let msg = if *n == 1 {
                    format!("{what} {}", why.trim_start_matches("are "))
                } else {
                    format!("{what} {why}")
                };
                Warning::new(file, None, None, msg)
            })
            .collect()
    }
}

/// Which part of a grade a scan's readings go to, when the file says so itself (an
/// optional `split` column: `fit`, `validation` or `held_out`), in place of a seeded
/// random split: to hold out a whole run, or to reproduce someone else's split.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SplitTag {
    /// EM's readings (the chapter's D_train).
    Fit,
    /// The temperature's readings (D_val).
    Validation,
    /// Graded only (D_test).
    HeldOut,
}

impl SplitTag {
    /// Every tag, in the order fit, validation, held out.
    pub const ALL: [SplitTag; 3] = [SplitTag::Fit, SplitTag::Validation, SplitTag::HeldOut];

    /// The spelling in a file and in reports: `fit`, `validation`, `held_out`.
    pub fn as_str(self) -> &'static str {
        match self {
            SplitTag::Fit => "fit",
            SplitTag::Validation => "validation",
            SplitTag::HeldOut => "held_out",
        }
    }

    /// Reads a spelling of [`SplitTag::as_str`].
    pub fn parse(text: &str) -> Option<SplitTag> {
        SplitTag::ALL.into_iter().find(|t| t.as_str() == text)
    }
}

/// Parses a `split` cell, naming the column on failure.
pub(crate) fn split_cell(
    file: &str,
    line: usize,
    col: &str,
    cell: &str,
) -> Result<SplitTag, RobotFileError> {
    SplitTag::parse(cell).ok_or_else(|| {
        col_err(
            ErrorKind::Value,
            file,
            line,
            col,
            format!(
                "{} is not a split: write fit, validation or held_out",
                show(cell)
            ),
        )
    })
}

/// The laser's pose in the map frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose2 {
    /// m.
    pub x: f64,
    /// m.
    pub y: f64,
    /// rad.
    pub theta: f64,
}

/// One scan row: where the laser was, its beam geometry, and each beam's reading.
#[derive(Debug, Clone, PartialEq)]
pub struct Scan {
    /// The 1-based line the row came from.
    pub line: usize,
    /// The laser's pose in the map frame.
    pub pose: Pose2,
    /// Bearing of beam 0 relative to the laser (rad).
    pub angle_min: f64,
    /// Bearing step between beams (rad, ≠ 0, may be negative).
    pub angle_increment: f64,
    /// The sensor's minimum valid range (m).
    pub range_min: f64,
    /// The sensor's maximum range (m).
    pub range_max: f64,
    /// The part of the grade the file assigns this scan to (its `split` cell), if any.
    pub split: Option<SplitTag>,
    /// One classified reading per beam, beam 0 first.
    pub readings: Vec<Reading>,
}

impl Scan {
    /// Beam `i`'s bearing relative to the laser: `angle_min + i · angle_increment`.
    pub fn beam_angle(&self, i: usize) -> f64 {
        self.angle_min + i as f64 * self.angle_increment
    }
}

/// How a parse is getting on, for a progress bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Progress {
    /// Bytes pushed so far.
    pub bytes: u64,
    /// Complete lines read.
    pub lines: usize,
    /// Data rows parsed.
    pub rows: usize,
    /// Readings parsed.
    pub readings: usize,
}

/// How the header laid out the range columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RangeLayout {
    /// `r0 … r{N−1}`: N ranges per row.
    Named(usize),
    /// A final `ranges` column: the rest of each row.
    Trailing,
}

/// What a finished parse found, besides the scans.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanSummary {
    /// Data rows (scans).
    pub rows: usize,
    /// Readings over all rows.
    pub readings: usize,
    /// Readings of each kind.
    pub counts: ReadingCounts,
    /// The header's range layout.
    pub layout: RangeLayout,
    /// Ignored columns and counts of unusable readings.
    pub warnings: Vec<Warning>,
}

/// A whole file's scans and summary.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanFile {
    /// Every scan, in file order.
    pub scans: Vec<Scan>,
    /// Counts and warnings.
    pub summary: ScanSummary,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Col {
    X,
    Y,
    Theta,
    AngleMin,
    AngleIncrement,
    RangeMin,
    RangeMax,
    AngleMax,
    Split,
    Ignored,
}

const NAMED: [(Col, &str); 8] = [
    (Col::X, "x"),
    (Col::Y, "y"),
    (Col::Theta, "theta"),
    (Col::AngleMin, "angle_min"),
    (Col::AngleIncrement, "angle_increment"),
    (Col::RangeMin, "range_min"),
    (Col::RangeMax, "range_max"),
    (Col::AngleMax, "angle_max"),
];

#[derive(Debug, Clone)]
struct Layout {
    /// The columns before the ranges, in file order, with their names.
    fixed: Vec<(Col, String)>,
    ranges: RangeLayout,
}

/// Parses `r<k>` (no leading zeros).
fn range_index(name: &str) -> Option<usize> {
    let digits = name.strip_prefix('r')?;
    if digits.is_empty()
        || !digits.bytes().all(|b| b.is_ascii_digit())
        || (digits.len() > 1 && digits.starts_with('0'))
    {
        return None;
    }
    digits.parse().ok()
}

pub(crate) fn col_err(
    kind: ErrorKind,
    file: &str,
    line: usize,
    col: &str,
    msg: String,
) -> RobotFileError {
    RobotFileError::new(
        kind,
        file,
        Some(line),
        Some(Field::Column(col.to_string())),
        msg,
    )
}

/// Parses a cell that must be a finite number, naming the column on failure.
pub(crate) fn finite_cell(
    file: &str,
    line: usize,
    col: &str,
    cell: &str,
) -> Result<f64, RobotFileError> {
    match parse_csv_number(cell) {
        Some(v) if v.is_finite() => Ok(v),
        Some(_) => Err(col_err(
            ErrorKind::Value,
            file,
            line,
            col,
            format!("{} must be a finite number here", show(cell)),
        )),
        None if cell.is_empty() => Err(col_err(
            ErrorKind::Type,
            file,
            line,
            col,
            "the cell is empty".to_string(),
        )),
        None => Err(col_err(
            ErrorKind::Type,
            file,
            line,
            col,
            format!("{} is not a number", show(cell)),
        )),
    }
}

/// The error for a range cell that is neither a number nor `inf`/`-inf`/`nan`.
pub(crate) fn range_cell_error(file: &str, line: usize, col: &str, cell: &str) -> RobotFileError {
    let msg = if cell.is_empty() {
        "the cell is empty (write nan for a missing reading)".to_string()
    } else {
        format!("{} is not a number (nor inf, -inf or nan)", show(cell))
    };
    col_err(ErrorKind::Type, file, line, col, msg)
}

/// Parses a range cell: a number or `inf`/`-inf`/`nan`.
pub(crate) fn range_cell(
    file: &str,
    line: usize,
    col: &str,
    cell: &str,
) -> Result<f64, RobotFileError> {
    parse_csv_number(cell).ok_or_else(|| range_cell_error(file, line, col, cell))
}

#[derive(Debug)]
struct ScanSink {
    file: String,
    limits: ScanLimits,
    layout: Option<Layout>,
    queue: VecDeque<Scan>,
    rows: usize,
    readings: usize,
    counts: ReadingCounts,
    warnings: Vec<Warning>,
}

/// The scans' lines: comments skipped, the header, the rows.
impl RowSink for ScanSink {
    type Item = Scan;

    fn has_header(&self) -> bool {
        self.layout.is_some()
    }

    fn queue(&mut self) -> &mut VecDeque<Scan> {
        &mut self.queue
    }

    fn header(&mut self, line: usize, text: &str) -> Result<(), RobotFileError> {
        let file = self.file.as_str();
        let names: Vec<&str> = csv_cells(text).collect();
        let mut fixed = Vec::new();
        let mut seen: Vec<&str> = Vec::new();
        let mut ranges: Option<RangeLayout> = None;
        for (i, &name) in names.iter().enumerate() {
            if name.is_empty() {
                return Err(col_err(
                    ErrorKind::Syntax,
                    file,
                    line,
                    "",
                    format!("header cell {} is empty; every column needs a name", i + 1),
                ));
            }
            if seen.contains(&name) {
                return Err(col_err(
                    ErrorKind::Duplicate,
                    file,
                    line,
                    name,
                    "the header names this column twice".to_string(),
                ));
            }
            seen.push(name);
            match ranges {
                Some(RangeLayout::Trailing) => {
                    return Err(col_err(
                        ErrorKind::Syntax,
                        file,
                        line,
                        name,
                        "'ranges' must be the header's last column (it takes the rest of each row)"
                            .to_string(),
                    ));
                }
                Some(RangeLayout::Named(n)) => {
                    if range_index(name) != Some(n) {
                        return Err(col_err(
                            ErrorKind::Syntax,
                            file,
                            line,
                            name,
                            format!("expected 'r{n}' here: range columns r0, r1, ... must be consecutive and come last"),
                        ));
                    }
                    if n >= self.limits.max_beams_per_scan {
                        return Err(col_err(
                            ErrorKind::Limit,
                            file,
                            line,
                            name,
                            format!(
                                "more than {} range columns (the per-scan limit)",
                                self.limits.max_beams_per_scan
                            ),
                        ));
                    }
                    ranges = Some(RangeLayout::Named(n + 1));
                    continue;
                }
                None => {}
            }
            if name == "ranges" {
                ranges = Some(RangeLayout::Trailing);
            } else if let Some(k) = range_index(name) {
                if k != 0 {
                    return Err(col_err(
                        ErrorKind::Syntax,
                        file,
                        line,
                        name,
                        "expected 'r0' here: range columns must start at r0".to_string(),
                    ));
                }
                ranges = Some(RangeLayout::Named(1));
            } else {
                let col = if name == "split" {
                    Col::Split
                } else {
                    NAMED
                        .iter()
                        .find(|(_, n)| *n == name)
                        .map_or(Col::Ignored, |(c, _)| *c)
                };
                if col == Col::Ignored {
                    self.warnings.push(Warning::new(
                        file,
                        Some(line),
                        Some(Field::Column(name.to_string())),
                        "unknown column ignored".to_string(),
                    ));
                }
                fixed.push((col, name.to_string()));
            }
        }
        for (c, name) in NAMED.iter().take(7) {
            if !fixed.iter().any(|(k, _)| k == c) {
                return Err(col_err(
                    ErrorKind::Missing,
                    file,
                    line,
                    name,
                    "the header has no such column, and it is required before the ranges"
                        .to_string(),
                ));
            }
        }
        let Some(ranges) = ranges else {
            return Err(col_err(
                ErrorKind::Missing,
                file,
                line,
                "r0",
                "the header has no range columns: name them r0, r1, ... or end it with 'ranges'"
                    .to_string(),
            ));
        };
        self.layout = Some(Layout { fixed, ranges });
        Ok(())
    }

    fn row(&mut self, line: usize, text: &str) -> Result<(), RobotFileError> {
        let file = self.file.as_str();
        let Some(layout) = self.layout.as_ref() else {
            return Ok(());
        };
        check_row_limit(file, line, self.rows, self.limits.max_rows, "scan rows")?;
        let header_cols = layout.fixed.len()
            + match layout.ranges {
                RangeLayout::Named(n) => n,
                RangeLayout::Trailing => 1,
            };
        let mut cells = csv_cells(text);
        let mut vals = [f64::NAN; 8];
        let mut has_angle_max = false;
        let mut split = None;
        for (i, (col, name)) in layout.fixed.iter().enumerate() {
            let Some(cell) = cells.next() else {
                return Err(col_err(
                    ErrorKind::Length,
                    file,
                    line,
                    name,
                    format!("the row ends before this column: it has {i} cells, the header names {header_cols} columns"),
                ));
            };
            if *col == Col::Ignored {
                continue;
            }
            if *col == Col::Split {
                split = Some(split_cell(file, line, name, cell)?);
                continue;
            }
            let v = finite_cell(file, line, name, cell)?;
            if let Some(slot) = vals.get_mut(*col as usize) {
                *slot = v;
            }
            has_angle_max |= *col == Col::AngleMax;
        }
        let get = |c: Col| vals.get(c as usize).copied().unwrap_or(f64::NAN);
        let (angle_min, inc) = (get(Col::AngleMin), get(Col::AngleIncrement));
        let (range_min, range_max) = (get(Col::RangeMin), get(Col::RangeMax));
        if inc == 0.0 {
            return Err(col_err(
                ErrorKind::Value,
                file,
                line,
                "angle_increment",
                "angle_increment is 0: the beams' bearings would all coincide".to_string(),
            ));
        }
        if range_min < 0.0 {
            return Err(col_err(
                ErrorKind::Value,
                file,
                line,
                "range_min",
                format!("range_min is {}: it cannot be negative", fmt_f64(range_min)),
            ));
        }
        if range_max <= range_min {
            return Err(col_err(
                ErrorKind::Value,
                file,
                line,
                "range_max",
                format!(
                    "range_max ({}) must be greater than range_min ({})",
                    fmt_f64(range_max),
                    fmt_f64(range_min)
                ),
            ));
        }
        let implied = if has_angle_max {
            let angle_max = get(Col::AngleMax);
            let span = (angle_max - angle_min) / inc;
            let limit = self.limits.max_beams_per_scan;
            if !span.is_finite() || span < -0.5 || span >= limit as f64 {
                return Err(col_err(
                    if span.is_finite() && span >= limit as f64 {
                        ErrorKind::Limit
                    } else {
                        ErrorKind::Value
                    },
                    file,
                    line,
                    "angle_max",
                    format!(
                        "angle_max {} with angle_min {} and angle_increment {} implies {} rays; \
                         a scan needs 1 to {limit}",
                        fmt_f64(angle_max),
                        fmt_f64(angle_min),
                        fmt_f64(inc),
                        fmt_f64(libm::round(span.clamp(-1e15, 1e15)) + 1.0)
                    ),
                ));
            }
            Some(libm::round(span) as usize + 1)
        } else {
            None
        };
        let expected = match layout.ranges {
            RangeLayout::Named(n) => Some(n),
            RangeLayout::Trailing => implied,
        };
        let capacity = expected.unwrap_or(0).min(self.limits.max_beams_per_scan);
        let mut readings = Vec::with_capacity(capacity);
        let mut counts = ReadingCounts::default();
        for (k, cell) in cells.by_ref().enumerate() {
            if let RangeLayout::Named(n) = layout.ranges {
                if k >= n {
                    return Err(RobotFileError::new(
                        ErrorKind::Length,
                        file,
                        Some(line),
                        None,
                        format!(
                            "the row has more cells than the header's {header_cols} columns (it names ranges r0..r{})",
                            n.saturating_sub(1)
                        ),
                    ));
                }
            }
            // The column's name is only spelled out for an error.
            let name = || format!("r{k}");
            if k >= self.limits.max_beams_per_scan {
                return Err(col_err(
                    ErrorKind::Limit,
                    file,
                    line,
                    &name(),
                    format!(
                        "more than {} ranges in one row (the per-scan limit)",
                        self.limits.max_beams_per_scan
                    ),
                ));
            }
            if self.readings.saturating_add(k) >= self.limits.max_readings {
                return Err(col_err(
                    ErrorKind::Limit,
                    file,
                    line,
                    &name(),
                    format!(
                        "more than {} readings in the file (the limit)",
                        self.limits.max_readings
                    ),
                ));
            }
            let z = parse_csv_number(cell)
                .ok_or_else(|| range_cell_error(file, line, &name(), cell))?;
            let r = classify(z, range_min, range_max);
            counts.add(&r);
            readings.push(r);
        }
        let found = readings.len();
        match layout.ranges {
            RangeLayout::Named(n) if found < n => {
                return Err(col_err(
                    ErrorKind::Length,
                    file,
                    line,
                    &format!("r{found}"),
                    format!("the row ends before this column: it has {found} of the header's {n} ranges"),
                ));
            }
            RangeLayout::Trailing if found == 0 => {
                return Err(col_err(
                    ErrorKind::Length,
                    file,
                    line,
                    "ranges",
                    "the row has no ranges".to_string(),
                ));
            }
            _ => {}
        }
        if let Some(implied) = implied {
            if implied != found {
                return Err(col_err(
                    ErrorKind::Length,
                    file,
                    line,
                    "angle_max",
                    format!(
                        "angle_max {} implies {implied} rays (round((angle_max - angle_min) / \
                         angle_increment) + 1), but the row has {found} ranges",
                        fmt_f64(get(Col::AngleMax))
                    ),
                ));
            }
        }
        self.rows += 1;
        self.readings += found;
        for (slot, add) in [
            (&mut self.counts.range, counts.range),
            (&mut self.counts.no_return, counts.no_return),
            (&mut self.counts.too_close, counts.too_close),
            (&mut self.counts.not_a_number, counts.not_a_number),
            (&mut self.counts.below_min, counts.below_min),
            (&mut self.counts.above_max, counts.above_max),
        ] {
            *slot = slot.saturating_add(add);
        }
        self.queue.push_back(Scan {
            line,
            pose: Pose2 {
                x: get(Col::X),
                y: get(Col::Y),
                theta: get(Col::Theta),
            },
            angle_min,
            angle_increment: inc,
            range_min,
            range_max,
            split,
            readings,
        });
        Ok(())
    }
}

/// An incremental scan parser: push chunks of any size as they arrive (a browser reading
/// a big file in slices), take the finished scans out between pushes, then `finish`.
/// Results never depend on the chunking. After an error every call returns that error.
#[derive(Debug)]
pub struct ScanStream {
    inner: RowStream<ScanSink>,
}

impl ScanStream {
    /// A parser for the file labelled `file`, with the default limits.
    pub fn new(file: &str) -> Self {
        Self::with_limits(file, ScanLimits::DEFAULT)
    }

    /// A parser for the file labelled `file`, with the given limits.
    pub fn with_limits(file: &str, limits: ScanLimits) -> Self {
        let sink = ScanSink {
            file: file.to_string(),
            limits,
            layout: None,
            queue: VecDeque::new(),
            rows: 0,
            readings: 0,
            counts: ReadingCounts::default(),
            warnings: Vec::new(),
        };
        Self {
            inner: RowStream::new(file, limits.max_line_bytes, sink),
        }
    }

    /// Feeds the next chunk; completed rows become scans waiting in [`ScanStream::next_scan`].
    pub fn push(&mut self, bytes: &[u8]) -> Result<(), RobotFileError> {
        self.inner.push(bytes)
    }

    /// The oldest parsed scan not yet taken.
    pub fn next_scan(&mut self) -> Option<Scan> {
        self.inner.next_row()
    }

    /// Takes every parsed scan not yet taken, oldest first.
    pub fn drain_scans(&mut self) -> impl Iterator<Item = Scan> + '_ {
        self.inner.drain_rows()
    }

    /// Bytes, lines, rows and readings so far.
    pub fn progress(&self) -> Progress {
        Progress {
            bytes: self.inner.bytes(),
            lines: self.inner.lines(),
            rows: self.inner.sink().rows,
            readings: self.inner.sink().readings,
        }
    }

    /// Ends the input: parses a last line without a line break and returns the summary.
    /// Scans still waiting can be taken afterwards.
    pub fn finish(&mut self) -> Result<ScanSummary, RobotFileError> {
        self.inner.finish(|sink| {
            let file = sink.file.as_str();
            let Some(layout) = &sink.layout else {
                return Err(no_header(file, None));
            };
            Ok(ScanSummary {
                rows: sink.rows,
                readings: sink.readings,
                counts: sink.counts,
                layout: layout.ranges,
                warnings: end_warnings(
                    file,
                    &sink.warnings,
                    sink.rows,
                    "scans",
                    sink.counts.warnings(file),
                ),
            })
        })
    }
}

/// Parses a whole scan file held in memory (the same code path as the stream).
pub fn parse_all(text: &str, file: &str) -> Result<ScanFile, RobotFileError> {
    parse_all_with_limits(text, file, ScanLimits::DEFAULT)
}

/// [`parse_all`] with explicit limits.
pub fn parse_all_with_limits(
    text: &str,
    file: &str,
    limits: ScanLimits,
) -> Result<ScanFile, RobotFileError> {
    let mut s = ScanStream::with_limits(file, limits);
    s.push(text.as_bytes())?;
    let summary = s.finish()?;
    Ok(ScanFile {
        scans: s.drain_scans().collect(),
        summary,
    })
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use alloc::vec;

    const HEAD: &str = "x,y,theta,angle_min,angle_increment,range_min,range_max";

    fn err(text: &str) -> RobotFileError {
        match parse_all(text, "scans.csv") {
            Ok(f) => panic!("expected an error, got {} scans", f.scans.len()),
            Err(e) => e,
        }
    }

    #[test]
    fn named_ranges_and_classification() {
        let text = format!(
            "# a log\n{HEAD},stamp,r0,r1,r2,r3,r4,r5\n\n1,2,0.5,-1.5,0.5,0.1,8,17.0,1.0,inf,-inf,nan,0.05,9\n"
        );
        let f = parse_all(&text, "scans.csv").unwrap();
        assert_eq!(f.scans.len(), 1);
        let s = &f.scans[0];
        assert_eq!(s.line, 4);
        assert_eq!(
            s.pose,
            Pose2 {
                x: 1.0,
                y: 2.0,
                theta: 0.5
            }
        );
        assert_eq!(s.beam_angle(2), -0.5);
        assert_eq!(
            s.readings,
            vec![
                Reading::Range(1.0),
                Reading::NoReturn,
                Reading::TooClose,
                Reading::Invalid(InvalidReason::NotANumber),
                Reading::Invalid(InvalidReason::BelowMin(0.05)),
                Reading::Invalid(InvalidReason::AboveMax(9.0)),
            ]
        );
        let c = f.summary.counts;
        assert_eq!(
            (
                c.range,
                c.no_return,
                c.too_close,
                c.not_a_number,
                c.below_min,
                c.above_max
            ),
            (1, 1, 1, 1, 1, 1)
        );
        assert_eq!(f.summary.layout, RangeLayout::Named(6));
        // One warning for 'stamp', four for the unusable kinds.
        assert_eq!(f.summary.warnings.len(), 5, "{:?}", f.summary.warnings);
        assert!(f.summary.warnings[0].to_string().contains("column 'stamp'"));
        assert!(
            f.summary.warnings[2].message.contains("1 reading is nan"),
            "{:?}",
            f.summary.warnings
        );
    }

    /// An ignored column whose quoted cell holds commas (RFC 4180) is one cell, so the
    /// ranges after it stay in place.
    #[test]
    fn quoted_commas_are_one_cell() {
        let text =
            format!("{HEAD},note,r0,r1\n1,2,0.5,-1.5,0.5,0.1,8,\"left, then right\",1.0,2.0\n");
        let f = parse_all(&text, "scans.csv").unwrap();
        assert_eq!(
            f.scans[0].readings,
            vec![Reading::Range(1.0), Reading::Range(2.0)]
        );
    }

    #[test]
    fn trailing_ranges_with_angle_max() {
        let text = format!(
            "\u{feff}{HEAD},angle_max,ranges\r\n0,0,0,0,0.1,0,5,0.2,1,2,3\r\n0,0,0,0,0.1,0,5,0.0,4\r\n"
        );
        let f = parse_all(&text, "s.csv").unwrap();
        assert_eq!(f.scans.len(), 2);
        assert_eq!(f.scans[0].readings.len(), 3);
        assert_eq!(f.scans[1].readings, vec![Reading::Range(4.0)]);
        assert_eq!(f.summary.layout, RangeLayout::Trailing);
        assert!(f.summary.warnings.is_empty());
        assert_eq!(f.scans[0].split, None);
    }

    #[test]
    fn a_split_column_assigns_scans() {
        let text =
            format!("{HEAD},split,r0\n0,0,0,0,0.1,0,5,validation,1\n0,0,0,0,0.1,0,5,held_out,2\n");
        let f = parse_all(&text, "s.csv").unwrap();
        assert!(f.summary.warnings.is_empty(), "{:?}", f.summary.warnings);
        let tags: Vec<_> = f.scans.iter().map(|s| s.split).collect();
        assert_eq!(tags, [Some(SplitTag::Validation), Some(SplitTag::HeldOut)]);
        let e = parse_all(&text.replace("held_out", "test"), "s.csv").unwrap_err();
        assert_eq!((e.line, e.field_name()), (Some(3), "split"), "{e}");
        assert!(
            e.to_string()
                .starts_with("s.csv line 3, column 'split': \"test\" is not a split"),
            "{e}"
        );
    }

    #[test]
    fn error_paths_name_line_and_column() {
        let ok_row = "0,0,0,0,0.1,0.1,8";
        let named = format!("{HEAD},r0,r1\n");
        let cases: Vec<(String, usize, &str, ErrorKind, &str)> = vec![
            (
                "x,y,angle_min,angle_increment,range_min,range_max,r0\n".to_string(),
                1,
                "theta",
                ErrorKind::Missing,
                "no such column",
            ),
            (
                format!("{HEAD}\n"),
                1,
                "r0",
                ErrorKind::Missing,
                "no range columns",
            ),
            (
                format!("{HEAD},r0,r2\n"),
                1,
                "r2",
                ErrorKind::Syntax,
                "expected 'r1'",
            ),
            (
                format!("{HEAD},r1\n"),
                1,
                "r1",
                ErrorKind::Syntax,
                "start at r0",
            ),
            (
                format!("{HEAD},ranges,x2\n"),
                1,
                "x2",
                ErrorKind::Syntax,
                "last column",
            ),
            (
                format!("{HEAD},x,r0\n"),
                1,
                "x",
                ErrorKind::Duplicate,
                "twice",
            ),
            (format!("{HEAD},,r0\n"), 1, "", ErrorKind::Syntax, "empty"),
            (
                format!("{named}{ok_row},1,1\n1,2,1.2.3,0,0.1,0.1,8,1,1\n"),
                3,
                "theta",
                ErrorKind::Type,
                "\"1.2.3\" is not a number",
            ),
            (
                format!("{named}{ok_row},1,x\n"),
                2,
                "r1",
                ErrorKind::Type,
                "\"x\" is not a number",
            ),
            (
                format!("{named}{ok_row},1,\n"),
                2,
                "r1",
                ErrorKind::Type,
                "empty",
            ),
            (
                format!("{named}{ok_row},1\n"),
                2,
                "r1",
                ErrorKind::Length,
                "1 of the header's 2",
            ),
            (
                format!("{named}{ok_row},1,2,3\n"),
                2,
                "",
                ErrorKind::Length,
                "more cells",
            ),
            (
                format!("{named}0,0,0\n"),
                2,
                "angle_min",
                ErrorKind::Length,
                "ends before",
            ),
            (
                format!("{named}0,0,0,0,0,0.1,8,1,1\n"),
                2,
                "angle_increment",
                ErrorKind::Value,
                "is 0",
            ),
            (
                format!("{named}0,0,0,0,nan,0.1,8,1,1\n"),
                2,
                "angle_increment",
                ErrorKind::Value,
                "finite",
            ),
            (
                format!("{named}0,0,0,0,0.1,8,8,1,1\n"),
                2,
                "range_max",
                ErrorKind::Value,
                "greater than range_min",
            ),
            (
                format!("{named}0,0,0,0,0.1,-1,8,1,1\n"),
                2,
                "range_min",
                ErrorKind::Value,
                "negative",
            ),
            (
                format!("{named}inf,0,0,0,0.1,0.1,8,1,1\n"),
                2,
                "x",
                ErrorKind::Value,
                "finite",
            ),
            (
                format!("{HEAD},angle_max,r0,r1\n{ok_row},0.3,1,1\n"),
                2,
                "angle_max",
                ErrorKind::Length,
                "implies 4 rays",
            ),
            (
                format!("{HEAD},angle_max,ranges\n{ok_row},0.3,1,1\n"),
                2,
                "angle_max",
                ErrorKind::Length,
                "but the row has 2",
            ),
            (
                format!("{HEAD},angle_max,ranges\n{ok_row},-0.3,1\n"),
                2,
                "angle_max",
                ErrorKind::Value,
                "implies",
            ),
            (
                format!("{HEAD},angle_max,ranges\n{ok_row},1e9,1\n"),
                2,
                "angle_max",
                ErrorKind::Limit,
                "implies",
            ),
            (
                format!("{HEAD},ranges\n{ok_row}\n"),
                2,
                "ranges",
                ErrorKind::Length,
                "no ranges",
            ),
            (
                format!("{HEAD},r0\n{ok_row},1\n\u{0}\u{ff}"),
                3,
                "x",
                ErrorKind::Type,
                "not a number",
            ),
        ];
        for (text, line, col, kind, needle) in cases {
            let e = err(&text);
            assert_eq!(e.line, Some(line), "{text:?}: {e}");
            assert_eq!(e.kind, kind, "{text:?}: {e}");
            if !col.is_empty() {
                assert_eq!(
                    e.field,
                    Some(Field::Column(col.to_string())),
                    "{text:?}: {e}"
                );
                assert!(
                    e.to_string()
                        .starts_with(&format!("scans.csv line {line}, column '{col}': ")),
                    "{e}"
                );
            }
            assert!(e.message.contains(needle), "{text:?}: {e}");
        }
        let e = err(&format!("{named}1,2,1.2.3,0,0.1,0.1,8,1,1\n"));
        assert_eq!(
            e.to_string(),
            "scans.csv line 2, column 'theta': \"1.2.3\" is not a number"
        );
        let e = err("# nothing\n\n");
        assert_eq!(e.kind, ErrorKind::Missing);
        let bad_utf8 = parse_all_bytes(&[HEAD.as_bytes(), b",r0\n\xff\n"].concat()).unwrap_err();
        assert_eq!((bad_utf8.kind, bad_utf8.line), (ErrorKind::Syntax, Some(2)));
    }

    fn parse_all_bytes(b: &[u8]) -> Result<ScanSummary, RobotFileError> {
        let mut s = ScanStream::new("scans.csv");
        s.push(b)?;
        s.finish()
    }

    #[test]
    fn limits_are_enforced_as_the_input_grows() {
        let row = "0,0,0,0,0.1,0.1,8,1,1,1\n";
        let head = format!("{HEAD},ranges\n");
        let small = |l: ScanLimits, t: &str| parse_all_with_limits(t, "s.csv", l).unwrap_err();
        let base = ScanLimits::DEFAULT;
        let e = small(
            ScanLimits {
                max_beams_per_scan: 2,
                ..base
            },
            &format!("{head}{row}"),
        );
        assert_eq!(
            (e.kind, e.line, e.field_name()),
            (ErrorKind::Limit, Some(2), "r2")
        );
        let e = small(
            ScanLimits {
                max_readings: 5,
                ..base
            },
            &format!("{head}{row}{row}"),
        );
        assert_eq!(
            (e.kind, e.line, e.field_name()),
            (ErrorKind::Limit, Some(3), "r2")
        );
        let e = small(
            ScanLimits {
                max_rows: 2,
                ..base
            },
            &format!("{head}{row}{row}{row}"),
        );
        assert_eq!((e.kind, e.line), (ErrorKind::Limit, Some(4)));
        let e = small(
            ScanLimits {
                max_line_bytes: 30,
                ..base
            },
            &format!("{head}{row}"),
        );
        assert_eq!((e.kind, e.line), (ErrorKind::Limit, Some(1)));
        let e = small(
            ScanLimits {
                max_beams_per_scan: 2,
                ..base
            },
            &format!("{HEAD},r0,r1,r2\n"),
        );
        assert_eq!((e.kind, e.field_name()), (ErrorKind::Limit, "r2"));
    }

    #[test]
    fn stream_errors_stick_and_finish_is_final() {
        let mut s = ScanStream::new("s.csv");
        assert!(s.push(b"x,y\n1,").is_err());
        assert!(s.push(b"2\n").is_err());
        assert!(s.finish().is_err());
        let mut s = ScanStream::new("s.csv");
        s.push(format!("{HEAD},r0\n0,0,0,0,0.1,0.1,8,1").as_bytes())
            .unwrap();
        assert_eq!(s.progress().rows, 0);
        let summary = s.finish().unwrap();
        assert_eq!(summary.rows, 1);
        assert_eq!(s.next_scan().map(|s| s.line), Some(2));
        assert_eq!(s.push(b"more").unwrap_err().kind, ErrorKind::Usage);
    }
}
