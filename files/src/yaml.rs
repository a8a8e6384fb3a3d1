//! A minimal YAML subset: enough for ROS map_server map files and nav2 parameter files,
//! with every value's line kept so errors can point at it.
//!
//! # The supported subset
//!
//! - Block mappings by indentation (spaces only; a tab in the indentation of a content
//!   line is an error naming the line), `key: value` on one line, or `key:` followed by a
//!   more indented block (a block sequence may also sit at the key's own indentation).
//!   Keys are plain or quoted scalars; a duplicate key in one mapping is an error.
//! - Block sequences `- item`, whose items may be scalars, flow sequences, nested
//!   sequences (`- - x`) or mappings (`- key: v` with further keys aligned under `key`).
//! - Flow collections: sequences `[a, "b", [1, 2]]` and mappings `{k: v, n: [1, 2]}`,
//!   nested, possibly spread over several lines and with a trailing comma (as nav2's own
//!   params files write them).
//! - Scalars: plain (to the end of the line or a ` #` comment), single-quoted (`''` is a
//!   quote) and double-quoted (escapes `\\ \" \/ \0 \a \b \t \n \v \f \r \e \xNN \uNNNN
//!   \UNNNNNNNN` and `\ `), each on one line.
//! - Comments `#` (at the start of a line, or after whitespace), blank lines, a `---`
//!   document start before the content and a `...` document end after it.
//! - Plain scalars resolve as in YAML 1.2's core schema: `~`/`null`/empty is null,
//!   `true`/`True`/`TRUE`/`false`/`False`/`FALSE` are booleans, decimal integers, floats
//!   (`1.5`, `.5`, `1e-3`, `.inf`, `-.inf`, `.nan`); anything else is a string. Quoted
//!   scalars are always strings.
//!
//! Not supported, each refused with a message naming the line: anchors `&a`, aliases `*a`,
//! tags `!t`, block scalars `|`/`>` and any other multi-line string, complex keys
//! (`? k`, or a collection as a key), `key: value` pairs directly inside `[ ]`, directives `%YAML`, several documents in one file, and a value
//! alone on the line after its key. Input above [`MAX_YAML_BYTES`] or nested deeper than
//! [`MAX_YAML_DEPTH`] is refused before it is parsed.
//! A character YAML 1.2 does not allow (outside `c-printable`, or a byte-order mark past
//! the start) is refused, naming its line, as is a plain key or value starting with `%`.
//!
//! # Why by hand, not `saphyr-parser` (issue 17, measured)
//!
//! The grade's Worker module (`web/pkg-grade`, budget 180 KB gzip) was built as `build.sh`
//! builds it (feature `grade`, `gzip -9`): with this parser and the hand CSV tokenizer,
//! 399,859 bytes raw, 177,681 gzip (173.5 KB; 172.7 KB before the crate split); with
//! `saphyr-parser` 0.4.1 and `csv-core` 0.1.13 linked in beside them, 195.4 KB; with
//! `saphyr-parser` in place of this parser's scanner (the hand path removed, no tree builder
//! yet) and `csv-core`, 441,742 bytes raw, 192,033 gzip (187.5 KB). The swap alone puts the
//! Worker 7.5 KB over its budget before it builds the tree of lines and spans the AMCL
//! splice needs, so the hand version stays, held to the library instead: the differential
//! tests (`tests/differential.rs`, `saphyr-parser` and `csv-core` as dev-dependencies only)
//! parse every committed YAML and CSV file and a seeded corpus of mutations both ways, and
//! whatever this parser accepts, the library reads as the same tree.

use alloc::collections::BTreeMap;
use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use super::error::{ErrorKind, Field, RobotFileError};
use super::text::{is_decimal_float, is_decimal_int, show};

/// The largest YAML text accepted (4 MiB); nav2's full params file is about 30 kB.
pub const MAX_YAML_BYTES: usize = 4 << 20;

/// The deepest nesting of mappings and sequences accepted.
pub const MAX_YAML_DEPTH: usize = 64;

/// How a scalar was written, which decides how it resolves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScalarStyle {
    /// Unquoted: resolves to null, bool, number or string by its text.
    Plain,
    /// `'like this'`: always a string.
    SingleQuoted,
    /// `"like this"`: always a string, escapes decoded.
    DoubleQuoted,
}

/// Where a value's text sits: line (1-based) and byte columns `start..end` in that line
/// (0-based, quotes included), so a writer can replace exactly that text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Span {
    /// The 1-based line.
    pub line: usize,
    /// Byte offset of the first character of the value in the line.
    pub start: usize,
    /// Byte offset just past the value.
    pub end: usize,
}

/// A scalar's decoded text and how it was written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct YamlScalar {
    /// The text with quotes removed and escapes decoded.
    pub text: String,
    /// Plain or quoted.
    pub style: ScalarStyle,
}

/// What a scalar means under the core schema (quoted scalars are always `Str`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Resolved<'a> {
    /// `~`, `null` or nothing.
    Null,
    /// `true` or `false` (any of YAML 1.2's three spellings).
    Bool(bool),
    /// A decimal integer that fits in `i64`.
    Int(i64),
    /// A float, including `.inf` and `.nan`, or an integer too large for `i64`.
    Float(f64),
    /// Anything else.
    Str(&'a str),
}

impl YamlScalar {
    /// The scalar's meaning under the core schema.
    pub fn resolve(&self) -> Resolved<'_> {
        if self.style != ScalarStyle::Plain {
            return Resolved::Str(&self.text);
        }
        let s = self.text.as_str();
        match s {
            "" | "~" | "null" | "Null" | "NULL" => return Resolved::Null,
            "true" | "True" | "TRUE" => return Resolved::Bool(true),
            "false" | "False" | "FALSE" => return Resolved::Bool(false),
            ".inf" | ".Inf" | ".INF" | "+.inf" | "+.Inf" | "+.INF" => {
                return Resolved::Float(f64::INFINITY)
            }
            "-.inf" | "-.Inf" | "-.INF" => return Resolved::Float(f64::NEG_INFINITY),
            ".nan" | ".NaN" | ".NAN" => return Resolved::Float(f64::NAN),
            _ => {}
        }
        if is_decimal_int(s) {
            if let Ok(i) = s.parse::<i64>() {
                return Resolved::Int(i);
            }
        }
        if is_decimal_float(s) {
            if let Some(f) = crate::decimal::parse_decimal(s) {
                return Resolved::Float(f);
            }
        }
        Resolved::Str(s)
    }
}

/// A YAML value.
#[derive(Debug, Clone, PartialEq)]
pub enum YamlValue {
    /// An absent value (`key:` with nothing after it).
    Null,
    /// A scalar.
    Scalar(YamlScalar),
    /// A block or flow sequence.
    Seq(Vec<YamlNode>),
    /// A block mapping.
    Map(YamlMap),
}

/// A value with the line it starts on and, for one-line values, its exact text span.
#[derive(Debug, Clone, PartialEq)]
pub struct YamlNode {
    /// The value.
    pub value: YamlValue,
    /// The 1-based line where the value starts (for `key:` + block, the block's line).
    pub line: usize,
    /// The value's text on its line: scalars and one-line flow sequences; for a null
    /// after `key:`, the empty span just past the colon. `None` for blocks.
    pub span: Option<Span>,
}

/// One `key: value` of a mapping.
#[derive(Debug, Clone, PartialEq)]
pub struct YamlEntry {
    /// The decoded key.
    pub key: String,
    /// The key's 1-based line.
    pub key_line: usize,
    /// The value.
    pub value: YamlNode,
    /// The last line holding any of this entry's content (comments after it excluded).
    pub end_line: usize,
}

/// A mapping: its entries in file order, the column its keys start at, and whether it was
/// written as a flow mapping `{ ... }`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct YamlMap {
    /// Entries in file order.
    pub entries: Vec<YamlEntry>,
    /// The column (number of spaces) the keys are indented by (for `{`, its column).
    pub indent: usize,
    /// Written as `{ ... }` rather than as indented `key: value` lines.
    pub flow: bool,
}

impl YamlMap {
    /// The entry for `key`, if present.
    pub fn get(&self, key: &str) -> Option<&YamlEntry> {
        self.entries.iter().find(|e| e.key == key)
    }

    /// The last line of the mapping's content, if it has entries.
    pub fn end_line(&self) -> Option<usize> {
        self.entries.last().map(|e| e.end_line)
    }
}

/// A parsed YAML file: its root value and the label errors will use.
#[derive(Debug, Clone, PartialEq)]
pub struct YamlDoc {
    /// The root value (`Null` for an empty file).
    pub root: YamlNode,
    /// The caller's label for the file.
    pub file: String,
}

impl YamlDoc {
    /// The root mapping, or an error saying the file must be a mapping of keys.
    pub fn root_map(&self) -> Result<&YamlMap, RobotFileError> {
        match &self.root.value {
            YamlValue::Map(m) => Ok(m),
            _ => Err(RobotFileError::new(
                ErrorKind::Type,
                &self.file,
                Some(self.root.line),
                None,
                format!(
                    "expected a mapping of `key: value` lines at the top of the file, got {}",
                    describe(&self.root.value)
                ),
            )),
        }
    }
}

/// YAML 1.2's `c-printable`: tab, line breaks, and the printable rest of Unicode.
fn yaml_printable(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r' | ' '..='~' | '\u{85}' | '\u{a0}'..='\u{d7ff}' | '\u{e000}'..='\u{fffd}')
        || c >= '\u{10000}'
}

/// Describes a value for "got ..." in messages: `"high"`, `true`, `a mapping`.
pub fn describe(v: &YamlValue) -> String {
    match v {
        YamlValue::Null => "nothing (the value is empty)".to_string(),
        YamlValue::Seq(_) => "a sequence".to_string(),
        YamlValue::Map(_) => "a mapping".to_string(),
        YamlValue::Scalar(s) => match s.style {
            ScalarStyle::Plain => match s.resolve() {
                Resolved::Bool(b) => format!("the boolean {b}"),
                _ => show(&s.text),
            },
            _ => format!("the quoted string {}", show(&s.text)),
        },
    }
}

fn key_err(kind: ErrorKind, file: &str, line: usize, key: &str, message: String) -> RobotFileError {
    RobotFileError::new(
        kind,
        file,
        Some(line),
        Some(Field::Key(key.to_string())),
        message,
    )
}

impl YamlNode {
    fn type_error(&self, file: &str, key: &str, expected: &str) -> RobotFileError {
        key_err(
            ErrorKind::Type,
            file,
            self.line,
            key,
            format!(
                "expected {expected} for '{key}', got {}",
                describe(&self.value)
            ),
        )
    }

    /// The value as a number, for a nav2 (rcl) parameter file: a plain integer or float.
    /// A quoted `"0.5"` is a string there, so it is refused with a hint.
    pub fn as_f64(&self, file: &str, key: &str) -> Result<f64, RobotFileError> {
        match &self.value {
            YamlValue::Scalar(s) => match s.resolve() {
                Resolved::Int(i) => Ok(i as f64),
                Resolved::Float(f) => Ok(f),
                Resolved::Str(t) if s.style != ScalarStyle::Plain && is_decimal_float(t.trim()) => {
                    Err(key_err(
                        ErrorKind::Type,
                        file,
                        self.line,
                        key,
                        format!(
                            "expected a number for '{key}', got the quoted string {} (quoted \
                             values are strings in ROS parameter files; remove the quotes)",
                            show(t)
                        ),
                    ))
                }
                _ => Err(self.type_error(file, key, "a number")),
            },
            _ => Err(self.type_error(file, key, "a number")),
        }
    }

    /// The value as a number the way yaml-cpp (map_server) reads one: quoted numbers too.
    pub fn as_f64_lenient(&self, file: &str, key: &str) -> Result<f64, RobotFileError> {
        if let YamlValue::Scalar(s) = &self.value {
            if s.style != ScalarStyle::Plain {
                let plain = YamlScalar {
                    text: s.text.trim().to_string(),
                    style: ScalarStyle::Plain,
                };
                match plain.resolve() {
                    Resolved::Int(i) => return Ok(i as f64),
                    Resolved::Float(f) => return Ok(f),
                    _ => {}
                }
            }
        }
        self.as_f64(file, key).map_err(|mut e| {
            e.message = format!(
                "expected a number for '{key}', got {}",
                describe(&self.value)
            );
            e
        })
    }

    /// The value as a finite number (`.inf` and `.nan` refused).
    pub fn as_finite_f64(&self, file: &str, key: &str) -> Result<f64, RobotFileError> {
        let v = self.as_f64(file, key)?;
        self.check_finite(file, key, v)
    }

    fn check_finite(&self, file: &str, key: &str, v: f64) -> Result<f64, RobotFileError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(key_err(
                ErrorKind::Value,
                file,
                self.line,
                key,
                format!(
                    "'{key}' must be a finite number, got {}",
                    describe(&self.value)
                ),
            ))
        }
    }

    /// The value as a finite number, reading quoted numbers too (map_server's way).
    pub fn as_finite_f64_lenient(&self, file: &str, key: &str) -> Result<f64, RobotFileError> {
        let v = self.as_f64_lenient(file, key)?;
        self.check_finite(file, key, v)
    }

    /// The value as a plain decimal integer.
    pub fn as_i64(&self, file: &str, key: &str) -> Result<i64, RobotFileError> {
        match &self.value {
            YamlValue::Scalar(s) => match s.resolve() {
                Resolved::Int(i) => Ok(i),
                _ => Err(self.type_error(file, key, "an integer")),
            },
            _ => Err(self.type_error(file, key, "an integer")),
        }
    }

    /// The value as a plain boolean.
    pub fn as_bool(&self, file: &str, key: &str) -> Result<bool, RobotFileError> {
        match &self.value {
            YamlValue::Scalar(s) => match s.resolve() {
                Resolved::Bool(b) => Ok(b),
                _ => Err(self.type_error(file, key, "true or false")),
            },
            _ => Err(self.type_error(file, key, "true or false")),
        }
    }

    /// The value as text: any scalar, plain or quoted (a plain `5` gives `"5"`).
    pub fn as_str(&self, file: &str, key: &str) -> Result<&str, RobotFileError> {
        match &self.value {
            YamlValue::Scalar(s) => Ok(&s.text),
            _ => Err(self.type_error(file, key, "a string")),
        }
    }

    /// The value as a sequence of nodes.
    pub fn as_seq(&self, file: &str, key: &str) -> Result<&[YamlNode], RobotFileError> {
        match &self.value {
            YamlValue::Seq(items) => Ok(items),
            _ => Err(self.type_error(file, key, "a sequence such as [1.0, 2.0]")),
        }
    }

    /// The value as a mapping.
    pub fn as_map(&self, file: &str, key: &str) -> Result<&YamlMap, RobotFileError> {
        match &self.value {
            YamlValue::Map(m) => Ok(m),
            _ => Err(self.type_error(file, key, "a mapping of `key: value` lines")),
        }
    }
}

/// Parses `text` (labelled `file` in errors) under the subset in the module docs.
pub fn parse_yaml(text: &str, file: &str) -> Result<YamlDoc, RobotFileError> {
    if text.len() > MAX_YAML_BYTES {
        return Err(RobotFileError::new(
            ErrorKind::Limit,
            file,
            None,
            None,
            format!(
                "{} bytes is more than the {} bytes a YAML file may have here",
                text.len(),
                MAX_YAML_BYTES
            ),
        ));
    }
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // YAML 1.2 allows only printable characters (`c-printable`), comments included, and a
    // byte-order mark only at the start: saphyr-parser, which the differential test holds
    // this parser to, refuses the rest, and so does this.
    if let Some((at, c)) = text
        .char_indices()
        .find(|&(_, c)| c == '\u{feff}' || !yaml_printable(c))
    {
        let line = text
            .get(..at)
            .map_or(0, |before| before.matches('\n').count())
            + 1;
        let what = if c == '\u{feff}' {
            "a byte-order mark (U+FEFF) inside the document: YAML allows one only at its start"
                .to_string()
        } else {
            format!(
                "the character U+{:04X} is not printable, which YAML does not allow",
                c as u32
            )
        };
        return Err(RobotFileError::new(
            ErrorKind::Syntax,
            file,
            Some(line),
            None,
            what,
        ));
    }
    let mut p = Parser {
        file,
        lines: Vec::new(),
    };
    p.scan_lines(text)?;
    let root = match p.next_content(0) {
        None => YamlNode {
            value: YamlValue::Null,
            line: 1,
            span: None,
        },
        Some(i) => {
            let col = p.indent(i);
            let (node, last) = p.block_node(i, col, 0)?;
            if let Some(j) = p.next_content(last + 1) {
                return Err(p.err(
                    ErrorKind::Syntax,
                    j,
                    format!(
                        "unexpected content: the document's top-level value ended on line {}",
                        last + 1
                    ),
                ));
            }
            node
        }
    };
    Ok(YamlDoc {
        root,
        file: String::from(file),
    })
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// Blank or comment-only (or a consumed `---`/`...` marker).
    Skip,
    Content,
}

#[derive(Debug)]
struct Line<'a> {
    text: &'a str,
    indent: usize,
    kind: Kind,
}

struct Parser<'a, 'f> {
    file: &'f str,
    lines: Vec<Line<'a>>,
}

fn is_ws(b: u8) -> bool {
    b == b' ' || b == b'\t'
}

/// Is the rest of the line (from `col`) blank or a comment?
fn rest_is_blank(text: &str, col: usize) -> bool {
    let rest = text
        .get(col..)
        .unwrap_or("")
        .trim_start_matches([' ', '\t']);
    rest.is_empty() || rest.starts_with('#')
}

/// Skips spaces and tabs from `col`.
fn skip_ws(text: &str, mut col: usize) -> usize {
    let b = text.as_bytes();
    while b.get(col).copied().is_some_and(is_ws) {
        col += 1;
    }
    col
}

/// Is the text at `col` a sequence item's dash (`-` then whitespace or the end)?
fn is_dash(text: &str, col: usize) -> bool {
    let b = text.as_bytes();
    b.get(col) == Some(&b'-') && b.get(col + 1).is_none_or(|&c| is_ws(c))
}

/// For a plain key, the byte offset of the `:` that ends it (a colon followed by
/// whitespace or the end of the line, before any ` #` comment).
fn plain_key_colon(text: &str, col: usize) -> Option<usize> {
    let b = text.as_bytes();
    let mut i = col;
    while let Some(&c) = b.get(i) {
        if c == b'#' && (i == col || b.get(i.wrapping_sub(1)).copied().is_some_and(is_ws)) {
            return None;
        }
        if c == b':' && b.get(i + 1).is_none_or(|&n| is_ws(n)) {
            return Some(i);
        }
        i += 1;
    }
    None
}

impl<'a> Parser<'a, '_> {
    fn err(&self, kind: ErrorKind, idx: usize, message: String) -> RobotFileError {
        RobotFileError::new(kind, self.file, Some(idx + 1), None, message)
    }

    fn text(&self, idx: usize) -> &'a str {
        self.lines.get(idx).map_or("", |l| l.text)
    }

    fn indent(&self, idx: usize) -> usize {
        self.lines.get(idx).map_or(0, |l| l.indent)
    }

    fn next_content(&self, from: usize) -> Option<usize> {
        (from..self.lines.len())
            .find(|&i| self.lines.get(i).is_some_and(|l| l.kind == Kind::Content))
    }

    /// Splits the text into lines, classifies them and handles the document markers.
    fn scan_lines(&mut self, text: &'a str) -> Result<(), RobotFileError> {
        let mut seen_content = false;
        let mut ended_at: Option<usize> = None;
        for (idx, raw) in text.split('\n').enumerate() {
            let line = raw.strip_suffix('\r').unwrap_or(raw);
            let indent = line.bytes().take_while(|&b| b == b' ').count();
            let after = line.get(indent..).unwrap_or("");
            let first_non_ws = after.trim_start_matches([' ', '\t']);
            let mut kind = if first_non_ws.is_empty() || first_non_ws.starts_with('#') {
                Kind::Skip
            } else {
                Kind::Content
            };
            if kind == Kind::Content {
                if after.starts_with('\t') {
                    return Err(self.err(
                        ErrorKind::Syntax,
                        idx,
                        "a tab in the indentation; YAML indents with spaces only".to_string(),
                    ));
                }
                if let Some(end) = ended_at {
                    return Err(self.err(
                        ErrorKind::Unsupported,
                        idx,
                        format!(
                            "content after the document end '...' on line {}; several \
                             documents in one file are not supported",
                            end + 1
                        ),
                    ));
                }
                let is_marker = |m: &str| {
                    indent == 0
                        && line.starts_with(m)
                        && line.as_bytes().get(3).is_none_or(|&c| is_ws(c))
                };
                if is_marker("---") {
                    if seen_content {
                        return Err(self.err(
                            ErrorKind::Unsupported,
                            idx,
                            "a second '---': several documents in one file are not supported"
                                .to_string(),
                        ));
                    }
                    if !rest_is_blank(line, 3) {
                        return Err(self.err(
                            ErrorKind::Unsupported,
                            idx,
                            "content on the '---' line is not supported; start it on the next \
                             line"
                                .to_string(),
                        ));
                    }
                    seen_content = true;
                    kind = Kind::Skip;
                } else if is_marker("...") {
                    if !rest_is_blank(line, 3) {
                        return Err(self.err(
                            ErrorKind::Syntax,
                            idx,
                            "unexpected text after the document end '...'".to_string(),
                        ));
                    }
                    ended_at = Some(idx);
                    kind = Kind::Skip;
                } else if indent == 0 && line.starts_with('%') && !seen_content {
                    return Err(self.err(
                        ErrorKind::Unsupported,
                        idx,
                        "YAML directives (%YAML, %TAG) are not supported".to_string(),
                    ));
                } else {
                    seen_content = true;
                }
            }
            self.lines.push(Line {
                text: line,
                indent,
                kind,
            });
        }
        Ok(())
    }

    fn check_depth(&self, idx: usize, depth: usize) -> Result<(), RobotFileError> {
        if depth > MAX_YAML_DEPTH {
            Err(self.err(
                ErrorKind::Limit,
                idx,
                format!("nesting deeper than {MAX_YAML_DEPTH} levels is not supported"),
            ))
        } else {
            Ok(())
        }
    }

    /// Parses the block value starting at line `idx`, column `col`. Returns the node and
    /// the index of the last line it used.
    fn block_node(
        &self,
        idx: usize,
        col: usize,
        depth: usize,
    ) -> Result<(YamlNode, usize), RobotFileError> {
        self.check_depth(idx, depth)?;
        let text = self.text(idx);
        if is_dash(text, col) {
            return self.sequence(idx, col, depth);
        }
        if self.is_key_line(text, col) {
            return self.mapping(idx, col, depth);
        }
        let (node, last) = self.inline_value(idx, col, depth)?;
        self.no_continuation(last, col, &node)?;
        Ok((node, last))
    }

    /// Does the text at `col` start a `key: value` entry?
    fn is_key_line(&self, text: &str, col: usize) -> bool {
        match text.as_bytes().get(col) {
            Some(b'"') | Some(b'\'') => {
                let Ok((_, after)) = self.quoted(text, col, 0) else {
                    return false;
                };
                let after = skip_ws(text, after);
                text.as_bytes().get(after) == Some(&b':')
                    && text.as_bytes().get(after + 1).is_none_or(|&c| is_ws(c))
            }
            Some(b'[') | Some(b'{') => false,
            _ => plain_key_colon(text, col).is_some(),
        }
    }

    /// After a one-line value ending on line `last`, a more indented content line would be
    /// a multi-line scalar (or stray indentation): refuse it.
    fn no_continuation(
        &self,
        last: usize,
        col: usize,
        node: &YamlNode,
    ) -> Result<(), RobotFileError> {
        if let Some(j) = self.next_content(last + 1) {
            if self.indent(j) > col {
                let msg = match node.value {
                    YamlValue::Scalar(_) | YamlValue::Null => {
                        "this line continues the value above it: multi-line strings are not \
                         supported (keep the value on one line)"
                    }
                    _ => "unexpected indentation",
                };
                return Err(self.err(ErrorKind::Unsupported, j, msg.to_string()));
            }
        }
        Ok(())
    }

    fn mapping(
        &self,
        first: usize,
        col: usize,
        depth: usize,
    ) -> Result<(YamlNode, usize), RobotFileError> {
        let mut map = YamlMap {
            entries: Vec::new(),
            indent: col,
            flow: false,
        };
        let mut seen: BTreeMap<String, usize> = BTreeMap::new();
        let mut idx = first;
        loop {
            let text = self.text(idx);
            if is_dash(text, col) {
                return Err(self.err(
                    ErrorKind::Syntax,
                    idx,
                    "a sequence item '- ' where a `key: value` line was expected".to_string(),
                ));
            }
            let (key, after_colon) = self.key(idx, col)?;
            if let Some(&prev) = seen.get(&key) {
                return Err(key_err(
                    ErrorKind::Duplicate,
                    self.file,
                    idx + 1,
                    &key,
                    format!("'{key}' appears twice in the same mapping (first on line {prev})"),
                ));
            }
            seen.insert(key.clone(), idx + 1);
            let vcol = skip_ws(text, after_colon);
            let (value, last) = if rest_is_blank(text, vcol) {
                match self.next_content(idx + 1) {
                    Some(j) if self.indent(j) > col => {
                        let (node, last) = self.block_node(j, self.indent(j), depth + 1)?;
                        (node, last)
                    }
                    Some(j) if self.indent(j) == col && is_dash(self.text(j), col) => {
                        self.sequence(j, col, depth + 1)?
                    }
                    _ => (
                        YamlNode {
                            value: YamlValue::Null,
                            line: idx + 1,
                            span: Some(Span {
                                line: idx + 1,
                                start: after_colon,
                                end: after_colon,
                            }),
                        },
                        idx,
                    ),
                }
            } else {
                let (node, last) = self.inline_value(idx, vcol, depth + 1)?;
                self.no_continuation(last, col, &node)?;
                (node, last)
            };
            map.entries.push(YamlEntry {
                key,
                key_line: idx + 1,
                value,
                end_line: last + 1,
            });
            match self.next_content(last + 1) {
                Some(j) if self.indent(j) == col => idx = j,
                Some(j) if self.indent(j) > col => {
                    return Err(self.err(
                        ErrorKind::Syntax,
                        j,
                        "unexpected indentation".to_string(),
                    ));
                }
                _ => return Ok((self.map_node(map, first), last)),
            }
        }
    }

    fn map_node(&self, map: YamlMap, first: usize) -> YamlNode {
        YamlNode {
            value: YamlValue::Map(map),
            line: first + 1,
            span: None,
        }
    }

    /// Reads the key at (`idx`, `col`); returns it and the offset just past its colon.
    fn key(&self, idx: usize, col: usize) -> Result<(String, usize), RobotFileError> {
        let text = self.text(idx);
        let b = text.as_bytes();
        match b.get(col) {
            Some(b'"') | Some(b'\'') => {
                let (s, after) = self.quoted(text, col, idx)?;
                let c = skip_ws(text, after);
                if b.get(c) == Some(&b':') && b.get(c + 1).is_none_or(|&n| is_ws(n)) {
                    Ok((s.text, c + 1))
                } else {
                    Err(self.err(
                        ErrorKind::Syntax,
                        idx,
                        "expected ':' after the quoted key".to_string(),
                    ))
                }
            }
            Some(b'?') if b.get(col + 1).is_none_or(|&n| is_ws(n)) => Err(self.err(
                ErrorKind::Unsupported,
                idx,
                "complex keys ('? key') are not supported".to_string(),
            )),
            Some(&c)
                if matches!(
                    c,
                    b'&' | b'*' | b'!' | b'[' | b'{' | b'|' | b'>' | b'@' | b'`' | b'%'
                ) =>
            {
                Err(self.indicator_error(idx, c))
            }
            _ => match plain_key_colon(text, col) {
                Some(pos) => {
                    let key = text.get(col..pos).unwrap_or("").trim_end();
                    if key.is_empty() {
                        Err(self.err(
                            ErrorKind::Syntax,
                            idx,
                            "a ':' with no key before it".to_string(),
                        ))
                    } else {
                        Ok((key.to_string(), pos + 1))
                    }
                }
                None => Err(self.err(
                    ErrorKind::Syntax,
                    idx,
                    format!(
                        "expected `key: value`, got {} (a key needs ': ' after it)",
                        show(text.get(col..).unwrap_or("").trim_end())
                    ),
                )),
            },
        }
    }

    fn indicator_error(&self, idx: usize, c: u8) -> RobotFileError {
        let (kind, what) = match c {
            b'&' => (
                ErrorKind::Unsupported,
                "anchors ('&name') are not supported",
            ),
            b'*' => (
                ErrorKind::Unsupported,
                "aliases ('*name') are not supported",
            ),
            b'!' => (ErrorKind::Unsupported, "tags ('!tag') are not supported"),
            b'|' | b'>' => (
                ErrorKind::Unsupported,
                "multi-line strings ('|' and '>' block scalars) are not supported",
            ),
            b'{' => (
                ErrorKind::Unsupported,
                "a flow mapping '{ ... }' cannot be a key",
            ),
            b'[' => (
                ErrorKind::Unsupported,
                "a flow sequence '[ ... ]' cannot be a key",
            ),
            b'@' | b'`' => (
                ErrorKind::Syntax,
                "'@' and '`' are reserved and cannot start a value",
            ),
            b'%' => (
                ErrorKind::Syntax,
                "'%' starts a directive, not a key or value; quote it",
            ),
            _ => (ErrorKind::Syntax, "unexpected character"),
        };
        self.err(kind, idx, what.to_string())
    }

    /// Parses a one-line value (scalar or flow sequence, which may run on) at (`idx`,
    /// `col`); returns the node and its last line.
    fn inline_value(
        &self,
        idx: usize,
        col: usize,
        depth: usize,
    ) -> Result<(YamlNode, usize), RobotFileError> {
        let text = self.text(idx);
        let b = text.as_bytes();
        match b.get(col) {
            Some(&open @ (b'[' | b'{')) => {
                let mut cur = Cursor { idx, col };
                let node = self.flow_collection(&mut cur, depth)?;
                if !rest_is_blank(self.text(cur.idx), cur.col) {
                    let close = if open == b'[' { ']' } else { '}' };
                    return Err(self.err(
                        ErrorKind::Syntax,
                        cur.idx,
                        format!("unexpected text after the closing '{close}'"),
                    ));
                }
                Ok((node, cur.idx))
            }
            Some(b'"') | Some(b'\'') => {
                let (s, end) = self.quoted(text, col, idx)?;
                if !rest_is_blank(text, end) {
                    return Err(self.err(
                        ErrorKind::Syntax,
                        idx,
                        "unexpected text after the closing quote".to_string(),
                    ));
                }
                Ok((self.scalar_node(s, idx, col, end), idx))
            }
            Some(&c) if matches!(c, b'&' | b'*' | b'!' | b'|' | b'>' | b'@' | b'`' | b'%') => {
                Err(self.indicator_error(idx, c))
            }
            Some(&c) if matches!(c, b']' | b'}' | b',') => Err(self.err(
                ErrorKind::Syntax,
                idx,
                format!("a value cannot start with '{}'", char::from(c)),
            )),
            Some(b'-') if is_dash(text, col) => Err(self.err(
                ErrorKind::Syntax,
                idx,
                "a sequence item '- ' cannot follow a key on the same line".to_string(),
            )),
            Some(b'?') if b.get(col + 1).is_none_or(|&n| is_ws(n)) => Err(self.err(
                ErrorKind::Unsupported,
                idx,
                "complex keys ('? key') are not supported".to_string(),
            )),
            _ => {
                let end = plain_end(text, col);
                let raw = text.get(col..end).unwrap_or("");
                if plain_key_colon(raw, 0).is_some() || raw.ends_with(':') {
                    return Err(self.err(
                        ErrorKind::Syntax,
                        idx,
                        format!(
                            "a second ': ' on one line ({}): nested mappings on one line are \
                             not supported; quote the value if it contains ': '",
                            show(raw)
                        ),
                    ));
                }
                let s = YamlScalar {
                    text: raw.to_string(),
                    style: ScalarStyle::Plain,
                };
                Ok((self.scalar_node(s, idx, col, end), idx))
            }
        }
    }

    fn scalar_node(&self, s: YamlScalar, idx: usize, start: usize, end: usize) -> YamlNode {
        YamlNode {
            value: YamlValue::Scalar(s),
            line: idx + 1,
            span: Some(Span {
                line: idx + 1,
                start,
                end,
            }),
        }
    }

    /// Reads a quoted scalar starting at `col` (a `'` or `"`); returns it and the offset
    /// just past the closing quote. It must close on the same line.
    fn quoted(
        &self,
        text: &str,
        col: usize,
        idx: usize,
    ) -> Result<(YamlScalar, usize), RobotFileError> {
        let Some(body) = text.get(col + 1..) else {
            return Err(self.err(ErrorKind::Syntax, idx, "a quote ends the line".to_string()));
        };
        let double = text.as_bytes().get(col) == Some(&b'"');
        let unterminated = || {
            self.err(
                ErrorKind::Unsupported,
                idx,
                "the quoted string does not close on this line: multi-line strings are not \
                 supported"
                    .to_string(),
            )
        };
        let mut out = String::new();
        let mut chars = body.char_indices();
        while let Some((i, c)) = chars.next() {
            if !double {
                if c == '\'' {
                    if body.as_bytes().get(i + 1) == Some(&b'\'') {
                        chars.next();
                        out.push('\'');
                        continue;
                    }
                    let style = ScalarStyle::SingleQuoted;
                    return Ok((YamlScalar { text: out, style }, col + 1 + i + 1));
                }
                out.push(c);
                continue;
            }
            match c {
                '"' => {
                    let style = ScalarStyle::DoubleQuoted;
                    return Ok((YamlScalar { text: out, style }, col + 1 + i + 1));
                }
                '\\' => {
                    let Some((_, e)) = chars.next() else {
                        return Err(unterminated());
                    };
                    let simple = match e {
                        '0' => Some('\0'),
                        'a' => Some('\u{7}'),
                        'b' => Some('\u{8}'),
                        't' | '\t' => Some('\t'),
                        'n' => Some('\n'),
                        'v' => Some('\u{b}'),
                        'f' => Some('\u{c}'),
                        'r' => Some('\r'),
                        'e' => Some('\u{1b}'),
                        ' ' => Some(' '),
                        '"' => Some('"'),
                        '/' => Some('/'),
                        '\\' => Some('\\'),
                        _ => None,
                    };
                    if let Some(s) = simple {
                        out.push(s);
                        continue;
                    }
                    let digits = match e {
                        'x' => 2,
                        'u' => 4,
                        'U' => 8,
                        _ => {
                            return Err(self.err(
                                ErrorKind::Syntax,
                                idx,
                                format!("unknown escape '\\{e}' in a double-quoted string"),
                            ))
                        }
                    };
                    let mut code: u32 = 0;
                    for _ in 0..digits {
                        let d = chars.next().and_then(|(_, h)| h.to_digit(16));
                        let Some(d) = d else {
                            return Err(self.err(
                                ErrorKind::Syntax,
                                idx,
                                format!("'\\{e}' needs {digits} hex digits"),
                            ));
                        };
                        code = code * 16 + d;
                    }
                    let Some(ch) = char::from_u32(code) else {
                        return Err(self.err(
                            ErrorKind::Syntax,
                            idx,
                            format!("'\\{e}{code:x}' is not a Unicode character"),
                        ));
                    };
                    out.push(ch);
                }
                c => out.push(c),
            }
        }
        Err(unterminated())
    }

    fn sequence(
        &self,
        first: usize,
        col: usize,
        depth: usize,
    ) -> Result<(YamlNode, usize), RobotFileError> {
        self.check_depth(first, depth)?;
        let mut items = Vec::new();
        let mut idx = first;
        loop {
            let text = self.text(idx);
            let c2 = skip_ws(text, col + 1);
            let (item, last) = if rest_is_blank(text, c2) {
                match self.next_content(idx + 1) {
                    Some(j) if self.indent(j) > col => {
                        self.block_node(j, self.indent(j), depth + 1)?
                    }
                    _ => (
                        YamlNode {
                            value: YamlValue::Null,
                            line: idx + 1,
                            span: None,
                        },
                        idx,
                    ),
                }
            } else if is_dash(text, c2) {
                self.sequence(idx, c2, depth + 1)?
            } else if self.is_key_line(text, c2) {
                self.mapping(idx, c2, depth + 1)?
            } else {
                let (node, last) = self.inline_value(idx, c2, depth + 1)?;
                self.no_continuation(last, col, &node)?;
                (node, last)
            };
            items.push(item);
            match self.next_content(last + 1) {
                Some(j) if self.indent(j) == col && is_dash(self.text(j), col) => idx = j,
                Some(j) if self.indent(j) > col => {
                    return Err(self.err(
                        ErrorKind::Syntax,
                        j,
                        "unexpected indentation".to_string(),
                    ));
                }
                _ => {
                    let node = YamlNode {
                        value: YamlValue::Seq(items),
                        line: first + 1,
                        span: None,
                    };
                    return Ok((node, last));
                }
            }
        }
    }

    /// Moves the cursor past whitespace, comments and line breaks inside a flow sequence.
    fn flow_skip(
        &self,
        cur: &mut Cursor,
        open_line: usize,
        open_ch: char,
    ) -> Result<u8, RobotFileError> {
        loop {
            let text = self.text(cur.idx);
            let b = text.as_bytes();
            cur.col = skip_ws(text, cur.col);
            match b.get(cur.col) {
                Some(b'#') => cur.col = b.len(),
                Some(&c) => return Ok(c),
                None => {
                    if cur.idx + 1 >= self.lines.len() {
                        return Err(self.err(
                            ErrorKind::Syntax,
                            open_line,
                            format!(
                                "the '{open_ch}' opened on this line is never closed with '{}'",
                                if open_ch == '[' { ']' } else { '}' }
                            ),
                        ));
                    }
                    cur.idx += 1;
                    cur.col = 0;
                }
            }
        }
    }

    /// Parses a flow collection (`[ ... ]` or `{ ... }`) whose opening bracket is at the
    /// cursor, possibly over several lines; leaves the cursor past the closing bracket.
    fn flow_collection(&self, cur: &mut Cursor, depth: usize) -> Result<YamlNode, RobotFileError> {
        self.check_depth(cur.idx, depth)?;
        let open = *cur;
        let is_map = self.text(open.idx).as_bytes().get(open.col) == Some(&b'{');
        let (open_ch, close, other) = if is_map {
            ('{', b'}', b']')
        } else {
            ('[', b']', b'}')
        };
        let what = if is_map {
            "flow mapping"
        } else {
            "flow sequence"
        };
        cur.col += 1;
        let mut items = Vec::new();
        let mut map = YamlMap {
            entries: Vec::new(),
            indent: open.col,
            flow: true,
        };
        let mut seen: BTreeMap<String, usize> = BTreeMap::new();
        let mut want_item = true;
        loop {
            let c = self.flow_skip(cur, open.idx, open_ch)?;
            if c == close {
                cur.col += 1;
                let span = (cur.idx == open.idx).then_some(Span {
                    line: open.idx + 1,
                    start: open.col,
                    end: cur.col,
                });
                let value = if is_map {
                    YamlValue::Map(map)
                } else {
                    YamlValue::Seq(items)
                };
                return Ok(YamlNode {
                    value,
                    line: open.idx + 1,
                    span,
                });
            }
            if c == b',' {
                if want_item {
                    return Err(self.err(
                        ErrorKind::Syntax,
                        cur.idx,
                        format!(
                            "an empty item (two commas, or a comma after '{open_ch}') in a {what}"
                        ),
                    ));
                }
                want_item = true;
                cur.col += 1;
                continue;
            }
            if !want_item || c == other {
                let open_note = if cur.idx == open.idx {
                    String::new()
                } else {
                    format!(
                        " (the '{open_ch}' opened on line {} is still open)",
                        open.idx + 1
                    )
                };
                return Err(self.err(
                    ErrorKind::Syntax,
                    cur.idx,
                    format!(
                        "expected ',' or '{}' between {what} items{open_note}",
                        char::from(close)
                    ),
                ));
            }
            if is_map {
                let key_idx = cur.idx;
                let key_node = self.flow_item(cur, depth)?;
                let YamlValue::Scalar(key) = key_node.value else {
                    return Err(self.err(
                        ErrorKind::Unsupported,
                        key_idx,
                        "complex keys (a collection as a key) are not supported".to_string(),
                    ));
                };
                if let Some(&prev) = seen.get(&key.text) {
                    return Err(key_err(
                        ErrorKind::Duplicate,
                        self.file,
                        key_idx + 1,
                        &key.text,
                        format!(
                            "'{}' appears twice in the same mapping (first on line {prev})",
                            key.text
                        ),
                    ));
                }
                seen.insert(key.text.clone(), key_idx + 1);
                let mut value = YamlNode {
                    value: YamlValue::Null,
                    line: cur.idx + 1,
                    span: None,
                };
                if self.flow_skip(cur, open.idx, open_ch)? == b':' {
                    cur.col += 1;
                    let n = self.flow_skip(cur, open.idx, open_ch)?;
                    if n != b',' && n != close {
                        value = self.flow_item(cur, depth)?;
                    }
                }
                map.entries.push(YamlEntry {
                    key: key.text,
                    key_line: key_idx + 1,
                    value,
                    end_line: cur.idx + 1,
                });
            } else {
                let item = self.flow_item(cur, depth)?;
                let text = self.text(cur.idx);
                let after = skip_ws(text, cur.col);
                if text.as_bytes().get(after) == Some(&b':') {
                    return Err(self.err(
                        ErrorKind::Unsupported,
                        cur.idx,
                        "'key: value' pairs directly inside '[ ]' are not supported; wrap them in '{ }'"
                            .to_string(),
                    ));
                }
                items.push(item);
            }
            want_item = false;
        }
    }

    /// Parses one flow value at the cursor: a nested collection, a quoted scalar or a plain
    /// scalar (which ends at `,`, brackets, a ` #` comment or a `: `).
    fn flow_item(&self, cur: &mut Cursor, depth: usize) -> Result<YamlNode, RobotFileError> {
        let text = self.text(cur.idx);
        match text.as_bytes().get(cur.col).copied() {
            Some(b'[' | b'{') => self.flow_collection(cur, depth + 1),
            Some(b'"' | b'\'') => {
                let (s, end) = self.quoted(text, cur.col, cur.idx)?;
                let node = self.scalar_node(s, cur.idx, cur.col, end);
                cur.col = end;
                Ok(node)
            }
            Some(c @ (b'&' | b'*' | b'!' | b'|' | b'>' | b'@' | b'`' | b'%')) => {
                Err(self.indicator_error(cur.idx, c))
            }
            _ => {
                let end = flow_plain_end(text, cur.col);
                if end == cur.col {
                    return Err(self.err(
                        ErrorKind::Syntax,
                        cur.idx,
                        "an empty key or value in a flow collection".to_string(),
                    ));
                }
                let raw = text.get(cur.col..end).unwrap_or("");
                let s = YamlScalar {
                    text: raw.to_string(),
                    style: ScalarStyle::Plain,
                };
                let node = self.scalar_node(s, cur.idx, cur.col, end);
                cur.col = end;
                Ok(node)
            }
        }
    }
}

/// The end of a plain scalar inside a flow collection starting at `col`: before `,`,
/// brackets, a ` #` comment, a `:` followed by a space or bracket, or the line's end;
/// trailing whitespace excluded.
fn flow_plain_end(text: &str, col: usize) -> usize {
    let b = text.as_bytes();
    let mut i = col;
    while let Some(&c) = b.get(i) {
        let ends_key = c == b':'
            && b.get(i + 1)
                .is_none_or(|&n| is_ws(n) || matches!(n, b',' | b'[' | b']' | b'{' | b'}'));
        if ends_key || matches!(c, b',' | b'[' | b']' | b'{' | b'}') {
            break;
        }
        if c == b'#' && i > col && b.get(i - 1).copied().is_some_and(is_ws) {
            break;
        }
        i += 1;
    }
    while i > col && b.get(i - 1).copied().is_some_and(is_ws) {
        i -= 1;
    }
    i
}

#[derive(Debug, Clone, Copy)]
struct Cursor {
    idx: usize,
    col: usize,
}

/// The end of a block-context plain scalar starting at `col`: the line's end or a ` #`
/// comment; trailing whitespace excluded.
fn plain_end(text: &str, col: usize) -> usize {
    let b = text.as_bytes();
    let mut i = col;
    while let Some(&c) = b.get(i) {
        if c == b'#' && i > col && b.get(i - 1).copied().is_some_and(is_ws) {
            break;
        }
        i += 1;
    }
    while i > col && b.get(i - 1).copied().is_some_and(is_ws) {
        i -= 1;
    }
    i
}

/// Writes `s` as a YAML scalar: plain when that reads back as the same string, otherwise
/// double-quoted with escapes.
pub fn yaml_string(s: &str) -> String {
    let plain_ok = !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"_./~+-$()".contains(&b))
        && !s.starts_with('-')
        && YamlScalar {
            text: s.to_string(),
            style: ScalarStyle::Plain,
        }
        .resolve()
            == Resolved::Str(s);
    if plain_ok {
        return s.to_string();
    }
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 || c == '\u{7f}' => {
                out.push_str(&format!("\\x{:02x}", c as u32))
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use alloc::vec;

    fn parse(s: &str) -> Result<YamlDoc, RobotFileError> {
        parse_yaml(s, "t.yaml")
    }

    fn err(s: &str) -> RobotFileError {
        match parse(s) {
            Ok(d) => panic!("expected an error for {s:?}, got {:?}", d.root),
            Err(e) => e,
        }
    }

    fn scalar(n: &YamlNode) -> &str {
        match &n.value {
            YamlValue::Scalar(s) => &s.text,
            v => panic!("not a scalar: {v:?}"),
        }
    }

    #[test]
    fn map_server_file() {
        let d = parse(
            "image: testmap.pgm\nresolution: 0.1\norigin: [2.0, 3.0, 1.0]\nnegate: 0\n\
             occupied_thresh: 0.65\nfree_thresh: 0.196\n",
        )
        .unwrap();
        let m = d.root_map().unwrap();
        assert_eq!(m.entries.len(), 6);
        let origin = m.get("origin").unwrap();
        assert_eq!(origin.key_line, 3);
        let items = origin.value.as_seq("t", "origin").unwrap();
        assert_eq!(items.len(), 3);
        assert_eq!(items[2].as_f64("t", "origin").unwrap(), 1.0);
        assert_eq!(
            m.get("negate")
                .unwrap()
                .value
                .as_i64("t", "negate")
                .unwrap(),
            0
        );
        assert_eq!(
            origin.value.span,
            Some(Span {
                line: 3,
                start: 8,
                end: 23
            })
        );
    }

    #[test]
    fn nested_blocks_sequences_and_comments() {
        let src = "---\n# top comment\namcl:\n  ros__parameters:\n    z_hit: 0.5  # weight\n\
                   \n    model: \"beam\"\n    list:\n      - a\n      - 'b c'\n    same_indent:\n    \
                   - 1\n    - 2\n    flow: [\n      \"x\",\n      y, # c\n    ]\n    items:\n      \
                   - name: one\n        v: 1\n      - - 5\n        - 6\nother:\n  k: v\n...\n# end\n";
        let d = parse(src).unwrap();
        let root = d.root_map().unwrap();
        let amcl = root.get("amcl").unwrap().value.as_map("t", "amcl").unwrap();
        let p = amcl
            .get("ros__parameters")
            .unwrap()
            .value
            .as_map("t", "p")
            .unwrap();
        assert_eq!(p.indent, 4);
        let z = p.get("z_hit").unwrap();
        assert_eq!(z.value.as_f64("t", "z_hit").unwrap(), 0.5);
        assert_eq!(
            z.value.span,
            Some(Span {
                line: 5,
                start: 11,
                end: 14
            })
        );
        assert_eq!(scalar(&p.get("model").unwrap().value), "beam");
        let list = p.get("list").unwrap().value.as_seq("t", "list").unwrap();
        assert_eq!(scalar(&list[1]), "b c");
        let same = p
            .get("same_indent")
            .unwrap()
            .value
            .as_seq("t", "s")
            .unwrap();
        assert_eq!(same.len(), 2);
        let flow = p.get("flow").unwrap();
        assert_eq!(flow.value.as_seq("t", "f").unwrap().len(), 2);
        assert_eq!(flow.end_line, 17);
        let items = p.get("items").unwrap().value.as_seq("t", "i").unwrap();
        assert_eq!(items[0].as_map("t", "i").unwrap().entries.len(), 2);
        assert_eq!(items[1].as_seq("t", "i").unwrap().len(), 2);
        assert_eq!(amcl.get("ros__parameters").unwrap().end_line, 22);
        assert!(root.get("other").is_some());
    }

    #[test]
    fn scalars_resolve() {
        let d = parse(
            "a: true\nb: False\nc: ~\nd: 12\ne: -1.5e-3\nf: .inf\ng: '0.5'\nh: \"q\\\"\\u00e9\"\n\
             i: it's\nj: 'it''s'\nk:\nl: http://x.org/a#b\nm: 0x10\n",
        )
        .unwrap();
        let m = d.root_map().unwrap();
        let r = |k: &str| match &m.get(k).unwrap().value.value {
            YamlValue::Scalar(s) => s.resolve(),
            YamlValue::Null => Resolved::Null,
            _ => panic!(),
        };
        assert_eq!(r("a"), Resolved::Bool(true));
        assert_eq!(r("b"), Resolved::Bool(false));
        assert_eq!(r("c"), Resolved::Null);
        assert_eq!(r("d"), Resolved::Int(12));
        assert_eq!(r("e"), Resolved::Float(-1.5e-3));
        assert_eq!(r("f"), Resolved::Float(f64::INFINITY));
        assert_eq!(r("g"), Resolved::Str("0.5"));
        assert_eq!(r("h"), Resolved::Str("q\"é"));
        assert_eq!(r("i"), Resolved::Str("it's"));
        assert_eq!(r("j"), Resolved::Str("it's"));
        assert_eq!(r("k"), Resolved::Null);
        assert_eq!(r("l"), Resolved::Str("http://x.org/a#b"));
        assert_eq!(r("m"), Resolved::Str("0x10"));
    }

    #[test]
    fn typed_getter_messages() {
        let d = parse("\n\n\n\n\n\n\n\n\n\n\nz_hit: high\nq: \"0.5\"\n").unwrap();
        let m = d.root_map().unwrap();
        let e = m
            .get("z_hit")
            .unwrap()
            .value
            .as_f64("p.yaml", "z_hit")
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "p.yaml line 12: expected a number for 'z_hit', got \"high\""
        );
        assert_eq!(e.field_name(), "z_hit");
        let e = m.get("q").unwrap().value.as_f64("p.yaml", "q").unwrap_err();
        assert!(
            e.to_string().contains("line 13") && e.message.contains("remove the quotes"),
            "{e}"
        );
        assert_eq!(
            m.get("q")
                .unwrap()
                .value
                .as_f64_lenient("p.yaml", "q")
                .unwrap(),
            0.5
        );
    }

    #[test]
    fn error_paths_name_the_line() {
        let cases: &[(&str, usize, ErrorKind, &str)] = &[
            ("a: 1\n\tb: 2\n", 2, ErrorKind::Syntax, "tab"),
            (
                "a:\n  b: 1\n  b: 2\n",
                3,
                ErrorKind::Duplicate,
                "'b' appears twice",
            ),
            ("a: &x 1\n", 1, ErrorKind::Unsupported, "anchors"),
            ("a: 1\nb: *x\n", 2, ErrorKind::Unsupported, "aliases"),
            ("a: !!str 1\n", 1, ErrorKind::Unsupported, "tags"),
            ("a: |\n  text\n", 1, ErrorKind::Unsupported, "multi-line"),
            ("a: >\n  text\n", 1, ErrorKind::Unsupported, "multi-line"),
            ("a: one\n  two\n", 2, ErrorKind::Unsupported, "multi-line"),
            (
                "a: \"open\n  close\"\n",
                1,
                ErrorKind::Unsupported,
                "multi-line",
            ),
            (
                "a: [b: 1]\n",
                1,
                ErrorKind::Unsupported,
                "wrap them in '{ }'",
            ),
            (
                "a: {b: 1, b: 2}\n",
                1,
                ErrorKind::Duplicate,
                "appears twice",
            ),
            ("a: {[1]: 2}\n", 1, ErrorKind::Unsupported, "complex keys"),
            ("a: {b: 1]\n", 1, ErrorKind::Syntax, "expected ',' or '}'"),
            ("a: {b: 1\n", 1, ErrorKind::Syntax, "never closed with '}'"),
            (
                "a: [1, 2\nb: 3\n",
                2,
                ErrorKind::Syntax,
                "opened on line 1 is still open",
            ),
            ("a: [1, 2\n\n", 1, ErrorKind::Syntax, "never closed"),
            ("a: [1,,2]\n", 1, ErrorKind::Syntax, "empty item"),
            ("a: [1 2] x\n", 1, ErrorKind::Syntax, "after the closing"),
            ("a: b: c\n", 1, ErrorKind::Syntax, "second ': '"),
            (
                "a: 1\n---\nb: 2\n",
                2,
                ErrorKind::Unsupported,
                "several documents",
            ),
            (
                "%YAML 1.2\n---\na: 1\n",
                1,
                ErrorKind::Unsupported,
                "directives",
            ),
            (
                "a: 1\n...\nb: 2\n",
                3,
                ErrorKind::Unsupported,
                "several documents",
            ),
            ("? a\n: 1\n", 1, ErrorKind::Unsupported, "complex keys"),
            (
                "a: 1\njunk\n",
                2,
                ErrorKind::Syntax,
                "expected `key: value`",
            ),
            ("a:\n  - 1\n  b: 2\n", 3, ErrorKind::Syntax, ""),
            ("a: \"\\q\"\n", 1, ErrorKind::Syntax, "unknown escape"),
            ("a:\n    b: 1\n  c: 2\n", 3, ErrorKind::Syntax, ""),
        ];
        for &(src, line, kind, needle) in cases {
            let e = err(src);
            assert_eq!(e.line, Some(line), "{src:?}: {e}");
            assert_eq!(e.kind, kind, "{src:?}: {e}");
            assert!(e.message.contains(needle), "{src:?}: {e}");
            assert!(
                e.to_string().starts_with(&format!("t.yaml line {line}: ")),
                "{e}"
            );
        }
    }

    #[test]
    fn flow_mappings() {
        let d = parse("base_scan: {data_type: LaserScan, rate: 0.4,\n  topic: \"/scan\", url: http://x,\n  n: [1, {a: b}], e: , f}\n")
            .unwrap();
        let m = d
            .root_map()
            .unwrap()
            .get("base_scan")
            .unwrap()
            .value
            .as_map("t", "b")
            .unwrap();
        assert!(m.flow);
        let keys: Vec<&str> = m.entries.iter().map(|e| e.key.as_str()).collect();
        assert_eq!(keys, ["data_type", "rate", "topic", "url", "n", "e", "f"]);
        assert_eq!(
            m.get("rate").unwrap().value.as_f64("t", "rate").unwrap(),
            0.4
        );
        assert_eq!(
            m.get("url").unwrap().value.as_str("t", "url").unwrap(),
            "http://x"
        );
        assert_eq!(m.get("topic").unwrap().key_line, 2);
        assert_eq!(m.get("e").unwrap().value.value, YamlValue::Null);
        assert_eq!(m.get("f").unwrap().value.value, YamlValue::Null);
        let n = m.get("n").unwrap().value.as_seq("t", "n").unwrap();
        assert!(matches!(n[1].value, YamlValue::Map(_)));
        let d = parse("{a: 1}").unwrap();
        assert_eq!(d.root_map().unwrap().entries.len(), 1);
    }

    #[test]
    fn depth_and_size_limits() {
        let mut deep = String::new();
        for i in 0..(MAX_YAML_DEPTH + 5) {
            deep.push_str(&" ".repeat(i));
            deep.push_str("k:\n");
        }
        deep.push_str(&" ".repeat(MAX_YAML_DEPTH + 5));
        deep.push_str("v: 1\n");
        assert_eq!(err(&deep).kind, ErrorKind::Limit);
        let nested = format!("a: {}{}\n", "[".repeat(200), "]".repeat(200));
        assert_eq!(err(&nested).kind, ErrorKind::Limit);
        let big = "#".repeat(MAX_YAML_BYTES + 1);
        assert_eq!(err(&big).kind, ErrorKind::Limit);
    }

    #[test]
    fn empty_and_scalar_documents() {
        assert_eq!(parse("").unwrap().root.value, YamlValue::Null);
        assert_eq!(
            parse("# only\n\n---\n").unwrap().root.value,
            YamlValue::Null
        );
        let d = parse("\u{feff}a: 1\r\nb: [x, y]\r\n").unwrap();
        assert_eq!(d.root_map().unwrap().entries.len(), 2);
        let e = parse("a: 1\nb\u{feff}: 2\n").unwrap_err();
        assert_eq!(e.line, Some(2), "{e}");
        let e = parse("a: 1 # bell \u{7}\n").unwrap_err();
        assert_eq!(e.line, Some(1), "{e}");
        assert!(e.to_string().contains("U+0007"), "{e}");
        assert!(parse("hello").unwrap().root_map().is_err());
        let d = parse("- 1\n- [2, 3]\n").unwrap();
        assert!(matches!(d.root.value, YamlValue::Seq(ref v) if v.len() == 2));
    }

    #[test]
    fn yaml_string_round_trips() {
        for s in [
            "map.pgm",
            "my map.pgm",
            "true",
            "0.5",
            "a: b",
            "x#y",
            "-a",
            "é",
            "",
            "q\"\\",
        ] {
            let src = format!("k: {}\n", yaml_string(s));
            let d = parse(&src).unwrap();
            let v = &d.root_map().unwrap().get("k").unwrap().value;
            assert_eq!(v.as_str("t", "k").unwrap(), s, "{src}");
            if let YamlValue::Scalar(sc) = &v.value {
                assert_eq!(sc.resolve(), Resolved::Str(s));
            }
        }
        let _ = vec![0u8];
    }
}
