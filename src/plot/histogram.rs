//! Histograms: Freedman–Diaconis bins and their chart.

use std::path::Path;

use plotters::prelude::*;

use super::*;
use crate::CliError;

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
/// same values, on one x-axis: `base.png` and `base.svg`; `subtitle` (what
/// a study lost, say) under the title.
pub fn histogram_chart(
    base: &Path,
    title: &str,
    subtitle: Option<&str>,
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
        let root = root.titled(title, font(26)).map_err(|x| e(&x))?;
        let (upper, lower) = root.split_vertically(px(360));
        let mut builder = ChartBuilder::on(&upper);
        if let Some(sub) = subtitle {
            builder.caption(sub, font(19));
        }
        let mut chart = builder
            .margin(px(18))
            .margin_right(px(36))
            .x_label_area_size(px(40))
            .y_label_area_size(px(95))
            .build_cartesian_2d(x0..x1, 0.0..top)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .y_desc("samples per bin")
            .label_style(font(17))
            .axis_desc_style(font(19))
            .y_label_formatter(&|v: &f64| format!("{v:.0}"))
            .light_line_style(TRANSPARENT)
            .bold_line_style(BLACK.mix(0.2).stroke_width(px(1)))
            .axis_style(BLACK.stroke_width(px(1)))
            .set_all_tick_mark_size(px(5))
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
                    Palette99::pick(0).stroke_width(px(1)),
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
            marked: false,
        }];
        let frame = Frame {
            x_range: Some((x0, x1)),
            ..Frame::new(x_label, "fraction of samples <= x")
        };
        draw_panel(
            &lower,
            &frame,
            &panel,
            // An ECDF runs from 0 at the left to 1 at the right; with the
            // long right tail of a delay it is near 1 well before the right
            // end, so the lower right stays clear of it.
            SeriesLabelPosition::LowerRight,
        )
    })
}
