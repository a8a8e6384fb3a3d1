//! Small text helpers shared by the formats: quoting values in messages, the one float
//! formatter (`json::fmt_f64`, re-exported), number grammar checks and CSV cells.

use alloc::string::String;
use core::fmt::Write;

pub(crate) use super::json::fmt_f64;

/// At most this many characters of a user's value are quoted back in a message.
const SHOW_CHARS: usize = 40;

/// Quotes `s` for a message, escaped like a Rust string and cut to 40 characters.
pub(crate) fn show(s: &str) -> String {
    let mut out = String::new();
    let mut chars = s.chars();
    let head: String = chars.by_ref().take(SHOW_CHARS).collect();
    let _ = write!(out, "{head:?}");
    if chars.next().is_some() {
        out.insert_str(out.len().saturating_sub(1), "...");
    }
    out
}

/// Quotes raw bytes for a message: printable ASCII as is, the rest as `\xNN`.
pub(crate) fn show_bytes(b: &[u8]) -> String {
    let mut out = String::from("\"");
    for &c in b.iter().take(SHOW_CHARS) {
        if (0x20..0x7f).contains(&c) && c != b'"' && c != b'\\' {
            out.push(char::from(c));
        } else {
            let _ = write!(out, "\\x{c:02x}");
        }
    }
    if b.len() > SHOW_CHARS {
        out.push_str("...");
    }
    out.push('"');
    out
}

/// Is `s` a decimal integer: an optional sign, then one or more digits?
pub(crate) fn is_decimal_int(s: &str) -> bool {
    let digits = s.strip_prefix(['+', '-']).unwrap_or(s);
    !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit())
}

/// Is `s` a decimal float in YAML 1.2's core grammar:
/// `[-+]? ( \. [0-9]+ | [0-9]+ ( \. [0-9]* )? ) ( [eE] [-+]? [0-9]+ )?`?
pub(crate) fn is_decimal_float(s: &str) -> bool {
    let b = s.as_bytes();
    let mut i = 0;
    if matches!(b.first(), Some(b'+' | b'-')) {
        i = 1;
    }
    let int_start = i;
    while b.get(i).is_some_and(u8::is_ascii_digit) {
        i += 1;
    }
    let int_digits = i - int_start;
    let mut frac_digits = 0;
    if b.get(i) == Some(&b'.') {
        i += 1;
        let frac_start = i;
        while b.get(i).is_some_and(u8::is_ascii_digit) {
            i += 1;
        }
        frac_digits = i - frac_start;
    }
    if int_digits == 0 && frac_digits == 0 {
        return false;
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(b.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        let exp_start = i;
        while b.get(i).is_some_and(u8::is_ascii_digit) {
            i += 1;
        }
        if i == exp_start {
            return false;
        }
    }
    i == b.len()
}

/// Parses a CSV number: a decimal float (`1`, `-2.5`, `.5`, `1e-3`) or one of REP 117's
/// special values `inf`, `+inf`, `-inf`, `infinity`, `nan` (any case). A decimal that
/// overflows to infinity (`1e400`) is refused, so it cannot pass for a no-return.
pub(crate) fn parse_csv_number(s: &str) -> Option<f64> {
    if is_decimal_float(s) {
        let v = crate::decimal::parse_decimal(s)?;
        return v.is_finite().then_some(v);
    }
    let body = s.strip_prefix(['+', '-']).unwrap_or(s);
    let negative = s.starts_with('-');
    if body.eq_ignore_ascii_case("inf") || body.eq_ignore_ascii_case("infinity") {
        Some(if negative {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        })
    } else if body.eq_ignore_ascii_case("nan") {
        Some(f64::NAN)
    } else {
        None
    }
}

/// Splits one CSV line into trimmed cells, quotes as RFC 4180 has them: a cell whose first
/// non-blank character is `"` runs to its closing quote, so commas inside it are its own
/// (`"hello, world"` is one cell) and `""` inside it is an escaped quote, which the cell
/// keeps as written (no number, split tag or column name contains a quote). The quotes are
/// removed and the text inside trimmed. A quote that is not closed before the line ends,
/// or is followed by more than blanks before the next comma, is not a quoted cell: the cell
/// then runs to the next comma as written, quotes and all, so its error can show it.
pub(crate) fn csv_cells(line: &str) -> CsvCells<'_> {
    CsvCells { rest: Some(line) }
}

/// The cells of one CSV line ([`csv_cells`]).
#[derive(Debug, Clone)]
pub(crate) struct CsvCells<'a> {
    /// The text after the last comma taken; `None` once the last cell is out.
    rest: Option<&'a str>,
}

impl<'a> Iterator for CsvCells<'a> {
    type Item = &'a str;

    fn next(&mut self) -> Option<&'a str> {
        let s = self.rest?;
        if let Some((cell, after)) = quoted_cell(s) {
            self.rest = after;
            return Some(cell);
        }
        match s.split_once(',') {
            Some((cell, after)) => {
                self.rest = Some(after);
                Some(cell.trim())
            }
            None => {
                self.rest = None;
                Some(s.trim())
            }
        }
    }
}

/// A quoted cell at the start of `s`: its trimmed text between the quotes and the text
/// after its comma (`None` at the line's end), or `None` if `s` does not start with a
/// closed quoted cell.
fn quoted_cell(s: &str) -> Option<(&str, Option<&str>)> {
    let body = s.trim_start().strip_prefix('"')?;
    let bytes = body.as_bytes();
    let mut from = 0;
    loop {
        let q = from + body.get(from..)?.find('"')?;
        if bytes.get(q + 1) == Some(&b'"') {
            from = q + 2;
            continue;
        }
        let (inside, after) = (body.get(..q)?, body.get(q + 1..)?.trim_start());
        return if after.is_empty() {
            Some((inside.trim(), None))
        } else {
            after
                .strip_prefix(',')
                .map(|rest| (inside.trim(), Some(rest)))
        };
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use alloc::vec::Vec;

    #[test]
    fn float_grammar() {
        for ok in [
            "1", "-1", "+1.5", ".5", "1.", "1e-3", "1E+3", "-.5e2", "0.05",
        ] {
            assert!(is_decimal_float(ok), "{ok}");
        }
        for bad in [
            "", ".", "-", "e3", "1e", "1.2.3", "abc", "1_0", " 1", "0x10", ".inf",
        ] {
            assert!(!is_decimal_float(bad), "{bad}");
        }
    }

    #[test]
    fn csv_numbers() {
        assert_eq!(parse_csv_number("2.5"), Some(2.5));
        assert_eq!(parse_csv_number("inf"), Some(f64::INFINITY));
        assert_eq!(parse_csv_number("+Inf"), Some(f64::INFINITY));
        assert_eq!(parse_csv_number("-inf"), Some(f64::NEG_INFINITY));
        assert!(parse_csv_number("NaN").is_some_and(f64::is_nan));
        assert_eq!(parse_csv_number("1e400"), None);
        assert_eq!(parse_csv_number("1.2.3"), None);
    }

    /// RFC 4180's quoted cells: commas inside are the cell's own, `""` stays as written,
    /// and a quote that is not a whole cell leaves the cell as written.
    #[test]
    fn csv_cells_read_quoted_commas() {
        fn cells(l: &str) -> Vec<&str> {
            csv_cells(l).collect()
        }
        assert_eq!(cells("a, b ,c"), ["a", "b", "c"]);
        assert_eq!(cells(r#"x,"a, b", c"#), ["x", "a, b", "c"]);
        assert_eq!(cells(r#" " 1.5 " ,"""#), ["1.5", ""]);
        assert_eq!(
            cells(r#""say ""hi"", then",2"#),
            [r#"say ""hi"", then"#, "2"]
        );
        assert_eq!(cells("a,"), ["a", ""]);
        assert_eq!(cells(""), [""]);
        // Not closed, or text after the closing quote: the cell as written, to the comma.
        assert_eq!(cells(r#""a,b"#), [r#""a"#, "b"]);
        assert_eq!(cells(r#""a"x,b"#), [r#""a"x"#, "b"]);
    }

    #[test]
    fn show_truncates_and_escapes() {
        assert_eq!(show("abc"), "\"abc\"");
        let long = "x".repeat(100);
        let s = show(&long);
        assert!(s.ends_with("...\"") && s.len() < 50, "{s}");
        assert_eq!(show_bytes(b"P\x00"), "\"P\\x00\"");
    }
}
