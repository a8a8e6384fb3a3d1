//! The functions JavaScript sees.
//!
//! Every export takes plain `JsValue`s and returns `Result<_, JsError>`: each argument is
//! read by [`crate::js`] (catching reads, no coercion, sizes checked before copying), so a
//! wrong type is a message naming the argument and no JavaScript exception ever unwinds
//! through a Rust frame. A widget's state lives in a [`Registry`] table per kind and
//! JavaScript holds its handle, a number: `trainerNew(config)` answers one, `trainerStep(h,
//! epochs)` looks it up, `trainerFree(h)` drops it, and a freed or forged handle is an
//! error. `web/lib/handles.mjs` wraps these functions in the classes the elements use
//! (`FilterTrainer`, `TemperingLab`, `ClinicView`, `Clinic`, `SeedSpread`, `Grader`).
//!
//! The page's module (feature `page`) exports the trainer's, the Tempering Lab's and the
//! Clinic's drawing (`page`, `clinic_view`); the Clinic's worker module (feature `clinic`)
//! the Clinic's state and computation (`clinic`); both the functions here.

use wasm_bindgen::prelude::*;

#[cfg(feature = "page")]
use crate::canvas::Canvas2d;
#[cfg(feature = "page")]
use crate::error::WidgetError;
#[cfg(any(feature = "page", feature = "clinic", feature = "grade"))]
use crate::error::WidgetResult;
use crate::js;
#[cfg(any(feature = "page", feature = "clinic", feature = "grade"))]
use crate::registry::Registry;

#[cfg(feature = "clinic")]
mod clinic;
#[cfg(feature = "page")]
mod clinic_view;
#[cfg(feature = "page")]
mod page;

#[cfg(feature = "report-json")]
pub use clinic::{clinic_json, clinic_json_seeds};

/// What every export returns.
pub(crate) type JsResult<T> = Result<T, JsError>;

/// A result passed to JavaScript as a plain object (JSON-compatible: maps as objects).
pub(crate) fn to_js<T: serde::Serialize>(value: &T) -> JsResult<JsValue> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&format!("could not pass the result to JavaScript: {e}")))
}

/// The handle argument of a call on a `what` (a number; the registry checks the rest).
#[cfg(any(feature = "page", feature = "clinic", feature = "grade"))]
pub(crate) fn handle(what: &str, value: &JsValue) -> WidgetResult<f64> {
    js::number(&format!("the {what} handle"), value)
}

/// Runs `f` on the object `handle` names in `table` (the thread-local registry of its kind).
#[cfg(any(feature = "page", feature = "clinic", feature = "grade"))]
pub(crate) fn with<T: 'static, R>(
    table: &'static std::thread::LocalKey<Registry<T>>,
    handle_value: &JsValue,
    f: impl FnOnce(&mut T) -> WidgetResult<R>,
) -> WidgetResult<R> {
    table.with(|t| {
        let h = handle(t.what(), handle_value)?;
        t.with(h, f)
    })
}

/// Adds `item` to `table`; its handle.
#[cfg(any(feature = "page", feature = "clinic", feature = "grade"))]
pub(crate) fn insert<T: 'static>(
    table: &'static std::thread::LocalKey<Registry<T>>,
    item: T,
) -> WidgetResult<f64> {
    table.with(|t| t.insert(item))
}

/// Drops the object `handle` names in `table`.
#[cfg(any(feature = "page", feature = "clinic", feature = "grade"))]
pub(crate) fn free<T: 'static>(
    table: &'static std::thread::LocalKey<Registry<T>>,
    handle_value: &JsValue,
) -> WidgetResult<()> {
    table.with(|t| {
        let h = handle(t.what(), handle_value)?;
        t.remove(h)
    })
}

/// A device pixel ratio argument the drawing accepts, or a message naming it.
#[cfg(feature = "page")]
pub(crate) fn dpr_arg(value: &JsValue) -> WidgetResult<f64> {
    let dpr = js::number("devicePixelRatio", value)?;
    if dpr.is_finite() && (0.25..=8.0).contains(&dpr) {
        Ok(dpr)
    } else {
        Err(WidgetError::new(format!(
            "devicePixelRatio = {} is out of range; it must lie in [0.25, 8]",
            crate::error::Short(dpr)
        )))
    }
}

/// The drawing arguments every draw call ends with: canvases first, then the device pixel
/// ratio and the theme, all checked before any state is borrowed.
#[cfg(feature = "page")]
pub(crate) fn draw_args(dpr: &JsValue, dark: &JsValue) -> WidgetResult<(f64, bool)> {
    Ok((dpr_arg(dpr)?, js::boolean("dark", dark)?))
}

/// A canvas argument, checked once (see [`Canvas2d::from_js`]).
#[cfg(feature = "page")]
pub(crate) fn canvas_arg(what: &str, value: &JsValue) -> WidgetResult<Canvas2d> {
    Canvas2d::from_js(what, value)
}

/// What an SVG export draws at: its size in backing pixels (the canvas's, at `dpr`), in CSS
/// pixels (the SVG's `width` and `height`), the canvas that measures its text, the ratio and
/// the theme.
#[cfg(feature = "page")]
pub(crate) struct SvgArgs {
    size: (u32, u32),
    css: (f64, f64),
    measure: Option<Canvas2d>,
    dpr: f64,
    dark: bool,
}

/// The arguments every SVG export ends with (`measure, cssWidth, cssHeight, dpr, dark`),
/// checked before any state is borrowed: `measure` is the panel's canvas (its `measureText`
/// sizes the labels as on the page) or `null` (the fixed-metric estimate); the size is held
/// to the canvas limits.
#[cfg(feature = "page")]
pub(crate) fn svg_args(
    measure: &JsValue,
    css_width: &JsValue,
    css_height: &JsValue,
    dpr: &JsValue,
    dark: &JsValue,
) -> WidgetResult<SvgArgs> {
    use crate::limits::{MAX_CANVAS_PIXELS, MAX_CANVAS_SIDE};
    let measure = if measure.is_null() || measure.is_undefined() {
        None
    } else {
        Some(Canvas2d::from_js("the measuring canvas", measure)?)
    };
    let (dpr, dark) = draw_args(dpr, dark)?;
    let side = |what: &str, value: &JsValue| -> WidgetResult<(f64, u32)> {
        let css = js::number(what, value)?;
        let px = (css * dpr).round();
        if !(css.is_finite() && css > 0.0 && px >= 1.0 && px <= MAX_CANVAS_SIDE as f64) {
            return Err(WidgetError::new(format!(
                "{what} = {} is out of range: at devicePixelRatio {dpr} the SVG must be 1 to {MAX_CANVAS_SIDE} pixels a side",
                crate::error::Short(css)
            )));
        }
        Ok((css, px as u32))
    };
    let (cw, w) = side("cssWidth", css_width)?;
    let (ch, h) = side("cssHeight", css_height)?;
    if w as u64 * h as u64 > MAX_CANVAS_PIXELS {
        return Err(WidgetError::new(format!(
            "an SVG of {w}x{h} pixels is too large; at most {MAX_CANVAS_PIXELS} pixels are drawn"
        )));
    }
    Ok(SvgArgs {
        size: (w, h),
        css: (cw, ch),
        measure,
        dpr,
        dark,
    })
}

/// The SVG document `draw` writes through plotters' SVG backend at `args`: the drawing in
/// backing pixels (`viewBox`, the canvas's own coordinates), shown at the CSS size.
#[cfg(feature = "page")]
pub(crate) fn svg_document(
    args: &SvgArgs,
    draw: impl FnOnce(crate::backend::PageBackend<'_>, f64, bool) -> WidgetResult<()>,
) -> WidgetResult<String> {
    use crate::backend::{PageBackend, SvgBackend};
    let mut out = String::new();
    let (w, h) = args.size;
    draw(
        PageBackend::Svg(SvgBackend::new(&mut out, args.size, args.measure.clone())),
        args.dpr,
        args.dark,
    )?;
    // plotters-svg opens with `<svg width="W" height="H" viewBox="0 0 W H" ...>`: the size
    // becomes the CSS one, the viewBox stays.
    let head = format!("<svg width=\"{w}\" height=\"{h}\" ");
    let rest = out
        .strip_prefix(&head)
        .ok_or_else(|| WidgetError::new("the SVG backend wrote an unexpected header"))?;
    Ok(format!(
        "<svg width=\"{}\" height=\"{}\" {rest}",
        args.css.0, args.css.1
    ))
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
#[wasm_bindgen(js_name = drawSeed)]
pub fn draw_seed() -> JsResult<f64> {
    Ok(crate::seed::draw_seed()? as f64)
}

/// The seed of the chapter's table (the clinic example's default).
#[wasm_bindgen(js_name = bookSeed)]
pub fn book_seed() -> f64 {
    inloop_lab::BOOK_SEED as f64
}

/// Every row of the clinic table in its order: `{id, label, short_label}` (the page builds
/// its buttons before its worker has a scene).
#[cfg(any(feature = "page", feature = "clinic"))]
#[wasm_bindgen(js_name = clinicRowNames)]
pub fn clinic_row_names() -> JsResult<JsValue> {
    to_js(&crate::clinic::row_names())
}

/// The limits every call is held to (the README's "Limits" table), for the page's slicing
/// and for tests: `{maxIdChars, maxWeightsBytes, maxPageHidden, ...}`.
#[wasm_bindgen]
pub fn limits() -> JsResult<JsValue> {
    to_js(&crate::limits::Limits::current())
}

/// How many objects of each kind are alive, `{FilterTrainer, TemperingLab, ...}` (a test
/// of the wrappers' `free`, and of the fuzz harness, which must not grow them).
#[wasm_bindgen(js_name = liveHandles)]
pub fn live_handles() -> JsResult<JsValue> {
    #[allow(unused_mut)]
    let mut live: Vec<(&'static str, usize)> = Vec::new();
    #[cfg(feature = "page")]
    live.extend(page::live());
    #[cfg(feature = "page")]
    live.extend(clinic_view::live());
    #[cfg(feature = "clinic")]
    live.extend(clinic::live());
    #[cfg(feature = "grade")]
    live.extend(crate::grade::live());
    let out = js_sys::Object::new();
    for (kind, n) in live {
        // A fresh plain object: setting a property runs no caller code and cannot throw.
        let _ = js_sys::Reflect::set(&out, &JsValue::from_str(kind), &JsValue::from(n as f64));
    }
    Ok(out.into())
}

#[cfg(all(test, target_arch = "wasm32", feature = "page", feature = "clinic"))]
mod tests;
