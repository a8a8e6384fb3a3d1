//! Drawing: view model in, pixels out, with plotters on an HTML canvas, or the same
//! drawing as an SVG document for the export (every function draws on a
//! [`PageBackend`]: the canvas, or plotters' SVG backend).
//!
//! Nothing here computes a number the reader is asked to believe; it only places
//! what a view model already holds. The page sizes each canvas's backing store by
//! `devicePixelRatio` and passes that ratio here as `dpr`, so strokes and text are
//! scaled to stay crisp on HiDPI screens.

use plotters::chart::MeshStyle;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::backend::{CanvasBackend, PageBackend};
use crate::canvas::Canvas2d;
use crate::error::{plot_err, WidgetResult};
use crate::map::MapRects;
use crate::paint;
use crate::picture::{ClinicGeometry, ClinicPicture};
use crate::tempering::TemperingVm;
use crate::trainer::TrainerVm;

/// Colours of one theme (light or dark, following `prefers-color-scheme`).
#[derive(Debug, Clone, Copy)]
pub struct Palette {
    /// Canvas background.
    pub bg: RGBColor,
    /// Axes, labels, text.
    pub fg: RGBColor,
    /// Light grid lines.
    pub grid: RGBColor,
    /// Ground truth (gray, drawn dashed).
    pub truth: RGBColor,
    /// Raw measurements.
    pub meas: RGBColor,
    /// The filter mean and the main curve of a plot.
    pub mean: RGBColor,
    /// The 95% band (purple) and posterior quantities.
    pub band: RGBColor,
    /// A second curve (e.g. q beside r).
    pub second: RGBColor,
    /// Map walls.
    pub wall: RGBColor,
    /// Particles.
    pub particle: RGBColor,
    /// The robot's true pose.
    pub robot: RGBColor,
}

/// The palette for a light (`dark = false`) or dark page.
pub fn palette(dark: bool) -> Palette {
    if dark {
        Palette {
            bg: RGBColor(24, 26, 31),
            fg: RGBColor(222, 224, 230),
            grid: RGBColor(60, 64, 72),
            truth: RGBColor(200, 202, 208),
            meas: RGBColor(95, 170, 220),
            mean: RGBColor(245, 170, 70),
            band: RGBColor(175, 130, 240),
            second: RGBColor(90, 200, 140),
            wall: RGBColor(205, 208, 215),
            particle: RGBColor(240, 110, 110),
            robot: RGBColor(90, 200, 140),
        }
    } else {
        Palette {
            bg: RGBColor(255, 255, 255),
            fg: RGBColor(30, 32, 38),
            grid: RGBColor(228, 230, 235),
            truth: RGBColor(70, 70, 78),
            meas: RGBColor(40, 120, 190),
            mean: RGBColor(215, 110, 0),
            band: RGBColor(120, 60, 200),
            second: RGBColor(20, 140, 80),
            wall: RGBColor(40, 42, 48),
            particle: RGBColor(205, 40, 40),
            robot: RGBColor(20, 140, 80),
        }
    }
}

/// The page's backend on a checked canvas.
pub fn on_canvas(canvas: &Canvas2d) -> PageBackend<'static> {
    PageBackend::Canvas(CanvasBackend::new(canvas.clone()))
}

/// A drawing area over the whole canvas (or SVG), cleared to the palette's background.
pub(crate) fn area<'a>(
    target: PageBackend<'a>,
    pal: &Palette,
) -> WidgetResult<DrawingArea<PageBackend<'a>, Shift>> {
    let root = target.into_drawing_area();
    root.fill(&pal.bg).map_err(plot_err)?;
    Ok(root)
}

/// One canvas ready for a chart: its drawing area cleared to the theme's background, the
/// theme, and the device pixel ratio every size is scaled by. Every chart starts here.
pub(crate) struct Frame<'t> {
    root: DrawingArea<PageBackend<'t>, Shift>,
    pal: Palette,
    dpr: f64,
    /// The canvas's size in CSS pixels.
    css: (f64, f64),
}

impl<'t> Frame<'t> {
    /// The canvas cleared for a chart in the light (`dark = false`) or dark theme.
    pub(crate) fn new(target: PageBackend<'t>, dpr: f64, dark: bool) -> WidgetResult<Frame<'t>> {
        let pal = palette(dark);
        let (w, h) = target.get_size();
        let root = area(target, &pal)?;
        let css = (w as f64 / dpr, h as f64 / dpr);
        Ok(Frame {
            root,
            pal,
            dpr,
            css,
        })
    }

    /// At most `wanted` tick labels along x, and no more than fit the canvas's width
    /// (one per 80 CSS px, at least 2), so a phone's narrow chart does not crowd them.
    fn x_ticks(&self, wanted: usize) -> usize {
        wanted.min(((self.css.0 / 80.0) as usize).max(2))
    }

    /// At most `wanted` tick labels along y, one per 30 CSS px of height, at least 3.
    fn y_ticks(&self, wanted: usize) -> usize {
        wanted.min(((self.css.1 / 30.0) as usize).max(3))
    }

    /// Whether the canvas is narrower than a phone held sideways (legends then need room
    /// of their own above the data).
    fn narrow(&self) -> bool {
        self.css.0 < 560.0
    }

    /// A chart over the whole canvas in the shared style (8 px margin, 13 px caption);
    /// `label_areas` are the CSS sizes of the x and y label areas, sized per chart to its
    /// tick labels.
    fn chart<X: AsRangedCoord, Y: AsRangedCoord>(
        &self,
        caption: impl AsRef<str>,
        label_areas: (f64, f64),
        x: X,
        y: Y,
    ) -> WidgetResult<Chart<'_, 't, X::CoordDescType, Y::CoordDescType>> {
        ChartBuilder::on(&self.root)
            .margin(px(self.dpr, 8.0))
            .x_label_area_size(px(self.dpr, label_areas.0))
            .y_label_area_size(px(self.dpr, label_areas.1))
            .caption(caption, font(self.dpr, 13.0).color(&self.pal.fg))
            .build_cartesian_2d(x, y)
            .map_err(plot_err)
    }

    /// Hands the finished picture to the canvas.
    fn present(&self) -> WidgetResult<()> {
        self.root.present().map_err(plot_err)
    }
}

/// Scaled pixel size for the given CSS size.
pub(crate) fn px(dpr: f64, css: f64) -> u32 {
    (css * dpr).round().max(1.0) as u32
}

/// Font of the given CSS size.
pub(crate) fn font(dpr: f64, css: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::SansSerif, css * dpr, FontStyle::Normal)
}

/// Legend glyph sizes in backing pixels: line length, half height, stroke width.
pub(crate) fn legend_sizes(dpr: f64) -> (i32, i32, u32) {
    (px(dpr, 14.0) as i32, px(dpr, 5.0) as i32, px(dpr, 2.0))
}

/// Range `[lo, hi]` padded by 5% (and widened when flat) so curves do not touch the frame.
pub(crate) fn padded(lo: f64, hi: f64) -> (f64, f64) {
    let (lo, hi) = if lo.is_finite() && hi.is_finite() && lo <= hi {
        (lo, hi)
    } else {
        (0.0, 1.0)
    };
    let span = if hi - lo > 1e-12 {
        hi - lo
    } else {
        lo.abs().max(1.0)
    };
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// A 2-D cartesian chart on a canvas (or SVG).
type Chart<'a, 't, X, Y> = ChartContext<'a, PageBackend<'t>, Cartesian2d<X, Y>>;

/// The shared axis style: major grid only, axes and 11 px tick labels in the text
/// colour. The caller adds descriptions, label counts and formatters, then draws.
fn mesh<'a, 'b, 't, X, Y>(
    chart: &'b mut Chart<'a, 't, X, Y>,
    frame: &Frame<'_>,
) -> MeshStyle<'a, 'b, X, Y, PageBackend<'t>>
where
    X: Ranged + ValueFormatter<X::ValueType>,
    Y: Ranged + ValueFormatter<Y::ValueType>,
{
    let (pal, dpr) = (&frame.pal, frame.dpr);
    let mut mesh = chart.configure_mesh();
    mesh.x_labels(frame.x_ticks(10))
        .y_labels(frame.y_ticks(10))
        .light_line_style(TRANSPARENT)
        .bold_line_style(pal.grid)
        .axis_style(pal.fg)
        .label_style(font(dpr, 11.0).color(&pal.fg));
    mesh
}

/// The axes of the trainer's two plots against epochs (loss, and r and q): whole
/// epochs along x, three decimals along y.
fn epoch_axes<X, Y>(chart: &mut Chart<'_, '_, X, Y>, frame: &Frame<'_>) -> WidgetResult<()>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    mesh(chart, frame)
        .x_desc("epoch")
        .x_labels(frame.x_ticks(5))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.3}"))
        .draw()
        .map_err(plot_err)
}

/// What stands for a series in its chart's legend.
#[derive(Debug, Clone, Copy)]
enum Glyph {
    /// A short line at the legend stroke width.
    Line(RGBColor),
    /// A filled box (a band).
    Band(RGBAColor),
    /// A filled dot (scattered points).
    Dot(RGBColor),
}

/// A chart's legend: its entries in drawing order.
#[derive(Debug, Default)]
struct Legend {
    entries: Vec<(&'static str, Glyph)>,
}

impl Legend {
    fn add(&mut self, label: &'static str, glyph: Glyph) {
        self.entries.push((label, glyph));
    }
}

/// A 2 px line of `color` through `points`, entered in the legend as `label` with a
/// glyph of the same colour.
fn labelled_line<X: Ranged, Y: Ranged>(
    chart: &mut Chart<'_, '_, X, Y>,
    legend: &mut Legend,
    points: impl IntoIterator<Item = (X::ValueType, Y::ValueType)>,
    color: RGBColor,
    label: &'static str,
    dpr: f64,
) -> WidgetResult<()>
where
    X::ValueType: Clone + 'static,
    Y::ValueType: Clone + 'static,
{
    chart
        .draw_series(LineSeries::new(points, color.stroke_width(px(dpr, 2.0))))
        .map_err(plot_err)?;
    legend.add(label, Glyph::Line(color));
    Ok(())
}

/// Where plotters places a legend box of `size` in a plotting area of `area` pixels.
fn legend_origin(position: SeriesLabelPosition, size: (i32, i32), area: (u32, u32)) -> (i32, i32) {
    use SeriesLabelPosition::*;
    let (w, h) = (area.0 as i32, area.1 as i32);
    let x = match position {
        UpperLeft | MiddleLeft | LowerLeft => 5,
        UpperMiddle | MiddleMiddle | LowerMiddle => (w - size.0) / 2,
        UpperRight | MiddleRight | LowerRight => w - size.0 - 5,
        Coordinate(x, _) => x,
    };
    let y = match position {
        UpperLeft | UpperMiddle | UpperRight => 5,
        MiddleLeft | MiddleMiddle | MiddleRight => (h - size.1) / 2,
        LowerLeft | LowerMiddle | LowerRight => h - size.1 - 5,
        Coordinate(_, y) => y,
    };
    (x, y)
}

/// Draws the chart's legend at `position` on a translucent background, so curves
/// behind it stay visible. The layout is plotters' series-label box (30 px of glyphs, a
/// 10 px margin, lines 1.25 font sizes apart), with the text measured by the canvas: the
/// series-label box of plotters measures through the document, which a strict
/// Content-Security-Policy, a Worker and Node do not offer.
fn draw_legend<X: Ranged, Y: Ranged>(
    chart: &Chart<'_, '_, X, Y>,
    legend: &Legend,
    position: SeriesLabelPosition,
    frame: &Frame<'_>,
) -> WidgetResult<()> {
    const GLYPH_AREA: i32 = 30;
    const MARGIN: i32 = 10;
    let (pal, dpr) = (&frame.pal, frame.dpr);
    let area = chart.plotting_area().strip_coord_spec();
    let style = font(dpr, 11.0).color(&pal.fg);
    let line_height = 11.0 * dpr * 1.25;
    let mut sizes = Vec::with_capacity(legend.entries.len());
    let (mut w, mut h) = (0i32, 0i32);
    for (i, (text, _)) in legend.entries.iter().enumerate() {
        let (tw, th) = area.estimate_text_size(text, &style).map_err(plot_err)?;
        let y = (i as f64 * line_height).round() as i32;
        w = w.max(tw as i32);
        h = h.max(y + th as i32);
        sizes.push(th as i32);
    }
    let (w, h) = (w + GLYPH_AREA + 2 * MARGIN, h + 2 * MARGIN);
    let (x0, y0) = legend_origin(position, (w, h), area.dim_in_pixel());
    let corners = [(x0, y0), (x0 + w, y0 + h)];
    area.draw(&Rectangle::new(corners, pal.bg.mix(0.85).filled()))
        .map_err(plot_err)?;
    area.draw(&Rectangle::new(corners, pal.grid))
        .map_err(plot_err)?;
    let (lw, lh, ls) = legend_sizes(dpr);
    let text_x = x0 + GLYPH_AREA + MARGIN;
    for (i, ((text, glyph), th)) in legend.entries.iter().zip(sizes).enumerate() {
        let ty = ((y0 + MARGIN) as f64 + i as f64 * line_height).round() as i32;
        area.draw(&Text::new(*text, (text_x, ty), style.clone()))
            .map_err(plot_err)?;
        let (x, y) = (x0 + MARGIN, (2 * ty + th) / 2);
        match *glyph {
            Glyph::Line(color) => area.draw(&PathElement::new(
                vec![(x, y), (x + lw, y)],
                color.stroke_width(ls),
            )),
            Glyph::Band(color) => area.draw(&Rectangle::new(
                [(x, y - lh), (x + lw, y + lh)],
                color.filled(),
            )),
            Glyph::Dot(color) => area.draw(&Circle::new(
                (x + lw / 2, y),
                lh.max(2) as u32 / 2 + 1,
                color.filled(),
            )),
        }
        .map_err(plot_err)?;
    }
    Ok(())
}

/// How many of the log's first steps the series plot shows (the rest would be a smear).
pub const TRAINER_VIEW_STEPS: usize = 240;

/// The trainer's time-series plot: truth (gray dashed), measurements, filter mean, 95% band.
pub fn trainer_series(
    vm: &TrainerVm,
    target: PageBackend<'_>,
    dpr: f64,
    dark: bool,
) -> WidgetResult<()> {
    let frame = Frame::new(target, dpr, dark)?;
    let pal = frame.pal;
    let log = vm.log();
    let steps = vm.filtered();
    let n = steps.len().min(TRAINER_VIEW_STEPS).min(log.x.len());
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for ((x, z), step) in log.x.iter().zip(&log.z).zip(steps).take(n) {
        for v in [*x, *z, step.lo95, step.hi95] {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    let (lo, mut hi) = padded(lo, hi);
    // On a narrow canvas the legend covers the upper part of the plot: keep it empty.
    if frame.narrow() {
        hi += 0.75 * (hi - lo);
    }
    let mut chart = frame.chart(
        "state x_t over time",
        (38.0, 40.0),
        0f64..n.max(2) as f64,
        lo..hi,
    )?;
    mesh(&mut chart, &frame)
        .x_desc("time step t")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.1}"))
        .draw()
        .map_err(plot_err)?;

    let mut band: Vec<(f64, f64)> = (0..n).map(|t| (t as f64, steps[t].hi95)).collect();
    band.extend((0..n).rev().map(|t| (t as f64, steps[t].lo95)));
    chart
        .draw_series(std::iter::once(Polygon::new(band, pal.band.mix(0.28))))
        .map_err(plot_err)?;
    let mut legend = Legend::default();
    legend.add("95% band", Glyph::Band(pal.band.mix(0.4)));
    chart
        .draw_series(LineSeries::new(
            (0..n).map(|t| (t as f64, steps[t].lo95)),
            pal.band.stroke_width(px(dpr, 1.0)),
        ))
        .map_err(plot_err)?;
    chart
        .draw_series(LineSeries::new(
            (0..n).map(|t| (t as f64, steps[t].hi95)),
            pal.band.stroke_width(px(dpr, 1.0)),
        ))
        .map_err(plot_err)?;
    let dot = px(dpr, 1.6);
    chart
        .draw_series((0..n).map(|t| Circle::new((t as f64, log.z[t]), dot, pal.meas.filled())))
        .map_err(plot_err)?;
    legend.add("measurements z", Glyph::Dot(pal.meas));
    labelled_line(
        &mut chart,
        &mut legend,
        (0..n).map(|t| (t as f64, steps[t].mean)),
        pal.mean,
        "filter mean",
        dpr,
    )?;
    chart
        .draw_series(DashedLineSeries::new(
            (0..n).map(|t| (t as f64, log.x[t])),
            px(dpr, 5.0),
            px(dpr, 4.0),
            pal.truth.stroke_width(px(dpr, 2.0)),
        ))
        .map_err(plot_err)?;
    legend.add(
        "truth x (never seen by the evidence)",
        Glyph::Line(pal.truth),
    );
    draw_legend(&chart, &legend, SeriesLabelPosition::UpperLeft, &frame)?;
    frame.present()
}

/// The loss curve against epochs.
pub fn trainer_loss(
    vm: &TrainerVm,
    target: PageBackend<'_>,
    dpr: f64,
    dark: bool,
) -> WidgetResult<()> {
    let frame = Frame::new(target, dpr, dark)?;
    let pal = frame.pal;
    let hist = vm.history();
    // At least ten epochs wide, so whole-epoch tick labels stay distinct.
    let last = hist.last().map_or(10.0, |p| p.epoch.max(10.0));
    let (lo, hi) = hist
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.loss), hi.max(p.loss))
        });
    let (lo, hi) = padded(lo, hi);
    let title = if vm.config().loss == crate::trainer::LossKind::StateNll {
        "state NLL per step (cheat: uses the truth)"
    } else {
        "evidence loss per step (nats)"
    };
    let mut chart = frame.chart(title, (38.0, 48.0), 0f64..last, lo..hi)?;
    epoch_axes(&mut chart, &frame)?;
    chart
        .draw_series(LineSeries::new(
            hist.iter().map(|p| (p.epoch, p.loss)),
            pal.mean.stroke_width(px(dpr, 2.0)),
        ))
        .map_err(plot_err)?;
    frame.present()
}

/// r and q against epochs on a log axis, with the true values dashed.
pub fn trainer_params(
    vm: &TrainerVm,
    target: PageBackend<'_>,
    dpr: f64,
    dark: bool,
) -> WidgetResult<()> {
    let frame = Frame::new(target, dpr, dark)?;
    let pal = frame.pal;
    let hist = vm.history();
    let cfg = vm.config();
    let last = hist.last().map_or(10.0, |p| p.epoch.max(10.0));
    let mut lo = cfg.r0.min(cfg.q0).min(cfg.r_true).min(cfg.q_true);
    let mut hi = cfg.r0.max(cfg.q0).max(cfg.r_true).max(cfg.q_true);
    for p in hist {
        lo = lo.min(p.r).min(p.q);
        hi = hi.max(p.r).max(p.q);
    }
    let mut chart = frame.chart(
        "r and q against truth (log scale)",
        (38.0, 48.0),
        0f64..last,
        (lo * 0.7..hi * 1.4).log_scale(),
    )?;
    epoch_axes(&mut chart, &frame)?;
    for (truth, color) in [(cfg.r_true, pal.mean), (cfg.q_true, pal.band)] {
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, truth), (last, truth)],
                px(dpr, 6.0),
                px(dpr, 4.0),
                color.mix(0.7).stroke_width(px(dpr, 1.0)),
            ))
            .map_err(plot_err)?;
    }
    let start_r = std::iter::once((0.0, cfg.r0));
    let start_q = std::iter::once((0.0, cfg.q0));
    let mut legend = Legend::default();
    labelled_line(
        &mut chart,
        &mut legend,
        start_r.chain(hist.iter().map(|p| (p.epoch, p.r))),
        pal.mean,
        "r (process noise)",
        dpr,
    )?;
    labelled_line(
        &mut chart,
        &mut legend,
        start_q.chain(hist.iter().map(|p| (p.epoch, p.q))),
        pal.band,
        "q (measurement noise)",
        dpr,
    )?;
    draw_legend(&chart, &legend, SeriesLabelPosition::UpperRight, &frame)?;
    frame.present()
}

/// The reliability diagram: empirical against nominal coverage, with the diagonal.
pub fn clinic_reliability(
    snap: &ClinicPicture,
    target: PageBackend<'_>,
    dpr: f64,
    dark: bool,
) -> WidgetResult<()> {
    let frame = Frame::new(target, dpr, dark)?;
    let pal = frame.pal;
    let mut chart = frame.chart(
        format!("reliability (ECE {:.4})", snap.ece),
        (38.0, 40.0),
        0f64..1f64,
        0f64..1f64,
    )?;
    mesh(&mut chart, &frame)
        .x_desc("claimed coverage b/B")
        .y_desc("observed")
        .x_labels(frame.x_ticks(6))
        .y_labels(frame.y_ticks(6))
        .x_label_formatter(&|v| format!("{v:.1}"))
        .y_label_formatter(&|v| format!("{v:.1}"))
        .draw()
        .map_err(plot_err)?;
    chart
        .draw_series(DashedLineSeries::new(
            [(0.0, 0.0), (1.0, 1.0)],
            px(dpr, 6.0),
            px(dpr, 4.0),
            pal.truth.stroke_width(px(dpr, 1.5)),
        ))
        .map_err(plot_err)?;
    let curve: Vec<(f64, f64)> = std::iter::once((0.0, 0.0))
        .chain(snap.reliability.iter().copied())
        .collect();
    let mut gap = curve.clone();
    gap.extend(curve.iter().rev().map(|&(x, _)| (x, x)));
    chart
        .draw_series(std::iter::once(Polygon::new(gap, pal.band.mix(0.18))))
        .map_err(plot_err)?;
    chart
        .draw_series(LineSeries::new(
            curve.iter().copied(),
            pal.band.stroke_width(px(dpr, 2.5)),
        ))
        .map_err(plot_err)?;
    chart
        .draw_series(
            curve
                .iter()
                .skip(1)
                .map(|&p| Circle::new(p, px(dpr, 3.0), pal.band.filled())),
        )
        .map_err(plot_err)?;
    frame.present()
}

/// The PIT histogram with the uniform expectation and its chi2.
pub fn clinic_pit(
    snap: &ClinicPicture,
    target: PageBackend<'_>,
    dpr: f64,
    dark: bool,
) -> WidgetResult<()> {
    let frame = Frame::new(target, dpr, dark)?;
    let pal = frame.pal;
    let bins = snap.pit_histogram.len().max(1);
    let expected = snap.n as f64 / bins as f64;
    let top = snap
        .pit_histogram
        .iter()
        .map(|&c| c as f64)
        .fold(expected, f64::max)
        * 1.12;
    let mut chart = frame.chart(
        format!(
            "PIT histogram (chi2 {:.1}, {} d.o.f.)",
            snap.pit_chi2,
            bins.saturating_sub(1)
        ),
        (38.0, 44.0),
        0f64..1f64,
        0f64..top.max(1.0),
    )?;
    mesh(&mut chart, &frame)
        .x_desc("PIT value v")
        .y_desc("readings")
        .x_labels(frame.x_ticks(6))
        .x_label_formatter(&|v| format!("{v:.1}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .draw()
        .map_err(plot_err)?;
    let width = 1.0 / bins as f64;
    chart
        .draw_series(snap.pit_histogram.iter().enumerate().map(|(b, &c)| {
            let x0 = b as f64 * width;
            Rectangle::new(
                [(x0 + 0.08 * width, 0.0), (x0 + 0.92 * width, c as f64)],
                pal.meas.mix(0.75).filled(),
            )
        }))
        .map_err(plot_err)?;
    chart
        .draw_series(DashedLineSeries::new(
            [(0.0, expected), (1.0, expected)],
            px(dpr, 6.0),
            px(dpr, 4.0),
            pal.truth.stroke_width(px(dpr, 1.5)),
        ))
        .map_err(plot_err)?;
    frame.present()
}

/// One canvas (or SVG) ready for direct painting ([`crate::paint`]): cleared to the
/// theme's background, the theme, the device pixel ratio, and the backing-store size.
struct PaintFrame<'t> {
    ctx: PageBackend<'t>,
    pal: Palette,
    dpr: f64,
    width: f64,
    height: f64,
}

impl<'t> PaintFrame<'t> {
    fn new(mut target: PageBackend<'t>, dpr: f64, dark: bool) -> WidgetResult<PaintFrame<'t>> {
        let pal = palette(dark);
        paint::clear(&mut target, pal.bg)?;
        let (w, h) = target.get_size();
        Ok(PaintFrame {
            ctx: target,
            pal,
            dpr,
            width: w as f64,
            height: h as f64,
        })
    }
}

/// The clouds before the update on the whole canvas (the Clinic's left map: it changes
/// only with the seed, so a slider move leaves it alone).
pub fn clinic_map_before(
    map: &MapRects,
    geometry: &ClinicGeometry,
    target: PageBackend<'_>,
    dpr: f64,
    dark: bool,
) -> WidgetResult<()> {
    let mut f = PaintFrame::new(target, dpr, dark)?;
    let panel = map_panel(map, 0.0, 0.0, f.width, f.height, f.dpr);
    clouds_before(&mut f, &panel, map, geometry)
}

/// The clouds after one weighting step on the whole canvas (the Clinic's right map).
pub fn clinic_map_after(
    map: &MapRects,
    geometry: &ClinicGeometry,
    picture: &ClinicPicture,
    target: PageBackend<'_>,
    dpr: f64,
    dark: bool,
) -> WidgetResult<()> {
    let mut f = PaintFrame::new(target, dpr, dark)?;
    let panel = map_panel(map, 0.0, 0.0, f.width, f.height, f.dpr);
    clouds_after(&mut f, &panel, map, geometry, picture)
}

/// Both maps on one canvas, side by side on a wide canvas and one above the other on a
/// narrow one (whichever draws the map larger).
pub fn clinic_map(
    map: &MapRects,
    geometry: &ClinicGeometry,
    picture: &ClinicPicture,
    target: PageBackend<'_>,
    dpr: f64,
    dark: bool,
) -> WidgetResult<()> {
    let mut f = PaintFrame::new(target, dpr, dark)?;
    let (w, h) = (f.width, f.height);
    let fit = |x, y, pw, ph| map_panel(map, x, y, pw, ph, f.dpr);
    let (side_l, side_r) = (fit(0.0, 0.0, w / 2.0, h), fit(w / 2.0, 0.0, w / 2.0, h));
    let (top, bottom) = (fit(0.0, 0.0, w, h / 2.0), fit(0.0, h / 2.0, w, h / 2.0));
    let (before, after) = if top.scale() > side_l.scale() {
        (top, bottom)
    } else {
        (side_l, side_r)
    };
    clouds_before(&mut f, &before, map, geometry)?;
    clouds_after(&mut f, &after, map, geometry, picture)
}

/// A map panel under a title band, in the Clinic's margins.
fn map_panel(map: &MapRects, x: f64, y: f64, w: f64, h: f64, dpr: f64) -> paint::MapPanel {
    paint::MapPanel::fit(map, x, y, w, h, 22.0 * dpr, 6.0 * dpr)
}

/// The walls and the title of one map panel.
fn cloud_panel(
    f: &mut PaintFrame<'_>,
    panel: &paint::MapPanel,
    map: &MapRects,
    text: &str,
) -> WidgetResult<()> {
    paint::walls(&mut f.ctx, panel, map, f.pal.wall)?;
    paint::title(&mut f.ctx, panel, text, 13.0 * f.dpr, f.pal.fg)
}

/// The true poses of the clouds (triangles).
fn truths(
    f: &mut PaintFrame<'_>,
    panel: &paint::MapPanel,
    geometry: &ClinicGeometry,
) -> WidgetResult<()> {
    paint::triangles(
        &mut f.ctx,
        panel,
        geometry.clouds.iter().map(|(truth, _)| (truth.x, truth.y)),
        5.0 * f.dpr,
        f.pal.robot.mix(1.0),
    )
}

/// Every particle as an equal dot.
fn clouds_before(
    f: &mut PaintFrame<'_>,
    panel: &paint::MapPanel,
    map: &MapRects,
    geometry: &ClinicGeometry,
) -> WidgetResult<()> {
    cloud_panel(f, panel, map, "clouds before the update")?;
    let dot = 1.3 * f.dpr;
    paint::dots(
        &mut f.ctx,
        panel,
        geometry
            .clouds
            .iter()
            .flat_map(|(_, particles)| particles.iter().map(move |p| (p.x, p.y, dot))),
        f.pal.particle.mix(0.45),
    )?;
    truths(f, panel, geometry)
}

/// Every particle with dot area proportional to its weight, and each cloud's weighted mean
/// as a cross.
fn clouds_after(
    f: &mut PaintFrame<'_>,
    panel: &paint::MapPanel,
    map: &MapRects,
    geometry: &ClinicGeometry,
    picture: &ClinicPicture,
) -> WidgetResult<()> {
    cloud_panel(f, panel, map, "after weighting by one scan")?;
    let dpr = f.dpr;
    // Radius grows with the square root of w M, so dot area is proportional to weight.
    paint::dots(
        &mut f.ctx,
        panel,
        geometry
            .clouds
            .iter()
            .zip(&picture.weights)
            .flat_map(|((_, particles), weights)| {
                let m = weights.len().max(1) as f64;
                particles.iter().zip(weights).filter_map(move |(p, &w)| {
                    let r = 1.3 * libm::sqrt(w * m);
                    (r >= 0.35).then_some((p.x, p.y, r.min(9.0) * dpr))
                })
            }),
        f.pal.band.mix(0.55),
    )?;
    let mean_color = f.pal.mean.mix(1.0);
    for &(mx, my) in &picture.means {
        paint::cross(&mut f.ctx, panel, mx, my, 4.0 * dpr, 2.0 * dpr, mean_color)?;
    }
    truths(f, panel, geometry)
}

/// The Tempering Lab's map: walls, the particles, the estimate (cross) and the true
/// robot (disc with a heading tick). Painted directly ([`crate::paint`]).
pub fn tempering_map(
    vm: &TemperingVm,
    target: PageBackend<'_>,
    dpr: f64,
    dark: bool,
) -> WidgetResult<()> {
    let PaintFrame {
        mut ctx,
        pal,
        dpr,
        width: w,
        height: h,
    } = PaintFrame::new(target, dpr, dark)?;
    let map = vm.map();
    let panel = paint::MapPanel::fit(map, 0.0, 0.0, w, h, 22.0 * dpr, 6.0 * dpr);
    let text = match vm.last() {
        Some(r) => format!(
            "step {}: estimate {:.2} m from the robot{}",
            r.step,
            r.error,
            if r.kidnapped { " (kidnapped!)" } else { "" }
        ),
        None => "step 0: the cloud starts around the robot".to_string(),
    };
    paint::walls(&mut ctx, &panel, map, pal.wall)?;
    paint::title(&mut ctx, &panel, &text, 13.0 * dpr, pal.fg)?;
    let dot = 1.4 * dpr;
    paint::dots(
        &mut ctx,
        &panel,
        vm.lab()
            .particles()
            .iter()
            .map(|p| (p.state.x, p.state.y, dot)),
        pal.particle.mix(0.5),
    )?;
    if let Some(r) = vm.last() {
        let color = pal.mean.mix(1.0);
        paint::cross(
            &mut ctx,
            &panel,
            r.estimate.x,
            r.estimate.y,
            6.0 * dpr,
            2.5 * dpr,
            color,
        )?;
    }
    let truth = vm.lab().truth();
    let robot = pal.robot.mix(1.0);
    paint::dots(
        &mut ctx,
        &panel,
        std::iter::once((truth.x, truth.y, 5.0 * dpr)),
        robot,
    )?;
    let heading = 0.35;
    let tip = (
        truth.x + heading * libm::cos(truth.theta),
        truth.y + heading * libm::sin(truth.theta),
    );
    paint::segment(&mut ctx, &panel, (truth.x, truth.y), tip, 2.5 * dpr, robot)
}

/// Observed ESS / M against F3's exp(-kappa^2 s^2) over the recent steps (log axis),
/// with the kidnaps marked.
pub fn tempering_ess(
    vm: &TemperingVm,
    target: PageBackend<'_>,
    dpr: f64,
    dark: bool,
) -> WidgetResult<()> {
    let frame = Frame::new(target, dpr, dark)?;
    let pal = frame.pal;
    let hist = vm.history();
    const FLOOR: f64 = 1e-4;
    let first = hist.front().map_or(0.0, |p| p.step);
    // At least ten steps wide, so whole-step tick labels stay distinct.
    let last = hist.back().map_or(1.0, |p| p.step).max(first + 10.0);
    let mut chart = frame.chart(
        "ESS / M: observed vs exp(-k^2 s^2)",
        (38.0, 48.0),
        first..last,
        (FLOOR..1.5).log_scale(),
    )?;
    mesh(&mut chart, &frame)
        .x_desc("step")
        .x_labels(frame.x_ticks(5))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(plot_err)?;
    chart
        .draw_series(hist.iter().filter(|p| p.kidnapped).map(|p| {
            PathElement::new(
                vec![(p.step, FLOOR), (p.step, 1.5)],
                pal.particle.stroke_width(px(dpr, 1.5)),
            )
        }))
        .map_err(plot_err)?;
    let mut legend = Legend::default();
    labelled_line(
        &mut chart,
        &mut legend,
        hist.iter().map(|p| (p.step, p.predicted.max(FLOOR))),
        pal.band,
        "predicted exp(-k^2 s^2)",
        dpr,
    )?;
    labelled_line(
        &mut chart,
        &mut legend,
        hist.iter().map(|p| (p.step, p.observed.max(FLOOR))),
        pal.mean,
        "observed ESS / M",
        dpr,
    )?;
    draw_legend(&chart, &legend, SeriesLabelPosition::LowerLeft, &frame)?;
    frame.present()
}
