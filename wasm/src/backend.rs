//! plotters' canvas backend, measuring text with the canvas itself.
//!
//! plotters sizes a label by appending a `<span>` to the document and reading its
//! `offsetHeight`: every label of every redraw forces the browser to lay out the whole
//! page, which on a phone costs more than the chart. [`TextCanvas`] passes every drawing
//! call to `plotters_canvas::CanvasBackend` unchanged and answers the size of a text from
//! the 2-D context's `measureText` in the font `draw_text` will use, so a redraw touches
//! nothing but its canvas.

use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};
use plotters_canvas::CanvasBackend;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

/// The canvas backend's error (its type is not exported by name).
type CanvasError = <CanvasBackend as DrawingBackend>::ErrorType;

/// Height of a line of text in font sizes when the browser reports no font box.
const LINE_HEIGHT: f64 = 1.2;

/// [`CanvasBackend`] with text measured by the canvas (see the module's documentation).
pub struct TextCanvas {
    inner: CanvasBackend,
    context: CanvasRenderingContext2d,
}

impl TextCanvas {
    /// The backend over `canvas`, or `None` if it has no 2-D context.
    pub fn new(canvas: &HtmlCanvasElement) -> Option<TextCanvas> {
        let context = canvas.get_context("2d").ok()??.dyn_into().ok()?;
        let inner = CanvasBackend::with_canvas_object(canvas.clone())?;
        Some(TextCanvas { inner, context })
    }
}

impl DrawingBackend for TextCanvas {
    type ErrorType = CanvasError;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.fill_polygon(vert, style)
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<CanvasError>> {
        self.inner.draw_text(text, style, pos)
    }

    /// The text's advance width and its font's line height, in backing pixels, in the
    /// font string `CanvasBackend::draw_text` sets.
    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<CanvasError>> {
        let size = style.size();
        self.context.set_font(&format!(
            "{} {}px {}",
            style.style().as_str(),
            size,
            style.family().as_str()
        ));
        let (width, height) = match self.context.measure_text(text) {
            Ok(m) => {
                let box_height = m.font_bounding_box_ascent() + m.font_bounding_box_descent();
                let height = if box_height.is_finite() && box_height > 0.0 {
                    box_height
                } else {
                    LINE_HEIGHT * size
                };
                (m.width(), height)
            }
            // A context that cannot measure (never seen in a browser): a wide guess.
            Err(_) => (0.6 * size * text.chars().count() as f64, LINE_HEIGHT * size),
        };
        Ok((width.ceil().max(0.0) as u32, height.ceil().max(0.0) as u32))
    }
}
