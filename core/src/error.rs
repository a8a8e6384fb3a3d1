//! One error type for every function that takes data a user supplies.
//!
//! Bad input from a slider, a JSON file or the command line must become a message a
//! reader understands, never a panic: a panic in wasm kills every widget on the page.
//!
//! ## Design
//!
//! - **A message names the input.** Every variant carries `what`: the parameter, field or
//!   collection at fault, in the words a reader knows (`sigma_hit`, `weights file params`).
//!   `Display` is the message; there is no separate code to look up.
//! - **Where, not only what.** A long computation (a clinic row, a weights file, one
//!   scan of a log) wraps the error of the step that failed with [`Error::context`] or
//!   [`ResultExt::context`]: the message reads outermost first (`clinic row 'em': EM fit:
//!   ...`) and [`core::error::Error::source`] walks back to the root cause.
//! - **Plain data.** The type is `Clone + PartialEq`, so tests compare errors directly and
//!   a widget can keep the last one to show; it allocates only for a `why` or a context.
//! - **Open for growth.** The enum is `#[non_exhaustive]`: callers match the variants they
//!   care about and keep a catch-all, so a new kind of fault is not a breaking change.

use alloc::boxed::Box;
use alloc::string::String;
use core::fmt;

/// What went wrong with an input, named so the message can say which input.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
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
    /// An error from one step of a larger computation, with the step named.
    Context {
        /// Where it happened (`clinic row 'em'`, `weights file field 'max_range'`).
        context: String,
        /// The error the step returned.
        source: Box<Error>,
    },
}

impl Error {
    /// This error as the cause of a failure in `context` (see the module's design notes).
    pub fn context(self, context: impl Into<String>) -> Error {
        Error::Context {
            context: context.into(),
            source: Box::new(self),
        }
    }

    /// The innermost error, under every context.
    pub fn root(&self) -> &Error {
        match self {
            Error::Context { source, .. } => source.root(),
            other => other,
        }
    }

    /// The input the innermost error is about (`"sigma_hit"`, `"beam model weights"`), so a
    /// reader can point at the field of its file that holds it.
    pub fn what(&self) -> &'static str {
        match self.root() {
            Error::Empty { what }
            | Error::NonFinite { what }
            | Error::OutOfRange { what, .. }
            | Error::Shape { what, .. }
            | Error::Invalid { what, .. } => what,
            // root() never returns a context.
            Error::Context { source, .. } => source.what(),
        }
    }
}

/// Adds a context to the error of a [`Result`].
pub trait ResultExt<T> {
    /// On error, wraps it with `context` (computed only on the error path).
    fn context<C: Into<String>>(self, context: impl FnOnce() -> C) -> Result<T>;
}

impl<T> ResultExt<T> for Result<T> {
    fn context<C: Into<String>>(self, context: impl FnOnce() -> C) -> Result<T> {
        self.map_err(|e| e.context(context()))
    }
}

impl core::error::Error for Error {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            Error::Context { source, .. } => Some(source.as_ref()),
            _ => None,
        }
    }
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
                    "{what} = {} is out of range; it must lie in [{}, {}]",
                    Short(*value),
                    Short(*min),
                    Short(*max)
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
            Error::Context { context, source } => write!(f, "{context}: {source}"),
        }
    }
}

/// A number as a message prints it: the shortest digits that read back to it, in exponent
/// form outside [1e-6, 1e15), so that a refused 1e308 is five characters, not 309.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Short(pub f64);

impl fmt::Display for Short {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x.is_finite() && x != 0.0 && !(1e-6..1e15).contains(&x.abs()) {
            write!(f, "{x:e}")
        } else {
            write!(f, "{x}")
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
    fn contexts_read_outermost_first_and_keep_the_root() {
        let root = check_range("sigma_hit", 0.0, 0.001, 1.0).unwrap_err();
        let e: Result<()> = Err(root.clone());
        let e = e
            .context(|| "EM fit")
            .context(|| alloc::format!("clinic row '{}'", "em"))
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "clinic row 'em': EM fit: sigma_hit = 0 is out of range; it must lie in [0.001, 1]"
        );
        assert_eq!(e.root(), &root);
        let source = core::error::Error::source(&e).map(alloc::string::ToString::to_string);
        assert_eq!(
            source.as_deref(),
            Some("EM fit: sigma_hit = 0 is out of range; it must lie in [0.001, 1]")
        );
        assert!(core::error::Error::source(&root).is_none());
    }

    #[test]
    fn long_text_is_clipped_in_messages() {
        assert_eq!(clip("em"), "em");
        let c = clip(&"x".repeat(10_000));
        assert!(c.starts_with(&"x".repeat(QUOTE_MAX_CHARS)), "{c}");
        assert!(c.ends_with("… (10000 characters)"), "{c}");
    }

    #[test]
    fn numbers_in_messages_are_short_and_read_back() {
        for (x, text) in [
            (1e308, "1e308"),
            (-1e-300, "-1e-300"),
            (5e-324, "5e-324"),
            (0.05, "0.05"),
            (1500.0, "1500"),
            (0.0, "0"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            let shown = alloc::format!("{}", Short(x));
            assert_eq!(shown, text);
            if x.is_finite() {
                assert_eq!(shown.parse::<f64>().unwrap().to_bits(), x.to_bits());
            }
        }
        let e = check_range("learning rate", 1e308, 0.001, 0.5).unwrap_err();
        assert_eq!(
            alloc::format!("{e}"),
            "learning rate = 1e308 is out of range; it must lie in [0.001, 0.5]"
        );
        // Multi-byte characters are cut on a character boundary.
        let c = clip(&"é".repeat(100));
        assert_eq!(c.chars().filter(|&ch| ch == 'é').count(), QUOTE_MAX_CHARS);
    }
}
