//! A canvas and its 2-D context, checked once per drawing and kept for it.
//!
//! Every canvas call goes through an import declared `catch`: a canvas whose `getContext`
//! or `width` throws, a context whose methods were replaced by throwing ones, or a context
//! that refuses an argument comes back as a [`WidgetError`] and never as an exception
//! unwinding through Rust. [`Canvas2d::from_js`] checks the element (an
//! `HTMLCanvasElement`, in a page: a Worker or Node has none), reads its size once
//! (within [`MAX_CANVAS_SIDE`] and [`MAX_CANVAS_PIXELS`]) and its context once; the
//! drawing then touches only that context.

use wasm_bindgen::prelude::*;
use wasm_bindgen::{Clamped, JsCast};

use crate::error::{WidgetError, WidgetResult};
use crate::js::{describe_exception, kind};
use crate::limits::{MAX_CANVAS_PIXELS, MAX_CANVAS_SIDE};

#[wasm_bindgen]
extern "C" {
    /// `HTMLCanvasElement` (the page's only; a Worker or Node has no such constructor, and
    /// the `instanceof` check, which wasm-bindgen's glue wraps in `try`, then answers false).
    #[wasm_bindgen(js_name = HTMLCanvasElement)]
    pub type HtmlCanvas;

    #[wasm_bindgen(method, catch, js_name = getContext)]
    fn get_context(this: &HtmlCanvas, kind: &str) -> Result<JsValue, JsValue>;

    #[wasm_bindgen(method, getter, catch)]
    fn width(this: &HtmlCanvas) -> Result<JsValue, JsValue>;

    #[wasm_bindgen(method, getter, catch)]
    fn height(this: &HtmlCanvas) -> Result<JsValue, JsValue>;

    /// `CanvasRenderingContext2D`.
    #[wasm_bindgen(js_name = CanvasRenderingContext2D)]
    #[derive(Clone)]
    pub type Context2d;

    #[wasm_bindgen(method, setter = fillStyle, catch)]
    fn set_fill_style(this: &Context2d, value: &str) -> Result<(), JsValue>;
    #[wasm_bindgen(method, setter = strokeStyle, catch)]
    fn set_stroke_style(this: &Context2d, value: &str) -> Result<(), JsValue>;
    #[wasm_bindgen(method, setter = lineWidth, catch)]
    fn set_line_width(this: &Context2d, value: f64) -> Result<(), JsValue>;
    #[wasm_bindgen(method, setter = font, catch)]
    fn set_font(this: &Context2d, value: &str) -> Result<(), JsValue>;
    #[wasm_bindgen(method, setter = textAlign, catch)]
    fn set_text_align(this: &Context2d, value: &str) -> Result<(), JsValue>;
    #[wasm_bindgen(method, setter = textBaseline, catch)]
    fn set_text_baseline(this: &Context2d, value: &str) -> Result<(), JsValue>;

    #[wasm_bindgen(method, catch, js_name = fillRect)]
    fn fill_rect(this: &Context2d, x: f64, y: f64, w: f64, h: f64) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch, js_name = strokeRect)]
    fn stroke_rect(this: &Context2d, x: f64, y: f64, w: f64, h: f64) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch)]
    fn rect(this: &Context2d, x: f64, y: f64, w: f64, h: f64) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch, js_name = beginPath)]
    fn begin_path(this: &Context2d) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch, js_name = closePath)]
    fn close_path(this: &Context2d) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch, js_name = moveTo)]
    fn move_to(this: &Context2d, x: f64, y: f64) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch, js_name = lineTo)]
    fn line_to(this: &Context2d, x: f64, y: f64) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch)]
    fn arc(this: &Context2d, x: f64, y: f64, r: f64, start: f64, end: f64) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch)]
    fn stroke(this: &Context2d) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch)]
    fn fill(this: &Context2d) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch, js_name = fillText)]
    fn fill_text(this: &Context2d, text: &str, x: f64, y: f64) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch)]
    fn save(this: &Context2d) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch)]
    fn restore(this: &Context2d) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch)]
    fn translate(this: &Context2d, x: f64, y: f64) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch)]
    fn rotate(this: &Context2d, angle: f64) -> Result<(), JsValue>;
    #[wasm_bindgen(method, catch, js_name = measureText)]
    fn measure_text(this: &Context2d, text: &str) -> Result<TextMetrics, JsValue>;

    #[wasm_bindgen(method, catch, js_name = drawImage)]
    fn draw_image(this: &Context2d, image: &Offscreen, x: f64, y: f64) -> Result<(), JsValue>;

    /// `OffscreenCanvas`: the scratch surface an image of pixels is put on before it is
    /// drawn, blended, onto a canvas (putImageData itself replaces the pixels under it).
    #[wasm_bindgen(js_name = OffscreenCanvas)]
    type Offscreen;
    #[wasm_bindgen(constructor, catch, js_class = OffscreenCanvas)]
    fn new(width: u32, height: u32) -> Result<Offscreen, JsValue>;
    #[wasm_bindgen(method, catch, js_name = getContext)]
    fn get_context(this: &Offscreen, kind: &str) -> Result<JsValue, JsValue>;

    /// `OffscreenCanvasRenderingContext2D`.
    #[wasm_bindgen(js_name = OffscreenCanvasRenderingContext2D)]
    type OffscreenContext2d;
    #[wasm_bindgen(method, catch, js_name = putImageData)]
    fn put_image_data(
        this: &OffscreenContext2d,
        image: &ImageData,
        x: f64,
        y: f64,
    ) -> Result<(), JsValue>;

    /// `ImageData`, over a copy of the pixels handed to it.
    type ImageData;
    #[wasm_bindgen(constructor, catch, js_class = ImageData)]
    fn new(data: Clamped<&[u8]>, width: u32, height: u32) -> Result<ImageData, JsValue>;

    /// What `measureText` answers.
    type TextMetrics;

    #[wasm_bindgen(method, getter, catch, js_name = width)]
    fn metrics_width(this: &TextMetrics) -> Result<JsValue, JsValue>;
    #[wasm_bindgen(method, getter, catch, js_name = fontBoundingBoxAscent)]
    fn font_ascent(this: &TextMetrics) -> Result<JsValue, JsValue>;
    #[wasm_bindgen(method, getter, catch, js_name = fontBoundingBoxDescent)]
    fn font_descent(this: &TextMetrics) -> Result<JsValue, JsValue>;
}

/// A canvas's 2-D context and backing-store size, read once.
#[derive(Clone)]
pub struct Canvas2d {
    ctx: Context2d,
    width: u32,
    height: u32,
}

impl std::fmt::Debug for Canvas2d {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Canvas2d({}x{})", self.width, self.height)
    }
}

/// A canvas call that threw, as a message.
fn failed(call: &str, e: JsValue) -> WidgetError {
    WidgetError::new(format!(
        "drawing failed: the canvas's {call} threw ({})",
        describe_exception(&e)
    ))
}

/// A canvas side from JavaScript: a whole number of device pixels in [0, MAX_CANVAS_SIDE].
fn side(what: &str, dim: &str, value: Result<JsValue, JsValue>) -> WidgetResult<u32> {
    let value = value.map_err(|e| {
        WidgetError::new(format!(
            "{what}: reading its {dim} threw ({})",
            describe_exception(&e)
        ))
    })?;
    let n = value.as_f64().ok_or_else(|| {
        WidgetError::new(format!(
            "{what}: its {dim} must be a number (got {})",
            kind(&value)
        ))
    })?;
    if !(0.0..=MAX_CANVAS_SIDE as f64).contains(&n) || n.fract() != 0.0 {
        return Err(WidgetError::new(format!(
            "{what}: its {dim} = {n} is out of range; a canvas may be at most {MAX_CANVAS_SIDE} device pixels wide or tall"
        )));
    }
    Ok(n as u32)
}

impl Canvas2d {
    /// Checks `value` as the canvas argument `what`: an `HTMLCanvasElement` with a
    /// non-empty backing store within the limits and a 2-D context.
    pub fn from_js(what: &str, value: &JsValue) -> WidgetResult<Canvas2d> {
        let canvas = value.dyn_ref::<HtmlCanvas>().ok_or_else(|| {
            WidgetError::new(format!(
                "{what} must be a <canvas> element (got {})",
                kind(value)
            ))
        })?;
        let width = side(what, "width", canvas.width())?;
        let height = side(what, "height", canvas.height())?;
        if width == 0 || height == 0 {
            return Err(WidgetError::new(format!("{what} has zero size")));
        }
        if width as u64 * height as u64 > MAX_CANVAS_PIXELS {
            return Err(WidgetError::new(format!(
                "{what} is {width}x{height} device pixels; at most {MAX_CANVAS_PIXELS} pixels are drawn"
            )));
        }
        let ctx = canvas.get_context("2d").map_err(|e| {
            WidgetError::new(format!(
                "{what}: its getContext threw ({})",
                describe_exception(&e)
            ))
        })?;
        let ctx = ctx
            .dyn_into::<Context2d>()
            .map_err(|_| WidgetError::new(format!("{what} has no 2-D context")))?;
        Ok(Canvas2d { ctx, width, height })
    }

    /// Backing-store width in device pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Backing-store height in device pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Draws `rgba` (`width` x `height` pixels, row-major, not premultiplied) with its
    /// top-left pixel at (x, y), blended over the canvas as a fill would be.
    pub fn draw_rgba(
        &self,
        x: f64,
        y: f64,
        width: u32,
        height: u32,
        rgba: &[u8],
    ) -> WidgetResult<()> {
        let image =
            ImageData::new(Clamped(rgba), width, height).map_err(|e| failed("ImageData", e))?;
        let scratch = Offscreen::new(width, height).map_err(|e| failed("OffscreenCanvas", e))?;
        let ctx = scratch
            .get_context("2d")
            .map_err(|e| failed("OffscreenCanvas getContext", e))?
            .dyn_into::<OffscreenContext2d>()
            .map_err(|_| {
                WidgetError::new("drawing failed: an OffscreenCanvas has no 2-D context")
            })?;
        ctx.put_image_data(&image, 0.0, 0.0)
            .map_err(|e| failed("putImageData", e))?;
        self.ctx
            .draw_image(&scratch, x, y)
            .map_err(|e| failed("drawImage", e))
    }

    /// Sets the fill colour (a CSS colour).
    pub fn fill_style(&self, css: &str) -> WidgetResult<()> {
        self.ctx
            .set_fill_style(css)
            .map_err(|e| failed("fillStyle", e))
    }

    /// Sets the stroke colour (a CSS colour).
    pub fn stroke_style(&self, css: &str) -> WidgetResult<()> {
        self.ctx
            .set_stroke_style(css)
            .map_err(|e| failed("strokeStyle", e))
    }

    /// Sets the line width (pixels).
    pub fn line_width(&self, w: f64) -> WidgetResult<()> {
        self.ctx
            .set_line_width(w)
            .map_err(|e| failed("lineWidth", e))
    }

    /// Sets the font (a CSS font string).
    pub fn font(&self, css: &str) -> WidgetResult<()> {
        self.ctx.set_font(css).map_err(|e| failed("font", e))
    }

    /// Sets the text alignment and baseline.
    pub fn text_anchor(&self, align: &str, baseline: &str) -> WidgetResult<()> {
        self.ctx
            .set_text_align(align)
            .map_err(|e| failed("textAlign", e))?;
        self.ctx
            .set_text_baseline(baseline)
            .map_err(|e| failed("textBaseline", e))
    }

    /// Fills a rectangle.
    pub fn fill_rect(&self, x: f64, y: f64, w: f64, h: f64) -> WidgetResult<()> {
        self.ctx
            .fill_rect(x, y, w, h)
            .map_err(|e| failed("fillRect", e))
    }

    /// Strokes a rectangle.
    pub fn stroke_rect(&self, x: f64, y: f64, w: f64, h: f64) -> WidgetResult<()> {
        self.ctx
            .stroke_rect(x, y, w, h)
            .map_err(|e| failed("strokeRect", e))
    }

    /// Adds a rectangle to the path.
    pub fn rect(&self, x: f64, y: f64, w: f64, h: f64) -> WidgetResult<()> {
        self.ctx.rect(x, y, w, h).map_err(|e| failed("rect", e))
    }

    /// Starts a new path.
    pub fn begin_path(&self) -> WidgetResult<()> {
        self.ctx.begin_path().map_err(|e| failed("beginPath", e))
    }

    /// Closes the current sub-path.
    pub fn close_path(&self) -> WidgetResult<()> {
        self.ctx.close_path().map_err(|e| failed("closePath", e))
    }

    /// Moves the pen.
    pub fn move_to(&self, x: f64, y: f64) -> WidgetResult<()> {
        self.ctx.move_to(x, y).map_err(|e| failed("moveTo", e))
    }

    /// Adds a line to the path.
    pub fn line_to(&self, x: f64, y: f64) -> WidgetResult<()> {
        self.ctx.line_to(x, y).map_err(|e| failed("lineTo", e))
    }

    /// Adds an arc to the path.
    pub fn arc(&self, x: f64, y: f64, r: f64, start: f64, end: f64) -> WidgetResult<()> {
        self.ctx
            .arc(x, y, r, start, end)
            .map_err(|e| failed("arc", e))
    }

    /// Strokes the path.
    pub fn stroke(&self) -> WidgetResult<()> {
        self.ctx.stroke().map_err(|e| failed("stroke", e))
    }

    /// Fills the path.
    pub fn fill(&self) -> WidgetResult<()> {
        self.ctx.fill().map_err(|e| failed("fill", e))
    }

    /// Draws text at a point.
    pub fn fill_text(&self, text: &str, x: f64, y: f64) -> WidgetResult<()> {
        self.ctx
            .fill_text(text, x, y)
            .map_err(|e| failed("fillText", e))
    }

    /// Saves the context's state.
    pub fn save(&self) -> WidgetResult<()> {
        self.ctx.save().map_err(|e| failed("save", e))
    }

    /// Restores the context's state.
    pub fn restore(&self) -> WidgetResult<()> {
        self.ctx.restore().map_err(|e| failed("restore", e))
    }

    /// Moves the origin.
    pub fn translate(&self, x: f64, y: f64) -> WidgetResult<()> {
        self.ctx.translate(x, y).map_err(|e| failed("translate", e))
    }

    /// Rotates the axes (radians).
    pub fn rotate(&self, angle: f64) -> WidgetResult<()> {
        self.ctx.rotate(angle).map_err(|e| failed("rotate", e))
    }

    /// The advance width of `text` and its font's box height (ascent plus descent; NaN
    /// where the browser reports no font box), in the font set last.
    pub fn measure(&self, text: &str) -> WidgetResult<(f64, f64)> {
        let m = self
            .ctx
            .measure_text(text)
            .map_err(|e| failed("measureText", e))?;
        let number = |v: Result<JsValue, JsValue>| v.ok().and_then(|v| v.as_f64());
        let width = number(m.metrics_width()).unwrap_or(f64::NAN);
        let height = match (number(m.font_ascent()), number(m.font_descent())) {
            (Some(a), Some(d)) => a + d,
            _ => f64::NAN,
        };
        Ok((width, height))
    }
}
