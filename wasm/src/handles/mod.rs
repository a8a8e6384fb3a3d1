//! The functions JavaScript sees.
//!
//! Every export takes plain `JsValue`s and returns `Result<_, JsError>`: each argument is
//! read by [`crate::js`] (catching reads, no coercion, sizes checked before copying), so a
//! wrong type is a message naming the argument and no JavaScript exception ever unwinds
//! through a Rust frame. A widget's state lives in a [`crate::registry::Registry`] table per
//! kind and JavaScript holds its handle, a number: `trainerNew(config)` answers one,
//! `trainerStep(h, epochs)` looks it up, `trainerFree(h)` drops it, and a freed or forged
//! handle is an error. `web/lib/handles.mjs` wraps these functions in the classes the
//! elements use (`FilterTrainer`, `TemperingLab`, `ClinicView`, `Clinic`, `SeedSpread`,
//! `Grader`).
//!
//! Each module build.sh makes is a set of whole submodules, each gated once below: the
//! page's (feature `page`: the trainer, the Tempering Lab and all the drawing), the
//! Clinic's worker's (`clinic`: its state and computation), the grade Worker's (`grade`)
//! and the determinism check's (`report-json`). Every module has the functions here.

use wasm_bindgen::prelude::*;

#[cfg(feature = "clinic")]
mod clinic;
#[cfg(any(feature = "page", feature = "clinic"))]
mod clinic_rows;
#[cfg(feature = "grade")]
mod grade;
#[cfg(feature = "page")]
mod page;
#[cfg(feature = "report-json")]
mod report_json;
#[cfg(all(test, target_arch = "wasm32", feature = "page", feature = "clinic"))]
mod tests;

/// What every export returns.
pub(crate) type JsResult<T> = Result<T, JsError>;

/// A result passed to JavaScript as a plain object (JSON-compatible: maps as objects).
pub(crate) fn to_js<T: serde::Serialize>(value: &T) -> JsResult<JsValue> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&format!("could not pass the result to JavaScript: {e}")))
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
pub fn widget_constants() -> JsResult<JsValue> {
    to_js(&crate::constants::widget_constants())
}

/// A fresh seed from the browser's entropy (the widgets' "new seed" buttons), as a whole
/// number below 2^32.
#[wasm_bindgen(js_name = newSeed)]
pub fn new_seed() -> JsResult<f64> {
    Ok(crate::seed::new_seed()? as f64)
}

/// The seed of the chapter's table (the clinic example's default).
#[wasm_bindgen(js_name = bookSeed)]
pub fn book_seed() -> f64 {
    inloop_lab::BOOK_SEED as f64
}

/// The limits every call is held to (the README's "Limits" table), for the page's slicing
/// and for tests: `{maxIdChars, maxWeightsBytes, maxPageHidden, ...}`.
#[wasm_bindgen]
pub fn limits() -> JsResult<JsValue> {
    to_js(&crate::limits::Limits::current())
}

/// The kinds of object this build's handles make: each gated module's list, under the same
/// feature as its `mod` line above.
const KINDS: &[&[&str]] = &[
    #[cfg(feature = "page")]
    page::KINDS,
    #[cfg(feature = "clinic")]
    clinic::KINDS,
    #[cfg(feature = "grade")]
    grade::KINDS,
];

/// How many objects of each kind this module can make are alive, `{FilterTrainer: 0,
/// TemperingLab: 1, ...}`: every kind named, 0 when none is alive, so a test of the
/// wrappers' `free` or of the fuzz harness (which must not grow them) can tell "none
/// alive" from "wrong name".
#[wasm_bindgen(js_name = liveHandles)]
pub fn live_handles() -> JsResult<JsValue> {
    let out = js_sys::Object::new();
    for &kind in KINDS.iter().copied().flatten() {
        let n = crate::registry::alive(kind);
        // A fresh plain object: setting a property runs no caller code and cannot throw.
        let _ = js_sys::Reflect::set(&out, &JsValue::from_str(kind), &JsValue::from(n as f64));
    }
    Ok(out.into())
}
