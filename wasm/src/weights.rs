//! Weights files in the browser: the trainer's JSON form (`inloop-beamnet-v1`, written by
//! `inloop-train export`) to and from plain JavaScript objects.
//!
//! The page parses the text with `JSON.parse`; serde maps the object onto this struct;
//! every check of the content is core's (`check_format`, `parse_checksum_hex`,
//! `load_weights`), so the browser rejects exactly what the native trainer rejects.

use inloop_core::weights::{
    check_format, format_checksum_hex, parse_checksum_hex, WeightsFile, WEIGHTS_FORMAT,
};
use inloop_lab::BakedSensor;
use serde::{Deserialize, Serialize};

use crate::error::{WidgetError, WidgetResult};

/// A weights file as JSON sees it. A misspelt or extra field is an error, never ignored.
///
/// Its twin is `inloop_train::json::JsonWeights`: the two crates cannot share one serde
/// struct (core carries no serde, and the wasm crate must not pull in the trainer), so
/// both stay field-for-field the same and leave every check to core.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JsonWeights {
    /// Always `inloop-beamnet-v1`.
    pub format: String,
    /// Hidden width H.
    pub hidden: usize,
    /// Maximum range the features are normalized by, metres.
    pub max_range: f64,
    /// The learned model's short-exponential rate, 1 / m.
    pub lambda_short: f64,
    /// The fitted temperature.
    pub temperature: f64,
    /// The 8 H + 5 parameters in core's flat layout.
    pub params: Vec<f64>,
    /// FNV-1a 64 of `params`, 16 hex digits.
    pub checksum: String,
}

impl JsonWeights {
    /// The JSON form of a weights file.
    pub fn from_file(file: &WeightsFile) -> JsonWeights {
        JsonWeights {
            format: WEIGHTS_FORMAT.to_string(),
            hidden: file.hidden,
            max_range: file.max_range,
            lambda_short: file.lambda_short,
            temperature: file.temperature,
            params: file.params.clone(),
            checksum: format_checksum_hex(file.checksum),
        }
    }

    /// Back to core's struct, checking the format tag and the checksum's spelling
    /// (the rest is checked by `load_weights`).
    pub fn to_file(&self) -> WidgetResult<WeightsFile> {
        check_format(&self.format)?;
        Ok(WeightsFile {
            hidden: self.hidden,
            max_range: self.max_range,
            lambda_short: self.lambda_short,
            temperature: self.temperature,
            params: self.params.clone(),
            checksum: parse_checksum_hex(&self.checksum)?,
        })
    }
}

/// The baked model for `which` (`clinic` or `range`) as a weights file.
pub fn baked(which: &str) -> WidgetResult<JsonWeights> {
    let sensor = match which {
        "clinic" => BakedSensor::Clinic,
        "range" => BakedSensor::RangeDependent,
        other => {
            return Err(WidgetError::new(format!(
                "'{}' is not a baked model; use 'clinic' or 'range'",
                crate::error::clip(other)
            )))
        }
    };
    Ok(JsonWeights::from_file(&sensor.weights_file()))
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use inloop_core::weights::load_weights;

    /// The baked file survives the round trip and loads; each kind of damage is
    /// rejected with a message that names it.
    #[test]
    fn baked_files_round_trip_and_damage_is_named() {
        let json = baked("clinic").unwrap();
        let file = json.to_file().unwrap();
        assert_eq!(file, BakedSensor::Clinic.weights_file());
        assert!(load_weights(&file).is_ok());

        let mut bad = json.clone();
        bad.format = "something-else".into();
        assert!(bad.to_file().unwrap_err().0.contains("format"));
        let mut bad = json.clone();
        bad.checksum = "xyz".into();
        assert!(bad.to_file().unwrap_err().0.contains("checksum"));
        let mut bad = json.clone();
        bad.params[3] += 1e-9;
        let message = load_weights(&bad.to_file().unwrap())
            .unwrap_err()
            .to_string();
        assert!(message.contains("checksum"), "{message}");
        let mut bad = json.clone();
        bad.params.pop();
        let message = load_weights(&bad.to_file().unwrap())
            .unwrap_err()
            .to_string();
        assert!(message.contains("params"), "{message}");
        assert!(baked("nope").unwrap_err().0.contains("not a baked model"));
    }
}
