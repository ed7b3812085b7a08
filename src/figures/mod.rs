//! `stiction figures`: the paper's figures and the new ones, each as PNG,
//! SVG and the CSV it is drawn from.
//!
//! * this file: the command and the paper's Figs. 2-7 and the stroke's
//!   parameter figures;
//! * [`studies`]: work-precision, the Monte Carlo delay distribution, the
//!   cost of stiction;
//! * [`tilt`]: the film under a tilting valve; [`cavity`]: the 2-D
//!   mass-conserving film's cavity; [`cycle`]: the cycle at periodic
//!   steady state; [`gas`]: real refrigerants and the oil's viscosity;
//! * [`reed`]: the reed valve's shape, its 2-D film and its delay;
//! * [`common`]: what they share (a stroke's trace, cases with overrides,
//!   the series CSV).

pub mod cavity;
mod common;
pub mod cycle;
pub mod gas;
pub mod reed;
mod studies;
pub mod tilt;

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;
use rayon::prelude::*;
use stiction_solver::case::Case;
use stiction_validation::suite;

use crate::plot::stacked_chart;
use crate::run_plot::{lift_and_velocity, rupture_label, rupture_marker};
use crate::CliError;
use common::{figure, trace, with, write_series_csv, Trace};

/// Regenerates the paper's figures (and two it could not draw) from the
/// embedded default case.
#[derive(Debug, Args)]
pub struct FiguresArgs {
    /// Output directory.
    #[arg(long, default_value = "out/figures")]
    out: PathBuf,
    /// Fewer points in the parameter figures and 50 film elements (for tests).
    #[arg(long)]
    quick: bool,
}

pub fn run(args: &FiguresArgs) -> Result<ExitCode, CliError> {
    let start = Instant::now();
    crate::error::create_out_dir(&args.out)?;
    let mut base = Case::default();
    if args.quick {
        base.film.elements = 50;
    }
    let viscosities = [100.0, 400.0, 1000.0];
    let land: Vec<f64> = if args.quick {
        vec![1.1, 1.2, 1.3]
    } else {
        (0..10).map(|i| 1.05 + 0.05 * i as f64).collect()
    };
    let p_cav: Vec<f64> = if args.quick {
        vec![10e3, 60e3]
    } else {
        vec![5e3, 10e3, 20e3, 30e3, 50e3, 80e3, 120e3, 160e3]
    };

    // Every run the figures need, in parallel.
    let mut jobs: Vec<(String, Vec<String>)> = Vec::new();
    for nu in viscosities {
        jobs.push((format!("nu{nu}"), vec![format!("film.viscosity_cst={nu}")]));
    }
    for x in &land {
        jobs.push((format!("x{x}"), vec![format!("valve.land_ratio={x}")]));
    }
    for model in ["reynolds", "jfo"] {
        for p in &p_cav {
            jobs.push((
                format!("{model}{p}"),
                vec![
                    format!("film.cavitation=\"{model}\""),
                    "film.qp=\"active-set\"".into(),
                    format!("film.cavitation_pressure_pa={p}"),
                ],
            ));
        }
    }
    let cases: Vec<Case> = jobs
        .iter()
        .map(|(_, s)| with(&base, s))
        .collect::<Result<_, _>>()?;
    eprintln!(
        "figures: {} runs on {} threads",
        cases.len(),
        rayon::current_num_threads()
    );
    let traces: Vec<Result<Trace, CliError>> = cases.par_iter().map(trace).collect();
    let mut traces: Vec<Trace> = traces.into_iter().collect::<Result<_, _>>()?;
    let get = |name: &str| jobs.iter().position(|(n, _)| n == name);
    let dir = &args.out;

    // Fig. 2: valve timing for the three oils.
    let series: Vec<(String, Vec<(f64, f64)>)> = viscosities
        .iter()
        .map(|nu| {
            let t = &traces[get(&format!("nu{nu}")).unwrap_or(0)];
            (
                format!("{nu} cSt"),
                t.records
                    .iter()
                    .map(|r| (r.crank_deg, r.lift * 1e3))
                    .collect(),
            )
        })
        .collect();
    figure(
        dir,
        "fig2_lift_vs_viscosity",
        "Fig. 2: valve lift, three oils",
        "crank angle (deg)",
        "valve lift (mm)",
        &series,
    )?;

    // Fig. 3: lift and velocity, 400 cSt, stacked on one crank axis with
    // the rupture marked; the micron lift on the film on the right axis
    // (on the millimetre axis it is a flat line).
    let t400 = &traces[get("nu400").unwrap_or(1)];
    let lift: Vec<(f64, f64)> = t400
        .records
        .iter()
        .map(|r| (r.crank_deg, r.lift * 1e3))
        .collect();
    let film_lift: Vec<(f64, f64)> = t400
        .records
        .iter()
        .filter(|r| r.film_intact)
        .map(|r| (r.crank_deg, r.lift * 1e6))
        .collect();
    let vel: Vec<(f64, f64)> = t400
        .records
        .iter()
        .map(|r| (r.crank_deg, r.velocity))
        .collect();
    // One y column for three axes: each series is named by its axis.
    write_series_csv(
        dir,
        "fig3_lift_velocity",
        "crank angle (deg)",
        "value",
        &[
            ("lift (mm)".into(), lift.clone()),
            ("lift on the film (um)".into(), film_lift.clone()),
            ("velocity (m/s)".into(), vel.clone()),
        ],
    )?;
    let rupture = t400.summary.rupture_deg;
    let label = rupture_label(rupture);
    stacked_chart(
        &dir.join("fig3_lift_velocity"),
        "Fig. 3: lift and velocity, 400 cSt",
        "crank angle (deg)",
        &lift_and_velocity(&lift, Some(&film_lift), &vel),
        &rupture_marker(rupture, &label),
    )?;

    // Fig. 4: film pressure across the land while it dilates.
    let r_i = base.valve.port_radius_m;
    let prof: Vec<(String, Vec<(f64, f64)>)> = t400
        .profiles
        .iter()
        .map(|(deg, p)| {
            (
                format!("{deg:.0} deg"),
                p.radii
                    .iter()
                    .zip(&p.pressure)
                    .map(|(r, v)| (r / r_i, v * 1e-6))
                    .collect(),
            )
        })
        .collect();
    figure(
        dir,
        "fig4_film_pressure",
        "Fig. 4: film pressure during dilation, 400 cSt",
        "r / R_i",
        "film pressure (MPa)",
        &prof,
    )?;

    // Fig. 5: cylinder pressure and spring force.
    let pc: Vec<(f64, f64)> = t400
        .records
        .iter()
        .map(|r| (r.crank_deg, r.p_cyl * 1e-6))
        .collect();
    figure(
        dir,
        "fig5_cylinder_pressure",
        "Fig. 5a: cylinder pressure, 400 cSt",
        "crank angle (deg)",
        "cylinder pressure (MPa)",
        &[("cylinder".into(), pc)],
    )?;
    let fk: Vec<(f64, f64)> = t400
        .records
        .iter()
        .map(|r| (r.crank_deg, r.f_spring))
        .collect();
    figure(
        dir,
        "fig5_spring_force",
        "Fig. 5b: spring force, 400 cSt",
        "crank angle (deg)",
        "spring force (N)",
        &[("spring".into(), fk)],
    )?;

    // Fig. 6: spring force in the first opening.
    let series: Vec<(String, Vec<(f64, f64)>)> = viscosities
        .iter()
        .map(|nu| {
            let t = &traces[get(&format!("nu{nu}")).unwrap_or(0)];
            let end = t.summary.first_impact_deg.unwrap_or(f64::INFINITY);
            (
                format!("{nu} cSt"),
                t.records
                    .iter()
                    .filter(|r| r.crank_deg <= end)
                    .map(|r| (r.crank_deg, r.f_spring))
                    .collect(),
            )
        })
        .collect();
    figure(
        dir,
        "fig6_spring_force_first_opening",
        "Fig. 6: spring force in the first opening",
        "crank angle (deg)",
        "spring force (N)",
        &series,
    )?;

    // Fig. 7: peak spring force against the contact-area ratio X^2 - 1.
    let pts: Vec<(f64, f64)> = land
        .iter()
        .map(|x| {
            (
                x * x - 1.0,
                traces[get(&format!("x{x}")).unwrap_or(0)]
                    .summary
                    .max_spring_force_first_opening,
            )
        })
        .collect();
    figure(
        dir,
        "fig7_peak_spring_force_vs_area_ratio",
        "Fig. 7: first-opening peak spring force, 400 cSt",
        "contact-area ratio A_c/A_p = X^2 - 1",
        "peak spring force (N)",
        &[("400 cSt".into(), pts)],
    )?;

    // New: opening delay against the cavitation pressure.
    let series: Vec<(String, Vec<(f64, f64)>)> = ["reynolds", "jfo"]
        .iter()
        .map(|m| {
            let pts = p_cav
                .iter()
                .filter_map(|p| {
                    traces[get(&format!("{m}{p}")).unwrap_or(0)]
                        .summary
                        .delay_deg
                        .map(|d| (p * 1e-3, d))
                })
                .collect();
            (m.to_string(), pts)
        })
        .collect();
    figure(
        dir,
        "fig8_delay_vs_cavitation_pressure",
        "Opening delay against cavitation pressure, 400 cSt",
        "cavitation pressure (kPa)",
        "opening delay (deg)",
        &series,
    )?;

    // New: the mesh convergence of the validation suite.
    let report = suite::run()?;
    let wanted = [
        ("eq15-viscous [p1]", "F_v (rel)"),
        ("eq13-gas [p1]", "F_g (rel)"),
        ("eq15-viscous [p2]", "F_v (rel)"),
        ("groove [p1]", "c (rel)"),
        ("reynolds-cavity [active-set]", "F_film (rel)"),
    ];
    let series: Vec<(String, Vec<(f64, f64)>)> = wanted
        .iter()
        .filter_map(|(c, q)| {
            report
                .series
                .iter()
                .find(|s| s.case == *c && s.quantity == *q)
        })
        .map(|s| {
            let pts = s
                .rows
                .iter()
                .filter(|r| r.error > 0.0)
                .map(|r| ((r.elements as f64).log10(), r.error.log10()))
                .collect();
            (format!("{} {}", s.case, s.quantity), pts)
        })
        .collect();
    figure(
        dir,
        "fig9_mesh_convergence",
        "Mesh convergence of the validation suite",
        "log10 N (elements)",
        "log10 relative error",
        &series,
    )?;
    traces.clear();
    studies::work_precision(dir, &base, args.quick)?;
    studies::delay_distribution(dir, &base, args.quick)?;
    studies::cost_of_stiction(dir, &base, args.quick)?;
    tilt::pressure_maps(dir, &base, args.quick)?;
    tilt::delay_against_tilt(dir, &base, args.quick)?;
    cycle::cost_at_periodic_steady_state(dir, &base, args.quick)?;
    cycle::delay_against_speed(dir, &base, args.quick)?;
    gas::oil_temperature_and_dilution(dir, &base, args.quick)?;
    gas::real_against_perfect_stroke(dir, &base)?;
    cavity::cavity_maps(dir, args.quick)?;
    reed::shapes(dir, &base)?;
    reed::pressure_under_reed(dir, &base, args.quick)?;
    reed::delay_against_viscosity(dir, &base, args.quick)?;
    println!(
        "figures: 25 figures (PNG, SVG, CSV) in {:.1} s -> {}",
        start.elapsed().as_secs_f64(),
        dir.display()
    );
    Ok(ExitCode::SUCCESS)
}
