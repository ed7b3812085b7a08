use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use serde::Serialize;
use stiction_solver::chamber::{Chamber, HbcCase};

use crate::plot::{line_chart, Series};
use crate::CliError;

/// The helical blade compressor chamber (docs/model.md, the helical blade chamber).
#[derive(Debug, Args)]
pub struct HbcArgs {
    /// A TOML file with an [hbc] table (default: the embedded geometry, see README).
    case: Option<PathBuf>,
    /// Override one value: `hbc.key=value`. Repeatable.
    #[arg(long = "set", value_name = "hbc.KEY=VALUE")]
    set: Vec<String>,
    /// Output directory.
    #[arg(long, default_value = "out/hbc")]
    out: PathBuf,
}

#[derive(Debug, Serialize)]
struct Summary {
    discharge_angle_deg: f64,
    v1_suction_m3: f64,
    v2_suction_m3: f64,
    v1_discharge_m3: f64,
    v2_discharge_m3: f64,
    built_in_ratio_without_v2: f64,
    built_in_ratio_with_v2: f64,
    discharge_pressure_pa: f64,
    p_at_discharge_opening_with_v2_pa: f64,
    under_compression: bool,
}

pub fn run(args: &HbcArgs) -> Result<ExitCode, CliError> {
    let mut case = match &args.case {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| {
                CliError::Input(format!("cannot read case file {}: {e}", p.display()))
            })?;
            HbcCase::from_toml(&text)
                .map_err(|e| CliError::Input(format!("{}: {e}", p.display())))?
        }
        None => HbcCase::default(),
    };
    for s in &args.set {
        case.set(s)?;
    }
    let chamber = Chamber::new(case.hbc.clone())?;
    let states = chamber.sweep();
    crate::error::create_out_dir(&args.out)?;
    let csv_path = args.out.join("hbc.csv");
    let csv_err = |source| CliError::Csv {
        path: csv_path.display().to_string(),
        source,
    };
    let mut w = csv::Writer::from_path(&csv_path).map_err(csv_err)?;
    w.write_record([
        "theta_deg",
        "v1_m3",
        "v2_m3",
        "p_without_v2_pa",
        "p_with_v2_pa",
    ])
    .map_err(csv_err)?;
    for s in &states {
        w.write_record([
            format!("{:.6}", s.theta.to_degrees()),
            format!("{:e}", s.v1),
            format!("{:e}", s.v2),
            format!("{:e}", s.p_without_v2),
            format!("{:e}", s.p_with_v2),
        ])
        .map_err(csv_err)?;
    }
    w.flush().map_err(|source| CliError::Write {
        path: csv_path.display().to_string(),
        source,
    })?;

    let mpa = 1e-6;
    let a: Vec<(f64, f64)> = states
        .iter()
        .map(|s| (s.theta.to_degrees(), s.p_without_v2 * mpa))
        .collect();
    let b: Vec<(f64, f64)> = states
        .iter()
        .map(|s| (s.theta.to_degrees(), s.p_with_v2 * mpa))
        .collect();
    line_chart(
        &args.out.join("hbc_p_theta"),
        "Helical blade compressor: chamber pressure",
        "rotation angle theta (deg)",
        "chamber pressure (MPa)",
        &[
            Series {
                label: "(A) V1 only",
                points: &a,
                dashed: false,
                marked: false,
            },
            Series {
                label: "(B) V1 + V2 (groove)",
                points: &b,
                dashed: false,
                marked: false,
            },
        ],
    )?;
    let cm3 = 1e6;
    let pa: Vec<(f64, f64)> = states
        .iter()
        .map(|s| (s.v1 * cm3, s.p_without_v2 * mpa))
        .collect();
    let pb: Vec<(f64, f64)> = states
        .iter()
        .map(|s| ((s.v1 + s.v2) * cm3, s.p_with_v2 * mpa))
        .collect();
    line_chart(
        &args.out.join("hbc_p_v"),
        "Helical blade compressor: P-V",
        "chamber volume (cm^3)",
        "chamber pressure (MPa)",
        &[
            Series {
                label: "(A) V1 only",
                points: &pa,
                dashed: false,
                marked: false,
            },
            Series {
                label: "(B) V1 + V2 (groove)",
                points: &pb,
                dashed: false,
                marked: false,
            },
        ],
    )?;

    let (ra, rb) = chamber.built_in_ratios();
    let first = states[0];
    let last = states[states.len() - 1];
    let t = &case.hbc;
    let summary = Summary {
        discharge_angle_deg: chamber.discharge_angle().to_degrees(),
        v1_suction_m3: first.v1,
        v2_suction_m3: first.v2,
        v1_discharge_m3: last.v1,
        v2_discharge_m3: last.v2,
        built_in_ratio_without_v2: ra,
        built_in_ratio_with_v2: rb,
        discharge_pressure_pa: t.discharge_pressure_pa,
        p_at_discharge_opening_with_v2_pa: last.p_with_v2,
        under_compression: last.p_with_v2 < t.discharge_pressure_pa,
    };
    let sum_path = args.out.join("hbc_summary.json");
    std::fs::write(&sum_path, serde_json::to_string_pretty(&summary)?).map_err(|source| {
        CliError::Write {
            path: sum_path.display().to_string(),
            source,
        }
    })?;
    println!("helical blade chamber -> {}", args.out.display());
    println!(
        "  discharge opens at {:.1} deg",
        summary.discharge_angle_deg
    );
    println!("  built-in pressure ratio: {ra:.4} without V2 (line A), {rb:.4} with V2 (line B)");
    println!(
        "  against P_d / P_s = {:.4}: {}",
        t.discharge_pressure_pa / t.suction_pressure_pa,
        if summary.under_compression {
            "under-compression (gas flows back at the discharge opening)"
        } else {
            "reaches discharge pressure"
        }
    );
    Ok(ExitCode::SUCCESS)
}
