//! The JSON form of a weights file (`inloop-beamnet-v1`), for `export` and `import`.
//!
//! Parsing is serde's; every check of the content is core's (`check_format`,
//! `parse_checksum_hex`, `load_weights`), so the browser, which fills the same
//! `WeightsFile` from the same JSON, rejects exactly what this does.

use crate::error::TrainResult;
use inloop_core::weights::{
    check_format, format_checksum_hex, load_weights, parse_checksum_hex, WeightsFile,
    WEIGHTS_FORMAT,
};
use inloop_core::LearnedBeamModel;
use serde::{Deserialize, Serialize};

/// The file as JSON sees it. Unknown fields are an error: a misspelt field must not
/// be silently replaced by nothing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JsonWeights {
    /// Always `inloop-beamnet-v1`.
    pub format: String,
    /// Hidden width.
    pub hidden: usize,
    /// Maximum range, metres.
    pub max_range: f64,
    /// Short-exponential rate, 1 / m.
    pub lambda_short: f64,
    /// Fitted temperature.
    pub temperature: f64,
    /// Flat parameters.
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

    /// Back to core's struct, checking the format tag and the checksum's spelling.
    pub fn to_file(&self) -> TrainResult<WeightsFile> {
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

/// Serializes a weights file as pretty JSON (serde_json prints every f64 with
/// round-trip precision).
pub fn to_json(file: &WeightsFile) -> String {
    // A struct of plain numbers and strings always serializes.
    serde_json::to_string_pretty(&JsonWeights::from_file(file)).unwrap_or_default()
}

/// Parses and validates a JSON weights file into the model it describes
/// (temperature applied), with a message naming what is wrong otherwise.
pub fn model_from_json(text: &str) -> TrainResult<(WeightsFile, LearnedBeamModel)> {
    let json: JsonWeights = serde_json::from_str(text)?;
    let file = json.to_file()?;
    let model = load_weights(&file)?;
    Ok((file, model))
}
