//! Map panels painted straight onto the canvas's 2-D context, one path per colour, or
//! written element by element through plotters' SVG backend for the export.
//!
//! The Apartment views hold a few hundred wall rectangles and up to a few thousand
//! particle dots. Drawn as separate plotters elements each costs a style change and a
//! fill; batched into one path per colour the whole map is a handful of canvas calls,
//! which is what keeps a Clinic slider move inside its frame budget. An SVG has no such
//! cost, so there each wall, dot and mark is its own element (plotters' backend calls,
//! at whole backing pixels). The charts stay with plotters ([`crate::draw`]).

use plotters::style::{
    FontDesc, FontFamily, FontStyle, RGBAColor, RGBColor, ShapeStyle, TextStyle,
};
use plotters_backend::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendCoord, DrawingBackend};

use crate::backend::PageBackend;
use crate::canvas::Canvas2d;
use crate::error::{plot_err, WidgetResult};
use crate::map::MapRects;
use crate::raster::{self, Square};

/// CSS colour string of `color` at opacity `alpha`.
pub fn css(color: RGBColor, alpha: f64) -> String {
    format!("rgba({},{},{},{alpha})", color.0, color.1, color.2)
}

/// CSS colour string of a colour with its opacity.
fn css_rgba(c: RGBAColor) -> String {
    css(RGBColor(c.0, c.1, c.2), c.3)
}

/// A pixel position rounded to the whole backing pixel an SVG element is placed at.
fn at(x: f64, y: f64) -> BackendCoord {
    (x.round() as i32, y.round() as i32)
}

/// A stroke of `color` `width` pixels wide (at least one).
fn stroke(color: RGBAColor, width: f64) -> ShapeStyle {
    ShapeStyle {
        color,
        filled: false,
        stroke_width: width.round().max(1.0) as u32,
    }
}

/// Where a map sits on the canvas: metres to backing-store pixels, y up, square cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapPanel {
    left: f64,
    bottom: f64,
    scale: f64,
    /// Centre of the panel, for the title.
    pub centre_x: f64,
    /// Top of the panel, for the title.
    pub top: f64,
}

impl MapPanel {
    /// The largest square-celled placement of `map` inside the pixel rectangle
    /// `(x, y, w, h)` below a title band of height `title`, centred.
    pub fn fit(
        map: &MapRects,
        x: f64,
        y: f64,
        w: f64,
        h: f64,
        title: f64,
        margin: f64,
    ) -> MapPanel {
        let avail_w = (w - 2.0 * margin).max(1.0);
        let avail_h = (h - 2.0 * margin - title).max(1.0);
        let scale = (avail_w / map.size_x).min(avail_h / map.size_y);
        let left = x + margin + (avail_w - scale * map.size_x) / 2.0;
        let top_of_map = y + margin + title + (avail_h - scale * map.size_y) / 2.0;
        MapPanel {
            left,
            bottom: top_of_map + scale * map.size_y,
            scale,
            centre_x: x + w / 2.0,
            top: y + margin,
        }
    }

    /// Pixel position of the world point `(x, y)`.
    pub fn to_px(&self, x: f64, y: f64) -> (f64, f64) {
        (self.left + x * self.scale, self.bottom - y * self.scale)
    }

    /// Pixels per metre.
    pub fn scale(&self) -> f64 {
        self.scale
    }
}

/// Clears the whole canvas to `bg`.
pub fn clear(b: &mut PageBackend<'_>, bg: RGBColor) -> WidgetResult<()> {
    let (w, h) = b.get_size();
    match b {
        PageBackend::Canvas(c) => {
            let ctx = c.canvas();
            ctx.fill_style(&css(bg, 1.0))?;
            ctx.fill_rect(0.0, 0.0, w as f64, h as f64)
        }
        PageBackend::Svg(_) => b
            .draw_rect((0, 0), (w as i32, h as i32), &bg, true)
            .map_err(plot_err),
    }
}

/// The walls of `map` in one fill.
pub fn walls(
    b: &mut PageBackend<'_>,
    panel: &MapPanel,
    map: &MapRects,
    color: RGBColor,
) -> WidgetResult<()> {
    let corners = map.rects.iter().map(|&(x0, y0, x1, y1)| {
        let (px0, py1) = panel.to_px(x0, y1);
        let (px1, py0) = panel.to_px(x1, y0);
        (px0, py1, px1, py0)
    });
    match b {
        PageBackend::Canvas(c) => {
            let ctx = c.canvas();
            ctx.begin_path()?;
            for (px0, py1, px1, py0) in corners {
                ctx.rect(px0, py1, px1 - px0, py0 - py1)?;
            }
            ctx.fill_style(&css(color, 1.0))?;
            ctx.fill()
        }
        PageBackend::Svg(_) => {
            for (px0, py1, px1, py0) in corners {
                b.draw_rect(at(px0, py1), at(px1, py0), &color, true)
                    .map_err(plot_err)?;
            }
            Ok(())
        }
    }
}

/// Above this many dots a canvas gets whole-pixel squares, not discs. Measured in headless
/// Chromium on a desktop core, a Tempering Lab map with its dots as a path of arcs takes
/// about 8 ms to draw at 1,000 particles and 30 ms at 4,000 (a phone's far more); as one
/// image of squares, 2-4 ms from 1,001 to 20,000. The lab's default 1,000 stay round.
pub const SQUARE_DOTS_ABOVE: usize = 1000;

/// The square root of pi (a square of side r * SQRT_PI has a disc of radius r's area).
const SQRT_PI: f64 = 1.772_453_850_905_516;

/// Filled dots at world points with pixel radii, in one fill (so overlaps do not darken).
/// On a canvas, more than [`SQUARE_DOTS_ABOVE`] of them are squares of a disc's area on
/// whole pixels, filled into one image ([`crate::raster`]; as a path where there is no
/// `OffscreenCanvas` or the image would be too large); the SVG export keeps discs.
pub fn dots(
    b: &mut PageBackend<'_>,
    panel: &MapPanel,
    points: impl Iterator<Item = (f64, f64, f64)>,
    color: RGBAColor,
) -> WidgetResult<()> {
    match b {
        PageBackend::Canvas(c) => {
            let ctx = c.canvas();
            let points: Vec<(f64, f64, f64)> = points.collect();
            if points.len() > SQUARE_DOTS_ABOVE {
                let squares: Vec<Square> = points
                    .iter()
                    .map(|&(x, y, r)| {
                        let (px, py) = panel.to_px(x, y);
                        let side = libm::round(r * SQRT_PI).max(1.0);
                        Square {
                            x: libm::round(px - side / 2.0) as i64,
                            y: libm::round(py - side / 2.0) as i64,
                            side: side as i64,
                        }
                    })
                    .collect();
                return squares_on(ctx, &squares, color);
            }
            ctx.begin_path()?;
            for &(x, y, r) in &points {
                let (px, py) = panel.to_px(x, y);
                ctx.move_to(px + r, py)?;
                ctx.arc(px, py, r, 0.0, core::f64::consts::TAU)?;
            }
            ctx.fill_style(&css_rgba(color))?;
            ctx.fill()
        }
        PageBackend::Svg(_) => {
            for (x, y, r) in points {
                let (px, py) = panel.to_px(x, y);
                let r = r.round().max(1.0) as u32;
                b.draw_circle(at(px, py), r, &color, true)
                    .map_err(plot_err)?;
            }
            Ok(())
        }
    }
}

/// Whole-pixel squares in one colour: one image where the canvas can take it, else the
/// same squares as one path.
fn squares_on(ctx: &Canvas2d, squares: &[Square], color: RGBAColor) -> WidgetResult<()> {
    let alpha = libm::round(color.3.clamp(0.0, 1.0) * 255.0) as u8;
    if let Some(image) = raster::rasterize(
        squares,
        ctx.width(),
        ctx.height(),
        [color.0, color.1, color.2, alpha],
    ) {
        let drawn = ctx.draw_rgba(
            image.x as f64,
            image.y as f64,
            image.width,
            image.height,
            &image.rgba,
        );
        if drawn.is_ok() {
            return Ok(());
        }
    }
    ctx.begin_path()?;
    for s in squares {
        ctx.rect(s.x as f64, s.y as f64, s.side as f64, s.side as f64)?;
    }
    ctx.fill_style(&css_rgba(color))?;
    ctx.fill()
}

/// A straight stroke between two pixel points.
type Segment = ((f64, f64), (f64, f64));

/// Straight strokes between pixel points, in one stroke.
fn lines(
    b: &mut PageBackend<'_>,
    segments: &[Segment],
    width: f64,
    color: RGBAColor,
) -> WidgetResult<()> {
    match b {
        PageBackend::Canvas(c) => {
            let ctx = c.canvas();
            ctx.begin_path()?;
            for &((ax, ay), (bx, by)) in segments {
                ctx.move_to(ax, ay)?;
                ctx.line_to(bx, by)?;
            }
            ctx.line_width(width)?;
            ctx.stroke_style(&css_rgba(color))?;
            ctx.stroke()
        }
        PageBackend::Svg(_) => {
            let style = stroke(color, width);
            for &((ax, ay), (bx, by)) in segments {
                b.draw_line(at(ax, ay), at(bx, by), &style)
                    .map_err(plot_err)?;
            }
            Ok(())
        }
    }
}

/// An x-shaped cross of half-size `r` pixels at a world point.
pub fn cross(
    b: &mut PageBackend<'_>,
    panel: &MapPanel,
    x: f64,
    y: f64,
    r: f64,
    width: f64,
    color: RGBAColor,
) -> WidgetResult<()> {
    let (px, py) = panel.to_px(x, y);
    lines(
        b,
        &[
            ((px - r, py - r), (px + r, py + r)),
            ((px - r, py + r), (px + r, py - r)),
        ],
        width,
        color,
    )
}

/// A line segment between two world points.
pub fn segment(
    b: &mut PageBackend<'_>,
    panel: &MapPanel,
    a: (f64, f64),
    z: (f64, f64),
    width: f64,
    color: RGBAColor,
) -> WidgetResult<()> {
    lines(
        b,
        &[(panel.to_px(a.0, a.1), panel.to_px(z.0, z.1))],
        width,
        color,
    )
}

/// Upward triangles of half-size `r` pixels at world points, in one fill.
pub fn triangles(
    b: &mut PageBackend<'_>,
    panel: &MapPanel,
    points: impl Iterator<Item = (f64, f64)>,
    r: f64,
    color: RGBAColor,
) -> WidgetResult<()> {
    let corners = points.map(|(x, y)| {
        let (px, py) = panel.to_px(x, y);
        [(px, py - r), (px + r, py + r * 0.8), (px - r, py + r * 0.8)]
    });
    match b {
        PageBackend::Canvas(c) => {
            let ctx = c.canvas();
            ctx.begin_path()?;
            for [p, q, s] in corners {
                ctx.move_to(p.0, p.1)?;
                ctx.line_to(q.0, q.1)?;
                ctx.line_to(s.0, s.1)?;
                ctx.close_path()?;
            }
            ctx.fill_style(&css_rgba(color))?;
            ctx.fill()
        }
        PageBackend::Svg(_) => {
            for [p, q, s] in corners {
                b.fill_polygon([at(p.0, p.1), at(q.0, q.1), at(s.0, s.1)], &color)
                    .map_err(plot_err)?;
            }
            Ok(())
        }
    }
}

/// A centred title line at the top of a panel.
pub fn title(
    b: &mut PageBackend<'_>,
    panel: &MapPanel,
    text: &str,
    px_size: f64,
    color: RGBColor,
) -> WidgetResult<()> {
    match b {
        PageBackend::Canvas(c) => {
            let ctx: &Canvas2d = c.canvas();
            ctx.font(&format!("{px_size:.0}px sans-serif"))?;
            ctx.text_anchor("center", "top")?;
            ctx.fill_style(&css(color, 1.0))?;
            ctx.fill_text(text, panel.centre_x, panel.top)
        }
        PageBackend::Svg(_) => {
            let style = TextStyle::from(FontDesc::new(
                FontFamily::SansSerif,
                px_size.round(),
                FontStyle::Normal,
            ))
            .color(&color)
            .pos(Pos::new(HPos::Center, VPos::Top));
            b.draw_text(text, &style, at(panel.centre_x, panel.top))
                .map_err(plot_err)
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    /// The map fills the limiting dimension, keeps metres square, and its corners
    /// land inside the panel (y pointing up on the map, down on the canvas).
    #[test]
    fn panels_keep_cells_square_and_inside() {
        let map = MapRects {
            size_x: 10.0,
            size_y: 8.0,
            rects: Vec::new(),
        };
        let p = MapPanel::fit(&map, 100.0, 0.0, 400.0, 300.0, 20.0, 5.0);
        // Height limits: (300 - 10 - 20) / 8 = 33.75 px per metre < (400 - 10) / 10.
        assert!((p.scale() - 33.75).abs() < 1e-12);
        let (x0, y0) = p.to_px(0.0, 0.0);
        let (x1, y1) = p.to_px(10.0, 8.0);
        assert!((x1 - x0 - 337.5).abs() < 1e-9 && (y0 - y1 - 270.0).abs() < 1e-9);
        assert!(x0 >= 105.0 && x1 <= 495.0 && y1 >= 25.0 && y0 <= 295.0);
        // Centred horizontally within the panel.
        assert!(((x0 - 100.0) - (500.0 - x1)).abs() < 1e-9);
    }
}
