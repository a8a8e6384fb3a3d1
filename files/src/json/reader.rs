//! The one JSON reader: a pull reader over the text, which each file format drives with its
//! own fields, so every limit is checked before the memory it guards is spent and every
//! fault is named by file, line and column.
//!
//! It descends only as deep as its caller does ([`JsonReader::skip_value`], the one place
//! it walks a value it was not asked for, is bounded by [`MAX_SKIP_DEPTH`] and keeps its
//! nesting in a bit set, not on the stack), so no input can overflow a stack. Numbers follow
//! JSON's grammar and are read by [`parse_decimal`], the workspace's one decimal
//! conversion, to the nearest `f64`.

use alloc::format;
use alloc::string::{String, ToString};

use crate::decimal::parse_decimal;
use crate::error::{ErrorKind, RobotFileError};

/// The deepest value [`JsonReader::skip_value`] steps over.
pub const MAX_SKIP_DEPTH: usize = 64;

/// A result of the reader.
pub type JsonResult<T> = Result<T, RobotFileError>;

/// The state of an object or array being read: whether its first member is still to come.
#[derive(Debug)]
pub struct Members {
    first: bool,
}

/// A JSON text read front to back.
#[derive(Debug, Clone)]
pub struct JsonReader<'a> {
    file: &'a str,
    text: &'a str,
    at: usize,
}

impl<'a> JsonReader<'a> {
    /// A reader of `text` (a leading byte-order mark is skipped); `file` labels its errors.
    pub fn new(file: &'a str, text: &'a str) -> JsonReader<'a> {
        let at = if text.starts_with('\u{feff}') { 3 } else { 0 };
        JsonReader { file, text, at }
    }

    /// An error of `kind` at the reader's position: `file line L, column C: message`.
    pub fn error(&self, kind: ErrorKind, message: impl ToString) -> RobotFileError {
        let (line, column) = self.position();
        RobotFileError::new(kind, self.file, Some(line), None, message.to_string())
            .at_column(column)
    }

    fn syntax(&self, message: impl ToString) -> RobotFileError {
        self.error(ErrorKind::Syntax, message)
    }

    /// The 1-based line and character column of the reader's position.
    pub fn position(&self) -> (usize, usize) {
        let at = self.at.min(self.text.len());
        let before = &self.text.as_bytes()[..at];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let start = before
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |k| k + 1);
        let column = self.text[start..at].chars().count() + 1;
        (line, column)
    }

    fn skip_space(&mut self) {
        while let Some(b' ' | b'\t' | b'\n' | b'\r') = self.text.as_bytes().get(self.at) {
            self.at += 1;
        }
    }

    /// The next byte that is not white space, without taking it.
    pub fn peek(&mut self) -> Option<u8> {
        self.skip_space();
        self.text.as_bytes().get(self.at).copied()
    }

    fn expect(&mut self, byte: u8, what: &str) -> JsonResult<()> {
        if self.peek() == Some(byte) {
            self.at += 1;
            Ok(())
        } else {
            Err(self.error(ErrorKind::Type, format!("expected {what}")))
        }
    }

    /// Opens an object (`what` names it in the error if the text has none here).
    pub fn begin_object(&mut self, what: &str) -> JsonResult<Members> {
        self.expect(b'{', what)?;
        Ok(Members { first: true })
    }

    /// Opens an array (`what` names it in the error if the text has none here).
    pub fn begin_array(&mut self, what: &str) -> JsonResult<Members> {
        self.expect(b'[', what)?;
        Ok(Members { first: true })
    }

    /// The next key of an object and its `:`, or `None` at its end; a key longer than
    /// `max_chars` characters is refused.
    pub fn next_key(
        &mut self,
        members: &mut Members,
        max_chars: usize,
    ) -> JsonResult<Option<String>> {
        if !self.more(members, b'}', "',' or '}' after a field")? {
            return Ok(None);
        }
        let key = self.string(max_chars)?;
        self.expect(b':', "':' after a field name")?;
        Ok(Some(key))
    }

    /// Whether the array has another element (its `,` taken), `false` at its end.
    pub fn next_element(&mut self, members: &mut Members, what: &str) -> JsonResult<bool> {
        self.more(members, b']', &format!("',' or ']' in {what}"))
    }

    fn more(&mut self, members: &mut Members, close: u8, expected: &str) -> JsonResult<bool> {
        let first = core::mem::replace(&mut members.first, false);
        match self.peek() {
            Some(b) if b == close => {
                self.at += 1;
                Ok(false)
            }
            Some(b',') if !first => {
                self.at += 1;
                Ok(true)
            }
            _ if first => Ok(true),
            _ => Err(self.syntax(format!("expected {expected}"))),
        }
    }

    /// A string, escapes decoded, of at most `max_chars` characters.
    pub fn string(&mut self, max_chars: usize) -> JsonResult<String> {
        self.expect(b'"', "a string")?;
        let mut out = String::new();
        let mut chars = 0usize;
        loop {
            // `at` moves by whole characters or ASCII bytes, so it is a character boundary.
            let Some(c) = self.text[self.at..].chars().next() else {
                return Err(self.syntax("a string is not closed"));
            };
            self.at += c.len_utf8();
            let c = match c {
                '"' => return Ok(out),
                '\\' => self.escape()?,
                c if (c as u32) < 0x20 => {
                    return Err(self.syntax("a control character inside a string"))
                }
                c => c,
            };
            chars += 1;
            if chars > max_chars {
                return Err(self.error(
                    ErrorKind::Limit,
                    format!(
                        "a string longer than {max_chars} characters where a short one belongs"
                    ),
                ));
            }
            out.push(c);
        }
    }

    /// The character a `\` escape stands for (the `\` taken already); a surrogate pair of
    /// `\u` escapes is one character, a lone surrogate is U+FFFD.
    fn escape(&mut self) -> JsonResult<char> {
        let Some(&e) = self.text.as_bytes().get(self.at) else {
            return Err(self.syntax("a string is not closed"));
        };
        self.at += 1;
        Ok(match e {
            b'"' => '"',
            b'\\' => '\\',
            b'/' => '/',
            b'b' => '\u{8}',
            b'f' => '\u{c}',
            b'n' => '\n',
            b'r' => '\r',
            b't' => '\t',
            b'u' => {
                let high = self.hex4()?;
                if (0xd800..0xdc00).contains(&high) && self.text[self.at..].starts_with("\\u") {
                    let back = self.at;
                    self.at += 2;
                    let low = self.hex4()?;
                    if (0xdc00..0xe000).contains(&low) {
                        let c = 0x10000 + ((high - 0xd800) << 10) + (low - 0xdc00);
                        return Ok(char::from_u32(c).unwrap_or('\u{fffd}'));
                    }
                    self.at = back;
                }
                char::from_u32(high).unwrap_or('\u{fffd}')
            }
            _ => return Err(self.syntax("an unknown escape in a string")),
        })
    }

    fn hex4(&mut self) -> JsonResult<u32> {
        let hex = self
            .text
            .as_bytes()
            .get(self.at..self.at + 4)
            .filter(|h| h.iter().all(u8::is_ascii_hexdigit))
            .ok_or_else(|| self.syntax("a \\u escape needs four hex digits"))?;
        let value = hex
            .iter()
            .fold(0, |v, &h| v * 16 + char::from(h).to_digit(16).unwrap_or(0));
        self.at += 4;
        Ok(value)
    }

    /// A number, in JSON's grammar, to the nearest `f64`; `what` names it in the error.
    pub fn number(&mut self, what: &str) -> JsonResult<f64> {
        self.skip_space();
        let b = self.text.as_bytes();
        let start = self.at;
        let digits = |at: &mut usize| {
            let s = *at;
            while b.get(*at).is_some_and(u8::is_ascii_digit) {
                *at += 1;
            }
            *at > s
        };
        let mut at = start;
        if b.get(at) == Some(&b'-') {
            at += 1;
        }
        let int_start = at;
        if !digits(&mut at) {
            return Err(self.error(ErrorKind::Type, format!("{what} must be a number")));
        }
        let malformed = |r: &Self| r.syntax(format!("{what} is not a well-formed number"));
        if b[int_start] == b'0' && at - int_start > 1 {
            return Err(malformed(self));
        }
        if b.get(at) == Some(&b'.') {
            at += 1;
            if !digits(&mut at) {
                return Err(malformed(self));
            }
        }
        if let Some(b'e' | b'E') = b.get(at) {
            at += 1;
            if let Some(b'+' | b'-') = b.get(at) {
                at += 1;
            }
            if !digits(&mut at) {
                return Err(malformed(self));
            }
        }
        let value = parse_decimal(&self.text[start..at]).ok_or_else(|| malformed(self))?;
        self.at = at;
        Ok(value)
    }

    /// Steps over one value of any kind, at most [`MAX_SKIP_DEPTH`] deep.
    pub fn skip_value(&mut self) -> JsonResult<()> {
        // Bit k of `arrays` says whether the container open at depth k is an array.
        let mut arrays: u64 = 0;
        let mut depth = 0usize;
        let mut members = Members { first: true };
        loop {
            // A value.
            match self.peek() {
                Some(b'{' | b'[') => {
                    if depth == MAX_SKIP_DEPTH {
                        return Err(self.error(
                            ErrorKind::Limit,
                            format!("nesting deeper than {MAX_SKIP_DEPTH} levels is not read"),
                        ));
                    }
                    let is_array = self.peek() == Some(b'[');
                    self.at += 1;
                    arrays = (arrays & !(1 << depth)) | (u64::from(is_array) << depth);
                    depth += 1;
                    members = Members { first: true };
                }
                Some(b'"') => {
                    self.string(usize::MAX)?;
                    members.first = false;
                }
                Some(b't' | b'f' | b'n') => {
                    let rest = &self.text[self.at..];
                    let word = ["true", "false", "null"]
                        .into_iter()
                        .find(|w| rest.starts_with(w))
                        .ok_or_else(|| self.syntax("expected a value"))?;
                    self.at += word.len();
                    members.first = false;
                }
                _ => {
                    self.number("a value")?;
                    members.first = false;
                }
            }
            // Close what ends here; then the next value, or done at depth 0.
            loop {
                if depth == 0 {
                    return Ok(());
                }
                let in_array = arrays & (1 << (depth - 1)) != 0;
                let more = if in_array {
                    self.next_element(&mut members, "an array")?
                } else {
                    self.next_key(&mut members, usize::MAX)?.is_some()
                };
                if more {
                    break;
                }
                depth -= 1;
                members.first = false;
            }
        }
    }

    /// Refuses anything but white space after the document; `what` names the document.
    pub fn end(&mut self, what: &str) -> JsonResult<()> {
        match self.peek() {
            None => Ok(()),
            Some(_) => Err(self.syntax(format!("text after {what}"))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{JsonReader, MAX_SKIP_DEPTH};
    use alloc::format;
    use alloc::string::String;
    use alloc::vec::Vec;

    /// An object of known fields, read the way the formats read theirs.
    #[test]
    fn reads_an_object_of_fields() {
        let text = "\u{feff}{\"a\": 1.5, \"b\" : \"x\\u00e9\\n\\ud83d\\ude00\",\n \"c\": [1, -2e3, 0.25], \"d\": {\"e\": [true, null, {\"f\": []}]}}  ";
        let mut r = JsonReader::new("t.json", text);
        let mut m = r.begin_object("an object").unwrap();
        let mut seen = Vec::new();
        while let Some(key) = r.next_key(&mut m, 8).unwrap() {
            match key.as_str() {
                "a" => assert_eq!(r.number("a").unwrap(), 1.5),
                "b" => assert_eq!(r.string(8).unwrap(), "x\u{e9}\n\u{1f600}"),
                "c" => {
                    let mut a = r.begin_array("c").unwrap();
                    let mut v = Vec::new();
                    while r.next_element(&mut a, "c").unwrap() {
                        v.push(r.number("c entry").unwrap());
                    }
                    assert_eq!(v, [1.0, -2000.0, 0.25]);
                }
                _ => r.skip_value().unwrap(),
            }
            seen.push(key);
        }
        r.end("the object").unwrap();
        assert_eq!(seen, ["a", "b", "c", "d"]);
    }

    /// Each fault is named with its line and column, and nothing panics on a prefix of a
    /// good document.
    #[test]
    fn faults_are_named_by_position() {
        let err = |text: &str| {
            let mut r = JsonReader::new("t.json", text);
            let mut m = r.begin_object("an object")?;
            while let Some(_key) = r.next_key(&mut m, 4)? {
                r.skip_value()?;
            }
            r.end("the object")
        };
        let cases = [
            ("", "t.json line 1, column 1: expected an object"),
            ("{\"a\":1 \"b\":2}", "line 1, column 8: expected ',' or '}'"),
            (
                "{\"a\":01}",
                "line 1, column 6: a value is not a well-formed number",
            ),
            (
                "{\"a\":\n  1.}",
                "line 2, column 3: a value is not a well-formed number",
            ),
            ("{\"a\":-}", "a value must be a number"),
            ("{\"abcde\":1}", "longer than 4 characters"),
            ("{\"a\":\"\\x\"}", "unknown escape"),
            ("{\"a\":\"\\u12\"}", "four hex digits"),
            ("{\"a\":\"\u{1}\"}", "control character"),
            ("{\"a\":\"b", "not closed"),
            ("{\"a\":tru}", "expected a value"),
            ("{\"a\":[1,]}", "a value must be a number"),
            ("{\"a\":1} x", "text after the object"),
            ("{,}", "expected a string"),
        ];
        for (text, want) in cases {
            let e = err(text).unwrap_err();
            assert!(format!("{e}").contains(want), "{text:?}: {e}");
        }
        let good = "{\"a\": [1, {\"b\": \"c\"}], \"d\": null}";
        for cut in 0..good.len() {
            assert!(err(&good[..cut]).is_err(), "{:?}", &good[..cut]);
        }
        assert!(err(good).is_ok());
        // Characters, not bytes, make the column.
        let e = err("{\"\u{e9}\u{e9}\": 1 2}").unwrap_err();
        assert_eq!(e.column, Some(10), "{e}");
    }

    /// Skipping walks nesting up to its bound and refuses one level more, without
    /// recursion (a deep input costs no stack).
    #[test]
    fn skipping_is_bounded() {
        let deep_ok = format!(
            "{}1{}",
            "[".repeat(MAX_SKIP_DEPTH),
            "]".repeat(MAX_SKIP_DEPTH)
        );
        assert!(JsonReader::new("t", &deep_ok).skip_value().is_ok());
        let too_deep = format!(
            "{}1{}",
            "[".repeat(MAX_SKIP_DEPTH + 1),
            "]".repeat(MAX_SKIP_DEPTH + 1)
        );
        let e = JsonReader::new("t", &too_deep).skip_value().unwrap_err();
        assert!(format!("{e}").contains("nesting deeper than 64"), "{e}");
        let huge: String = "[".repeat(1_000_000);
        assert!(JsonReader::new("t", &huge).skip_value().is_err());
        let mixed = "[{\"a\":[{\"b\":{}}]},[[],{}],\"s\",1,true]";
        let mut r = JsonReader::new("t", mixed);
        r.skip_value().unwrap();
        r.end("it").unwrap();
        let mismatched = "[{\"a\":1]}";
        assert!(JsonReader::new("t", mismatched).skip_value().is_err());
    }
}
