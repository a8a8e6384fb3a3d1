//! The learned beam model's weights file and its validating loader.
//!
//! Training happens natively (the `inloop-train` crate, candle); the browser never
//! trains a net ("The learned model"). What crosses over is numbers: a weights file that
//! the page or the trainer parses into a [`WeightsFile`] and hands to [`load_weights`],
//! which checks everything before a model exists (the baked models the trainer writes
//! as Rust source go through the same loader).

use alloc::format;
use alloc::vec::Vec;

use crate::error::{check_range, Error, Result, ResultExt};
use crate::mlp::{checksum, BeamNet, LearnedBeamModel};
use crate::model::ScaleFamily;
use crate::temperature::{TEMPERATURE_SCALE_MAX, TEMPERATURE_SCALE_MIN};

/// The `format` tag of a JSON weights file this crate can read.
pub const WEIGHTS_FORMAT: &str = "inloop-beamnet-v1";

/// Largest hidden width a weights file may declare (the baked nets use 64); a bound
/// that keeps a corrupt file from asking for an absurd allocation.
pub const MAX_HIDDEN: usize = 4096;

/// A BeamNet weights file, already parsed from JSON by the caller (this crate parses
/// no JSON): `{ "format": "inloop-beamnet-v1", "hidden", "max_range", "lambda_short",
/// "temperature", "params": [...], "checksum": "<16 hex digits>" }`.
///
/// `params` is core's flat layout (see [`BeamNet::from_flat`]); `checksum` is
/// [`checksum`]`(params)`, FNV-1a 64 over the parameters' bits, so a file whose
/// numbers were altered (or rounded on the way) is caught.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightsFile {
    /// Hidden width H of the network.
    pub hidden: usize,
    /// The sensor's maximum range the features are normalized by, metres.
    pub max_range: f64,
    /// The learned model's fixed short-exponential rate, 1 / m.
    pub lambda_short: f64,
    /// The fitted temperature: sigma_hit is multiplied by it (F3, fit_temperature).
    pub temperature: f64,
    /// The 8 H + 5 network parameters, in core's flat layout.
    pub params: Vec<f64>,
    /// FNV-1a 64 checksum of `params`.
    pub checksum: u64,
}

/// Rejects a weights file whose `format` tag is not [`WEIGHTS_FORMAT`].
pub fn check_format(tag: &str) -> Result<()> {
    if tag == WEIGHTS_FORMAT {
        Ok(())
    } else {
        Err(Error::Invalid {
            what: "weights file format",
            why: format!(
                "the format tag is \"{tag}\"; this reader understands only \"{WEIGHTS_FORMAT}\""
            ),
        })
    }
}

/// Parses the file's checksum field: exactly 16 hexadecimal digits (either case).
pub fn parse_checksum_hex(text: &str) -> Result<u64> {
    let well_formed = text.len() == 16 && text.bytes().all(|b| b.is_ascii_hexdigit());
    match u64::from_str_radix(text, 16) {
        Ok(value) if well_formed => Ok(value),
        _ => Err(Error::Invalid {
            what: "weights file checksum",
            why: format!("\"{text}\" is not 16 hexadecimal digits"),
        }),
    }
}

/// The checksum as the file writes it: 16 lower-case hexadecimal digits.
pub fn format_checksum_hex(value: u64) -> alloc::string::String {
    format!("{value:016x}")
}

/// Builds the learned model a weights file describes, temperature applied
/// (`scale = temperature`), after checking it completely: the hidden width (1 to
/// [`MAX_HIDDEN`]), the number of parameters (8 H + 5), every parameter finite and
/// plausible (as [`BeamNet::from_flat`] requires), `max_range`, `lambda_short` and a
/// `temperature` inside fit_temperature's search range, and finally the checksum.
pub fn load_weights(file: &WeightsFile) -> Result<LearnedBeamModel> {
    if file.hidden == 0 || file.hidden > MAX_HIDDEN {
        return Err(Error::OutOfRange {
            what: "hidden",
            value: file.hidden as f64,
            min: 1.0,
            max: MAX_HIDDEN as f64,
        });
    }
    let expected = BeamNet::flat_len(file.hidden);
    if file.params.len() != expected {
        return Err(Error::Shape {
            what: "weights file params",
            expected,
            found: file.params.len(),
        });
    }
    if let Some(i) = file.params.iter().position(|p| !p.is_finite()) {
        return Err(Error::Invalid {
            what: "weights file params",
            why: format!(
                "entry {i} is {}; every parameter must be a finite number",
                file.params[i]
            ),
        });
    }
    let field = |name: &'static str| move || alloc::format!("weights file field '{name}'");
    check_range("max_range", file.max_range, 1e-3, 1e6).context(field("max_range"))?;
    check_range(
        "temperature",
        file.temperature,
        TEMPERATURE_SCALE_MIN,
        TEMPERATURE_SCALE_MAX,
    )
    .context(field("temperature"))?;
    let net =
        BeamNet::from_flat(file.hidden, &file.params, file.max_range).context(field("params"))?;
    let model = LearnedBeamModel::new(net, file.lambda_short).context(field("lambda_short"))?;
    let actual = checksum(&file.params);
    if actual != file.checksum {
        return Err(Error::Invalid {
            what: "weights file checksum",
            why: format!(
                "the file says {} but its params hash to {}; the numbers were altered or truncated",
                format_checksum_hex(file.checksum),
                format_checksum_hex(actual)
            ),
        });
    }
    Ok(model.scaled(file.temperature))
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use alloc::string::ToString;
    use alloc::vec;

    /// A well-formed file for a 64-wide net with small seeded parameters.
    fn file() -> WeightsFile {
        let mut rng = crate::rng::Rng::seed_from_u64(64);
        let params: alloc::vec::Vec<f64> = (0..BeamNet::flat_len(64))
            .map(|_| rng.uniform(-0.5, 0.5))
            .collect();
        WeightsFile {
            hidden: 64,
            max_range: 8.0,
            lambda_short: 1.0,
            temperature: 0.99,
            checksum: checksum(&params),
            params,
        }
    }

    #[test]
    fn a_well_formed_file_loads_with_its_temperature() {
        let f = file();
        let model = load_weights(&f).unwrap();
        assert_eq!(model.scale(), 0.99);
        assert_eq!(model.lambda_short(), 1.0);
        assert_eq!(model.net().to_flat(), f.params);
    }

    #[test]
    fn malformed_files_are_rejected_with_messages() {
        let mut short = file();
        short.params.pop();
        let e = load_weights(&short).unwrap_err().to_string();
        assert!(
            e.contains("weights file params has 516 values where 517 are needed"),
            "{e}"
        );

        let mut nan = file();
        nan.params[7] = f64::NAN;
        let e = load_weights(&nan).unwrap_err().to_string();
        assert!(e.contains("entry 7 is NaN"), "{e}");

        let mut altered = file();
        altered.params[0] = f64::from_bits(altered.params[0].to_bits() ^ 1);
        let e = load_weights(&altered).unwrap_err().to_string();
        assert!(e.contains("checksum") && e.contains("altered"), "{e}");

        let mut bad_sum = file();
        bad_sum.checksum ^= 0xff;
        assert!(load_weights(&bad_sum).is_err());

        let mut zero_hidden = file();
        zero_hidden.hidden = 0;
        assert!(load_weights(&zero_hidden)
            .unwrap_err()
            .to_string()
            .starts_with("hidden = 0"));

        let mut huge_hidden = file();
        huge_hidden.hidden = MAX_HIDDEN + 1;
        assert!(load_weights(&huge_hidden).is_err());

        let mut bad_range = file();
        bad_range.max_range = -8.0;
        assert!(load_weights(&bad_range)
            .unwrap_err()
            .to_string()
            .starts_with("weights file field 'max_range': max_range = -8"));

        let mut bad_lambda = file();
        bad_lambda.lambda_short = f64::INFINITY;
        assert!(load_weights(&bad_lambda)
            .unwrap_err()
            .to_string()
            .starts_with("weights file field 'lambda_short': lambda_short"));

        let mut bad_temperature = file();
        bad_temperature.temperature = 0.0;
        assert!(load_weights(&bad_temperature)
            .unwrap_err()
            .to_string()
            .starts_with("weights file field 'temperature': temperature = 0"));

        let mut empty = file();
        empty.params = vec![];
        assert!(load_weights(&empty).is_err());
    }

    #[test]
    fn format_tag_and_checksum_spelling() {
        assert!(check_format("inloop-beamnet-v1").is_ok());
        let e = check_format("inloop-beamnet-v2").unwrap_err().to_string();
        assert!(
            e.contains("\"inloop-beamnet-v2\"") && e.contains("inloop-beamnet-v1"),
            "{e}"
        );
        assert_eq!(parse_checksum_hex("00000000000000ff"), Ok(255));
        assert_eq!(
            parse_checksum_hex("DEADBEEFdeadbeef"),
            Ok(0xdead_beef_dead_beef)
        );
        for bad in [
            "ff",
            "+0000000000000ff",
            "0x00000000000000",
            "00000000000000fg",
            "00000000000000000",
        ] {
            assert!(parse_checksum_hex(bad).is_err(), "{bad} accepted");
        }
        let sum = checksum(&[1.0, -2.5]);
        assert_eq!(parse_checksum_hex(&format_checksum_hex(sum)), Ok(sum));
        assert_eq!(format_checksum_hex(255), "00000000000000ff");
    }
}
