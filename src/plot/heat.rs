//! Heat maps of a field over a plane, with a colour bar.

use std::path::Path;

use plotters::prelude::*;

use super::*;
use crate::CliError;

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

/// The range of the colour scale: every panel's values (one scale, one
/// colour bar).
fn value_range(panels: &[HeatPanel]) -> (f64, f64) {
    let (lo, hi) = panels
        .iter()
        .flat_map(|p| p.value.iter())
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    if !lo.is_finite() {
        (0.0, 1.0)
    } else if hi > lo {
        (lo, hi)
    } else {
        (lo, lo + 1.0)
    }
}

/// Draws one heat-map panel into `area`, coloured over `lo..hi`.
fn draw_heat_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &HeatPanel,
    (x_label, y_label): (&str, &str),
    (lo, hi): (f64, f64),
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let rings = panel.radii.len();
    let n_phi = panel.n_phi;
    let (r0, r1) = (panel.radii[0], panel.radii[rings - 1]);
    let span = hi - lo;
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.caption, font(19))
        .margin(px(10))
        .x_label_area_size(px(if x_label.is_empty() { 30 } else { 50 }))
        .y_label_area_size(px(70))
        .build_cartesian_2d(0.0..360.0, r0..r1)
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels(9)
        .x_label_formatter(&|v: &f64| format!("{v:.0}"))
        .label_style(font(15))
        .axis_desc_style(font(16))
        .light_line_style(TRANSPARENT)
        .bold_line_style(TRANSPARENT)
        .axis_style(BLACK.stroke_width(px(1)))
        .set_all_tick_mark_size(px(5))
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
                .map(|p| PathElement::new(p, WHITE.stroke_width(px(2)))),
        )
        .map_err(|x| e(&x))?;
    Ok(())
}

/// The colour bar of `lo..hi` over the height of `area`, its tick labels
/// and `label` on its right.
fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    (lo, hi): (f64, f64),
    label: &str,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let span = hi - lo;
    let mut bar = ChartBuilder::on(area)
        .margin_top(px(40))
        .margin_bottom(px(60))
        .margin_left(px(10))
        .margin_right(px(5))
        .y_label_area_size(0)
        .right_y_label_area_size(px(62))
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|x| e(&x))?;
    let decimals = (2.0 - span.log10().floor()).clamp(0.0, 6.0) as usize;
    bar.configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .y_desc(label)
        .y_labels(8)
        .y_label_formatter(&|v: &f64| format!("{:.*}", decimals, v))
        .label_style(font(15))
        .axis_desc_style(font(16))
        .light_line_style(TRANSPARENT)
        .bold_line_style(TRANSPARENT)
        .axis_style(BLACK.stroke_width(px(1)))
        .set_all_tick_mark_size(px(5))
        .draw()
        .map_err(|x| e(&x))?;
    let steps = 128;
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
/// per panel) on one colour scale, its colour bar on the right over the
/// whole height; `base.png` and `base.svg`. `labels`: the x-axis (under
/// the bottom panel), the y-axis and the colour bar.
pub fn heat_map(
    base: &Path,
    title: &str,
    labels: (&str, &str, &str),
    panels: &[HeatPanel],
) -> Result<(), CliError> {
    let height = 60 + 250 * panels.len() as u32;
    let range = value_range(panels);
    render(base, (1000, height), |root| {
        let e = |x: &dyn std::fmt::Display| x.to_string();
        let root = root.titled(title, font(24)).map_err(|x| e(&x))?;
        let (maps, bar) = root.split_horizontally(px(1000 - 120) as i32);
        let areas = maps.split_evenly((panels.len().max(1), 1));
        let last = panels.len().saturating_sub(1);
        for (k, (area, p)) in areas.iter().zip(panels).enumerate() {
            let x_label = if k == last { labels.0 } else { "" };
            draw_heat_panel(area, p, (x_label, labels.1), range)?;
        }
        draw_colour_bar(&bar, range, labels.2)
    })
}
