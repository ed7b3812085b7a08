//! The figures of the compressor cycle at periodic steady state:
//!
//! * fig15: what stiction costs the settled compressor: volumetric
//!   efficiency, indicated power and isentropic efficiency against the
//!   suction oil's viscosity, with the film that re-forms `fixed` at `h_0`
//!   against the film the closing valve `squeeze`s (both with `reynolds`
//!   cavitation), the full film (fixed) of the default case, and no film
//!   on either valve as a line;
//! * fig16: the suction valve's opening delay against the speed with the
//!   squeezed film (and the fixed one): the longer the valve is held shut,
//!   the thinner its film.

use std::path::Path;

use rayon::prelude::*;
use stiction_solver::case::Case;
use stiction_solver::cycle::CycleMetrics;
use stiction_validation::cycle_run::run_cycle;

use super::common::write_series_csv;
use crate::plot::{stacked_chart, Panel, Series, SeriesLabelPosition};
use crate::CliError;

/// The periodic cycle of each case, in parallel (one case per task).
fn cycles(cases: &[Case]) -> Result<Vec<CycleMetrics>, CliError> {
    cases
        .par_iter()
        .with_max_len(1)
        .map(|c| {
            let o = run_cycle(c, &mut |_, _| {})?;
            if let Some(e) = o.error {
                return Err(e.into());
            }
            o.run
                .cycles
                .last()
                .copied()
                .ok_or_else(|| CliError::Input("no cycle ran".into()))
        })
        .collect()
}

/// The case with overrides, checked for the cycle, without rows.
fn with(base: &Case, sets: &[String]) -> Result<Case, CliError> {
    let mut c = base.clone();
    c.run.output = "none".into();
    c.run.profile_angles_deg.clear();
    for s in sets {
        c.set(s)?;
    }
    c.validate_cycle()?;
    Ok(c)
}

/// The film memories of the figures: `(label, overrides)`.
fn memories() -> [(&'static str, Vec<String>); 2] {
    let reynolds = |reform: &str| {
        vec![
            "film.cavitation=reynolds".to_string(),
            "film.qp=active-set".into(),
            format!("cycle.film_reform={reform}"),
        ]
    };
    [
        ("fixed film (reynolds)", reynolds("fixed")),
        ("squeezed film (reynolds)", reynolds("squeeze")),
    ]
}

/// A metric of a cycle and its axis label.
type Metric = (&'static str, fn(&CycleMetrics) -> f64);

/// Fig. 15: the cost of stiction at periodic steady state against the
/// suction oil's viscosity.
pub fn cost_at_periodic_steady_state(dir: &Path, base: &Case, quick: bool) -> Result<(), CliError> {
    let nus: Vec<f64> = if quick {
        vec![100.0, 1000.0]
    } else {
        vec![50.0, 100.0, 200.0, 400.0, 600.0, 800.0, 1000.0]
    };
    let mut mems = memories().to_vec();
    mems.push(("fixed full film", Vec::new()));
    let mut cases = vec![with(
        base,
        &[
            "film.viscosity_cst=0".into(),
            "discharge_valve.viscosity_cst=0".into(),
        ],
    )?];
    for (_, sets) in &mems {
        for nu in &nus {
            let mut s = sets.clone();
            s.push(format!("film.viscosity_cst={nu}"));
            cases.push(with(base, &s)?);
        }
    }
    let m = cycles(&cases)?;
    let (none, films) = (&m[0], &m[1..]);
    let metrics: [Metric; 3] = [
        ("volumetric efficiency", |m| m.volumetric_efficiency),
        ("indicated power (W)", |m| m.indicated_power),
        ("isentropic efficiency", |m| m.isentropic_efficiency),
    ];
    let mut curves: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (name, f) in metrics {
        for (k, (label, _)) in mems.iter().enumerate() {
            let pts = nus
                .iter()
                .zip(&films[k * nus.len()..(k + 1) * nus.len()])
                .map(|(nu, m)| (*nu, f(m)))
                .collect();
            curves.push((format!("{name}: {label}"), pts));
        }
        let flat = vec![(nus[0], f(none)), (nus[nus.len() - 1], f(none))];
        curves.push((format!("{name}: no film"), flat));
    }
    write_series_csv(dir, "fig15_cycle_cost", "viscosity_cst", "y", &curves)?;
    // Off the data: the full film's curves fall (rise for the power) with
    // the viscosity from the others' level at the left.
    let legends = [
        SeriesLabelPosition::LowerLeft,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerLeft,
    ];
    let panels: Vec<Panel> = metrics
        .iter()
        .zip(curves.chunks(mems.len() + 1))
        .zip(legends)
        .map(|(((name, _), c), legend)| {
            let mut series: Vec<Series> = mems
                .iter()
                .zip(c)
                .map(|((label, _), (_, pts))| Series {
                    label,
                    points: pts,
                    dashed: false,
                    marked: false,
                })
                .collect();
            series.push(Series {
                label: "no film on either valve",
                points: &c[mems.len()].1,
                dashed: true,
                marked: false,
            });
            Panel {
                secondary: None,
                y_label: name,
                legend,
                series,
            }
        })
        .collect();
    stacked_chart(
        &dir.join("fig15_cycle_cost"),
        "Fig. 15: the cost of stiction at periodic steady state",
        "suction oil's kinematic viscosity (cSt)",
        &panels,
        &[],
    )
}

/// Fig. 16: the suction valve's opening delay against the speed, the film
/// squeezed while the valve is held shut, and the fixed film.
pub fn delay_against_speed(dir: &Path, base: &Case, quick: bool) -> Result<(), CliError> {
    let rpms: Vec<f64> = if quick {
        vec![1000.0, 2500.0]
    } else {
        vec![750.0, 1000.0, 1250.0, 1750.0, 2500.0, 3500.0]
    };
    let mems = memories();
    let mut cases = Vec::new();
    for (_, sets) in &mems {
        for rpm in &rpms {
            let mut s = sets.clone();
            s.push(format!("compressor.speed_rpm={rpm}"));
            cases.push(with(base, &s)?);
        }
    }
    let m = cycles(&cases)?;
    let mut curves: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (k, (label, _)) in mems.iter().enumerate() {
        let part = &m[k * rpms.len()..(k + 1) * rpms.len()];
        curves.push((
            format!("delay: {label}"),
            rpms.iter()
                .zip(part)
                .filter_map(|(r, m)| m.suction.delay_deg.map(|d| (*r, d)))
                .collect(),
        ));
        curves.push((
            format!("film at lift-off: {label}"),
            rpms.iter()
                .zip(part)
                .filter_map(|(r, m)| {
                    m.suction
                        .film_thickness_at_lift_off_m
                        .map(|h| (*r, h * 1e6))
                })
                .collect(),
        ));
    }
    write_series_csv(dir, "fig16_delay_against_speed", "speed_rpm", "y", &curves)?;
    let panel = |y_label, a: usize, legend| Panel {
        secondary: None,
        y_label,
        legend,
        series: vec![
            Series {
                label: mems[0].0,
                points: &curves[a].1,
                dashed: false,
                marked: false,
            },
            Series {
                label: mems[1].0,
                points: &curves[a + 2].1,
                dashed: false,
                marked: false,
            },
        ],
    };
    stacked_chart(
        &dir.join("fig16_delay_against_speed"),
        "Fig. 16: the suction valve's delay against the speed, periodic steady state",
        "speed (rpm)",
        &[
            panel(
                "suction opening delay (crank deg)",
                0,
                SeriesLabelPosition::UpperLeft,
            ),
            panel("film at lift-off (um)", 1, SeriesLabelPosition::UpperRight),
        ],
        &[],
    )
}
