//! The classes and functions JavaScript sees.
//!
//! Each handle owns one view model; methods validate, delegate, and convert a
//! [`WidgetError`] into a `JsError` carrying its message (by `?`:
//! `JsError` takes any error type). The page's module (feature `page`) exports the
//! trainer's and the Tempering Lab's handles (`page`) and the Clinic's drawing
//! (`clinic_view`); the Clinic's worker module (feature `clinic`) the Clinic's state and
//! computation (`clinic`); both export the functions here.

use wasm_bindgen::prelude::*;

#[cfg(any(feature = "page", feature = "clinic"))]
use crate::error::{WidgetError, WidgetResult};

#[cfg(feature = "clinic")]
mod clinic;
#[cfg(feature = "page")]
mod clinic_view;
#[cfg(feature = "page")]
mod page;

#[cfg(feature = "report-json")]
pub use clinic::{clinic_json, clinic_json_seeds};
#[cfg(feature = "clinic")]
pub use clinic::{Clinic, SeedSpread};
#[cfg(feature = "page")]
pub use clinic_view::ClinicView;
#[cfg(feature = "page")]
pub use page::{FilterTrainer, TemperingHandle};

pub(crate) fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&format!("could not pass the result to JavaScript: {e}")))
}

#[cfg(feature = "page")]
pub(crate) fn from_js<T: serde::de::DeserializeOwned + Default>(value: JsValue) -> WidgetResult<T> {
    if value.is_undefined() || value.is_null() {
        return Ok(T::default());
    }
    serde_wasm_bindgen::from_value(value)
        .map_err(|e| WidgetError::new(format!("invalid configuration: {e}")))
}

/// A string argument from JavaScript, refused with a message if it is anything else (a
/// number or an object where a string belongs never reaches the glue's string copy).
#[cfg(any(feature = "page", feature = "clinic"))]
pub(crate) fn string_arg(what: &str, value: &JsValue) -> WidgetResult<String> {
    value.as_string().ok_or_else(|| {
        WidgetError::new(format!(
            "{what} must be a string (got {})",
            value.js_typeof().as_string().unwrap_or_default()
        ))
    })
}

/// A device pixel ratio the drawing accepts, or a message naming it.
#[cfg(feature = "page")]
pub(crate) fn check_dpr(dpr: f64) -> WidgetResult<f64> {
    if dpr.is_finite() && (0.25..=8.0).contains(&dpr) {
        Ok(dpr)
    } else {
        Err(WidgetError::new(format!(
            "devicePixelRatio = {dpr} is out of range; it must lie in [0.25, 8]"
        )))
    }
}

/// Installs the panic hook, so a bug (never bad input) is logged to the console
/// with its message instead of an opaque `unreachable`.
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// The widgets' ranges, defaults and model constants, so the page's JavaScript holds none
/// of its own (see [`crate::constants`]).
#[wasm_bindgen(js_name = widgetConstants)]
pub fn widget_constants() -> Result<JsValue, JsError> {
    to_js(&crate::constants::widget_constants())
}

/// A fresh seed from the browser's entropy (the widgets' "new seed" buttons), as a whole
/// number below 2^32.
#[wasm_bindgen(js_name = drawSeed)]
pub fn draw_seed() -> Result<f64, JsError> {
    Ok(crate::seed::draw_seed()? as f64)
}

/// The seed of the chapter's table (the clinic example's default).
#[wasm_bindgen(js_name = bookSeed)]
pub fn book_seed() -> f64 {
    inloop_lab::BOOK_SEED as f64
}
