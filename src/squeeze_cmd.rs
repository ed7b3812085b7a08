use std::io::Write;
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;
use std::f64::consts::PI;

use stiction_solver::film::squeeze::{self, GapMotion, SqueezeRun};
use stiction_solver::film2d::squeeze::{self as squeeze2d, TiltMotion};
use stiction_solver::film2d::{Film2dParams, Film2dSettings};
use stiction_solver::{CavitationModel, JfoScheme, QpMethod, QpSettings, SolverError};

use crate::land::LandArgs;
use crate::CliError;

/// A prescribed gap motion with fixed boundary pressures. Defaults: the
/// representative land (docs/model.md, the representative case) oscillating 25.4 um +- 60 % at
/// 100 Hz for two periods, P_s = 0.2 MPa, P_c = 0.18 MPa, the
/// mass-conserving jfo model with p_cav = 30 kPa.
#[derive(Debug, Args)]
pub struct SqueezeArgs {
    #[command(flatten)]
    land: LandArgs,
    /// Motion: ramp (h = h0 + v t) or sine (h = h0 (1 + a sin(2 pi f t))).
    #[arg(long, default_value = "sine")]
    motion: String,
    /// Initial / mean gap h0, m.
    #[arg(long, default_value_t = 25.4e-6, allow_hyphen_values = true)]
    h0: f64,
    /// Ramp velocity v, m/s.
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    v: f64,
    /// Sine amplitude a (0 <= a < 1).
    #[arg(long, default_value_t = 0.6, allow_hyphen_values = true)]
    amplitude: f64,
    /// Sine frequency f, Hz.
    #[arg(long, default_value_t = 100.0, allow_hyphen_values = true)]
    frequency: f64,
    /// Time step, s.
    #[arg(long, default_value_t = 1e-5, allow_hyphen_values = true)]
    dt: f64,
    /// End time, s.
    #[arg(long, default_value_t = 0.02, allow_hyphen_values = true)]
    t_end: f64,
    /// Suction (port) pressure P_s, Pa absolute.
    #[arg(long, default_value_t = 2e5, allow_hyphen_values = true)]
    ps: f64,
    /// Cylinder pressure P_c, Pa absolute.
    #[arg(long, default_value_t = 1.8e5, allow_hyphen_values = true)]
    pc: f64,
    /// Cavitation model: none, reynolds or jfo.
    #[arg(long, default_value = "jfo")]
    cavitation: String,
    /// Cavitation pressure p_cav, Pa absolute.
    #[arg(long, default_value_t = 30e3, allow_hyphen_values = true)]
    p_cav: f64,
    /// QP solver: active-set (default: fast, exact) or clarabel (reference).
    #[arg(long, default_value = "active-set")]
    qp: String,
    /// The jfo film's time scheme: bdf2 (second order, after an Euler first
    /// step) or euler (first order).
    #[arg(long, default_value = "bdf2")]
    jfo_scheme: String,
    /// Output CSV (t_s,h_m,f_film_n,cavity_inner_m,cavity_outer_m,oil_volume_m3,
    /// volume_balance_error_m3,p_min_pa,qp_iterations,moment_x_n_m,
    /// cavitated_area_fraction).
    #[arg(long, default_value = "out/squeeze.csv")]
    out: String,
    /// The 2-D film on the whole annulus (flat seat) on --nr x --nphi
    /// cells instead of the 1-D film on --nodes elements; the valve may
    /// tilt (--tilt-amplitude).
    #[arg(long)]
    film2d: bool,
    /// Radial cells n_r of the 2-D film (>= 2).
    #[arg(long, default_value_t = 16)]
    nr: usize,
    /// Angular cells n_phi of the 2-D film (>= 8).
    #[arg(long, default_value_t = 64)]
    nphi: usize,
    /// Tilt amplitude A, rad: a_x = A sin(2 pi F t + phase) (needs --film2d).
    #[arg(long, allow_hyphen_values = true)]
    tilt_amplitude: Option<f64>,
    /// Tilt frequency F, Hz (default: the sine's --frequency; needs --film2d).
    #[arg(long, allow_hyphen_values = true)]
    tilt_frequency: Option<f64>,
    /// Tilt phase, degrees (default 0; needs --film2d).
    #[arg(long, allow_hyphen_values = true)]
    tilt_phase: Option<f64>,
}

/// The CSV's columns.
const COLUMNS: [&str; 11] = [
    "t_s",
    "h_m",
    "f_film_n",
    "cavity_inner_m",
    "cavity_outer_m",
    "oil_volume_m3",
    "volume_balance_error_m3",
    "p_min_pa",
    "qp_iterations",
    "moment_x_n_m",
    "cavitated_area_fraction",
];

/// A row of either film, as text.
type Fields = [String; 11];

/// The flags of the 2-D film, checked: its land, mesh and tilt.
fn film2d_setup(
    args: &SqueezeArgs,
) -> Result<Option<(Film2dParams, Film2dSettings, TiltMotion)>, CliError> {
    if !args.film2d {
        for (flag, set) in [
            ("--tilt-amplitude", args.tilt_amplitude.is_some()),
            ("--tilt-frequency", args.tilt_frequency.is_some()),
            ("--tilt-phase", args.tilt_phase.is_some()),
        ] {
            if set {
                return Err(CliError::Input(format!(
                    "{flag} needs --film2d (the 1-D film keeps the valve level)"
                )));
            }
        }
        return Ok(None);
    }
    for (flag, value, least) in [("--nr", args.nr, 2), ("--nphi", args.nphi, 8)] {
        if value < least {
            return Err(CliError::Input(format!(
                "{flag} must be a whole number >= {least}, got {value}"
            )));
        }
    }
    let (p, settings) = args.land.film()?;
    if !p.seat.is_flat() {
        return Err(CliError::Input(format!(
            "--film2d needs a flat seat (--seat flat), got {}",
            p.seat
        )));
    }
    let params = Film2dParams::from(&p);
    let mesh = Film2dSettings {
        n_r: args.nr,
        n_phi: args.nphi,
        grading: settings.grading,
        ..Default::default()
    };
    let tilt = TiltMotion {
        amplitude: args.tilt_amplitude.unwrap_or(0.0),
        frequency: args.tilt_frequency.unwrap_or(args.frequency),
        phase_deg: args.tilt_phase.unwrap_or(0.0),
    };
    Ok(Some((params, mesh, tilt)))
}

pub fn run(args: &SqueezeArgs) -> Result<ExitCode, CliError> {
    let two_d = film2d_setup(args)?;
    let (params, settings) = args.land.film()?;
    let model: CavitationModel = args.cavitation.parse().map_err(CliError::Input)?;
    let method: QpMethod = args.qp.parse().map_err(CliError::Input)?;
    let scheme: JfoScheme = args
        .jfo_scheme
        .parse()
        .map_err(|e| CliError::Input(format!("--jfo-scheme: {e}")))?;
    let motion = match args.motion.as_str() {
        "ramp" => GapMotion::Ramp {
            h0: args.h0,
            velocity: args.v,
        },
        "sine" => GapMotion::Sine {
            h0: args.h0,
            amplitude: args.amplitude,
            frequency: args.frequency,
        },
        other => {
            return Err(CliError::Input(format!(
                "motion must be ramp or sine, got {other:?}"
            )))
        }
    };
    let run = SqueezeRun {
        motion,
        p_suction: args.ps,
        p_cylinder: args.pc,
        dt: args.dt,
        t_end: args.t_end,
        model,
        p_cav: args.p_cav,
        qp: QpSettings {
            method,
            ..Default::default()
        },
        scheme,
    };
    // The table is opened with the first row (the state at t = 0 solved):
    // a run refused by its checks, or by its first solve, leaves nothing.
    let open = || -> Result<csv::Writer<std::fs::File>, CliError> {
        let csv_err = |source| CliError::Csv {
            path: args.out.clone(),
            source,
        };
        if let Some(dir) = std::path::Path::new(&args.out)
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
        {
            std::fs::create_dir_all(dir).map_err(|source| CliError::Write {
                path: dir.display().to_string(),
                source,
            })?;
        }
        let mut w = csv::Writer::from_path(&args.out).map_err(csv_err)?;
        w.write_record(COLUMNS).map_err(csv_err)?;
        Ok(w)
    };
    let mut writer: Option<csv::Writer<std::fs::File>> = None;
    let start = Instant::now();
    let mut last_report = start;
    let opt = |v: Option<f64>| v.map(|x| format!("{x:e}")).unwrap_or_default();
    let mut write_error: Option<CliError> = None;
    let annulus = PI * (params.r_outer.powi(2) - params.r_inner.powi(2));
    let mut emit = |t: f64, rec: Fields| -> Result<(), SolverError> {
        let written = match writer.as_mut() {
            Some(w) => Ok(w),
            None => open().map(|w| writer.insert(w)),
        }
        .and_then(|w| {
            w.write_record(&rec).map_err(|source| CliError::Csv {
                path: args.out.clone(),
                source,
            })
        });
        if let Err(e) = written {
            write_error = Some(e);
            return Err(SolverError::Qp("output stopped".into()));
        }
        if last_report.elapsed().as_secs_f64() > 1.0 {
            last_report = Instant::now();
            eprintln!("squeeze: t = {t:.4e} s ({:.0} %)", 100.0 * t / args.t_end);
        }
        Ok(())
    };
    let result = match &two_d {
        None => squeeze::run(params, settings, &run, |r| {
            // The cavity's share of the land, the annulus between its edges.
            let area = match (r.cavity_inner, r.cavity_outer) {
                (Some(a), Some(b)) => PI * (b * b - a * a) / annulus,
                _ => 0.0,
            };
            emit(
                r.t,
                [
                    format!("{:e}", r.t),
                    format!("{:e}", r.gap),
                    format!("{:e}", r.f_film),
                    opt(r.cavity_inner),
                    opt(r.cavity_outer),
                    format!("{:e}", r.oil_volume),
                    format!("{:e}", r.balance_error),
                    format!("{:e}", r.p_min),
                    r.qp_iterations.to_string(),
                    "0e0".into(),
                    format!("{area:e}"),
                ],
            )
        }),
        Some((p2, s2, tilt)) => squeeze2d::run(*p2, *s2, &run, *tilt, |r| {
            emit(
                r.t,
                [
                    format!("{:e}", r.t),
                    format!("{:e}", r.gap),
                    format!("{:e}", r.force),
                    String::new(),
                    String::new(),
                    format!("{:e}", r.oil_volume),
                    opt(r.balance_error),
                    format!("{:e}", r.p_min),
                    r.qp_iterations.to_string(),
                    format!("{:e}", r.moment_x),
                    format!("{:e}", r.cavitated_area_fraction),
                ],
            )
        }),
    };
    if let Some(w) = writer.as_mut() {
        w.flush().map_err(|source| CliError::Write {
            path: args.out.clone(),
            source,
        })?;
    }
    if let Some(e) = write_error {
        return Err(e);
    }
    let summary = result?;
    let mut out = std::io::stdout().lock();
    let mesh = match &two_d {
        Some((_, s2, _)) => format!("2-D film, {} x {} cells", s2.n_r, s2.n_phi),
        None => format!("{} elements", settings.elements),
    };
    let _ = writeln!(
        out,
        "squeeze: {} steps of {:e} s ({} model, {mesh}) in {:.2} s -> {}",
        summary.steps,
        args.dt,
        model.name(),
        start.elapsed().as_secs_f64(),
        args.out
    );
    let _ = writeln!(
        out,
        "  largest oil-volume balance error per step: {:.3e} of the volume{}",
        summary.max_relative_balance_error,
        match model {
            _ if two_d.is_some() && model != CavitationModel::Jfo => {
                " (quasi-static 2-D film: not reported)"
            }
            CavitationModel::Jfo => " (mass-conserving: round-off)",
            CavitationModel::Reynolds => " (Swift-Stieber does not conserve oil in a cavity)",
            CavitationModel::None => " (full film; O(dt^2) from the rate at the step end)",
        }
    );
    let _ = writeln!(
        out,
        "  {} QP iterations in all over {} steps",
        summary.qp_iterations, summary.steps
    );
    Ok(ExitCode::SUCCESS)
}
