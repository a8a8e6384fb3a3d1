//! plotters' drawing backend on a checked [`Canvas2d`].
//!
//! The drawing calls follow `plotters-canvas` 0.3 (MIT; the half-pixel shift of axis-aligned
//! lines, the text anchors and rotations), but every call goes through the catching
//! bindings of [`crate::canvas`], so a canvas that throws makes a drawing error and not an
//! exception through Rust, and the size is the one read when the canvas was checked. Text
//! is measured by the canvas's `measureText` in the font `draw_text` will use: plotters'
//! own measure appends a styled `<span>` to the document for every label (a page layout
//! each, refused under a strict Content-Security-Policy, and impossible in a Worker or
//! Node, which have no document).

use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontTransform,
};

use crate::canvas::Canvas2d;
use crate::error::WidgetError;

/// Height of a line of text in font sizes when the browser reports no font box.
const LINE_HEIGHT: f64 = 1.2;

/// A failed canvas call, as plotters carries it.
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
        let size = style.size();
        let measured = self
            .canvas
            .font(&Self::font_css(style))
            .and_then(|_| self.canvas.measure(text))
            .map_err(|e| DrawingErrorKind::DrawingError(CanvasError(e.0)))?;
        let (width, height) = measured;
        let width = if width.is_finite() && width >= 0.0 {
            width
        } else {
            // A context that cannot measure (never seen in a browser): a wide guess.
            0.6 * size * text.chars().count() as f64
        };
        let height = if height.is_finite() && height > 0.0 {
            height
        } else {
            LINE_HEIGHT * size
        };
        Ok((width.ceil().min(1e6) as u32, height.ceil().min(1e6) as u32))
    }
}
