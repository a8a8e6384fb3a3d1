//! The learned beam model's weights: the validating loader of a weights file, and
//! (once trained) the weights baked into the crate as generated Rust source.
//!
//! Training happens natively (the `inloop-train` crate, candle); the browser never
//! trains a net ("The learned model"). What crosses over is numbers: either a
//! generated module in this folder (written by `./build.sh weights`), or a JSON
//! weights file that the page or the trainer parses into a [`WeightsFile`] and hands
//! to [`load_weights`], which checks everything before a model exists.

pub mod clinic_sensor;
pub mod range_sensor;

use alloc::format;
use alloc::vec::Vec;

use crate::error::{check_range, Error, Result};
use crate::mlp::{checksum, BeamNet, LearnedBeamModel};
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
    check_range("max_range", file.max_range, 1e-3, 1e6)?;
    check_range(
        "temperature",
        file.temperature,
        TEMPERATURE_SCALE_MIN,
        TEMPERATURE_SCALE_MAX,
    )?;
    let net = BeamNet::from_flat(file.hidden, &file.params, file.max_range)?;
    let model = LearnedBeamModel::new(net, file.lambda_short)?;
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
    Ok(LearnedBeamModel {
        scale: file.temperature,
        ..model
    })
}

/// The two learned models baked into the crate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BakedSensor {
    /// Learned from the clinic's true sensor (sigma_hit 0.11 m, z_short 0.08;
    /// `BOOK_TRUE_SENSOR`, `ClinicConfig::book()`'s): [`clinic_sensor`].
    Clinic,
    /// Learned from the range-dependent LiDAR (`RangeDependentSensor::lidar()`),
    /// whose mixture changes with z*: [`range_sensor`].
    RangeDependent,
}

/// What the trainer recorded about a baked model (from its generated module).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BakedMetadata {
    /// Hidden width.
    pub hidden: usize,
    /// Maximum range, metres.
    pub max_range: f64,
    /// The fixed short-exponential rate, 1 / m.
    pub lambda_short: f64,
    /// The temperature fitted on validation (held-out NLL).
    pub temperature: f64,
    /// Mean NLL on the trainer's test split, no temperature.
    pub test_nll: f64,
    /// Mean NLL on the test split, temperature applied.
    pub test_nll_tempered: f64,
    /// ECE on the test split, no temperature.
    pub test_ece: f64,
    /// ECE on the test split, temperature applied.
    pub test_ece_tempered: f64,
    /// FNV-1a 64 checksum of the parameters.
    pub checksum: u64,
}

impl BakedSensor {
    /// Both baked models.
    pub const ALL: [BakedSensor; 2] = [BakedSensor::Clinic, BakedSensor::RangeDependent];

    /// The baked flat parameters.
    pub fn params(self) -> &'static [f64] {
        match self {
            BakedSensor::Clinic => clinic_sensor::PARAMS,
            BakedSensor::RangeDependent => range_sensor::PARAMS,
        }
    }

    /// The trainer's record of this model.
    pub fn metadata(self) -> BakedMetadata {
        macro_rules! meta {
            ($m:ident) => {
                BakedMetadata {
                    hidden: $m::HIDDEN,
                    max_range: $m::MAX_RANGE,
                    lambda_short: $m::LAMBDA_SHORT,
                    temperature: $m::TEMPERATURE,
                    test_nll: $m::TEST_NLL,
                    test_nll_tempered: $m::TEST_NLL_TEMPERED,
                    test_ece: $m::TEST_ECE,
                    test_ece_tempered: $m::TEST_ECE_TEMPERED,
                    checksum: $m::CHECKSUM,
                }
            };
        }
        match self {
            BakedSensor::Clinic => meta!(clinic_sensor),
            BakedSensor::RangeDependent => meta!(range_sensor),
        }
    }
}

/// The fitted temperature of a baked model: `LearnedBeamModel::baked(which)
/// .scaled(baked_temperature(which))` is the calibrated model.
pub fn baked_temperature(which: BakedSensor) -> f64 {
    which.metadata().temperature
}

impl WeightsFile {
    /// The weights file of a baked model (what `inloop-train export` writes).
    pub fn baked(which: BakedSensor) -> WeightsFile {
        let meta = which.metadata();
        WeightsFile {
            hidden: meta.hidden,
            max_range: meta.max_range,
            lambda_short: meta.lambda_short,
            temperature: meta.temperature,
            params: which.params().to_vec(),
            checksum: meta.checksum,
        }
    }
}

impl LearnedBeamModel {
    /// A baked learned model, without its temperature (`scale = 1`); apply
    /// [`baked_temperature`] with `ScaleFamily::scaled` for the calibrated one.
    ///
    /// The baked numbers are constants of this crate, not input: the tests check
    /// that both load through [`load_weights`] (shape, finiteness, checksum), so the
    /// `expect` below cannot fire in a build that passed them.
    pub fn baked(which: BakedSensor) -> LearnedBeamModel {
        let model = load_weights(&WeightsFile::baked(which))
            .expect("baked weights are validated by the weights tests");
        LearnedBeamModel {
            scale: 1.0,
            ..model
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use alloc::string::ToString;
    use alloc::vec;

    fn file() -> WeightsFile {
        WeightsFile::baked(BakedSensor::Clinic)
    }

    #[test]
    fn both_baked_models_load_and_match_their_records() {
        for which in BakedSensor::ALL {
            let meta = which.metadata();
            assert_eq!(which.params().len(), 8 * meta.hidden + 5);
            assert_eq!(checksum(which.params()), meta.checksum);
            let model = LearnedBeamModel::baked(which);
            assert_eq!(model.scale, 1.0);
            assert_eq!(model.lambda_short, meta.lambda_short);
            assert_eq!(model.net.to_flat(), which.params());
            let loaded = load_weights(&WeightsFile::baked(which)).unwrap();
            assert_eq!(loaded.scale, baked_temperature(which));
            // A temperature is a small correction to a model trained by a proper score.
            assert!((0.8..1.25).contains(&meta.temperature), "{meta:?}");
        }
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
            .starts_with("max_range"));

        let mut bad_lambda = file();
        bad_lambda.lambda_short = f64::INFINITY;
        assert!(load_weights(&bad_lambda)
            .unwrap_err()
            .to_string()
            .starts_with("lambda_short"));

        let mut bad_temperature = file();
        bad_temperature.temperature = 0.0;
        assert!(load_weights(&bad_temperature)
            .unwrap_err()
            .to_string()
            .starts_with("temperature"));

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
