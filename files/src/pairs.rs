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
//! (any order). Two more columns are optional: `scan`, a whole number naming the scan a
//! reading came from (consecutive rows with one number form one scan, which a grade keeps
//! together when it splits the readings), and `split` (`fit`, `validation`, `held_out`;
//! see [`SplitTag`]). Other columns are ignored with a warning. Cells are trimmed and may
//! be quoted RFC 4180's way, commas inside a quoted cell being its own, as in a scan log. `z_star` must be finite, in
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
    classify, col_err, finite_cell, range_cell, split_cell, Progress, Reading, ReadingCounts,
    ScanLimits, SplitTag,
};
use super::stream::{check_row_limit, end_warnings, no_header, RowSink, RowStream};
use super::text::{csv_cells, fmt_f64, parse_csv_number, show};

/// One pair: the expected range, the classified reading, and where it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair {
    /// The 1-based line of the row.
    pub line: usize,
    /// The expected range `z*` (m), in `0..=max_range`.
    pub z_star: f64,
    /// The measured reading, classified.
    pub z: Reading,
    /// The scan the reading belongs to (its `scan` cell), if the file groups readings.
    pub scan: Option<u64>,
    /// The part of a grade the file assigns the reading's scan to (its `split` cell).
    pub split: Option<SplitTag>,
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

/// What the header fixed: the max range and where each column is.
#[derive(Debug, Clone, Copy)]
struct PairHeader {
    max_range: f64,
    source: MaxRangeSource,
    z_star: usize,
    z: usize,
    scan: Option<usize>,
    split: Option<usize>,
    /// Every column's name is kept only as its index; this is the count.
    columns: usize,
}

#[derive(Debug)]
struct PairSink {
    file: String,
    limits: ScanLimits,
    caller_max: Option<f64>,
    file_max: Option<(f64, usize)>,
    /// Resolved at the header.
    header: Option<PairHeader>,
    /// The header's column names, for naming a missing cell.
    names: Vec<String>,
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

/// The pairs' lines: the `# max_range:` comment, the header, the rows.
impl RowSink for PairSink {
    type Item = Pair;

    fn has_header(&self) -> bool {
        self.header.is_some()
    }

    fn queue(&mut self) -> &mut VecDeque<Pair> {
        &mut self.queue
    }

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
        let mut scan = None;
        let mut split = None;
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
                "scan" => scan = Some(i),
                "split" => split = Some(i),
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
        self.header = Some(PairHeader {
            max_range,
            source,
            z_star,
            z,
            scan,
            split,
            columns: names.len(),
        });
        self.names = names.iter().map(|n| n.to_string()).collect();
        Ok(())
    }

    fn row(&mut self, line: usize, text: &str) -> Result<(), RobotFileError> {
        let file = self.file.as_str();
        let Some(h) = self.header else {
            return Ok(());
        };
        check_row_limit(file, line, self.rows, self.limits.max_readings, "rows")?;
        let mut cells: [Option<&str>; 4] = [None; 4];
        let mut count = 0;
        for (i, cell) in csv_cells(text).enumerate() {
            for (slot, col) in cells
                .iter_mut()
                .zip([Some(h.z_star), Some(h.z), h.scan, h.split])
            {
                if col == Some(i) {
                    *slot = Some(cell);
                }
            }
            count = i + 1;
        }
        if count != h.columns {
            let (column, message) = if count < h.columns {
                (
                    self.names.get(count).cloned().unwrap_or_default(),
                    format!(
                        "the row ends before this column: it has {count} cells, the header names {} columns",
                        h.columns
                    ),
                )
            } else {
                (
                    String::new(),
                    format!(
                        "the row has {count} cells, more than the header's {} columns",
                        h.columns
                    ),
                )
            };
            let field = (!column.is_empty()).then_some(Field::Column(column));
            return Err(RobotFileError::new(
                ErrorKind::Length,
                file,
                Some(line),
                field,
                message,
            ));
        }
        let [zs_cell, z_cell, scan_cell, split_cell_text] = cells;
        let zs = finite_cell(file, line, "z_star", zs_cell.unwrap_or(""))?;
        if !(0.0..=h.max_range).contains(&zs) {
            return Err(col_err(
                ErrorKind::Value,
                file,
                line,
                "z_star",
                format!(
                    "z_star {} is outside 0..=max_range ({})",
                    fmt_f64(zs),
                    fmt_f64(h.max_range)
                ),
            ));
        }
        let z = range_cell(file, line, "z", z_cell.unwrap_or(""))?;
        let z = classify(z, 0.0, h.max_range);
        let scan = match scan_cell {
            None => None,
            Some(cell) => Some(cell.parse::<u64>().map_err(|_| {
                col_err(
                    ErrorKind::Type,
                    file,
                    line,
                    "scan",
                    format!(
                        "{} is not a scan number (a whole number, 0 or more)",
                        show(cell)
                    ),
                )
            })?),
        };
        let split = match split_cell_text {
            None => None,
            Some(cell) => Some(split_cell(file, line, "split", cell)?),
        };
        self.counts.add(&z);
        self.rows += 1;
        self.queue.push_back(Pair {
            line,
            z_star: zs,
            z,
            scan,
            split,
        });
        Ok(())
    }
}

/// An incremental parser for the simple `z_star,z` form; used like [`super::scans::ScanStream`].
#[derive(Debug)]
pub struct PairStream {
    inner: RowStream<PairSink>,
}

impl PairStream {
    /// A parser for `file`; `max_range` is the caller's value, if it has one.
    pub fn new(file: &str, max_range: Option<f64>) -> Self {
        Self::with_limits(file, max_range, ScanLimits::DEFAULT)
    }

    /// A parser with explicit limits (`max_readings` bounds the rows).
    pub fn with_limits(file: &str, max_range: Option<f64>, limits: ScanLimits) -> Self {
        let sink = PairSink {
            file: file.to_string(),
            limits,
            caller_max: max_range,
            file_max: None,
            header: None,
            names: Vec::new(),
            queue: VecDeque::new(),
            rows: 0,
            counts: ReadingCounts::default(),
            warnings: Vec::new(),
        };
        Self {
            inner: RowStream::new(file, limits.max_line_bytes, sink),
        }
    }

    /// Feeds the next chunk; completed rows wait in [`PairStream::next_pair`].
    pub fn push(&mut self, bytes: &[u8]) -> Result<(), RobotFileError> {
        self.inner.push(bytes)
    }

    /// The oldest parsed pair not yet taken.
    pub fn next_pair(&mut self) -> Option<Pair> {
        self.inner.next_row()
    }

    /// Takes every parsed pair not yet taken, oldest first.
    pub fn drain_pairs(&mut self) -> impl Iterator<Item = Pair> + '_ {
        self.inner.drain_rows()
    }

    /// The max range in force, once the header has been read.
    pub fn max_range(&self) -> Option<f64> {
        self.inner.sink().header.map(|h| h.max_range)
    }

    /// Bytes, lines and rows so far (`readings` equals `rows`).
    pub fn progress(&self) -> Progress {
        Progress {
            bytes: self.inner.bytes(),
            lines: self.inner.lines(),
            rows: self.inner.sink().rows,
            readings: self.inner.sink().rows,
        }
    }

    /// Ends the input and returns the summary; waiting pairs can be taken afterwards.
    pub fn finish(&mut self) -> Result<PairSummary, RobotFileError> {
        self.inner.finish(|sink| {
            let file = sink.file.as_str();
            let Some(PairHeader {
                max_range,
                source: max_range_source,
                ..
            }) = sink.header
            else {
                return Err(no_header(file, Some("z_star,z")));
            };
            Ok(PairSummary {
                rows: sink.rows,
                max_range,
                max_range_source,
                counts: sink.counts,
                warnings: end_warnings(
                    file,
                    &sink.warnings,
                    sink.rows,
                    "rows",
                    sink.counts.warnings(file),
                ),
            })
        })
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
        // The optional scan and split columns, in any position.
        let f = parse_all(
            "split,z_star,scan,z\nfit,1,7,1.5\nheld_out,2,8,inf\n",
            "p.csv",
            Some(5.0),
        )
        .unwrap();
        assert!(f.summary.warnings.is_empty(), "{:?}", f.summary.warnings);
        assert_eq!(
            f.pairs
                .iter()
                .map(|p| (p.scan, p.split, p.z_star))
                .collect::<Vec<_>>(),
            vec![
                (Some(7), Some(SplitTag::Fit), 1.0),
                (Some(8), Some(SplitTag::HeldOut), 2.0)
            ]
        );
        assert_eq!(f.pairs[0].z, Reading::Range(1.5));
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
                "z",
                ErrorKind::Length,
                "ends before this column: it has 1 cells",
            ),
            (
                "z_star,z\n1,2,3\n",
                Some(8.0),
                Some(2),
                "",
                ErrorKind::Length,
                "more than the header's 2 columns",
            ),
            (
                "z_star,z,scan,split\n1,1,x,fit\n",
                Some(8.0),
                Some(2),
                "scan",
                ErrorKind::Type,
                "\"x\" is not a scan number",
            ),
            (
                "z_star,z,scan,split\n1,1,3,test\n",
                Some(8.0),
                Some(2),
                "split",
                ErrorKind::Value,
                "write fit, validation or held_out",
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
