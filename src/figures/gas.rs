//! The figures of the real refrigerant and the oil:
//!
//! * fig17: the suction valve's opening delay and the volumetric
//!   efficiency of the stroke against the oil's temperature (-40 to 0 C)
//!   for a POE 32 (ASTM D341 through 32 and 5.4 cSt at 40 and 100 C)
//!   diluted by 0, 10, 20 and 30 % R404A, the gas R404A from CoolProp;
//! * fig18: the default suction stroke with R404A from CoolProp against
//!   the perfect gas of the default case (`n` = 1.16, `R_g` = 85.2): the
//!   cylinder's pressure and temperature and the lift.

use std::path::Path;

use rayon::prelude::*;
use stiction_solver::case::Case;
use stiction_solver::stroke::{Record, Summary};

use super::common::write_series_csv;
use crate::plot::{px, stacked_chart, Panel, Series, SeriesLabelPosition, NO_LEGEND};
use crate::run_cmd::simulate;
use crate::CliError;

/// The case with overrides, checked.
fn with(base: &Case, sets: &[String]) -> Result<Case, CliError> {
    let mut c = base.clone();
    c.run.profile_angles_deg.clear();
    for s in sets {
        c.set(s)?;
    }
    c.validate()?;
    Ok(c)
}

/// The stroke of `case`: its summary, and its rows unless `run.output =
/// "none"`.
fn stroke(case: &Case) -> Result<(Summary, Vec<Record>), CliError> {
    let mut rows = Vec::new();
    let o = simulate(
        case,
        |r| {
            rows.push(*r);
            Ok(())
        },
        |_, _| Ok(()),
    )?;
    if let Some(e) = o.error {
        return Err(e.into());
    }
    Ok((o.summary, rows))
}

/// Fig. 17: the delay and the volumetric efficiency against the oil's
/// temperature at four dilutions by R404A.
pub fn oil_temperature_and_dilution(dir: &Path, base: &Case, quick: bool) -> Result<(), CliError> {
    let celsius: Vec<f64> = if quick {
        vec![-40.0, 0.0]
    } else {
        (0..=8).map(|k| -40.0 + 5.0 * k as f64).collect()
    };
    let dilutions = [0.0, 0.1, 0.2, 0.3];
    let mut cases = Vec::new();
    for w in dilutions {
        for t in &celsius {
            cases.push(with(
                base,
                &[
                    "gas.model=coolprop".into(),
                    "run.output=none".into(),
                    "film.viscosity_model=astm-d341".into(),
                    format!("film.dilution={w}"),
                    format!("film.oil_temperature_k={}", t + 273.15),
                ],
            )?);
        }
    }
    // A stroke that cannot finish (the cold oil with little refrigerant
    // holds the valve shut until the re-expanding R404A, through its dome,
    // reaches the 200 K limit of its equation of state) is a gap in its
    // curve, reported.
    let outcomes: Vec<Result<Summary, CliError>> = cases
        .par_iter()
        .with_max_len(1)
        .map(|c| stroke(c).map(|(s, _)| s))
        .collect();
    let mut summaries = Vec::new();
    for (k, o) in outcomes.into_iter().enumerate() {
        match o {
            Ok(s) => summaries.push(Some(s)),
            Err(e) => {
                let (w, t) = (dilutions[k / celsius.len()], celsius[k % celsius.len()]);
                println!("  fig17: no point at {t} C, dilution {w}: {e}");
                summaries.push(None);
            }
        }
    }
    let labels: Vec<String> = dilutions
        .iter()
        .map(|w| format!("{:.0} % R404A in the oil", w * 100.0))
        .collect();
    let mut curves: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    type Metric = (&'static str, fn(&Summary) -> Option<f64>);
    let metrics: [Metric; 2] = [
        ("opening delay (crank deg)", |s| s.delay_deg),
        ("volumetric efficiency", |s| Some(s.volumetric_efficiency)),
    ];
    for (name, f) in metrics {
        for (k, label) in labels.iter().enumerate() {
            let part = &summaries[k * celsius.len()..(k + 1) * celsius.len()];
            let pts = celsius
                .iter()
                .zip(part)
                .filter_map(|(t, s)| s.as_ref().and_then(f).map(|v| (*t, v)))
                .collect();
            curves.push((format!("{name}: {label}"), pts));
        }
    }
    write_series_csv(
        dir,
        "fig17_oil_temperature",
        "oil_temperature_c",
        "y",
        &curves,
    )?;
    // One legend, in the efficiency panel where no curve runs (-30 to -20
    // C, below 0.856); the delay panel has none.
    let legends = [
        NO_LEGEND,
        SeriesLabelPosition::Coordinate(px(212) as i32, px(82) as i32),
    ];
    let panels: Vec<Panel> = metrics
        .iter()
        .zip(curves.chunks(labels.len()))
        .zip(legends)
        .map(|(((name, _), c), legend)| Panel {
            secondary: None,
            y_label: name,
            legend,
            series: labels
                .iter()
                .zip(c)
                .map(|(label, (_, pts))| Series {
                    label,
                    points: pts,
                    dashed: false,
                    marked: false,
                })
                .collect(),
        })
        .collect();
    stacked_chart(
        &dir.join("fig17_oil_temperature"),
        "Fig. 17: a POE 32 diluted by R404A: the stroke against the oil's temperature",
        "oil temperature (C)",
        &panels,
        &[],
    )
}

/// Fig. 18: the default stroke with R404A from CoolProp against the
/// perfect gas.
pub fn real_against_perfect_stroke(dir: &Path, base: &Case) -> Result<(), CliError> {
    let gases = [
        ("R404A (CoolProp)", "gas.model=coolprop"),
        ("perfect gas (n = 1.16)", "gas.model=perfect"),
    ];
    let runs: Vec<Vec<Record>> = gases
        .par_iter()
        .map(|(_, set)| {
            let c = with(base, &[(*set).into(), "run.output=grid".into()])?;
            stroke(&c).map(|(_, rows)| rows)
        })
        .collect::<Result<_, _>>()?;
    type Column = (&'static str, fn(&Record) -> f64);
    let columns: [Column; 3] = [
        ("cylinder pressure (bar)", |r| r.p_cyl * 1e-5),
        ("cylinder temperature (K)", |r| r.t_cyl),
        ("lift (mm)", |r| r.lift * 1e3),
    ];
    let mut curves: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (name, f) in columns {
        for ((label, _), rows) in gases.iter().zip(&runs) {
            curves.push((
                format!("{name}: {label}"),
                rows.iter().map(|r| (r.crank_deg, f(r))).collect(),
            ));
        }
    }
    write_series_csv(dir, "fig18_real_gas_stroke", "crank_deg", "y", &curves)?;
    let legends = [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::UpperRight,
    ];
    let panels: Vec<Panel> = columns
        .iter()
        .zip(curves.chunks(gases.len()))
        .zip(legends)
        .map(|(((name, _), c), legend)| Panel {
            secondary: None,
            y_label: name,
            legend,
            series: gases
                .iter()
                .zip(c)
                .enumerate()
                .map(|(k, ((label, _), (_, pts)))| Series {
                    label,
                    points: pts,
                    dashed: k == 1,
                    marked: false,
                })
                .collect(),
        })
        .collect();
    stacked_chart(
        &dir.join("fig18_real_gas_stroke"),
        "Fig. 18: the default suction stroke, R404A from CoolProp and the perfect gas",
        "crank angle (deg)",
        &panels,
        &[],
    )
}
