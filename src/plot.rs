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

static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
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
        builder.caption(c, ("sans-serif", 26));
    }
    let mut chart = builder
        .margin(18)
        // Room for the last x tick label, centred on the right edge.
        .margin_right(36)
        .x_label_area_size(55)
        .y_label_area_size(95)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 17))
        .axis_desc_style(("sans-serif", 19))
        .y_label_formatter(&ylab)
        // No minor grid: cleaner figures, and PNGs a fifth of the size.
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(|x| e(&x))?;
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
            chart.draw_series(DashedLineSeries::new(points, 9, 6, color.stroke_width(2)))
        } else {
            chart.draw_series(LineSeries::new(points, color.stroke_width(2)))
        };
        let drawn = drawn.map_err(|x| e(&x))?;
        if !companion {
            drawn.label(s.label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3))
            });
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 17))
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

/// Draws with `paint` into an SVG of `size` pixels, writes `base.svg`, and
/// rasterises the same SVG to `base.png` at twice the size.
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
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|x| fail(&svg_path, x.to_string()))?;
        paint(&root).map_err(|m| fail(&svg_path, m))?;
        root.present().map_err(|x| fail(&svg_path, x.to_string()))?;
    }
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
/// and units), `base.png` and `base.svg`, 1000 px wide, 260 px per panel.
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
        let root = root.titled(title, ("sans-serif", 26)).map_err(|x| e(&x))?;
        let areas = root.split_evenly((panels.len(), 1));
        for (area, p) in areas.iter().zip(panels) {
            draw_panel(
                area,
                None,
                x_label,
                p.y_label,
                &p.series,
                p.legend.clone(),
                Some((x0, x1)),
            )?;
        }
        Ok(())
    })
}

/// Histogram bins of `values`: the Freedman–Diaconis width `2 IQR n^(-1/3)`,
/// between 5 and 60 bins over `[min, max]`. Each bin is `(lo, hi, count)`;
/// the last bin includes its upper edge.
pub fn histogram(values: &[f64]) -> Vec<(f64, f64, usize)> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return Vec::new();
    }
    v.sort_by(f64::total_cmp);
    let (lo, hi) = (v[0], v[v.len() - 1]);
    let n = v.len() as f64;
    let q = |p: f64| stiction_solver::study::stats::quantile(&v, p).unwrap_or(lo);
    let iqr = q(0.75) - q(0.25);
    let bins = if hi > lo && iqr > 0.0 {
        ((hi - lo) / (2.0 * iqr * n.powf(-1.0 / 3.0))).ceil() as usize
    } else {
        n.sqrt().ceil() as usize
    }
    .clamp(5, 60);
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        let d = 0.5 * lo.abs().max(1e-300) * 1e-6;
        (lo - d, hi + d)
    };
    let w = (hi - lo) / bins as f64;
    let mut counts = vec![0usize; bins];
    for x in &v {
        let k = (((x - lo) / w) as usize).min(bins - 1);
        counts[k] += 1;
    }
    counts
        .into_iter()
        .enumerate()
        .map(|(k, c)| (lo + k as f64 * w, lo + (k + 1) as f64 * w, c))
        .collect()
}

/// A histogram (counts) above the empirical distribution function of the
/// same values, on one x-axis: `base.png` and `base.svg`.
pub fn histogram_chart(
    base: &Path,
    title: &str,
    x_label: &str,
    bins: &[(f64, f64, usize)],
    ecdf: &[(f64, f64)],
) -> Result<(), CliError> {
    let (x0, x1) = match (bins.first(), bins.last()) {
        (Some(a), Some(b)) => (a.0, b.1),
        _ => (0.0, 1.0),
    };
    let pad = 0.03 * (x1 - x0);
    let (x0, x1) = (x0 - pad, x1 + pad);
    let top = bins.iter().map(|b| b.2).max().unwrap_or(1).max(1) as f64 * 1.08;
    render(base, (1000, 700), |root| {
        let e = |x: &dyn std::fmt::Display| x.to_string();
        let root = root.titled(title, ("sans-serif", 26)).map_err(|x| e(&x))?;
        let (upper, lower) = root.split_vertically(360);
        let mut chart = ChartBuilder::on(&upper)
            .margin(18)
            .margin_right(36)
            .x_label_area_size(40)
            .y_label_area_size(95)
            .build_cartesian_2d(x0..x1, 0.0..top)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .y_desc("samples per bin")
            .label_style(("sans-serif", 17))
            .axis_desc_style(("sans-serif", 19))
            .y_label_formatter(&|v: &f64| format!("{v:.0}"))
            .light_line_style(TRANSPARENT)
            .draw()
            .map_err(|x| e(&x))?;
        let fill = Palette99::pick(0).mix(0.55).filled();
        chart
            .draw_series(
                bins.iter()
                    .map(|&(a, b, c)| Rectangle::new([(a, 0.0), (b, c as f64)], fill)),
            )
            .map_err(|x| e(&x))?;
        chart
            .draw_series(bins.iter().map(|&(a, b, c)| {
                Rectangle::new(
                    [(a, 0.0), (b, c as f64)],
                    Palette99::pick(0).stroke_width(1),
                )
            }))
            .map_err(|x| e(&x))?;
        let steps: Vec<(f64, f64)> = ecdf
            .iter()
            .enumerate()
            .flat_map(|(i, &(x, f))| {
                let before = if i == 0 { 0.0 } else { ecdf[i - 1].1 };
                [(x, before), (x, f)]
            })
            .collect();
        let panel = [Series {
            label: "empirical distribution function",
            points: &steps,
            dashed: false,
        }];
        draw_panel(
            &lower,
            None,
            x_label,
            "fraction of samples <= x",
            &panel,
            // An ECDF rises from lower left to upper right: upper left is free.
            SeriesLabelPosition::UpperLeft,
            Some((x0, x1)),
        )
    })
}

/// One panel of [`heat_map`]: a nodal field on the polar grid of the land,
/// drawn unrolled (angle across, radius up), each node over its lumped area.
pub struct HeatPanel<'a> {
    pub caption: String,
    /// Node radii, ring by ring (`n_r + 1` of them), mm.
    pub radii: &'a [f64],
    /// Nodes per ring.
    pub n_phi: usize,
    /// The field at every node (ring by ring), in the colour bar's unit.
    pub value: &'a [f64],
    /// Nodes inside the outlined region (the cavity).
    pub outlined: &'a [bool],
}

/// Viridis, by linear interpolation between five of its colours; `t` in [0, 1].
fn viridis(t: f64) -> RGBColor {
    const C: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = t.clamp(0.0, 1.0) * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f64;
    let mix = |a: f64, b: f64| (a + f * (b - a)).round() as u8;
    let (a, b) = (C[k], C[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The dual-cell edges of the nodes of one ring direction: midpoints
/// between nodes, the ends clipped to the first and last node.
fn dual_edges(nodes: &[f64]) -> Vec<f64> {
    let mut e = Vec::with_capacity(nodes.len() + 1);
    e.push(nodes[0]);
    e.extend(nodes.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(nodes[nodes.len() - 1]);
    e
}

/// Draws one heat-map panel and its colour bar into `area`.
fn draw_heat_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &HeatPanel,
    x_label: &str,
    y_label: &str,
    bar_label: &str,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let (map_area, bar_area) = area.split_horizontally(area.dim_in_pixel().0 as i32 - 150);
    let rings = panel.radii.len();
    let n_phi = panel.n_phi;
    let (r0, r1) = (panel.radii[0], panel.radii[rings - 1]);
    let (lo, hi) = panel
        .value
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let span = if hi > lo { hi - lo } else { 1.0 };
    let mut chart = ChartBuilder::on(&map_area)
        .caption(&panel.caption, ("sans-serif", 19))
        .margin(10)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..360.0, r0..r1)
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels(9)
        .x_label_formatter(&|v: &f64| format!("{v:.0}"))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(TRANSPARENT)
        .bold_line_style(TRANSPARENT)
        .draw()
        .map_err(|x| e(&x))?;
    let r_edges = dual_edges(panel.radii);
    let dphi = 360.0 / n_phi as f64;
    // Angular dual cells: node j spans phi_j -+ dphi/2; node 0 is split
    // between both ends of [0, 360].
    let phi_cells = |j: usize| -> Vec<(f64, f64)> {
        let c = j as f64 * dphi;
        if j == 0 {
            vec![(0.0, 0.5 * dphi), (360.0 - 0.5 * dphi, 360.0)]
        } else {
            vec![(c - 0.5 * dphi, c + 0.5 * dphi)]
        }
    };
    let mut cells = Vec::with_capacity(rings * (n_phi + 1));
    for i in 0..rings {
        for j in 0..n_phi {
            let color = viridis((panel.value[i * n_phi + j] - lo) / span);
            for (a, b) in phi_cells(j) {
                cells.push(Rectangle::new(
                    [(a, r_edges[i]), (b, r_edges[i + 1])],
                    color.filled(),
                ));
            }
        }
    }
    chart.draw_series(cells).map_err(|x| e(&x))?;
    // The outline: every dual-cell edge between an outlined node and one
    // that is not.
    let inside = |i: usize, j: usize| panel.outlined[i * n_phi + j % n_phi];
    let mut edges = Vec::new();
    for i in 0..rings {
        for j in 0..n_phi {
            if inside(i, j) != inside(i, j + 1) {
                let phi = j as f64 * dphi + 0.5 * dphi;
                edges.push(vec![(phi, r_edges[i]), (phi, r_edges[i + 1])]);
            }
            if i + 1 < rings && inside(i, j) != inside(i + 1, j) {
                for (a, b) in phi_cells(j) {
                    edges.push(vec![(a, r_edges[i + 1]), (b, r_edges[i + 1])]);
                }
            }
        }
    }
    chart
        .draw_series(
            edges
                .into_iter()
                .map(|p| PathElement::new(p, WHITE.stroke_width(2))),
        )
        .map_err(|x| e(&x))?;
    // The colour bar.
    let mut bar = ChartBuilder::on(&bar_area)
        .margin_top(40)
        .margin_bottom(55)
        .margin_right(10)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..1.0, lo..lo + span)
        .map_err(|x| e(&x))?;
    let decimals = (2.0 - span.log10().floor()).clamp(0.0, 6.0) as usize;
    bar.configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .y_desc(bar_label)
        .y_labels(5)
        .y_label_formatter(&|v: &f64| format!("{:.*}", decimals, v))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(TRANSPARENT)
        .bold_line_style(TRANSPARENT)
        .draw()
        .map_err(|x| e(&x))?;
    let steps = 64;
    bar.draw_series((0..steps).map(|k| {
        let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
        Rectangle::new(
            [(0.0, lo + a * span), (1.0, lo + b * span)],
            viridis(0.5 * (a + b)).filled(),
        )
    }))
    .map_err(|x| e(&x))?;
    Ok(())
}

/// Heat maps of nodal fields on the land, stacked (1000 px wide, 250 px
/// per panel), each with its own colour bar; `base.png` and `base.svg`.
pub fn heat_map(
    base: &Path,
    title: &str,
    labels: (&str, &str, &str),
    panels: &[HeatPanel],
) -> Result<(), CliError> {
    let height = 60 + 250 * panels.len() as u32;
    render(base, (1000, height), |root| {
        let e = |x: &dyn std::fmt::Display| x.to_string();
        let root = root.titled(title, ("sans-serif", 24)).map_err(|x| e(&x))?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        for (area, p) in areas.iter().zip(panels) {
            draw_heat_panel(area, p, labels.0, labels.1, labels.2)?;
        }
        Ok(())
    })
}
