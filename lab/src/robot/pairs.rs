//! The simple form of a reading log: `z_star, z` pairs (the expected range from ray
//! casting and the measured one) under one stated `max_range`, streamed like scans.
//!
//! # Format
//!
//! ```text
//! # max_range: 8.0
//! z_star,z
//! 2.5,2.47
//! 8.0,inf
//! ```
//!
//! `max_range` comes from a `# max_range: <number>` comment before the header, or from the
//! caller; if both are given they must agree exactly, and one of them is required. Other
//! comments and blank lines are skipped anywhere. The header must name `z_star` and `z`
//! (any order; other columns are ignored with a warning). `z_star` must be finite, in
//! `0..=max_range`. `z` is classified like a scan's reading ([`Reading`]) against
//! `[0, max_range]`: `inf` no return, `-inf` too close, `nan` invalid, finite values below 0
//! or above `max_range` invalid. Limits: [`ScanLimits::max_readings`] rows and
//! [`ScanLimits::max_line_bytes`] per line.

use alloc::collections::VecDeque;
use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use super::error::{ErrorKind, Field, RobotFileError, Warning};
use super::scans::{
    classify, col_err, finite_cell, is_skippable, range_cell, Progress, Reading, ReadingCounts,
    ScanLimits,
};
use super::text::{csv_cells, fmt_f64, parse_csv_number, show, LineAssembler, LineSink};

/// One pair: the expected range, the classified reading, and where it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair {
    /// The 1-based line of the row.
    pub line: usize,
    /// The expected range `z*` (m), in `0..=max_range`.
    pub z_star: f64,
    /// The measured reading, classified.
    pub z: Reading,
}

/// Where the `max_range` in force came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MaxRangeSource {
    /// The `# max_range:` comment on this line.
    File {
        /// Its 1-based line.
        line: usize,
    },
    /// The caller.
    Caller,
    /// Both, agreeing; the comment's line.
    Both {
        /// Its 1-based line.
        line: usize,
    },
}

/// What a finished pair parse found, besides the pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct PairSummary {
    /// Data rows.
    pub rows: usize,
    /// The sensor's maximum range (m).
    pub max_range: f64,
    /// Where it came from.
    pub max_range_source: MaxRangeSource,
    /// Readings of each kind.
    pub counts: ReadingCounts,
    /// Ignored columns and counts of unusable readings.
    pub warnings: Vec<Warning>,
}

/// A whole pair file.
#[derive(Debug, Clone, PartialEq)]
pub struct PairFile {
    /// Every pair in file order.
    pub pairs: Vec<Pair>,
    /// Counts, max range and warnings.
    pub summary: PairSummary,
}

#[derive(Debug)]
struct PairSink {
    file: String,
    limits: ScanLimits,
    caller_max: Option<f64>,
    file_max: Option<(f64, usize)>,
    /// Resolved at the header: max range, source, z_star column, z column, column count.
    header: Option<(f64, MaxRangeSource, usize, usize, usize)>,
    queue: VecDeque<Pair>,
    rows: usize,
    counts: ReadingCounts,
    warnings: Vec<Warning>,
}

fn max_range_key_err(
    file: &str,
    line: Option<usize>,
    kind: ErrorKind,
    msg: String,
) -> RobotFileError {
    RobotFileError::new(
        kind,
        file,
        line,
        Some(Field::Key("max_range".to_string())),
        msg,
    )
}

impl PairSink {
    /// Reads a `# max_range: v` comment, if this comment is one.
    fn comment(&mut self, line: usize, text: &str) -> Result<(), RobotFileError> {
        let body = text.trim_start().trim_start_matches('#').trim();
        let Some(rest) = body.strip_prefix("max_range") else {
            return Ok(());
        };
        let file = self.file.as_str();
        let Some(value) = rest.trim_start().strip_prefix(':') else {
            return Err(max_range_key_err(
                file,
                Some(line),
                ErrorKind::Syntax,
                "write the 'max_range' comment as `# max_range: 8.0`".to_string(),
            ));
        };
        if self.header.is_some() {
            return Err(max_range_key_err(
                file,
                Some(line),
                ErrorKind::Syntax,
                "the '# max_range:' comment must come before the header row".to_string(),
            ));
        }
        if let Some((_, first)) = self.file_max {
            return Err(max_range_key_err(
                file,
                Some(line),
                ErrorKind::Duplicate,
                format!("'max_range' is given twice (first on line {first})"),
            ));
        }
        let value = value.trim();
        match parse_csv_number(value) {
            Some(v) if v.is_finite() && v > 0.0 => {
                self.file_max = Some((v, line));
                Ok(())
            }
            _ => Err(max_range_key_err(
                file,
                Some(line),
                ErrorKind::Value,
                format!(
                    "'max_range' must be a positive number of metres, got {}",
                    show(value)
                ),
            )),
        }
    }

    fn header(&mut self, line: usize, text: &str) -> Result<(), RobotFileError> {
        let file = self.file.as_str();
        let (max_range, source) = match (self.caller_max, self.file_max) {
            (Some(c), _) if !(c.is_finite() && c > 0.0) => {
                return Err(max_range_key_err(
                    file,
                    None,
                    ErrorKind::Value,
                    format!(
                        "the max_range supplied ({}) must be a positive number of metres",
                        fmt_f64(c)
                    ),
                ));
            }
            (Some(c), Some((f, l))) if c != f => {
                return Err(max_range_key_err(
                    file,
                    Some(l),
                    ErrorKind::Value,
                    format!(
                        "'max_range' {} in the file disagrees with the max_range {} supplied",
                        fmt_f64(f),
                        fmt_f64(c)
                    ),
                ));
            }
            (Some(c), Some((_, l))) => (c, MaxRangeSource::Both { line: l }),
            (Some(c), None) => (c, MaxRangeSource::Caller),
            (None, Some((f, l))) => (f, MaxRangeSource::File { line: l }),
            (None, None) => {
                return Err(max_range_key_err(
                    file,
                    Some(line),
                    ErrorKind::Missing,
                    "no max_range: put a `# max_range: 8.0` line above the header, or supply it"
                        .to_string(),
                ));
            }
        };
        let names: Vec<&str> = csv_cells(text).collect();
        let mut z_star = None;
        let mut z = None;
        for (i, &name) in names.iter().enumerate() {
            if names.get(..i).is_some_and(|before| before.contains(&name)) {
                return Err(col_err(
                    ErrorKind::Duplicate,
                    file,
                    line,
                    name,
                    "the header names this column twice".to_string(),
                ));
            }
            match name {
                "z_star" => z_star = Some(i),
                "z" => z = Some(i),
                _ => self.warnings.push(Warning::new(
                    file,
                    Some(line),
                    Some(Field::Column(name.to_string())),
                    "unknown column ignored".to_string(),
                )),
            }
        }
        let missing = |name: &str| {
            col_err(
                ErrorKind::Missing,
                file,
                line,
                name,
                "the header has no such column (expected `z_star,z`)".to_string(),
            )
        };
        let z_star = z_star.ok_or_else(|| missing("z_star"))?;
        let z = z.ok_or_else(|| missing("z"))?;
        self.header = Some((max_range, source, z_star, z, names.len()));
        Ok(())
    }

    fn row(
        &mut self,
        line: usize,
        text: &str,
        max_range: f64,
        zs_col: usize,
        z_col: usize,
        n: usize,
    ) -> Result<(), RobotFileError> {
        let file = self.file.as_str();
        if self.rows >= self.limits.max_readings {
            return Err(RobotFileError::new(
                ErrorKind::Limit,
                file,
                Some(line),
                None,
                format!("more than {} rows (the limit)", self.limits.max_readings),
            ));
        }
        let mut zs_cell = None;
        let mut z_cell = None;
        let mut count = 0;
        for (i, cell) in csv_cells(text).enumerate() {
            if i == zs_col {
                zs_cell = Some(cell);
            } else if i == z_col {
                z_cell = Some(cell);
            }
            count = i + 1;
        }
        if count != n {
            return Err(RobotFileError::new(
                ErrorKind::Length,
                file,
                Some(line),
                None,
                format!("the row has {count} cells, the header names {n} columns"),
            ));
        }
        let zs = finite_cell(file, line, "z_star", zs_cell.unwrap_or(""))?;
        if !(0.0..=max_range).contains(&zs) {
            return Err(col_err(
                ErrorKind::Value,
                file,
                line,
                "z_star",
                format!(
                    "z_star {} is outside 0..=max_range ({})",
                    fmt_f64(zs),
                    fmt_f64(max_range)
                ),
            ));
        }
        let z = range_cell(file, line, "z", z_cell.unwrap_or(""))?;
        let z = classify(z, 0.0, max_range);
        self.counts.add(&z);
        self.rows += 1;
        self.queue.push_back(Pair {
            line,
            z_star: zs,
            z,
        });
        Ok(())
    }
}

impl LineSink for PairSink {
    fn line(&mut self, line: usize, text: &str) -> Result<(), RobotFileError> {
        if text.trim_start().starts_with('#') {
            return self.comment(line, text);
        }
        if is_skippable(text) {
            return Ok(());
        }
        match self.header {
            None => self.header(line, text),
            Some((max, _, zs, z, n)) => self.row(line, text, max, zs, z, n),
        }
    }
}

/// An incremental parser for the simple `z_star,z` form; used like [`super::scans::ScanStream`].
#[derive(Debug)]
pub struct PairStream {
    lines: LineAssembler,
    sink: PairSink,
    failed: Option<RobotFileError>,
    finished: bool,
}

impl PairStream {
    /// A parser for `file`; `max_range` is the caller's value, if it has one.
    pub fn new(file: &str, max_range: Option<f64>) -> Self {
        Self::with_limits(file, max_range, ScanLimits::DEFAULT)
    }

    /// A parser with explicit limits (`max_readings` bounds the rows).
    pub fn with_limits(file: &str, max_range: Option<f64>, limits: ScanLimits) -> Self {
        Self {
            lines: LineAssembler::new(file, limits.max_line_bytes),
            sink: PairSink {
                file: file.to_string(),
                limits,
                caller_max: max_range,
                file_max: None,
                header: None,
                queue: VecDeque::new(),
                rows: 0,
                counts: ReadingCounts::default(),
                warnings: Vec::new(),
            },
            failed: None,
            finished: false,
        }
    }

    fn guard(&self) -> Result<(), RobotFileError> {
        if let Some(e) = &self.failed {
            return Err(e.clone());
        }
        if self.finished {
            return Err(RobotFileError::new(
                ErrorKind::Usage,
                &self.sink.file,
                None,
                None,
                "the parser was already finished".to_string(),
            ));
        }
        Ok(())
    }

    /// Feeds the next chunk; completed rows wait in [`PairStream::next_pair`].
    pub fn push(&mut self, bytes: &[u8]) -> Result<(), RobotFileError> {
        self.guard()?;
        let r = self.lines.push(&mut self.sink, bytes);
        if let Err(e) = &r {
            self.failed = Some(e.clone());
        }
        r
    }

    /// The oldest parsed pair not yet taken.
    pub fn next_pair(&mut self) -> Option<Pair> {
        self.sink.queue.pop_front()
    }

    /// Takes every parsed pair not yet taken, oldest first.
    pub fn drain_pairs(&mut self) -> impl Iterator<Item = Pair> + '_ {
        self.sink.queue.drain(..)
    }

    /// Bytes, lines and rows so far (`readings` equals `rows`).
    pub fn progress(&self) -> Progress {
        Progress {
            bytes: self.lines.bytes(),
            lines: self.lines.lines(),
            rows: self.sink.rows,
            readings: self.sink.rows,
        }
    }

    /// Ends the input and returns the summary; waiting pairs can be taken afterwards.
    pub fn finish(&mut self) -> Result<PairSummary, RobotFileError> {
        self.guard()?;
        self.finished = true;
        let r = self.lines.finish(&mut self.sink).and_then(|()| {
            let file = self.sink.file.as_str();
            let Some((max_range, max_range_source, ..)) = self.sink.header else {
                return Err(RobotFileError::new(
                    ErrorKind::Missing,
                    file,
                    None,
                    None,
                    "no header row `z_star,z`: the file holds nothing but blank lines and comments"
                        .to_string(),
                ));
            };
            let mut warnings = self.sink.warnings.clone();
            if self.sink.rows == 0 {
                warnings.push(Warning::new(
                    file,
                    None,
                    None,
                    "the file has a header but no rows".to_string(),
                ));
            }
            warnings.extend(self.sink.counts.warnings(file));
            Ok(PairSummary {
                rows: self.sink.rows,
                max_range,
                max_range_source,
                counts: self.sink.counts,
                warnings,
            })
        });
        if let Err(e) = &r {
            self.failed = Some(e.clone());
        }
        r
    }
}

/// Parses a whole pair file held in memory.
pub fn parse_all(
    text: &str,
    file: &str,
    max_range: Option<f64>,
) -> Result<PairFile, RobotFileError> {
    let mut s = PairStream::new(file, max_range);
    s.push(text.as_bytes())?;
    let summary = s.finish()?;
    Ok(PairFile {
        pairs: s.drain_pairs().collect(),
        summary,
    })
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::super::scans::InvalidReason;
    use super::*;
    use alloc::vec;

    #[test]
    fn reads_pairs_with_file_max_range() {
        let f = parse_all(
            "# max_range: 8.0\n# other\nz_star,z\n2.5,2.47\n8.0,inf\n1,nan\n1,-1\n1,9\n1,-inf\n",
            "p.csv",
            None,
        )
        .unwrap();
        assert_eq!(f.summary.max_range, 8.0);
        assert_eq!(f.summary.max_range_source, MaxRangeSource::File { line: 1 });
        let zs: Vec<Reading> = f.pairs.iter().map(|p| p.z).collect();
        assert_eq!(
            zs,
            vec![
                Reading::Range(2.47),
                Reading::NoReturn,
                Reading::Invalid(InvalidReason::NotANumber),
                Reading::Invalid(InvalidReason::BelowMin(-1.0)),
                Reading::Invalid(InvalidReason::AboveMax(9.0)),
                Reading::TooClose,
            ]
        );
        assert_eq!(f.pairs[0].line, 4);
        assert_eq!(f.summary.warnings.len(), 4);
        let f = parse_all("z,z_star,note\n1,2,x\n", "p.csv", Some(5.0)).unwrap();
        assert_eq!(f.pairs[0].z_star, 2.0);
        assert_eq!(f.summary.max_range_source, MaxRangeSource::Caller);
        assert_eq!(f.summary.warnings.len(), 1);
        let f = parse_all("# max_range: 5\nz_star,z\n", "p.csv", Some(5.0)).unwrap();
        assert_eq!(f.summary.max_range_source, MaxRangeSource::Both { line: 1 });
    }

    #[test]
    fn error_paths() {
        type Case<'a> = (
            &'a str,
            Option<f64>,
            Option<usize>,
            &'a str,
            ErrorKind,
            &'a str,
        );
        let cases: &[Case] = &[
            (
                "# max_range: 8.0\nz_star,z\n",
                Some(10.0),
                Some(1),
                "max_range",
                ErrorKind::Value,
                "disagrees",
            ),
            (
                "z_star,z\n1,1\n",
                None,
                Some(1),
                "max_range",
                ErrorKind::Missing,
                "no max_range",
            ),
            (
                "# max_range: big\nz_star,z\n",
                None,
                Some(1),
                "max_range",
                ErrorKind::Value,
                "positive",
            ),
            (
                "# max_range 8\nz_star,z\n",
                None,
                Some(1),
                "max_range",
                ErrorKind::Syntax,
                "# max_range: 8.0",
            ),
            (
                "# max_range: 8\n# max_range: 8\nz_star,z\n",
                None,
                Some(2),
                "max_range",
                ErrorKind::Duplicate,
                "twice",
            ),
            (
                "z_star,z\n# max_range: 8\n",
                Some(8.0),
                Some(2),
                "max_range",
                ErrorKind::Syntax,
                "before the header",
            ),
            (
                "z_star,z\n",
                Some(-1.0),
                None,
                "max_range",
                ErrorKind::Value,
                "positive",
            ),
            (
                "z_star\n",
                Some(8.0),
                Some(1),
                "z",
                ErrorKind::Missing,
                "no such column",
            ),
            (
                "z,z\n",
                Some(8.0),
                Some(1),
                "z",
                ErrorKind::Duplicate,
                "twice",
            ),
            (
                "z_star,z\n1\n",
                Some(8.0),
                Some(2),
                "",
                ErrorKind::Length,
                "1 cells",
            ),
            (
                "z_star,z\n1.2.3,1\n",
                Some(8.0),
                Some(2),
                "z_star",
                ErrorKind::Type,
                "\"1.2.3\" is not a number",
            ),
            (
                "z_star,z\n9,1\n",
                Some(8.0),
                Some(2),
                "z_star",
                ErrorKind::Value,
                "outside",
            ),
            (
                "z_star,z\ninf,1\n",
                Some(8.0),
                Some(2),
                "z_star",
                ErrorKind::Value,
                "finite",
            ),
            (
                "z_star,z\n1,abc\n",
                Some(8.0),
                Some(2),
                "z",
                ErrorKind::Type,
                "not a number",
            ),
            (
                "\n# c\n",
                Some(8.0),
                None,
                "",
                ErrorKind::Missing,
                "no header",
            ),
        ];
        for &(text, max, line, field, kind, needle) in cases {
            let e = parse_all(text, "pairs.csv", max).unwrap_err();
            assert_eq!((e.line, e.kind), (line, kind), "{text:?}: {e}");
            assert_eq!(e.field_name(), field, "{text:?}: {e}");
            let s = e.to_string();
            assert!(s.starts_with("pairs.csv"), "{s}");
            assert!(s.contains(needle), "{text:?}: {s}");
            if !field.is_empty() {
                assert!(s.contains(field), "{s}");
            }
        }
    }
}
