//! The figures drawn from studies of many strokes: the integrators'
//! work-precision, the delay distribution of a Monte Carlo, the cost of
//! stiction.

use std::path::Path;

use rayon::prelude::*;
use stiction_solver::case::Case;
use stiction_solver::stroke::Summary;
use stiction_solver::study::montecarlo::MonteCarlo;

use std::time::Instant;

use super::common::{figure, with, write_series_csv};
use crate::plot::{stacked_chart, Panel, Series, SeriesLabelPosition};
use crate::run_cmd::simulate;
use crate::study::montecarlo::distribution_figure;
use crate::CliError;

/// The simulation alone (no rows, no profiles) of `case`, best of
/// `repeats` wall times, and its summary.
fn timed(case: &Case, repeats: usize) -> Result<(f64, Summary), CliError> {
    let mut c = case.clone();
    c.run.output = "none".into();
    c.run.profile_angles_deg.clear();
    let mut best = f64::INFINITY;
    let mut summary = Summary::default();
    for _ in 0..repeats {
        let t0 = Instant::now();
        let o = simulate(&c, |_| Ok(()), |_, _| Ok(()))?;
        best = best.min(t0.elapsed().as_secs_f64());
        if let Some(e) = o.error {
            return Err(e.into());
        }
        summary = o.summary;
    }
    Ok((best, summary))
}

/// Fig. 10: error of the rupture angle (deg) and of the first-opening peak
/// velocity (relative) against the simulation's run time, for each
/// integrator over a range of rtol, against the converged run (Radau IIA(5)
/// and Dopri5 at rtol 1e-11, events to 1e-13 s). Runs one at a time, so
/// that the times are not shared with other work.
pub(super) fn work_precision(dir: &Path, base: &Case, quick: bool) -> Result<(), CliError> {
    let set = |sets: &[String]| with(base, sets);
    let reference = timed(
        &set(&[
            "run.rtol=1e-11".into(),
            "run.event_tolerance_s=1e-13".into(),
        ])?,
        1,
    )?
    .1;
    let (Some(r_ref), v_ref) = (reference.rupture_deg, reference.max_velocity_first_opening) else {
        return Err(CliError::Input("the reference run did not rupture".into()));
    };
    let methods: [(&str, &[f64]); 3] = if quick {
        [
            ("radau5-dopri5", &[1e-4, 1e-6]),
            ("radau5", &[1e-4, 1e-6]),
            ("sdirk2", &[1e-4]),
        ]
    } else {
        [
            ("radau5-dopri5", &[1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9]),
            ("radau5", &[1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9]),
            ("sdirk2", &[1e-4, 1e-5, 1e-6, 1e-7]),
        ]
    };
    let mut series = Vec::new();
    for (method, rtols) in methods {
        let (mut rupture, mut velocity) = (Vec::new(), Vec::new());
        for rtol in rtols {
            let case = set(&[format!("run.method={method}"), format!("run.rtol={rtol}")])?;
            let (wall, s) = timed(&case, if quick { 1 } else { 3 })?;
            let er = s.rupture_deg.map_or(f64::NAN, |r| (r - r_ref).abs());
            let ev = (s.max_velocity_first_opening / v_ref - 1.0).abs();
            println!(
                "  fig10 {method} rtol {rtol:e}: {:.3} ms, {} steps, {} rhs, rupture error {er:.2e} deg, peak velocity error {ev:.2e}",
                wall * 1e3,
                s.steps,
                s.rhs_evaluations
            );
            // Errors at round-off are drawn at 1e-14 (a log scale has no 0).
            let lg = |e: f64| e.max(1e-14).log10();
            rupture.push((wall.log10(), lg(er)));
            velocity.push((wall.log10(), lg(ev)));
        }
        series.push((format!("rupture angle (deg) / {method}"), rupture));
        series.push((format!("peak velocity (rel) / {method}"), velocity));
    }
    figure(
        dir,
        "fig10_work_precision",
        "Work and precision of the stroke's integrators (default case, FEM film)",
        "log10 simulation time (s)",
        "log10 error against the converged run",
        &series,
    )
}

/// The summaries of `cases` (no output rows), in parallel.
fn summaries(cases: &[Case]) -> Result<Vec<Summary>, CliError> {
    cases
        .par_iter()
        .map(|c| {
            let mut c = c.clone();
            c.run.output = "none".into();
            c.run.profile_angles_deg.clear();
            let o = simulate(&c, |_| Ok(()), |_, _| Ok(()))?;
            match o.error {
                Some(e) => Err(e.into()),
                None => Ok(o.summary),
            }
        })
        .collect()
}

/// Fig. 11: the opening delay over a Monte Carlo of the oil left on the
/// seat: film thickness lognormal (median 25.4 um, s = 0.3), viscosity
/// uniform on [100, 1000] cSt; 1000 samples (40 with --quick), seed 1.
pub(super) fn delay_distribution(dir: &Path, base: &Case, quick: bool) -> Result<(), CliError> {
    let dists = [
        ("film.initial_thickness_m", "lognormal:25.4e-6:0.3"),
        ("film.viscosity_cst", "uniform:100:1000"),
    ]
    .iter()
    .map(|(k, d)| Ok((k.to_string(), d.parse()?)))
    .collect::<Result<Vec<_>, stiction_solver::SolverError>>()?;
    let mc = MonteCarlo::new(if quick { 40 } else { 1000 }, 1, dists)?;
    mc.check_support(base)?;
    let cases = (0..mc.samples())
        .map(|i| mc.case(base, i).map(|(_, c)| c))
        .collect::<Result<Vec<_>, _>>()?;
    let delays: Vec<f64> = summaries(&cases)?
        .iter()
        .filter_map(|s| s.delay_deg)
        .collect();
    distribution_figure(
        dir,
        "fig11_delay_distribution",
        "Fig. 11: opening delay over the oil left on the seat",
        "opening delay (crank deg); h0 lognormal (median 25.4 um, s 0.3), viscosity uniform 100-1000 cSt",
        &delays,
        None,
    )
}

/// Fig. 12: what stiction costs the compressor: volumetric efficiency and
/// suction loss against the oil's viscosity, with the no-film run (zero
/// viscosity) as a line.
pub(super) fn cost_of_stiction(dir: &Path, base: &Case, quick: bool) -> Result<(), CliError> {
    let nus: Vec<f64> = if quick {
        vec![100.0, 500.0, 1000.0]
    } else {
        (1..=20).map(|i| 50.0 * i as f64).collect()
    };
    let mut cases = vec![with(base, &["film.viscosity_cst=0".into()])?];
    for nu in &nus {
        cases.push(with(base, &[format!("film.viscosity_cst={nu}")])?);
    }
    let s = summaries(&cases)?;
    let (none, film) = (&s[0], &s[1..]);
    let curve = |f: &dyn Fn(&Summary) -> f64| -> Vec<(f64, f64)> {
        nus.iter().zip(film).map(|(nu, s)| (*nu, f(s))).collect()
    };
    let flat = |v: f64| vec![(nus[0], v), (nus[nus.len() - 1], v)];
    let eta = curve(&|s| s.volumetric_efficiency);
    let loss = curve(&|s| s.suction_loss);
    let eta0 = flat(none.volumetric_efficiency);
    let loss0 = flat(none.suction_loss);
    let curves: Vec<(String, Vec<(f64, f64)>)> = [
        ("volumetric_efficiency", &eta),
        ("volumetric_efficiency (no film)", &eta0),
        ("suction_loss_j", &loss),
        ("suction_loss_j (no film)", &loss0),
    ]
    .into_iter()
    .map(|(name, pts)| (name.to_string(), pts.clone()))
    .collect();
    write_series_csv(dir, "fig12_cost_of_stiction", "viscosity_cst", "y", &curves)?;
    let panel = |y_label, with_film, without, legend| Panel {
        secondary: None,
        y_label,
        legend,
        series: vec![
            Series {
                label: "with the oil film",
                points: with_film,
                dashed: false,
                marked: false,
            },
            Series {
                label: "no film (zero viscosity)",
                points: without,
                dashed: true,
                marked: false,
            },
        ],
    };
    stacked_chart(
        &dir.join("fig12_cost_of_stiction"),
        "Fig. 12: the cost of stiction, against the oil's viscosity",
        "kinematic viscosity (cSt)",
        &[
            panel(
                "volumetric efficiency",
                &eta,
                &eta0,
                SeriesLabelPosition::LowerLeft,
            ),
            panel(
                "suction loss per stroke (J)",
                &loss,
                &loss0,
                SeriesLabelPosition::UpperLeft,
            ),
        ],
        &[],
    )
}
