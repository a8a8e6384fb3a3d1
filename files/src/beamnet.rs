//! The learned model's weights file (`inloop-beamnet-v1`, JSON), read and written once for
//! the trainer and the browser, so both refuse the same files with the same messages.
//!
//! The reader is bounded before it allocates: the text is at most the caller's
//! [`WeightsLimits::max_bytes`], nesting at most [`WEIGHTS_DEPTH`] (the object and its
//! `params` array; nothing deeper is descended into), `params` at most the count a
//! [`WeightsLimits::max_hidden`]-wide net has, every field known, typed and given once.
//! What it reads goes to core's checks (`check_format`, `parse_checksum_hex`), and the
//! caller's `load_weights` checks the net itself.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use inloop_core::error::clip;
use inloop_core::mlp::BeamNet;
use inloop_core::weights::{
    check_format, format_checksum_hex, parse_checksum_hex, WeightsFile, WEIGHTS_FORMAT,
};

use crate::error::{ErrorKind, Field, RobotFileError};
use crate::json::{JsonReader, JsonResult, JsonWriter};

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

/// How deep a weights file nests: the object and its `params` array.
pub const WEIGHTS_DEPTH: usize = 2;

/// The longest string a weights file holds (its format tag and checksum are far shorter).
pub const MAX_WEIGHTS_STRING: usize = 64;

/// What a reader accepts: the text's size and the widest net.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WeightsLimits {
    /// The most bytes of text.
    pub max_bytes: usize,
    /// The widest hidden layer (which bounds `params` at `8 max_hidden + 5`).
    pub max_hidden: usize,
    /// Said of the widest net in the message that refuses a wider one ("the page loads nets
    /// 1 to 256 wide").
    pub reader: &'static str,
}

impl WeightsLimits {
    /// The most parameters a file may hold: those of a `max_hidden`-wide net.
    pub fn max_params(&self) -> usize {
        BeamNet::flat_len(self.max_hidden)
    }
}

/// Reads a weights file from its text (`file` labels the messages): every fault named with
/// its line and column, every limit checked before the memory it guards is used.
pub fn read_weights(text: &str, file: &str, limits: &WeightsLimits) -> JsonResult<WeightsFile> {
    if text.len() > limits.max_bytes {
        return Err(RobotFileError::new(
            ErrorKind::Limit,
            file,
            None,
            None,
            format!(
                "the file has {} bytes, more than the {} a weights file may have",
                text.len(),
                limits.max_bytes
            ),
        ));
    }
    let mut r = JsonReader::new(file, text);
    let mut format = None;
    let mut hidden = None;
    let mut numbers: [Option<f64>; 3] = [None; 3];
    let mut params: Option<Vec<f64>> = None;
    let mut checksum = None;
    let mut seen = [false; FIELDS.len()];
    let mut members = r.begin_object("a JSON object")?;
    while let Some(key) = r.next_key(&mut members, MAX_WEIGHTS_STRING)? {
        let Some(k) = FIELDS.iter().position(|f| *f == key) else {
            return Err(r.error(
                ErrorKind::Unsupported,
                format!(
                    "unknown field '{}'; a weights file has {}",
                    clip(&key),
                    FIELDS.join(", ")
                ),
            ));
        };
        if seen[k] {
            return Err(r.error(
                ErrorKind::Duplicate,
                format!("the field '{key}' is given twice"),
            ));
        }
        seen[k] = true;
        let what = format!("'{key}'");
        if k != 5 {
            single(&mut r, &what)?;
        }
        match k {
            0 => format = Some(r.string(MAX_WEIGHTS_STRING)?),
            6 => checksum = Some(r.string(MAX_WEIGHTS_STRING)?),
            1 => hidden = Some(r.number(&what)?),
            2..=4 => numbers[k - 2] = Some(r.number(&what)?),
            _ => params = Some(read_params(&mut r, limits)?),
        }
    }
    r.end("the weights object")?;
    let fault = |kind, key: &str, message: String| {
        RobotFileError::new(kind, file, None, Some(Field::Key(key.to_string())), message)
    };
    let missing = |key: &str| {
        fault(
            ErrorKind::Missing,
            key,
            format!("the field '{key}' is missing"),
        )
    };
    let hidden = hidden.ok_or_else(|| missing("hidden"))?;
    if !(1.0..=limits.max_hidden as f64).contains(&hidden) || libm::trunc(hidden) != hidden {
        return Err(fault(
            ErrorKind::Value,
            "hidden",
            format!(
                "hidden = {hidden} is out of range; {} 1 to {} wide (the baked ones are 64)",
                limits.reader, limits.max_hidden
            ),
        ));
    }
    let format = format.ok_or_else(|| missing("format"))?;
    check_format(&format).map_err(|e| fault(ErrorKind::Value, "format", e.to_string()))?;
    let checksum = checksum.ok_or_else(|| missing("checksum"))?;
    Ok(WeightsFile {
        hidden: hidden as usize,
        max_range: numbers[0].ok_or_else(|| missing("max_range"))?,
        lambda_short: numbers[1].ok_or_else(|| missing("lambda_short"))?,
        temperature: numbers[2].ok_or_else(|| missing("temperature"))?,
        params: params.ok_or_else(|| missing("params"))?,
        checksum: parse_checksum_hex(&checksum)
            .map_err(|e| fault(ErrorKind::Value, "checksum", e.to_string()))?,
    })
}

/// Refuses an object or array where `what`, a single value, belongs: the file nests no
/// deeper than [`WEIGHTS_DEPTH`], and nothing deeper is read.
fn single(r: &mut JsonReader<'_>, what: &str) -> JsonResult<()> {
    match r.peek() {
        Some(b'{' | b'[') => Err(r.error(
            ErrorKind::Limit,
            format!("{what} must be a single value; nesting deeper than {WEIGHTS_DEPTH} levels is not read"),
        )),
        _ => Ok(()),
    }
}

/// The `params` array: numbers only, at most [`WeightsLimits::max_params`] of them.
fn read_params(r: &mut JsonReader<'_>, limits: &WeightsLimits) -> JsonResult<Vec<f64>> {
    let max = limits.max_params();
    let mut members = r.begin_array("'params' to be an array of numbers")?;
    let mut out = Vec::new();
    while r.next_element(&mut members, "'params'")? {
        if out.len() == max {
            return Err(r.error(
                ErrorKind::Limit,
                format!(
                    "'params' has more than {max} entries, the most a {}-wide net has",
                    limits.max_hidden
                ),
            ));
        }
        let what = format!("'params' entry {}", out.len());
        single(r, &what)?;
        out.push(r.number(&what)?);
    }
    Ok(out)
}

/// A weights file as JSON, one line (the trainer's export and the page's download).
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

#[cfg(test)]
mod tests {
    use super::{read_weights, write_weights, WeightsLimits};
    use alloc::format;
    use alloc::string::ToString;
    use alloc::vec::Vec;
    use inloop_core::mlp::{checksum, BeamNet};
    use inloop_core::weights::{format_checksum_hex, load_weights, WeightsFile, WEIGHTS_FORMAT};

    const LIMITS: WeightsLimits = WeightsLimits {
        max_bytes: 1 << 20,
        max_hidden: 256,
        reader: "this reader reads nets",
    };

    fn file() -> WeightsFile {
        let hidden = 4;
        let params: Vec<f64> = (0..BeamNet::flat_len(hidden))
            .map(|k| (k as f64 * 0.37).sin() * 0.1 + 1e-300 * k as f64)
            .collect();
        WeightsFile {
            hidden,
            max_range: 8.0,
            lambda_short: 1.3,
            temperature: 1.0625,
            checksum: checksum(&params),
            params,
        }
    }

    /// A file survives the trip through its text bit for bit and loads.
    #[test]
    fn round_trip() {
        let f = file();
        let text = write_weights(&f);
        let back = read_weights(&text, "w.json", &LIMITS).unwrap();
        assert_eq!(back, f);
        for (a, b) in back.params.iter().zip(&f.params) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        assert!(load_weights(&back).is_ok());
    }

    /// Each kind of damage is refused with a message naming the file and what is wrong,
    /// before it costs memory or stack.
    #[test]
    fn damage_is_named() {
        let text = write_weights(&file());
        let err = |t: &str| read_weights(t, "w.json", &LIMITS).unwrap_err().to_string();
        let sum = format_checksum_hex(file().checksum);
        let cases = [
            (text.replace(WEIGHTS_FORMAT, "other"), "format"),
            (text.replace(&sum, "xyz"), "checksum"),
            (
                text.replace("\"hidden\":4", "\"hidden\":4096"),
                "hidden = 4096 is out of range",
            ),
            (
                text.replace("\"hidden\":4", "\"hidden\":4.5"),
                "hidden = 4.5",
            ),
            (
                text.replace("\"hidden\"", "\"hiden\""),
                "unknown field 'hiden'",
            ),
            (
                text.replace("\"hidden\":4", "\"hidden\":\"4\""),
                "'hidden' must be a number",
            ),
            (
                text.replacen('{', "{\"hidden\":4,", 1),
                "the field 'hidden' is given twice",
            ),
            (
                text.replace(",\"temperature\":1.0625", ""),
                "the field 'temperature' is missing",
            ),
            (format!("{text} x"), "text after the weights object"),
            (
                format!(
                    "{{\"params\": {}1{}}}",
                    "[".repeat(100_000),
                    "]".repeat(100_000)
                ),
                "'params' entry 0 must be a single value; nesting",
            ),
            (
                "{\"format\":".repeat(50_000),
                "'format' must be a single value; nesting",
            ),
            (
                format!("{{\"params\": [{}0]}}", "0,".repeat(3000)),
                "more than 2053 entries",
            ),
            (" ".repeat((1 << 20) + 1), "bytes, more than the 1048576"),
            (
                format!("{{\"format\": \"{}\"}}", "x".repeat(1 << 16)),
                "longer than 64 characters",
            ),
        ];
        for (bad, want) in cases {
            let e = err(&bad);
            assert!(e.starts_with("w.json") && e.contains(want), "{want}: {e}");
            assert!(e.len() < 300, "{e}");
        }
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
            assert!(
                err(bad).starts_with("w.json line 1, column"),
                "{bad:?}: {}",
                err(bad)
            );
        }
    }
}
