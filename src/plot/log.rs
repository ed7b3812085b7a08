//! Charts on logarithmic axes (the p–V diagram of a cycle).

use std::path::Path;

use plotters::prelude::*;

use super::*;
use crate::CliError;

/// Writes `base.png` and `base.svg` (1000 x 700 px): the curves on
/// log–log axes (positive points only), legend at `legend`.
pub fn log_log_chart(
    base: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    legend: SeriesLabelPosition,
) -> Result<(), CliError> {
    let positive: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .copied()
                .filter(|p| p.0 > 0.0 && p.1 > 0.0 && p.0.is_finite() && p.1.is_finite())
                .collect()
        })
        .collect();
    let mut b = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in positive.iter().flatten() {
        b = (b.0.min(p.0), b.1.max(p.0), b.2.min(p.1), b.3.max(p.1));
    }
    if !(b.0.is_finite() && b.1 > b.0 && b.3 > b.2) {
        b = (1.0, 10.0, 1.0, 10.0);
    }
    // A margin of 4 % of each decade span.
    let pad = |lo: f64, hi: f64| {
        let f = (hi / lo).powf(0.04);
        (lo / f, hi * f)
    };
    let ((x0, x1), (y0, y1)) = (pad(b.0, b.1), pad(b.2, b.3));
    render(base, (1000, 700), |root| {
        let e = |x: &dyn std::fmt::Display| x.to_string();
        let mut chart = ChartBuilder::on(root)
            .caption(title, font(26))
            .margin(px(18))
            .margin_right(px(36))
            .x_label_area_size(px(55))
            .y_label_area_size(px(95))
            .build_cartesian_2d(log_range(x0, x1), log_range(y0, y1))
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(font(17))
            .axis_desc_style(font(19))
            .x_labels(12)
            .y_labels(12)
            .x_label_formatter(&|v| short(*v))
            .y_label_formatter(&|v| short(*v))
            .light_line_style(TRANSPARENT)
            .bold_line_style(BLACK.mix(0.2).stroke_width(px(1)))
            .axis_style(BLACK.stroke_width(px(1)))
            .set_all_tick_mark_size(px(5))
            .draw()
            .map_err(|x| e(&x))?;
        let shown: Vec<Series> = series
            .iter()
            .zip(&positive)
            .map(|(s, pts)| Series {
                label: s.label,
                points: pts,
                dashed: s.dashed,
                marked: false,
            })
            .collect();
        draw_curves(&mut chart, &shown)?;
        draw_legend(&mut chart, legend)
    })
}

/// A log axis from `lo` to `hi`: ticks at the powers of 10 with their
/// multiples, which plotters draws only from the first power of 10 up, or
/// at powers of 2 when that power is far above `lo` (a volume from 2 to
/// 42 cm^3 is read at 2, 4, 8, 16, 32 rather than at 10, 20, 30, 40).
fn log_range(lo: f64, hi: f64) -> plotters::coord::combinators::LogCoord<f64> {
    let first = 10f64.powf(lo.log10().ceil());
    match first / lo > 3.0 && hi / lo > 4.0 {
        true => (lo..hi).log_scale().base(2.0).into(),
        false => (lo..hi).log_scale().into(),
    }
}

/// A tick label with the digits its decade needs: 2, 20, 0.5, 0.05.
fn short(v: f64) -> String {
    let d = (1.0 - v.abs().log10().floor()).clamp(0.0, 6.0) as usize;
    let s = format!("{v:.d$}");
    match s.contains('.') {
        true => s.trim_end_matches('0').trim_end_matches('.').to_string(),
        false => s,
    }
}
