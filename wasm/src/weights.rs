//! Weights files in the browser: the trainer's JSON form (`inloop-beamnet-v1`, written by
//! `inloop-train export`), read from its text and written for download.
//!
//! The reader is bounded before it allocates: the text is at most [`MAX_WEIGHTS_BYTES`],
//! nesting at most [`MAX_WEIGHTS_DEPTH`] (the object and its `params` array; nothing
//! deeper is descended into, so no input can overflow a stack), `params` at most the
//! count a [`MAX_PAGE_HIDDEN`]-wide net has, every field known, typed and given once.
//! What it reads goes to core's checks (`check_format`, `parse_checksum_hex`,
//! `load_weights`), so the browser rejects what the native trainer rejects, and more
//! (a net wider than the page evaluates in good time).

use inloop_core::mlp::BeamNet;
use inloop_core::weights::{
    check_format, format_checksum_hex, parse_checksum_hex, WeightsFile, WEIGHTS_FORMAT,
};
use inloop_files::JsonWriter;
use inloop_lab::BakedSensor;

use crate::error::{clip, WidgetError, WidgetResult};
use crate::limits::{MAX_ID_CHARS, MAX_PAGE_HIDDEN, MAX_WEIGHTS_BYTES, MAX_WEIGHTS_DEPTH};

/// The fields of a weights file, in the order the trainer writes them.
pub const FIELDS: [&str; 7] = [
    "format",
    "hidden",
    "max_range",
    "lambda_short",
    "temperature",
    "params",
    "checksum",
];

/// The most parameters a file may hold: those of a [`MAX_PAGE_HIDDEN`]-wide net.
pub fn max_params() -> usize {
    BeamNet::flat_len(MAX_PAGE_HIDDEN)
}

/// A position in the text, for messages.
struct Cursor<'a> {
    name: &'a str,
    text: &'a str,
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Cursor<'a> {
    fn err(&self, why: impl std::fmt::Display) -> WidgetError {
        let before = &self.bytes[..self.at.min(self.bytes.len())];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let column = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        WidgetError::new(format!("{} line {line}, column {column}: {why}", self.name))
    }

    fn skip_space(&mut self) {
        while let Some(b' ' | b'\t' | b'\n' | b'\r') = self.bytes.get(self.at) {
            self.at += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip_space();
        self.bytes.get(self.at).copied()
    }

    fn expect_byte(&mut self, byte: u8, what: &str) -> WidgetResult<()> {
        if self.peek() == Some(byte) {
            self.at += 1;
            Ok(())
        } else {
            Err(self.err(format!("expected {what}")))
        }
    }

    /// A JSON string of at most `max` characters (escapes decoded).
    fn string(&mut self, max: usize) -> WidgetResult<String> {
        self.expect_byte(b'"', "a string")?;
        let mut out = String::new();
        let mut chars = 0usize;
        loop {
            // `at` only ever moves by whole characters, so it is a character boundary.
            let c = match self
                .text
                .get(self.at..)
                .and_then(|rest| rest.chars().next())
            {
                Some(c) => c,
                None => return Err(self.err("a string is not closed")),
            };
            self.at += c.len_utf8();
            let c = match c {
                '"' => return Ok(out),
                '\\' => {
                    let e = *self
                        .bytes
                        .get(self.at)
                        .ok_or_else(|| self.err("a string is not closed"))?;
                    self.at += 1;
                    match e {
                        b'"' => '"',
                        b'\\' => '\\',
                        b'/' => '/',
                        b'b' => '\u{8}',
                        b'f' => '\u{c}',
                        b'n' => '\n',
                        b'r' => '\r',
                        b't' => '\t',
                        b'u' => {
                            let hex = self
                                .bytes
                                .get(self.at..self.at + 4)
                                .and_then(|h| std::str::from_utf8(h).ok())
                                .and_then(|h| u32::from_str_radix(h, 16).ok())
                                .ok_or_else(|| self.err("a \\u escape needs four hex digits"))?;
                            self.at += 4;
                            // Surrogates stand for themselves here: the fields read are ASCII.
                            char::from_u32(hex).unwrap_or('\u{fffd}')
                        }
                        _ => return Err(self.err("an unknown escape in a string")),
                    }
                }
                c if (c as u32) < 0x20 => {
                    return Err(self.err("a control character inside a string"))
                }
                c => c,
            };
            chars += 1;
            if chars > max {
                return Err(self.err(format!(
                    "a string longer than {max} characters where a short one belongs"
                )));
            }
            out.push(c);
        }
    }

    /// A JSON number, parsed to the nearest f64 (Rust's correctly rounded parse).
    fn number(&mut self, what: &str) -> WidgetResult<f64> {
        self.skip_space();
        let start = self.at;
        let b = self.bytes;
        let digits = |at: &mut usize| {
            let s = *at;
            while b.get(*at).is_some_and(u8::is_ascii_digit) {
                *at += 1;
            }
            *at > s
        };
        let mut at = self.at;
        if b.get(at) == Some(&b'-') {
            at += 1;
        }
        let int_start = at;
        if !digits(&mut at) || (b[int_start] == b'0' && at - int_start > 1) {
            return Err(self.err(format!("{what} must be a number")));
        }
        if b.get(at) == Some(&b'.') {
            at += 1;
            if !digits(&mut at) {
                return Err(self.err(format!("{what} is not a well-formed number")));
            }
        }
        if let Some(b'e' | b'E') = b.get(at) {
            at += 1;
            if let Some(b'+' | b'-') = b.get(at) {
                at += 1;
            }
            if !digits(&mut at) {
                return Err(self.err(format!("{what} is not a well-formed number")));
            }
        }
        self.at = at;
        self.text[start..at]
            .parse::<f64>()
            .map_err(|_| self.err(format!("{what} is not a well-formed number")))
    }

    /// Refuses a value that opens a container where a scalar belongs (nothing inside it
    /// is read).
    fn no_container(&mut self, what: &str) -> WidgetResult<()> {
        match self.peek() {
            Some(b'{' | b'[') => Err(self.err(format!(
                "{what} must be a single value; nesting deeper than {MAX_WEIGHTS_DEPTH} levels is not read"
            ))),
            _ => Ok(()),
        }
    }
}

/// Reads a weights file from its text (`name` labels the messages): every fault named
/// with its line and column, every limit checked before the memory it guards is used.
pub fn parse_weights(text: &str, name: &str) -> WidgetResult<WeightsFile> {
    if text.len() > MAX_WEIGHTS_BYTES {
        return Err(WidgetError::new(format!(
            "{name}: the file has {} bytes, more than the {MAX_WEIGHTS_BYTES} a weights file may have",
            text.len()
        )));
    }
    let mut c = Cursor {
        name,
        text,
        bytes: text.as_bytes(),
        at: 0,
    };
    if text.starts_with('\u{feff}') {
        c.at = 3;
    }
    c.expect_byte(b'{', "a JSON object")?;
    let mut format = None;
    let mut hidden = None;
    let mut numbers: [Option<f64>; 3] = [None; 3];
    let mut params: Option<Vec<f64>> = None;
    let mut checksum = None;
    let mut seen = [false; FIELDS.len()];
    if c.peek() == Some(b'}') {
        c.at += 1;
    } else {
        loop {
            let key = c.string(MAX_ID_CHARS)?;
            let Some(k) = FIELDS.iter().position(|f| *f == key) else {
                return Err(c.err(format!(
                    "unknown field '{}'; a weights file has {}",
                    clip(&key),
                    FIELDS.join(", ")
                )));
            };
            if seen[k] {
                return Err(c.err(format!("the field '{key}' is given twice")));
            }
            seen[k] = true;
            c.expect_byte(b':', "':' after a field name")?;
            let what = format!("'{key}'");
            if key != "params" {
                c.no_container(&what)?;
            }
            match key.as_str() {
                "format" => format = Some(c.string(MAX_ID_CHARS)?),
                "checksum" => checksum = Some(c.string(MAX_ID_CHARS)?),
                "hidden" => hidden = Some(c.number(&what)?),
                "max_range" => numbers[0] = Some(c.number(&what)?),
                "lambda_short" => numbers[1] = Some(c.number(&what)?),
                "temperature" => numbers[2] = Some(c.number(&what)?),
                _ => params = Some(read_params(&mut c)?),
            }
            match c.peek() {
                Some(b',') => c.at += 1,
                Some(b'}') => {
                    c.at += 1;
                    break;
                }
                _ => return Err(c.err("expected ',' or '}' after a field")),
            }
        }
    }
    if c.peek().is_some() {
        return Err(c.err("text after the weights object"));
    }
    let missing = |field: &str| WidgetError::new(format!("{name}: the field '{field}' is missing"));
    let hidden = hidden.ok_or_else(|| missing("hidden"))?;
    if !(1.0..=MAX_PAGE_HIDDEN as f64).contains(&hidden) || hidden.fract() != 0.0 {
        return Err(WidgetError::new(format!(
            "{name}: hidden = {hidden} is out of range; the page loads nets 1 to {MAX_PAGE_HIDDEN} wide (the baked ones are 64)"
        )));
    }
    let format = format.ok_or_else(|| missing("format"))?;
    check_format(&format).map_err(|e| WidgetError::new(format!("{name}: {e}")))?;
    let checksum = checksum.ok_or_else(|| missing("checksum"))?;
    Ok(WeightsFile {
        hidden: hidden as usize,
        max_range: numbers[0].ok_or_else(|| missing("max_range"))?,
        lambda_short: numbers[1].ok_or_else(|| missing("lambda_short"))?,
        temperature: numbers[2].ok_or_else(|| missing("temperature"))?,
        params: params.ok_or_else(|| missing("params"))?,
        checksum: parse_checksum_hex(&checksum)
            .map_err(|e| WidgetError::new(format!("{name}: {e}")))?,
    })
}

/// The `params` array: numbers only, at most [`max_params`] of them.
fn read_params(c: &mut Cursor<'_>) -> WidgetResult<Vec<f64>> {
    let max = max_params();
    c.expect_byte(b'[', "'params' to be an array of numbers")?;
    let mut out = Vec::new();
    if c.peek() == Some(b']') {
        c.at += 1;
        return Ok(out);
    }
    loop {
        if out.len() == max {
            return Err(c.err(format!(
                "'params' has more than {max} entries, the most a {MAX_PAGE_HIDDEN}-wide net has"
            )));
        }
        let what = format!("'params' entry {}", out.len());
        c.no_container(&what)?;
        out.push(c.number(&what)?);
        match c.peek() {
            Some(b',') => c.at += 1,
            Some(b']') => {
                c.at += 1;
                return Ok(out);
            }
            _ => return Err(c.err("expected ',' or ']' in 'params'")),
        }
    }
}

/// A weights file as the trainer's JSON (one field a line, `params` on one line).
pub fn write_weights(file: &WeightsFile) -> String {
    let mut w = JsonWriter::new();
    w.begin_object()
        .field_string("format", WEIGHTS_FORMAT)
        .field_integer("hidden", file.hidden as u64)
        .field_number("max_range", file.max_range)
        .field_number("lambda_short", file.lambda_short)
        .field_number("temperature", file.temperature)
        .field_numbers("params", &file.params)
        .field_string("checksum", &format_checksum_hex(file.checksum))
        .end_object();
    w.finish()
}

/// The baked model for `which` (`clinic` or `range`) as a weights file's text.
pub fn baked(which: &str) -> WidgetResult<String> {
    let sensor = match which {
        "clinic" => BakedSensor::Clinic,
        "range" => BakedSensor::RangeDependent,
        other => {
            return Err(WidgetError::new(format!(
                "'{}' is not a baked model; use 'clinic' or 'range'",
                clip(other)
            )))
        }
    };
    Ok(write_weights(&sensor.weights_file()))
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use inloop_core::weights::load_weights;

    /// The baked file survives the round trip through its text and loads; each kind of
    /// damage is refused with a message that names it.
    #[test]
    fn baked_files_round_trip_and_damage_is_named() {
        let text = baked("clinic").unwrap();
        let file = parse_weights(&text, "w.json").unwrap();
        assert_eq!(file, BakedSensor::Clinic.weights_file());
        assert!(load_weights(&file).is_ok());

        let bad = text.replace(WEIGHTS_FORMAT, "something-else");
        assert!(parse_weights(&bad, "w.json")
            .unwrap_err()
            .0
            .contains("format"));
        let sum = format_checksum_hex(file.checksum);
        let bad = text.replace(&sum, "xyz");
        assert!(parse_weights(&bad, "w.json")
            .unwrap_err()
            .0
            .contains("checksum"));
        let mut altered = file.clone();
        altered.params[3] += 1e-9;
        let e = load_weights(&altered).unwrap_err().to_string();
        assert!(e.contains("checksum"), "{e}");
        assert!(baked("nope").unwrap_err().0.contains("not a baked model"));
    }

    /// Hostile files are refused before they cost memory or stack: deep nesting, huge
    /// params arrays, wide nets, unknown and doubled fields, wrong types.
    #[test]
    fn hostile_files_are_refused_with_their_position() {
        let text = baked("clinic").unwrap();
        let deep = format!(
            "{{\"params\": {}1{}}}",
            "[".repeat(100_000),
            "]".repeat(100_000)
        );
        let e = parse_weights(&deep, "deep.json").unwrap_err();
        assert!(
            e.0.contains("'params' entry 0") && e.0.contains("nesting"),
            "{e}"
        );
        let deep = "{\"format\":".repeat(50_000);
        let e = parse_weights(&deep, "deep.json").unwrap_err();
        assert!(e.0.contains("nesting"), "{e}");

        let many = format!("{{\"params\": [{}0]}}", "0,".repeat(3000));
        let e = parse_weights(&many, "many.json").unwrap_err();
        assert!(e.0.contains("more than 2053 entries"), "{e}");
        let huge = " ".repeat(MAX_WEIGHTS_BYTES + 1);
        assert!(parse_weights(&huge, "huge.json")
            .unwrap_err()
            .0
            .contains("bytes"));

        let wide = text.replace("\"hidden\":64", "\"hidden\":4096");
        let e = parse_weights(&wide, "wide.json").unwrap_err();
        assert!(e.0.contains("hidden = 4096"), "{e}");
        let e = parse_weights(&text.replace("\"hidden\"", "\"hiden\""), "w.json").unwrap_err();
        assert!(e.0.contains("unknown field 'hiden'"), "{e}");
        let e = parse_weights(
            &text.replace("\"hidden\":64", "\"hidden\":\"64\""),
            "w.json",
        )
        .unwrap_err();
        assert!(e.0.contains("'hidden' must be a number"), "{e}");
        let twice = text.replacen('{', "{\"hidden\":64,", 1);
        assert!(parse_weights(&twice, "w.json")
            .unwrap_err()
            .0
            .contains("twice"));
        let e = parse_weights("{\"format\": \"x\"} trailing", "w.json").unwrap_err();
        assert!(e.0.contains("text after"), "{e}");
        for bad in [
            "",
            "[",
            "{",
            "{\"format\"",
            "{\"format\":\"a",
            "nul",
            "{\"hidden\": 01}",
            "{\"hidden\": 1.}",
            "{\"hidden\": -}",
        ] {
            let e = parse_weights(bad, "b.json").unwrap_err();
            assert!(e.0.starts_with("b.json"), "{bad:?}: {e}");
        }
        let long = format!("{{\"format\": \"{}\"}}", "x".repeat(1 << 16));
        assert!(parse_weights(&long, "w.json").unwrap_err().0.len() < 200);
    }
}
