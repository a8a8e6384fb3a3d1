//! One error type for every function that takes data a user supplies.
//!
//! Bad input from a slider, a JSON file or the command line must become a message a
//! reader understands, never a panic: a panic in wasm kills every widget on the page.

use alloc::string::String;
use core::fmt;

/// What went wrong with an input, named so the message can say which input.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A collection that must hold at least one element was empty.
    Empty {
        /// Which input was empty.
        what: &'static str,
    },
    /// A value that must be a finite number was NaN or infinite.
    NonFinite {
        /// Which input held the bad value.
        what: &'static str,
    },
    /// A parameter lay outside the range where it means anything.
    OutOfRange {
        /// Which parameter.
        what: &'static str,
        /// The value supplied.
        value: f64,
        /// Smallest admissible value.
        min: f64,
        /// Largest admissible value.
        max: f64,
    },
    /// Two inputs that must agree in length (or a declared shape) did not.
    Shape {
        /// Which input had the wrong size.
        what: &'static str,
        /// The size it should have.
        expected: usize,
        /// The size it had.
        found: usize,
    },
    /// An input is malformed in a way the other variants do not describe.
    Invalid {
        /// Which input.
        what: &'static str,
        /// Why it was rejected.
        why: String,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Empty { what } => write!(f, "{what} is empty; at least one value is needed"),
            Error::NonFinite { what } => {
                write!(f, "{what} must be a finite number (got NaN or infinity)")
            }
            Error::OutOfRange {
                what,
                value,
                min,
                max,
            } => {
                write!(
                    f,
                    "{what} = {value} is out of range; it must lie in [{min}, {max}]"
                )
            }
            Error::Shape {
                what,
                expected,
                found,
            } => {
                write!(f, "{what} has {found} values where {expected} are needed")
            }
            Error::Invalid { what, why } => write!(f, "{what} is invalid: {why}"),
        }
    }
}

/// Result with the crate's [`Error`].
pub type Result<T> = core::result::Result<T, Error>;

/// Longest piece of a user's text quoted back in a message.
pub const QUOTE_MAX_CHARS: usize = 64;

/// `text` as a message may quote it: at most [`QUOTE_MAX_CHARS`] characters, then an
/// ellipsis and the full length, so a huge input is never echoed whole.
pub fn clip(text: &str) -> String {
    match text.char_indices().nth(QUOTE_MAX_CHARS) {
        None => String::from(text),
        Some((end, _)) => alloc::format!("{}… ({} characters)", &text[..end], text.chars().count()),
    }
}

/// Rejects NaN and infinities.
pub fn check_finite(what: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { what })
    }
}

/// Rejects a value outside `[min, max]` (and any non-finite value).
pub fn check_range(what: &'static str, value: f64, min: f64, max: f64) -> Result<f64> {
    check_finite(what, value)?;
    if value < min || value > max {
        Err(Error::OutOfRange {
            what,
            value,
            min,
            max,
        })
    } else {
        Ok(value)
    }
}

/// Rejects an empty slice and any non-finite element in it.
pub fn check_all_finite(what: &'static str, values: &[f64]) -> Result<()> {
    if values.is_empty() {
        return Err(Error::Empty { what });
    }
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite { what })
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use alloc::string::ToString;

    #[test]
    fn messages_name_the_input() {
        let e = check_range("sigma_hit", -1.0, 0.001, 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "sigma_hit = -1 is out of range; it must lie in [0.001, 1]"
        );
        let e = check_all_finite("ranges", &[1.0, f64::NAN]).unwrap_err();
        assert!(e.to_string().starts_with("ranges must be a finite number"));
        assert_eq!(
            check_all_finite("ranges", &[]),
            Err(Error::Empty { what: "ranges" })
        );
    }

    #[test]
    fn long_text_is_clipped_in_messages() {
        assert_eq!(clip("em"), "em");
        let c = clip(&"x".repeat(10_000));
        assert!(c.starts_with(&"x".repeat(QUOTE_MAX_CHARS)), "{c}");
        assert!(c.ends_with("… (10000 characters)"), "{c}");
        // Multi-byte characters are cut on a character boundary.
        let c = clip(&"é".repeat(100));
        assert_eq!(c.chars().filter(|&ch| ch == 'é').count(), QUOTE_MAX_CHARS);
    }
}
