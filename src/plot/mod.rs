//! Line charts as SVG (plotters) and PNG (the same SVG rasterised by resvg,
//! anti-aliased, at twice the nominal size), drawn with the DejaVu Sans font
//! shipped in `assets/fonts` (registered at first use, for plotters' text
//! layout and for resvg's text), so that the figures render the same on
//! every machine without system fonts.

use std::path::Path;
use std::sync::{Arc, Once, OnceLock};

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

/// Draws one chart into `area`: axes, curves, legend.
#[allow(clippy::too_many_arguments)] // one chart: its area, texts, curves and legend
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    caption: Option<&str>,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    legend: SeriesLabelPosition,
    x_range: Option<(f64, f64)>,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let (mut x0, mut x1, y0, y1) = bounds(series);
    if let Some((a, b)) = x_range {
        (x0, x1) = (a, b);
    }
    // Tick labels with as many decimals as the range needs, and no "-0".
    let decimals = (2.0 - (y1 - y0).log10().floor()).clamp(0.0, 8.0) as usize;
    let ylab = move |v: &f64| {
        let s = format!("{:.*}", decimals, v);
        if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
            s[1..].to_string()
        } else {
            s
        }
    };
    let mut builder = ChartBuilder::on(area);
    if let Some(c) = caption {
        builder.caption(c, font(26));
    }
    let mut chart = builder
        .margin(px(18))
        // Room for the last x tick label, centred on the right edge.
        .margin_right(px(36))
        // A panel without an axis label (one of a stack above the bottom
        // one) needs room for its tick labels only.
        .x_label_area_size(px(if x_label.is_empty() { 30 } else { 55 }))
        .y_label_area_size(px(95))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(font(17))
        .axis_desc_style(font(19))
        .y_label_formatter(&ylab)
        .axis_style(BLACK.stroke_width(px(1)))
        .bold_line_style(BLACK.mix(0.2).stroke_width(px(1)))
        .set_all_tick_mark_size(px(5))
        // No minor grid: cleaner figures, and PNGs a fifth of the size.
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(|x| e(&x))?;
    draw_curves(&mut chart, series, legend)
}

/// A legend position that draws none: for a panel of a stack whose curves
/// another panel's legend names.
pub const NO_LEGEND: SeriesLabelPosition = SeriesLabelPosition::Coordinate(i32::MIN, i32::MIN);

/// The curves of `series` on `chart` (finite points only) and their legend
/// at `legend`: a dashed curve with an empty label takes the colour of the
/// curve before it and has no legend entry.
fn draw_curves<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    series: &[Series],
    legend: SeriesLabelPosition,
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let mut next = 0;
    for s in series {
        let companion = s.dashed && s.label.is_empty() && next > 0;
        if !companion {
            next += 1;
        }
        let color = Palette99::pick(next - 1).to_rgba();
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
            // The legend's sample is drawn as the curve is: dashed or whole.
            let dashed = s.dashed;
            drawn.label(s.label).legend(move |(x, y)| {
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
            });
        }
    }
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
        .map_err(|x| e(&x))?;
    Ok(())
}

/// The font database of the PNG rasteriser: the shipped DejaVu Sans, also
/// as the generic `sans-serif` the SVG asks for.
fn font_database() -> Arc<resvg::usvg::fontdb::Database> {
    static DB: OnceLock<Arc<resvg::usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_font_data(FONT.to_vec());
        db.set_sans_serif_family("DejaVu Sans");
        Arc::new(db)
    })
    .clone()
}

/// Draws with `paint` into an SVG of `size` nominal pixels (a canvas of
/// [`SCALE`] times that), writes `base.svg`, and rasterises the same SVG to
/// `base.png` at twice the nominal size.
fn render(
    base: &Path,
    size: (u32, u32),
    paint: impl FnOnce(&DrawingArea<SVGBackend, plotters::coord::Shift>) -> Result<(), String>,
) -> Result<(), CliError> {
    register();
    let png = base.with_extension("png");
    let svg_path = base.with_extension("svg");
    let fail =
        |p: &Path, msg: String| CliError::Input(format!("cannot draw {}: {msg}", p.display()));
    let mut svg = String::new();
    let canvas = (px(size.0), px(size.1));
    {
        let root = SVGBackend::with_string(&mut svg, canvas).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|x| fail(&svg_path, x.to_string()))?;
        paint(&root).map_err(|m| fail(&svg_path, m))?;
        root.present().map_err(|x| fail(&svg_path, x.to_string()))?;
    }
    // The nominal size, the canvas as the viewBox.
    let svg = svg.replacen(
        &format!("<svg width=\"{}\" height=\"{}\"", canvas.0, canvas.1),
        &format!("<svg width=\"{}\" height=\"{}\"", size.0, size.1),
        1,
    );
    std::fs::write(&svg_path, &svg).map_err(|source| CliError::Write {
        path: svg_path.display().to_string(),
        source,
    })?;
    let mut opt = resvg::usvg::Options {
        font_family: "DejaVu Sans".into(),
        ..Default::default()
    };
    opt.fontdb = font_database();
    let tree = resvg::usvg::Tree::from_str(&svg, &opt).map_err(|x| fail(&png, x.to_string()))?;
    // usvg maps the viewBox onto the nominal size.
    let scale = 2.0;
    let (w, h) = (size.0 * 2, size.1 * 2);
    let mut pixmap = resvg::tiny_skia::Pixmap::new(w, h)
        .ok_or_else(|| fail(&png, format!("cannot allocate {w} x {h} pixels")))?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    write_rgb_png(&png, w, h, pixmap.data()).map_err(|m| fail(&png, m))
}

/// Writes opaque RGBA pixels as an RGB PNG at the best compression.
fn write_rgb_png(path: &Path, w: u32, h: u32, rgba: &[u8]) -> Result<(), String> {
    let rgb: Vec<u8> = rgba
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Best);
    enc.set_filter(png::FilterType::Paeth);
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(&rgb).map_err(|e| e.to_string())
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
    // A curve that lies on an earlier one is dashed, and its legend says so.
    let labels: Vec<Option<String>> = (0..series.len())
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
        .collect();
    let shown: Vec<Series> = series
        .iter()
        .zip(&labels)
        .map(|(s, l)| Series {
            label: l.as_deref().unwrap_or(s.label),
            points: s.points,
            dashed: s.dashed || l.is_some(),
        })
        .collect();
    render(base, (1000, 650), |root| {
        draw_panel(root, Some(title), x_label, y_label, &shown, legend, None)
    })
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
/// legend goes.
pub struct Panel<'a> {
    pub y_label: &'a str,
    pub series: Vec<Series<'a>>,
    pub legend: SeriesLabelPosition,
}

/// Panels stacked on one shared x-axis range (each with its own y-axis
/// and units, the x-axis label once, under the bottom panel), `base.png`
/// and `base.svg`, 1000 px wide, 260 px per panel.
pub fn stacked_chart(
    base: &Path,
    title: &str,
    x_label: &str,
    panels: &[Panel],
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
            draw_panel(
                area,
                None,
                // One axis label under the stack.
                if k == last { x_label } else { "" },
                p.y_label,
                &p.series,
                p.legend.clone(),
                Some((x0, x1)),
            )?;
        }
        Ok(())
    })
}

mod heat;
mod histogram;
mod log;

pub use heat::*;
pub use histogram::*;
pub use log::*;
