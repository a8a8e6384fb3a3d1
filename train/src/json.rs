//! The JSON form of a weights file (`inloop-beamnet-v1`), for `export` and `import`:
//! inloop-files' one codec (`inloop_files::beamnet`), which the browser reads with too, so
//! the trainer and the page write the same bytes and refuse the same files. Every check of
//! the content past the JSON is core's (`check_format`, `parse_checksum_hex`,
//! `load_weights`).

use crate::error::{TrainError, TrainResult};
use inloop_core::weights::{load_weights, WeightsFile, MAX_HIDDEN};
use inloop_core::LearnedBeamModel;
use inloop_files::beamnet::{read_weights, write_weights, WeightsLimits};

/// What the trainer reads: nets up to core's widest ([`MAX_HIDDEN`], about 0.8 MB of
/// text), in at most 16 MiB of text (a bound against reading a wrong, huge file).
pub const TRAINER_LIMITS: WeightsLimits = WeightsLimits {
    max_bytes: 16 << 20,
    max_hidden: MAX_HIDDEN,
    reader: "the trainer reads nets",
};

/// A weights file as JSON text, one line (what the page's download writes too).
pub fn to_json(file: &WeightsFile) -> String {
    write_weights(file)
}

/// Parses and validates a JSON weights file (`name` labels the messages) into the model it
/// describes (temperature applied), with a message naming what is wrong otherwise.
pub fn model_from_json(text: &str, name: &str) -> TrainResult<(WeightsFile, LearnedBeamModel)> {
    let file = read_weights(text, name, &TRAINER_LIMITS)?;
    let model = load_weights(&file).map_err(|e| TrainError::from(e).in_file(name))?;
    Ok((file, model))
}
