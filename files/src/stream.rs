//! The streaming shell of the row-per-line logs ([`crate::scans`], [`crate::pairs`]), written
//! once: chunks of any size assembled into lines, each line a comment, a blank, the header or
//! a row, the first error latched, the parsed rows queued until taken, and the messages both
//! formats give at their limits and at the end of input.

use alloc::collections::VecDeque;
use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use super::error::{ErrorKind, RobotFileError, Warning};

/// What a line-oriented parser does with each complete line the assembler hands it.
pub(crate) trait LineSink {
    /// Handles line number `line` (1-based), already stripped of its `\r\n`/`\n`, its
    /// UTF-8 checked and, for line 1, its byte-order mark removed.
    fn line(&mut self, line: usize, text: &str) -> Result<(), RobotFileError>;
}

/// Turns chunks of bytes into whole lines, whatever the chunk boundaries: a line split
/// across chunks is buffered (up to `max_line_bytes`), so results never depend on how
/// the input was sliced.
#[derive(Debug)]
pub(crate) struct LineAssembler {
    pending: Vec<u8>,
    lines: usize,
    bytes: u64,
    max_line_bytes: usize,
    file: String,
}

impl LineAssembler {
    pub(crate) fn new(file: &str, max_line_bytes: usize) -> Self {
        Self {
            pending: Vec::new(),
            lines: 0,
            bytes: 0,
            max_line_bytes,
            file: String::from(file),
        }
    }

    /// Bytes pushed so far.
    pub(crate) fn bytes(&self) -> u64 {
        self.bytes
    }

    /// Complete lines handed on so far.
    pub(crate) fn lines(&self) -> usize {
        self.lines
    }

    fn too_long(&self) -> RobotFileError {
        RobotFileError::new(
            ErrorKind::Limit,
            &self.file,
            Some(self.lines.saturating_add(1)),
            None,
            format!(
                "line is longer than {} bytes (the limit); is this really a CSV file with one \
                 row per line?",
                self.max_line_bytes
            ),
        )
    }

    fn emit<S: LineSink>(&mut self, sink: &mut S, raw: &[u8]) -> Result<(), RobotFileError> {
        self.lines = self.lines.saturating_add(1);
        let mut raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        if self.lines == 1 {
            raw = raw.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(raw);
        }
        match core::str::from_utf8(raw) {
            Ok(text) => sink.line(self.lines, text),
            Err(e) => Err(RobotFileError::new(
                ErrorKind::Syntax,
                &self.file,
                Some(self.lines),
                None,
                format!(
                    "not valid UTF-8 text (bad byte at column {})",
                    e.valid_up_to() + 1
                ),
            )),
        }
    }

    /// Feeds a chunk: every line it completes goes to `sink`, the unfinished tail waits.
    pub(crate) fn push<S: LineSink>(
        &mut self,
        sink: &mut S,
        bytes: &[u8],
    ) -> Result<(), RobotFileError> {
        self.bytes = self.bytes.saturating_add(bytes.len() as u64);
        let mut rest = bytes;
        while let Some(pos) = rest.iter().position(|&b| b == b'\n') {
            let (head, tail) = rest.split_at(pos);
            rest = tail.get(1..).unwrap_or(&[]);
            if self.pending.len().saturating_add(head.len()) > self.max_line_bytes {
                return Err(self.too_long());
            }
            if self.pending.is_empty() {
                self.emit(sink, head)?;
            } else {
                let mut line = core::mem::take(&mut self.pending);
                line.extend_from_slice(head);
                let result = self.emit(sink, &line);
                line.clear();
                self.pending = line;
                result?;
            }
        }
        if self.pending.len().saturating_add(rest.len()) > self.max_line_bytes {
            return Err(self.too_long());
        }
        self.pending.extend_from_slice(rest);
        Ok(())
    }

    /// Hands on the last line if the input did not end with a line break.
    pub(crate) fn finish<S: LineSink>(&mut self, sink: &mut S) -> Result<(), RobotFileError> {
        if self.pending.is_empty() {
            return Ok(());
        }
        let line = core::mem::take(&mut self.pending);
        self.emit(sink, &line)
    }
}

/// A log read one row per line after one header line: what each format says about its own
/// lines, the rest ([`RowStream`]) being the same for all.
pub(crate) trait RowSink {
    /// What one data row becomes (a scan, a pair).
    type Item;

    /// Reads a `#` comment line; the default skips it (the pairs read `# max_range:`).
    fn comment(&mut self, _line: usize, _text: &str) -> Result<(), RobotFileError> {
        Ok(())
    }

    /// Whether the header has been read (every later line is a row).
    fn has_header(&self) -> bool;

    /// Reads the header: the first line neither blank nor a comment.
    fn header(&mut self, line: usize, text: &str) -> Result<(), RobotFileError>;

    /// Reads one data row into [`RowSink::queue`], its limits checked before it is stored.
    fn row(&mut self, line: usize, text: &str) -> Result<(), RobotFileError>;

    /// The rows parsed and not yet taken, oldest first.
    fn queue(&mut self) -> &mut VecDeque<Self::Item>;
}

/// Every row format's lines: `#` comments to [`RowSink::comment`], blank lines skipped,
/// then the header, then rows.
impl<S: RowSink> LineSink for S {
    fn line(&mut self, line: usize, text: &str) -> Result<(), RobotFileError> {
        let start = text.trim_start();
        if start.starts_with('#') {
            self.comment(line, text)
        } else if start.is_empty() {
            Ok(())
        } else if self.has_header() {
            self.row(line, text)
        } else {
            self.header(line, text)
        }
    }
}

/// An incremental parser around a [`RowSink`]: push chunks of any size, take the rows out
/// between pushes, then finish. After an error every call returns that error; after
/// `finish`, another push or finish is refused.
#[derive(Debug)]
pub(crate) struct RowStream<S> {
    lines: LineAssembler,
    sink: S,
    failed: Option<RobotFileError>,
    finished: bool,
}

impl<S: RowSink> RowStream<S> {
    /// A parser for the file labelled `file`, its lines at most `max_line_bytes` long.
    pub(crate) fn new(file: &str, max_line_bytes: usize, sink: S) -> Self {
        Self {
            lines: LineAssembler::new(file, max_line_bytes),
            sink,
            failed: None,
            finished: false,
        }
    }

    /// The error already latched, or the refusal of a call after `finish`.
    fn guard(&self) -> Result<(), RobotFileError> {
        if let Some(e) = &self.failed {
            return Err(e.clone());
        }
        if self.finished {
            return Err(RobotFileError::new(
                ErrorKind::Usage,
                &self.lines.file,
                None,
                None,
                "the parser was already finished".to_string(),
            ));
        }
        Ok(())
    }

    /// Keeps `r`'s error for every later call.
    fn latch<R>(&mut self, r: Result<R, RobotFileError>) -> Result<R, RobotFileError> {
        if let Err(e) = &r {
            self.failed = Some(e.clone());
        }
        r
    }

    /// Feeds the next chunk; the rows it completes wait in the queue.
    pub(crate) fn push(&mut self, bytes: &[u8]) -> Result<(), RobotFileError> {
        self.guard()?;
        let r = self.lines.push(&mut self.sink, bytes);
        self.latch(r)
    }

    /// Ends the input: reads a last line without a line break, then `summary` of the sink.
    pub(crate) fn finish<R>(
        &mut self,
        summary: impl FnOnce(&S) -> Result<R, RobotFileError>,
    ) -> Result<R, RobotFileError> {
        self.guard()?;
        self.finished = true;
        let r = self
            .lines
            .finish(&mut self.sink)
            .and_then(|()| summary(&self.sink));
        self.latch(r)
    }

    /// The oldest parsed row not yet taken.
    pub(crate) fn next_row(&mut self) -> Option<S::Item> {
        self.sink.queue().pop_front()
    }

    /// Takes every parsed row not yet taken, oldest first.
    pub(crate) fn drain_rows(&mut self) -> impl Iterator<Item = S::Item> + '_ {
        self.sink.queue().drain(..)
    }

    /// The format's own state.
    pub(crate) fn sink(&self) -> &S {
        &self.sink
    }

    /// Bytes pushed so far.
    pub(crate) fn bytes(&self) -> u64 {
        self.lines.bytes()
    }

    /// Complete lines read so far.
    pub(crate) fn lines(&self) -> usize {
        self.lines.lines()
    }
}

/// Refuses row `line` when `rows` rows, the limit, are already stored ("more than {limit}
/// {what} (the limit)"): checked before the row is read.
pub(crate) fn check_row_limit(
    file: &str,
    line: usize,
    rows: usize,
    limit: usize,
    what: &str,
) -> Result<(), RobotFileError> {
    if rows >= limit {
        return Err(RobotFileError::new(
            ErrorKind::Limit,
            file,
            Some(line),
            None,
            format!("more than {limit} {what} (the limit)"),
        ));
    }
    Ok(())
}

/// The end of a file with no header row (`header`, if given, shows the expected one).
pub(crate) fn no_header(file: &str, header: Option<&str>) -> RobotFileError {
    let shown = header.map_or(String::new(), |h| format!(" `{h}`"));
    RobotFileError::new(
        ErrorKind::Missing,
        file,
        None,
        None,
        format!("no header row{shown}: the file holds nothing but blank lines and comments"),
    )
}

/// The warnings a finished file reports: the sink's own, then "a header but no {what}" if
/// it has no rows, then `counts` (the readings set aside).
pub(crate) fn end_warnings(
    file: &str,
    own: &[Warning],
    rows: usize,
    what: &str,
    counts: Vec<Warning>,
) -> Vec<Warning> {
    let mut warnings = own.to_vec();
    if rows == 0 {
        warnings.push(Warning::new(
            file,
            None,
            None,
            format!("the file has a header but no {what}"),
        ));
    }
    warnings.extend(counts);
    warnings
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    /// A format of one header line and rows of one number, refusing `bad`.
    #[derive(Debug, Default)]
    struct Numbers {
        header: Option<usize>,
        comments: Vec<usize>,
        queue: VecDeque<(usize, String)>,
    }

    impl RowSink for Numbers {
        type Item = (usize, String);

        fn comment(&mut self, line: usize, _text: &str) -> Result<(), RobotFileError> {
            self.comments.push(line);
            Ok(())
        }

        fn has_header(&self) -> bool {
            self.header.is_some()
        }

        fn header(&mut self, line: usize, _text: &str) -> Result<(), RobotFileError> {
            self.header = Some(line);
            Ok(())
        }

        fn row(&mut self, line: usize, text: &str) -> Result<(), RobotFileError> {
            check_row_limit("n.csv", line, self.queue.len(), 3, "rows")?;
            if text == "bad" {
                return Err(RobotFileError::new(
                    ErrorKind::Value,
                    "n.csv",
                    Some(line),
                    None,
                    "bad row".to_string(),
                ));
            }
            self.queue.push_back((line, text.to_string()));
            Ok(())
        }

        fn queue(&mut self) -> &mut VecDeque<(usize, String)> {
            &mut self.queue
        }
    }

    #[test]
    fn lines_go_to_comment_header_and_rows_whatever_the_chunks() {
        let text = b"# c\n\n  \nn\r\n1\n  # d\n2";
        for cut in 0..text.len() {
            let mut s = RowStream::new("n.csv", 64, Numbers::default());
            s.push(&text[..cut]).unwrap();
            s.push(&text[cut..]).unwrap();
            let header = s.finish(|n| Ok(n.header)).unwrap();
            assert_eq!(header, Some(4));
            assert_eq!(s.sink().comments, [1, 6]);
            let rows: Vec<_> = s.drain_rows().collect();
            assert_eq!(rows, [(5, "1".to_string()), (7, "2".to_string())]);
            assert_eq!((s.bytes(), s.lines()), (text.len() as u64, 7));
        }
    }

    #[test]
    fn the_first_error_is_latched_and_a_finished_stream_refuses() {
        let mut s = RowStream::new("n.csv", 64, Numbers::default());
        let e = s.push(b"n\n1\nbad\n2\n").unwrap_err();
        assert_eq!((e.line, e.kind), (Some(3), ErrorKind::Value));
        assert_eq!(s.push(b"3\n").unwrap_err(), e);
        assert_eq!(s.finish(|_| Ok(())).unwrap_err(), e);
        assert_eq!(s.next_row(), Some((2, "1".to_string())));

        let mut s = RowStream::new("n.csv", 64, Numbers::default());
        s.push(b"n\n1\n").unwrap();
        s.finish(|_| Ok(())).unwrap();
        let e = s.push(b"2\n").unwrap_err();
        assert_eq!(e.kind, ErrorKind::Usage, "{e}");
        assert!(s.finish(|_| Ok(())).is_err());

        // The row limit is checked before the fourth row is stored; a long line is refused.
        let mut s = RowStream::new("n.csv", 64, Numbers::default());
        let e = s.push(b"n\n1\n2\n3\n4\n").unwrap_err();
        assert_eq!((e.line, e.kind), (Some(5), ErrorKind::Limit));
        assert!(
            e.to_string().contains("more than 3 rows (the limit)"),
            "{e}"
        );
        let mut s = RowStream::new("n.csv", 4, Numbers::default());
        assert_eq!(s.push(b"n\n12345").unwrap_err().kind, ErrorKind::Limit);
    }

    #[test]
    fn end_of_input_messages() {
        let e = no_header("p.csv", Some("z_star,z"));
        assert!(
            e.to_string()
                .contains("no header row `z_star,z`: the file holds"),
            "{e}"
        );
        assert!(no_header("s.csv", None)
            .to_string()
            .contains("no header row: the file"));
        let w = end_warnings("s.csv", &[], 0, "scans", Vec::new());
        assert_eq!(w.len(), 1);
        assert!(
            w[0].to_string().contains("a header but no scans"),
            "{}",
            w[0]
        );
        assert!(end_warnings("s.csv", &[], 1, "scans", Vec::new()).is_empty());
    }
}
