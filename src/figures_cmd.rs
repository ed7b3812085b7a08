use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;
use rayon::prelude::*;
use stiction_solver::case::Case;
use stiction_solver::stroke::film_model::Profile;
use stiction_solver::stroke::simulation::{Record, Summary};
use stiction_solver::study::montecarlo::MonteCarlo;
use stiction_validation::suite;

use crate::plot::{line_chart, stacked_chart, Panel, Series, SeriesLabelPosition};
use crate::run_cmd::simulate;
use crate::study::montecarlo::distribution_figure;
use crate::CliError;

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

pub(crate) struct Trace {
    pub summary: Summary,
    pub records: Vec<Record>,
    pub profiles: Vec<(f64, Profile)>,
}

pub(crate) fn trace(case: &Case) -> Result<Trace, CliError> {
    let mut records = Vec::new();
    let mut profiles = Vec::new();
    let outcome = simulate(
        case,
        |r| {
            records.push(*r);
            Ok(())
        },
        |deg, p| {
            profiles.push((deg, p.clone()));
            Ok(())
        },
    )?;
    if let Some(e) = outcome.error {
        return Err(e.into());
    }
    Ok(Trace {
        summary: outcome.summary,
        records,
        profiles,
    })
}

/// Writes `name.csv`: columns `series`, `x`, `y`, a row per point of each
/// named curve.
pub(crate) fn write_series_csv(
    dir: &Path,
    name: &str,
    x: &str,
    y: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<(), CliError> {
    let path = dir.join(format!("{name}.csv"));
    let csv_err = |source| CliError::Csv {
        path: path.display().to_string(),
        source,
    };
    let mut w = csv::Writer::from_path(&path).map_err(csv_err)?;
    w.write_record(["series", x, y]).map_err(csv_err)?;
    for (label, pts) in series {
        for (a, b) in pts {
            w.write_record([label.clone(), format!("{a:e}"), format!("{b:e}")])
                .map_err(csv_err)?;
        }
    }
    w.flush().map_err(|source| CliError::Write {
        path: path.display().to_string(),
        source,
    })
}

/// Writes `name.csv` (series, x, y) and the chart.
fn figure(
    dir: &Path,
    name: &str,
    title: &str,
    x: &str,
    y: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<(), CliError> {
    write_series_csv(dir, name, x, y, series)?;
    let s: Vec<Series> = series
        .iter()
        .map(|(l, p)| Series {
            label: l,
            points: p,
            dashed: false,
            marked: false,
        })
        .collect();
    line_chart(&dir.join(name), title, x, y, &s)
}

pub(crate) fn with(base: &Case, sets: &[String]) -> Result<Case, CliError> {
    let mut c = base.clone();
    for s in sets {
        c.set(s)?;
    }
    c.validate()?;
    Ok(c)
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

    // Fig. 3: lift and velocity, 400 cSt.
    let t400 = &traces[get("nu400").unwrap_or(1)];
    let lift: Vec<(f64, f64)> = t400
        .records
        .iter()
        .map(|r| (r.crank_deg, r.lift * 1e3))
        .collect();
    let vel: Vec<(f64, f64)> = t400
        .records
        .iter()
        .map(|r| (r.crank_deg, r.velocity))
        .collect();
    figure(
        dir,
        "fig3_lift_velocity",
        "Fig. 3: lift and velocity, 400 cSt",
        "crank angle (deg)",
        "lift (mm) and velocity (m/s)",
        &[("lift (mm)".into(), lift), ("velocity (m/s)".into(), vel)],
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
    work_precision(dir, &base, args.quick)?;
    delay_distribution(dir, &base, args.quick)?;
    cost_of_stiction(dir, &base, args.quick)?;
    crate::tilt_figures::pressure_maps(dir, &base, args.quick)?;
    crate::tilt_figures::delay_against_tilt(dir, &base, args.quick)?;
    crate::cycle_figures::cost_at_periodic_steady_state(dir, &base, args.quick)?;
    crate::cycle_figures::delay_against_speed(dir, &base, args.quick)?;
    crate::gas_figures::oil_temperature_and_dilution(dir, &base, args.quick)?;
    crate::gas_figures::real_against_perfect_stroke(dir, &base)?;
    crate::cavity_figures::cavity_maps(dir, args.quick)?;
    println!(
        "figures: 21 figures (PNG, SVG, CSV) in {:.1} s -> {}",
        start.elapsed().as_secs_f64(),
        dir.display()
    );
    Ok(ExitCode::SUCCESS)
}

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
fn work_precision(dir: &Path, base: &Case, quick: bool) -> Result<(), CliError> {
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
fn delay_distribution(dir: &Path, base: &Case, quick: bool) -> Result<(), CliError> {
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
    )
}

/// Fig. 12: what stiction costs the compressor: volumetric efficiency and
/// suction loss against the oil's viscosity, with the no-film run (zero
/// viscosity) as a line.
fn cost_of_stiction(dir: &Path, base: &Case, quick: bool) -> Result<(), CliError> {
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
