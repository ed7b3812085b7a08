//! Line charts as SVG (plotters) and PNG (the same SVG rasterised by resvg,
//! anti-aliased, at twice the nominal size: `render`), drawn with the DejaVu Sans font
//! shipped in `assets/fonts` (registered at first use, for plotters' text
//! layout and for resvg's text), so that the figures render the same on
//! every machine without system fonts.

use std::path::Path;
use std::sync::Once;

use plotters::coord::types::RangedCoordf64;
use plotters::element::ComposedElement;
pub use plotters::prelude::SeriesLabelPosition;
use plotters::prelude::*;

use crate::CliError;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Drawing units per nominal pixel. plotters places every vertex on a whole
/// pixel of its canvas, so the charts are drawn on a canvas of `SCALE`
/// times the nominal size (the SVG's `viewBox`; its `width` and `height`
/// stay nominal), which puts the curves' vertices on half pixels of the
/// PNG, rasterised at twice the nominal size: a curve is anti-aliased along
/// its path instead of being a staircase of nominal pixels (the default
/// stroke's PNG: 29 % of its curve's pixels partly covered, 4.9 % drawn on
/// nominal pixels).
pub const SCALE: u32 = 4;

/// `v` nominal pixels (sizes, margins, fonts, widths) in drawing units.
pub const fn px(v: u32) -> u32 {
    v * SCALE
}

/// The chart font at `size` nominal pixels.
pub fn font(size: u32) -> (&'static str, u32) {
    ("sans-serif", px(size))
}
static REGISTER: Once = Once::new();

/// One curve of a chart.
pub struct Series<'a> {
    pub label: &'a str,
    pub points: &'a [(f64, f64)],
    /// Drawn dashed (a fitted line, a curve that coincides with another).
    /// A dashed curve with an empty label takes the colour of the curve
    /// before it and has no legend entry (the fit of that curve).
    pub dashed: bool,
    /// A marker at every point (computed points joined by lines: each
    /// marked point is a run).
    pub marked: bool,
}

fn register() {
    REGISTER.call_once(|| {
        // The font is compiled in; registration can only fail on a corrupt file.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

fn bounds(series: &[Series]) -> (f64, f64, f64, f64) {
    let mut b = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in series {
        for &(x, y) in s.points {
            if x.is_finite() && y.is_finite() {
                b = (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y));
            }
        }
    }
    if !b.0.is_finite() {
        return (0.0, 1.0, 0.0, 1.0);
    }
    let pad = |lo: f64, hi: f64| {
        let d = if hi > lo {
            0.04 * (hi - lo)
        } else {
            0.5 * lo.abs().max(1.0)
        };
        (lo - d, hi + d)
    };
    let (x0, x1) = if b.1 > b.0 { (b.0, b.1) } else { pad(b.0, b.1) };
    let (y0, y1) = pad(b.2, b.3);
    (x0, x1, y0, y1)
}

/// What one chart shows besides its curves: texts, the x range, the
/// vertical markers and a second y-axis.
struct Frame<'a> {
    caption: Option<&'a str>,
    x_label: &'a str,
    y_label: &'a str,
    /// The x range (default: the curves' extent).
    x_range: Option<(f64, f64)>,
    markers: &'a [Marker<'a>],
    /// Names each marker in the legend (the bottom panel of a stack; the
    /// others draw the lines alone).
    marker_labels: bool,
    secondary: Option<&'a Secondary<'a>>,
    /// Keeps room on the right for a second axis that another panel of the
    /// stack has.
    room_right: bool,
}

impl<'a> Frame<'a> {
    fn new(x_label: &'a str, y_label: &'a str) -> Self {
        Frame {
            caption: None,
            x_label,
            y_label,
            x_range: None,
            markers: &[],
            marker_labels: false,
            secondary: None,
            room_right: false,
        }
    }
}

impl<'a> Series<'a> {
    /// A solid curve without point markers.
    pub fn solid(label: &'a str, points: &'a [(f64, f64)]) -> Self {
        Series {
            label,
            points,
            dashed: false,
            marked: false,
        }
    }
}

/// A vertical line across a chart at `x` (an event: the film's rupture),
/// dashed grey, named in the legend.
pub struct Marker<'a> {
    pub x: f64,
    pub label: &'a str,
}

/// Curves on a second y-axis, on the right (a quantity of another scale:
/// the micron-scale lift on the film beside the millimetre lift after).
pub struct Secondary<'a> {
    pub y_label: &'a str,
    pub series: Vec<Series<'a>>,
}

/// Tick labels with as many decimals as the range `y0..y1` needs, and no
/// "-0".
fn tick_label(y0: f64, y1: f64) -> impl Fn(&f64) -> String {
    let decimals = (2.0 - (y1 - y0).log10().floor()).clamp(0.0, 8.0) as usize;
    move |v: &f64| {
        let s = format!("{:.*}", decimals, v);
        if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
            s[1..].to_string()
        } else {
            s
        }
    }
}

/// Draws one chart into `area`: axes, markers, curves, legend.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    frame: &Frame,
    series: &[Series],
    legend: SeriesLabelPosition,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let (mut x0, mut x1, y0, y1) = bounds(series);
    if let Some((a, b)) = frame.x_range {
        (x0, x1) = (a, b);
    }
    let mut builder = ChartBuilder::on(area);
    if let Some(c) = frame.caption {
        builder.caption(c, font(26));
    }
    builder
        .margin(px(18))
        // Room for the last x tick label, centred on the right edge (or,
        // in a stack with a second axis, for that axis: every panel's plot
        // is then as wide).
        .margin_right(px(if frame.room_right { 103 } else { 36 }))
        // A panel without an axis label (one of a stack above the bottom
        // one) needs room for its tick labels only.
        .x_label_area_size(px(if frame.x_label.is_empty() { 30 } else { 55 }))
        .y_label_area_size(px(95));
    if frame.secondary.is_some() {
        builder.right_y_label_area_size(px(95)).margin_right(px(8));
    }
    let chart = builder
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|x| e(&x))?;
    let Some(second) = frame.secondary else {
        let mut chart = chart;
        configure_mesh(&mut chart, frame, (y0, y1))?;
        draw_markers(&mut chart, frame, (y0, y1))?;
        draw_curves(&mut chart, series)?;
        return draw_legend(&mut chart, legend);
    };
    // The second axis takes the right label area before the mesh is drawn
    // (the primary's tick labels would go there too).
    let (_, _, s0, s1) = bounds(&second.series);
    let mut chart = chart.set_secondary_coord(x0..x1, s0..s1);
    configure_mesh(&mut chart, frame, (y0, y1))?;
    let slab = tick_label(s0, s1);
    chart
        .configure_secondary_axes()
        .y_desc(second.y_label)
        .label_style(font(17))
        .axis_desc_style(font(19))
        .y_label_formatter(&slab)
        .axis_style(BLACK.stroke_width(px(1)))
        .draw()
        .map_err(|x| e(&x))?;
    draw_markers(&mut chart, frame, (y0, y1))?;
    draw_curves(&mut chart, series)?;
    // The secondary curves follow the primary ones in the palette and the
    // legend; their labels say which axis they belong to.
    let first = series.iter().filter(|s| !is_companion(s)).count();
    for (k, s) in second.series.iter().enumerate() {
        let color = Palette99::pick(first + k).to_rgba();
        let points = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        chart
            .draw_secondary_series(LineSeries::new(points, color.stroke_width(px(2))))
            .map_err(|x| e(&x))?
            .label(s.label)
            .legend(move |at| legend_sample(color, false, at));
    }
    draw_legend(&mut chart, legend)
}

/// The axes, grid and tick labels of a chart over `y0..y1`.
fn configure_mesh<'a, DB>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    frame: &Frame,
    (y0, y1): (f64, f64),
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
{
    let ylab = tick_label(y0, y1);
    chart
        .configure_mesh()
        .x_desc(frame.x_label)
        .y_desc(frame.y_label)
        .label_style(font(17))
        .axis_desc_style(font(19))
        .y_label_formatter(&ylab)
        .axis_style(BLACK.stroke_width(px(1)))
        .bold_line_style(BLACK.mix(0.2).stroke_width(px(1)))
        .set_all_tick_mark_size(px(5))
        // No minor grid: cleaner figures, and PNGs a fifth of the size.
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(|x| x.to_string())
}

/// The dashed vertical lines of `frame.markers` over `y0..y1`, with legend
/// entries if the frame names them.
fn draw_markers<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    frame: &Frame,
    (y0, y1): (f64, f64),
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let grey = BLACK.mix(0.55);
    for m in frame.markers.iter().filter(|m| m.x.is_finite()) {
        let drawn = chart
            .draw_series(DashedLineSeries::new(
                [(m.x, y0), (m.x, y1)],
                px(6),
                px(4),
                grey.stroke_width(px(2)),
            ))
            .map_err(|x| x.to_string())?;
        if frame.marker_labels {
            drawn
                .label(m.label)
                .legend(move |at| legend_sample(grey, true, at));
        }
    }
    Ok(())
}

/// A legend position that draws none: for a panel of a stack whose curves
/// another panel's legend names.
pub const NO_LEGEND: SeriesLabelPosition = SeriesLabelPosition::Coordinate(i32::MIN, i32::MIN);

/// A dashed curve with an empty label: the companion (a fit) of the curve
/// before it, in its colour and without a legend entry.
fn is_companion(s: &Series) -> bool {
    s.dashed && s.label.is_empty()
}

/// Each curve's colour, and whether it is a companion (a fit) of the curve
/// before it: a companion takes that curve's colour, the others the
/// palette in turn.
fn colours(series: &[Series]) -> Vec<(RGBAColor, bool)> {
    let mut next = 0;
    series
        .iter()
        .map(|s| {
            let companion = is_companion(s) && next > 0;
            if !companion {
                next += 1;
            }
            (Palette99::pick(next - 1).to_rgba(), companion)
        })
        .collect()
}

/// A legend sample: two segments (one line drawn twice, or a dash and a gap).
type LegendSample<DB> =
    ComposedElement<(i32, i32), DB, PathElement<(i32, i32)>, PathElement<(i32, i32)>>;

/// The legend's sample of a curve, drawn as the curve is: dashed or whole.
fn legend_sample<DB: DrawingBackend>(
    color: RGBAColor,
    dashed: bool,
    (x, y): (i32, i32),
) -> LegendSample<DB> {
    let style = color.stroke_width(px(3));
    let u = px(1) as i32;
    let ((a0, a1), (b0, b1)) = if dashed {
        ((0, 9 * u), (15 * u, 24 * u))
    } else {
        ((0, 24 * u), (0, 24 * u))
    };
    EmptyElement::at((x, y))
        + PathElement::new(vec![(a0, 0), (a1, 0)], style)
        + PathElement::new(vec![(b0, 0), (b1, 0)], style)
}

/// The curves of `series` on `chart` (finite points only), each with its
/// legend entry: a dashed curve with an empty label takes the colour of
/// the curve before it and has no legend entry.
fn draw_curves<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    series: &[Series],
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    for (s, (color, companion)) in series.iter().zip(colours(series)) {
        let points = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        let drawn = if s.dashed {
            chart.draw_series(DashedLineSeries::new(
                points,
                px(9),
                px(6),
                color.stroke_width(px(2)),
            ))
        } else {
            chart.draw_series(LineSeries::new(points, color.stroke_width(px(2))))
        };
        let drawn = drawn.map_err(|x| e(&x))?;
        if !companion {
            let dashed = s.dashed;
            drawn
                .label(s.label)
                .legend(move |at| legend_sample(color, dashed, at));
        }
        if s.marked {
            let points = s
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite());
            chart
                .draw_series(points.map(|&p| Circle::new(p, px(4), color.filled())))
                .map_err(|x| e(&x))?;
        }
    }
    Ok(())
}

/// The legend of the curves drawn on `chart`, at `legend`.
fn draw_legend<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    legend: SeriesLabelPosition,
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    if legend == NO_LEGEND {
        return Ok(());
    }
    chart
        .configure_series_labels()
        .margin(px(5))
        .legend_area_size(px(30))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.stroke_width(px(1)))
        .label_font(font(17))
        .position(legend)
        .draw()
        .map_err(|x| x.to_string())?;
    Ok(())
}

/// Prints the figures `names` (each `.png` and `.svg`) written in `dir`.
pub fn print_written(dir: &Path, names: &[&str]) {
    let files: Vec<String> = names
        .iter()
        .flat_map(|n| ["png", "svg"].map(|e| dir.join(format!("{n}.{e}")).display().to_string()))
        .collect();
    println!("  plots: {}", files.join(", "));
}

/// Writes `base.png` and `base.svg` (1000 x 650 px), legend upper right.
pub fn line_chart(
    base: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), CliError> {
    line_chart_at(
        base,
        title,
        x_label,
        y_label,
        series,
        SeriesLabelPosition::UpperRight,
    )
}

/// [`line_chart`] with the legend at `legend`.
pub fn line_chart_at(
    base: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    legend: SeriesLabelPosition,
) -> Result<(), CliError> {
    let labels = coincidence_labels(series);
    let shown = with_labels(series, &labels);
    render(base, (1000, 650), |root| {
        let frame = Frame {
            caption: Some(title),
            ..Frame::new(x_label, y_label)
        };
        draw_panel(root, &frame, &shown, legend)
    })
}

/// [`line_chart`] with the legend under the chart, one entry a line, off
/// the data whatever the curves do (for many curves with long labels).
pub fn line_chart_legend_below(
    base: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), CliError> {
    let labels = coincidence_labels(series);
    let shown = with_labels(series, &labels);
    let entries: Vec<(RGBAColor, &Series)> = colours(&shown)
        .into_iter()
        .zip(&shown)
        .filter(|((_, companion), _)| !companion)
        .map(|((c, _), s)| (c, s))
        .collect();
    const ROW: u32 = 26;
    let below = 20 + ROW * entries.len() as u32;
    render(base, (1000, 650 + below), |root| {
        let e = |x: &dyn std::fmt::Display| x.to_string();
        let (chart, legend) = root.split_vertically(px(650));
        let frame = Frame {
            caption: Some(title),
            ..Frame::new(x_label, y_label)
        };
        draw_panel(&chart, &frame, &shown, NO_LEGEND)?;
        // Aligned with the plot's left edge (margin + y label area).
        let x = px(18 + 95) as i32;
        for (k, (color, s)) in entries.iter().enumerate() {
            let y = px(ROW * k as u32 + ROW / 2) as i32;
            legend
                .draw(&legend_sample(*color, s.dashed, (x, y)))
                .map_err(|x| e(&x))?;
            let text = Text::new(
                s.label.to_string(),
                (x + px(32) as i32, y - px(10) as i32),
                font(17),
            );
            legend.draw(&text).map_err(|x| e(&x))?;
        }
        Ok(())
    })
}

/// For each curve that lies on an earlier one, its legend label saying so
/// (it is then drawn dashed).
fn coincidence_labels(series: &[Series]) -> Vec<Option<String>> {
    (0..series.len())
        .map(|i| {
            coincides_with(series, i).map(|(j, d)| {
                // The other curve by its name alone (its own notes, such as
                // a fitted slope, would double the legend's width).
                let other = series[j]
                    .label
                    .split(" (")
                    .next()
                    .unwrap_or(series[j].label);
                format!(
                    "{} (dashed: on {other} to {d:.1e} of the range)",
                    series[i].label
                )
            })
        })
        .collect()
}

/// `series` with the labels of [`coincidence_labels`], dashed where given.
fn with_labels<'a>(series: &[Series<'a>], labels: &'a [Option<String>]) -> Vec<Series<'a>> {
    series
        .iter()
        .zip(labels)
        .map(|(s, l)| Series {
            label: l.as_deref().unwrap_or(s.label),
            points: s.points,
            dashed: s.dashed || l.is_some(),
            marked: s.marked,
        })
        .collect()
}

/// The first earlier curve that curve `i` lies on — same abscissae, every
/// ordinate within 1e-3 of the chart's y-range — and the largest difference
/// relative to that range. Fitted companions (no label) take no part.
fn coincides_with(series: &[Series], i: usize) -> Option<(usize, f64)> {
    let (_, _, lo, hi) = bounds(series);
    let range = hi - lo;
    let pi = series[i].points;
    if series[i].label.is_empty() || range.is_nan() || range <= 0.0 || pi.len() < 2 {
        return None;
    }
    (0..i).find_map(|j| {
        let pj = series[j].points;
        if series[j].label.is_empty() || pj.len() != pi.len() {
            return None;
        }
        let mut worst: f64 = 0.0;
        for (a, b) in pi.iter().zip(pj) {
            if a.0 != b.0 {
                return None;
            }
            worst = worst.max((a.1 - b.1).abs() / range);
        }
        (worst <= 1e-3).then_some((j, worst))
    })
}

/// One panel of a stacked chart: its y-axis label, curves and where its
/// legend goes, and curves on a second y-axis if any.
pub struct Panel<'a> {
    pub y_label: &'a str,
    pub series: Vec<Series<'a>>,
    pub legend: SeriesLabelPosition,
    pub secondary: Option<Secondary<'a>>,
}

/// Panels stacked on one shared x-axis range (each with its own y-axis
/// and units, the x-axis label once, under the bottom panel), `base.png`
/// and `base.svg`, 1000 px wide, 260 px per panel; `markers` cross every
/// panel, named in the bottom one's legend.
pub fn stacked_chart(
    base: &Path,
    title: &str,
    x_label: &str,
    panels: &[Panel],
    markers: &[Marker],
) -> Result<(), CliError> {
    let all: Vec<&Series> = panels.iter().flat_map(|p| p.series.iter()).collect();
    let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &all {
        for &(x, _) in s.points {
            if x.is_finite() {
                x0 = x0.min(x);
                x1 = x1.max(x);
            }
        }
    }
    if x1.is_nan() || x0.is_nan() || x1 <= x0 {
        (x0, x1) = (0.0, 1.0);
    }
    let height = 60 + 260 * panels.len() as u32;
    render(base, (1000, height), |root| {
        let e = |x: &dyn std::fmt::Display| x.to_string();
        let root = root.titled(title, font(26)).map_err(|x| e(&x))?;
        let areas = root.split_evenly((panels.len(), 1));
        let last = panels.len().saturating_sub(1);
        for (k, (area, p)) in areas.iter().zip(panels).enumerate() {
            let frame = Frame {
                x_range: Some((x0, x1)),
                markers,
                marker_labels: k == last,
                secondary: p.secondary.as_ref(),
                room_right: p.secondary.is_none() && panels.iter().any(|q| q.secondary.is_some()),
                // One axis label under the stack.
                ..Frame::new(if k == last { x_label } else { "" }, p.y_label)
            };
            draw_panel(area, &frame, &p.series, p.legend.clone())?;
        }
        Ok(())
    })
}

mod heat;
mod histogram;
mod log;
mod render;

pub use heat::*;
pub use histogram::*;
pub use log::*;
use render::render;
