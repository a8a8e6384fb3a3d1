//! The one error type of the widget layer: a readable message.
//!
//! View models return it so they stay testable off the browser (a `JsError` can only
//! be built inside a JavaScript engine); the exported handles turn it into a `JsError`.

use core::fmt;

/// A message for the reader, naming the input or state at fault.
#[derive(Debug, Clone, PartialEq)]
pub struct WidgetError(pub String);

impl WidgetError {
    /// An error with this message.
    pub fn new(message: impl Into<String>) -> WidgetError {
        WidgetError(message.into())
    }

    /// The same refusal, prefixed with the configuration and its field as JavaScript
    /// spells them, so a message names both the quantity and the key that carried it.
    pub fn in_field(self, config: &str, field: &str) -> WidgetError {
        WidgetError(format!("{config} field '{field}': {}", self.0))
    }
}

/// Checks one field of a configuration object: `check`'s refusal, named by `config` and
/// `field` as JavaScript spells them ([`WidgetError::in_field`]).
pub fn in_field<T>(config: &str, field: &str, check: WidgetResult<T>) -> WidgetResult<T> {
    check.map_err(|e| e.in_field(config, field))
}

/// Turns a drawing backend's error (plotters' or the pixel painter's) into a readable
/// widget error; both `draw` and `paint` report through it.
pub(crate) fn plot_err<E: fmt::Debug>(e: E) -> WidgetError {
    WidgetError::new(format!("drawing failed: {e:?}"))
}

impl fmt::Display for WidgetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for WidgetError {}

impl From<inloop_core::Error> for WidgetError {
    fn from(e: inloop_core::Error) -> WidgetError {
        WidgetError(e.to_string())
    }
}

/// Result of the widget layer.
pub type WidgetResult<T> = Result<T, WidgetError>;

pub use inloop_core::error::{clip, Short};

/// Accepts a seed given as a JavaScript number: a whole number in [0, 2^53].
pub fn check_seed(seed: f64) -> WidgetResult<u64> {
    const MAX_SAFE: f64 = 9_007_199_254_740_992.0;
    if !(0.0..=MAX_SAFE).contains(&seed) || seed.fract() != 0.0 {
        return Err(WidgetError::new(format!(
            "seed = {} is invalid: it must be a whole number between 0 and 2^53",
            Short(seed)
        )));
    }
    Ok(seed as u64)
}

/// Accepts a count given as a JavaScript number: a whole number in [min, max].
pub fn check_count(what: &str, value: f64, min: usize, max: usize) -> WidgetResult<usize> {
    if !(min as f64..=max as f64).contains(&value) || value.fract() != 0.0 {
        return Err(WidgetError::new(format!(
            "{what} = {} is invalid: it must be a whole number in [{min}, {max}]",
            Short(value)
        )));
    }
    Ok(value as usize)
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn seeds_and_counts_must_be_whole_numbers_in_range() {
        assert_eq!(check_seed(7.0), Ok(7));
        assert!(check_seed(-1.0).is_err());
        assert!(check_seed(1.5).is_err());
        assert!(check_seed(f64::NAN).is_err());
        assert_eq!(check_count("epochs", 3.0, 1, 10), Ok(3));
        let e = check_count("epochs", 11.0, 1, 10).unwrap_err();
        assert!(e.0.contains("epochs = 11"), "{e}");
        let e = check_seed(1e308).unwrap_err();
        assert_eq!(
            e.0,
            "seed = 1e308 is invalid: it must be a whole number between 0 and 2^53"
        );
        let e = in_field(
            "tempering config",
            "nParticles",
            check_count("particles", 9.0, 10, 20),
        );
        assert_eq!(
            e.unwrap_err().0,
            "tempering config field 'nParticles': particles = 9 is invalid: it must be a whole number in [10, 20]"
        );
    }
}
