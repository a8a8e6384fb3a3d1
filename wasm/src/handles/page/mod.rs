//! The page's module (feature `page`): the trainer's and the Tempering Lab's handles, the
//! Clinic's drawing and a graded row's, with the drawing arguments they all check. The
//! page's module holds all the plotting; the workers' modules none.

use wasm_bindgen::prelude::*;

use crate::canvas::Canvas2d;
use crate::error::{WidgetError, WidgetResult};
use crate::js;

pub(crate) mod clinic_view;
pub(crate) mod grade_row;
pub(crate) mod tempering;
pub(crate) mod trainer;

/// The kinds of object this module's handles make (each table's name), which `liveHandles`
/// reports even when none is alive.
pub(crate) const KINDS: &[&str] = &["FilterTrainer", "TemperingLab", "ClinicView"];

/// An SVG request for a plot this widget does not have.
pub(crate) fn unknown_panel(name: &str, valid: &str) -> WidgetError {
    WidgetError::new(format!(
        "panel: no plot called '{name}'; this widget's plots are {valid}"
    ))
}

/// A device pixel ratio argument the drawing accepts, or a message naming it.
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
pub(crate) fn draw_args(dpr: &JsValue, dark: &JsValue) -> WidgetResult<(f64, bool)> {
    Ok((dpr_arg(dpr)?, js::boolean("dark", dark)?))
}

/// A canvas argument, checked once (see [`Canvas2d::from_js`]).
pub(crate) fn canvas_arg(what: &str, value: &JsValue) -> WidgetResult<Canvas2d> {
    Canvas2d::from_js(what, value)
}

/// What an SVG export draws at: its size in backing pixels (the canvas's, at `dpr`), in CSS
/// pixels (the SVG's `width` and `height`), the canvas that measures its text, the ratio and
/// the theme.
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
