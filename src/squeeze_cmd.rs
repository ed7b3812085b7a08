use std::io::Write;
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;
use stiction_solver::film::squeeze::{self, GapMotion, SqueezeRun};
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
    /// volume_balance_error_m3,p_min_pa,qp_iterations).
    #[arg(long, default_value = "out/squeeze.csv")]
    out: String,
}

pub fn run(args: &SqueezeArgs) -> Result<ExitCode, CliError> {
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
        w.write_record([
            "t_s",
            "h_m",
            "f_film_n",
            "cavity_inner_m",
            "cavity_outer_m",
            "oil_volume_m3",
            "volume_balance_error_m3",
            "p_min_pa",
            "qp_iterations",
        ])
        .map_err(csv_err)?;
        Ok(w)
    };
    let mut writer: Option<csv::Writer<std::fs::File>> = None;
    let start = Instant::now();
    let mut last_report = start;
    let opt = |v: Option<f64>| v.map(|x| format!("{x:e}")).unwrap_or_default();
    let mut write_error: Option<CliError> = None;
    let result = squeeze::run(params, settings, &run, |r| {
        let rec = [
            format!("{:e}", r.t),
            format!("{:e}", r.gap),
            format!("{:e}", r.f_film),
            opt(r.cavity_inner),
            opt(r.cavity_outer),
            format!("{:e}", r.oil_volume),
            format!("{:e}", r.balance_error),
            format!("{:e}", r.p_min),
            r.qp_iterations.to_string(),
        ];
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
            eprintln!(
                "squeeze: t = {:.4e} s ({:.0} %)",
                r.t,
                100.0 * r.t / args.t_end
            );
        }
        Ok(())
    });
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
    let _ = writeln!(
        out,
        "squeeze: {} steps of {:e} s ({} model, {} elements) in {:.2} s -> {}",
        summary.steps,
        args.dt,
        model.name(),
        settings.elements,
        start.elapsed().as_secs_f64(),
        args.out
    );
    let _ = writeln!(
        out,
        "  largest oil-volume balance error per step: {:.3e} of the volume{}",
        summary.max_relative_balance_error,
        match model {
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
