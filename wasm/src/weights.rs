//! Weights files in the browser: the trainer's JSON form (`inloop-beamnet-v1`), read and
//! written by inloop-files' one codec (`inloop_files::beamnet`) under the page's limits, so
//! the browser rejects what the native trainer rejects, and more (a net wider than the
//! page evaluates in good time, [`MAX_PAGE_HIDDEN`]).

use inloop_core::weights::WeightsFile;
use inloop_files::beamnet::{read_weights, WeightsLimits};
use inloop_lab::BakedSensor;

use crate::error::{clip, WidgetError, WidgetResult};
use crate::limits::{MAX_PAGE_HIDDEN, MAX_WEIGHTS_BYTES};

pub use inloop_files::beamnet::write_weights;

/// What the page reads: at most [`MAX_WEIGHTS_BYTES`] of text, nets at most
/// [`MAX_PAGE_HIDDEN`] wide.
pub const PAGE_LIMITS: WeightsLimits = WeightsLimits {
    max_bytes: MAX_WEIGHTS_BYTES,
    max_hidden: MAX_PAGE_HIDDEN,
    reader: "the page loads nets",
};

/// Reads a weights file from its text (`name` labels the messages): every fault named
/// with its line and column, every limit checked before the memory it guards is used.
pub fn parse_weights(text: &str, name: &str) -> WidgetResult<WeightsFile> {
    read_weights(text, name, &PAGE_LIMITS).map_err(|e| WidgetError::new(e.to_string()))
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
    use crate::limits::MAX_WEIGHTS_DEPTH;
    use inloop_core::weights::{format_checksum_hex, load_weights, WEIGHTS_FORMAT};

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

    /// The page's limits hold, before a file costs memory or stack: its nesting, its
    /// size, the widest net it loads and that net's parameter count (the codec's other
    /// refusals are inloop-files' tests).
    #[test]
    fn the_page_limits_are_held() {
        let text = baked("clinic").unwrap();
        let deep = format!(
            "{{\"params\": {}1{}}}",
            "[".repeat(100_000),
            "]".repeat(100_000)
        );
        let e = parse_weights(&deep, "deep.json").unwrap_err();
        let deeper = format!("nesting deeper than {MAX_WEIGHTS_DEPTH} levels");
        assert!(
            e.0.contains("'params' entry 0") && e.0.contains(&deeper),
            "{e}"
        );
        let many = format!("{{\"params\": [{}0]}}", "0,".repeat(3000));
        let e = parse_weights(&many, "many.json").unwrap_err();
        let most = inloop_core::mlp::BeamNet::flat_len(MAX_PAGE_HIDDEN);
        assert!(e.0.contains(&format!("more than {most} entries")), "{e}");
        let huge = " ".repeat(MAX_WEIGHTS_BYTES + 1);
        let e = parse_weights(&huge, "huge.json").unwrap_err();
        assert!(
            e.0.contains(&format!("more than the {MAX_WEIGHTS_BYTES}")),
            "{e}"
        );
        let wide = text.replace("\"hidden\":64", "\"hidden\":4096");
        let e = parse_weights(&wide, "wide.json").unwrap_err();
        let range = format!(
            "hidden = 4096 is out of range; the page loads nets 1 to {MAX_PAGE_HIDDEN} wide"
        );
        assert!(e.0.starts_with("wide.json") && e.0.contains(&range), "{e}");
    }
}
