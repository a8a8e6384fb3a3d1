//! plotters' drawing backends: a checked [`Canvas2d`], or plotters' own SVG backend
//! ([`SvgBackend`]), behind one [`PageBackend`] so every chart is drawn by the same code
//! for the page and for the SVG export.
//!
//! The drawing calls follow `plotters-canvas` 0.3 (MIT; the half-pixel shift of axis-aligned
//! lines, the text anchors and rotations), but every call goes through the catching
//! bindings of [`crate::canvas`], so a canvas that throws makes a drawing error and not an
//! exception through Rust, and the size is the one read when the canvas was checked. Text
//! is measured by the canvas's `measureText` in the font `draw_text` will use: plotters'
//! own measure appends a styled `<span>` to the document for every label (a page layout
//! each, refused under a strict Content-Security-Policy, and impossible in a Worker or
//! Node, which have no document).

use plotters::backend::SVGBackend;
use plotters_backend::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontFamily, FontStyle, FontTransform,
};

use crate::canvas::Canvas2d;
use crate::error::WidgetError;

/// Height of a line of text in font sizes when the browser reports no font box.
const LINE_HEIGHT: f64 = 1.2;

/// A failed canvas call (or SVG write), as plotters carries it.
#[derive(Debug)]
pub struct CanvasError(pub String);

impl std::fmt::Display for CanvasError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CanvasError {}

type Drawn = Result<(), DrawingErrorKind<CanvasError>>;

fn drawn(r: Result<(), WidgetError>) -> Drawn {
    r.map_err(|e| DrawingErrorKind::DrawingError(CanvasError(e.0)))
}

fn css(color: BackendColor) -> String {
    let (r, g, b) = color.rgb;
    format!("rgba({r},{g},{b},{})", color.alpha)
}

/// plotters' backend over a [`Canvas2d`].
pub struct CanvasBackend {
    canvas: Canvas2d,
}

impl CanvasBackend {
    /// The backend over a checked canvas.
    pub fn new(canvas: Canvas2d) -> CanvasBackend {
        CanvasBackend { canvas }
    }

    /// The canvas drawn on (the map panels paint it directly).
    pub fn canvas(&self) -> &Canvas2d {
        &self.canvas
    }

    fn line_style(&self, style: &impl BackendStyle) -> Result<(), WidgetError> {
        self.canvas.stroke_style(&css(style.color()))?;
        self.canvas.line_width(style.stroke_width() as f64)
    }

    fn font_css(style: &impl BackendTextStyle) -> String {
        format!(
            "{} {}px {}",
            style.style().as_str(),
            style.size(),
            style.family().as_str()
        )
    }
}

/// Moves an axis-aligned line by half a pixel so a 1-pixel stroke covers one pixel row.
fn fine_hor_ver_lines(from: BackendCoord, end: BackendCoord) -> ((f64, f64), (f64, f64)) {
    let mut from = (from.0 as f64, from.1 as f64);
    let mut end = (end.0 as f64, end.1 as f64);
    if from.0 == end.0 {
        from.0 -= 0.5;
        end.0 -= 0.5;
    }
    if from.1 == end.1 {
        from.1 -= 0.5;
        end.1 -= 0.5;
    }
    (from, end)
}

impl DrawingBackend for CanvasBackend {
    type ErrorType = CanvasError;

    fn get_size(&self) -> (u32, u32) {
        (self.canvas.width(), self.canvas.height())
    }

    fn ensure_prepared(&mut self) -> Drawn {
        Ok(())
    }

    fn present(&mut self) -> Drawn {
        Ok(())
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Drawn {
        if color.alpha == 0.0 {
            return Ok(());
        }
        let c = &self.canvas;
        drawn(
            c.fill_style(&css(color))
                .and_then(|_| c.fill_rect(point.0 as f64, point.1 as f64, 1.0, 1.0)),
        )
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Drawn {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let (from, to) = fine_hor_ver_lines(from, to);
        let c = &self.canvas;
        drawn((|| {
            self.line_style(style)?;
            c.begin_path()?;
            c.move_to(from.0, from.1)?;
            c.line_to(to.0, to.1)?;
            c.stroke()
        })())
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Drawn {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let (x, y) = (upper_left.0 as f64, upper_left.1 as f64);
        let (w, h) = (
            (bottom_right.0 - upper_left.0) as f64,
            (bottom_right.1 - upper_left.1) as f64,
        );
        let c = &self.canvas;
        drawn((|| {
            if fill {
                c.fill_style(&css(style.color()))?;
                c.fill_rect(x, y, w, h)
            } else {
                self.line_style(style)?;
                c.stroke_rect(x, y, w, h)
            }
        })())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Drawn {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let c = &self.canvas;
        drawn((|| {
            let mut path = path.into_iter();
            c.begin_path()?;
            if let Some(start) = path.next() {
                self.line_style(style)?;
                c.move_to(start.0 as f64, start.1 as f64)?;
                for next in path {
                    c.line_to(next.0 as f64, next.1 as f64)?;
                }
            }
            c.stroke()
        })())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Drawn {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let c = &self.canvas;
        drawn((|| {
            let mut path = vert.into_iter();
            c.begin_path()?;
            if let Some(start) = path.next() {
                c.fill_style(&css(style.color()))?;
                c.move_to(start.0 as f64, start.1 as f64)?;
                for next in path {
                    c.line_to(next.0 as f64, next.1 as f64)?;
                }
                c.close_path()?;
            }
            c.fill()
        })())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Drawn {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let c = &self.canvas;
        drawn((|| {
            if fill {
                c.fill_style(&css(style.color()))?;
            } else {
                self.line_style(style)?;
            }
            c.begin_path()?;
            c.arc(
                center.0 as f64,
                center.1 as f64,
                radius as f64,
                0.0,
                std::f64::consts::TAU,
            )?;
            if fill {
                c.fill()
            } else {
                c.stroke()
            }
        })())
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Drawn {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let degrees = match style.transform() {
            FontTransform::None => 0.0,
            FontTransform::Rotate90 => 90.0,
            FontTransform::Rotate180 => 180.0,
            FontTransform::Rotate270 => 270.0,
        };
        let c = &self.canvas;
        drawn((|| {
            let (mut x, mut y) = (pos.0 as f64, pos.1 as f64);
            if degrees != 0.0 {
                c.save()?;
                c.translate(x, y)?;
                c.rotate(degrees / 180.0 * std::f64::consts::PI)?;
                x = 0.0;
                y = 0.0;
            }
            let baseline = match style.anchor().v_pos {
                VPos::Top => "top",
                VPos::Center => "middle",
                VPos::Bottom => "bottom",
            };
            let align = match style.anchor().h_pos {
                HPos::Left => "start",
                HPos::Right => "end",
                HPos::Center => "center",
            };
            c.text_anchor(align, baseline)?;
            c.fill_style(&css(color))?;
            c.font(&Self::font_css(style))?;
            c.fill_text(text, x, y)?;
            if degrees != 0.0 {
                c.restore()?;
            }
            Ok(())
        })())
    }

    /// The text's advance width and its font's line height, in backing pixels, in the
    /// font string `draw_text` sets.
    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<CanvasError>> {
        measure_text(Some(&self.canvas), text, style)
    }
}

/// Average advance of a sans-serif character in font sizes, for the fixed-metric estimate.
const CHAR_WIDTH: f64 = 0.6;

/// The advance width and line height of `text` in backing pixels: measured by `canvas`'s
/// `measureText` in the font `draw_text` sets, or, without a canvas (or where it reports
/// nothing), the fixed-metric estimate of [`CHAR_WIDTH`] font sizes a character and
/// [`LINE_HEIGHT`] a line (a wide guess, so labels get room rather than overlap).
fn measure_text<S: BackendTextStyle>(
    canvas: Option<&Canvas2d>,
    text: &str,
    style: &S,
) -> Result<(u32, u32), DrawingErrorKind<CanvasError>> {
    let size = style.size();
    let (width, height) = match canvas {
        Some(c) => c
            .font(&CanvasBackend::font_css(style))
            .and_then(|_| c.measure(text))
            .map_err(|e| DrawingErrorKind::DrawingError(CanvasError(e.0)))?,
        None => (f64::NAN, f64::NAN),
    };
    let width = if width.is_finite() && width >= 0.0 {
        width
    } else {
        CHAR_WIDTH * size * text.chars().count() as f64
    };
    let height = if height.is_finite() && height > 0.0 {
        height
    } else {
        LINE_HEIGHT * size
    };
    Ok((width.ceil().min(1e6) as u32, height.ceil().min(1e6) as u32))
}

/// plotters-svg writes a font of size `s` as `font-size = s / 1.24`; the canvas draws it at
/// `s` px. This factor undoes the shrink, so the SVG's labels are the canvas's size.
const SVG_FONT_SHRINK: f64 = 1.24;

/// A text style as plotters-svg should write it: the same, at the size the canvas draws.
struct SvgText<'s, S>(&'s S);

impl<S: BackendTextStyle> BackendTextStyle for SvgText<'_, S> {
    type FontError = S::FontError;
    fn color(&self) -> BackendColor {
        self.0.color()
    }
    fn size(&self) -> f64 {
        self.0.size() * SVG_FONT_SHRINK
    }
    fn transform(&self) -> FontTransform {
        self.0.transform()
    }
    fn style(&self) -> FontStyle {
        self.0.style()
    }
    fn anchor(&self) -> Pos {
        self.0.anchor()
    }
    fn family(&self) -> FontFamily<'_> {
        self.0.family()
    }
    fn layout_box(&self, text: &str) -> Result<((i32, i32), (i32, i32)), Self::FontError> {
        self.0.layout_box(text)
    }
    fn draw<E, F: FnMut(i32, i32, BackendColor) -> Result<(), E>>(
        &self,
        text: &str,
        pos: BackendCoord,
        draw: F,
    ) -> Result<Result<(), E>, Self::FontError> {
        self.0.draw(text, pos, draw)
    }
}

/// plotters' SVG backend writing into a string, with text measured as on the page: by the
/// panel's canvas when one is given (the same widths, so the same layout as the canvas), else
/// by a fixed-metric estimate (0.6 font sizes a character, 1.2 a line). Nothing here needs `window` (plotters'
/// own measure would build a `<span>` in the document).
pub struct SvgBackend<'a> {
    svg: SVGBackend<'a>,
    measure: Option<Canvas2d>,
}

impl<'a> SvgBackend<'a> {
    /// An SVG of `size` backing pixels written into `out`, text measured by `measure`.
    pub fn new(out: &'a mut String, size: (u32, u32), measure: Option<Canvas2d>) -> Self {
        SvgBackend {
            svg: SVGBackend::with_string(out, size),
            measure,
        }
    }
}

/// A failed SVG write as a drawing error.
fn svg_err(e: DrawingErrorKind<std::io::Error>) -> DrawingErrorKind<CanvasError> {
    DrawingErrorKind::DrawingError(CanvasError(format!("writing the SVG failed: {e}")))
}

/// The page's backend: a canvas, or an SVG for the export.
pub enum PageBackend<'a> {
    /// Drawing on a checked canvas.
    Canvas(CanvasBackend),
    /// Writing an SVG document.
    Svg(SvgBackend<'a>),
}

impl DrawingBackend for PageBackend<'_> {
    type ErrorType = CanvasError;

    fn get_size(&self) -> (u32, u32) {
        match self {
            PageBackend::Canvas(c) => c.get_size(),
            PageBackend::Svg(s) => s.svg.get_size(),
        }
    }

    fn ensure_prepared(&mut self) -> Drawn {
        Ok(())
    }

    fn present(&mut self) -> Drawn {
        match self {
            PageBackend::Canvas(c) => c.present(),
            PageBackend::Svg(s) => s.svg.present().map_err(svg_err),
        }
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Drawn {
        match self {
            PageBackend::Canvas(c) => c.draw_pixel(point, color),
            PageBackend::Svg(s) => s.svg.draw_pixel(point, color).map_err(svg_err),
        }
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Drawn {
        match self {
            PageBackend::Canvas(c) => c.draw_line(from, to, style),
            PageBackend::Svg(s) => s.svg.draw_line(from, to, style).map_err(svg_err),
        }
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Drawn {
        match self {
            PageBackend::Canvas(c) => c.draw_rect(upper_left, bottom_right, style, fill),
            PageBackend::Svg(s) => s
                .svg
                .draw_rect(upper_left, bottom_right, style, fill)
                .map_err(svg_err),
        }
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Drawn {
        match self {
            PageBackend::Canvas(c) => c.draw_path(path, style),
            PageBackend::Svg(s) => s.svg.draw_path(path, style).map_err(svg_err),
        }
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Drawn {
        match self {
            PageBackend::Canvas(c) => c.fill_polygon(vert, style),
            PageBackend::Svg(s) => s.svg.fill_polygon(vert, style).map_err(svg_err),
        }
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Drawn {
        match self {
            PageBackend::Canvas(c) => c.draw_circle(center, radius, style, fill),
            PageBackend::Svg(s) => s
                .svg
                .draw_circle(center, radius, style, fill)
                .map_err(svg_err),
        }
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Drawn {
        match self {
            PageBackend::Canvas(c) => c.draw_text(text, style, pos),
            PageBackend::Svg(s) => s.svg.draw_text(text, &SvgText(style), pos).map_err(svg_err),
        }
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<CanvasError>> {
        match self {
            PageBackend::Canvas(c) => c.estimate_text_size(text, style),
            PageBackend::Svg(s) => measure_text(s.measure.as_ref(), text, style),
        }
    }
}
