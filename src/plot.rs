//! Line charts as PNG and SVG with plotters, drawn with the DejaVu Sans
//! font shipped in `assets/fonts` (registered at first use), so that the
//! figures render the same on every machine without system fonts.

use std::path::Path;
use std::sync::Once;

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

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    legend: SeriesLabelPosition,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let (x0, x1, y0, y1) = bounds(series);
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
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 26))
        .margin(18)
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
    root.present().map_err(|x| e(&x))?;
    Ok(())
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
    register();
    let png = base.with_extension("png");
    let svg = base.with_extension("svg");
    let fail =
        |p: &Path, msg: String| CliError::Input(format!("cannot draw {}: {msg}", p.display()));
    draw(
        BitMapBackend::new(&png, (1000, 650)).into_drawing_area(),
        title,
        x_label,
        y_label,
        series,
        legend.clone(),
    )
    .map_err(|m| fail(&png, m))?;
    draw(
        SVGBackend::new(&svg, (1000, 650)).into_drawing_area(),
        title,
        x_label,
        y_label,
        series,
        legend,
    )
    .map_err(|m| fail(&svg, m))?;
    Ok(())
}
