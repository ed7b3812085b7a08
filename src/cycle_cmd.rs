//! `stiction cycle`: the compressor cycle at periodic steady state (docs/model.md,
//! the compressor cycle): both valves on their films, cycles from TDC to
//! TDC until the state repeats; `summary.json` of the last cycle,
//! `cycles.csv` (a row per cycle), `timeseries.csv` and `profiles.csv` of
//! the last cycle, and with `--plot` its p–V diagram and valve lifts.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;
use serde::ser::{Serialize, SerializeMap, Serializer};
use serde_json::Value;
use stiction_solver::case::Case;
use stiction_solver::cycle::{CycleMetrics, CycleRun, ValveMetrics};
use stiction_solver::decimal;
pub use stiction_validation::cycle_run::{run_cycle, CycleOutcome};

use crate::run_cmd::CaseArgs;
use crate::timeseries::{cycle_columns, reed_columns, NumericCsv, CYCLE_PROFILE_COLUMNS};
use crate::CliError;
use stiction_solver::valve::Body;

#[derive(Debug, Args)]
pub struct CycleArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// Output directory for summary.json, cycles.csv, and timeseries.csv
    /// and profiles.csv of the last cycle.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Also draw pv.png / pv.svg (the p–V diagram, log–log, the ideal cycle
    /// dashed) and cycle.png / cycle.svg (P_c and both valves' lifts).
    #[arg(long)]
    plot: bool,
}

fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

fn opt(x: Option<f64>) -> Value {
    x.map_or(Value::Null, num)
}

/// One valve's keys, prefixed `suction_` or `discharge_`.
fn valve_values(side: &str, v: &ValveMetrics, out: &mut Vec<(String, Value)>) {
    let keys: [(&str, Value); 8] = [
        ("lift_off_deg", opt(v.lift_off_deg)),
        ("rupture_deg", opt(v.rupture_deg)),
        ("delay_deg", opt(v.delay_deg)),
        ("closing_deg", opt(v.closing_deg)),
        ("impacts", v.impacts.map_or(Value::Null, |n| n.into())),
        (
            "max_velocity_first_opening_m_s",
            opt(v.max_velocity_first_opening_m_s),
        ),
        (
            "max_spring_force_first_opening_n",
            opt(v.max_spring_force_first_opening_n),
        ),
        (
            "film_thickness_at_lift_off_m",
            opt(v.film_thickness_at_lift_off_m),
        ),
    ];
    out.extend(keys.into_iter().map(|(k, x)| (format!("{side}_{k}"), x)));
}

/// The keys of one cycle, in order (null for a cycle that did not run).
pub fn metric_values(m: Option<&CycleMetrics>) -> Vec<(String, Value)> {
    let d = CycleMetrics::default();
    let c = m.unwrap_or(&d);
    let f = |x: f64| if m.is_some() { num(x) } else { Value::Null };
    let mut out: Vec<(String, Value)> = [
        ("volumetric_efficiency", f(c.volumetric_efficiency)),
        ("inducted_mass_kg", f(c.inducted_mass)),
        ("delivered_mass_kg", f(c.delivered_mass)),
        ("indicated_work_j", f(c.indicated_work)),
        ("indicated_power_w", f(c.indicated_power)),
        ("isentropic_efficiency", f(c.isentropic_efficiency)),
        ("energy_balance_error", f(c.energy_balance_error)),
        ("mass_balance_error", f(c.mass_balance_error)),
        ("mass_imbalance", f(c.mass_imbalance)),
        ("suction_loss_j", f(c.suction.loss_j)),
        ("discharge_loss_j", f(c.discharge.loss_j)),
        ("min_cylinder_pressure_pa", f(c.min_cylinder_pressure)),
        ("max_cylinder_pressure_pa", f(c.max_cylinder_pressure)),
        ("min_quality", f(c.dome.min_quality)),
        (
            "dome_entry_deg",
            c.dome
                .entry_deg
                .filter(|_| m.is_some())
                .map_or(Value::Null, num),
        ),
        (
            "dome_exit_deg",
            c.dome
                .exit_deg
                .filter(|_| m.is_some())
                .map_or(Value::Null, num),
        ),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    valve_values("suction", &c.suction, &mut out);
    valve_values("discharge", &c.discharge, &mut out);
    out
}

/// The keys of `summary.json` (and of a study's row), in order: the run's
/// settling, the last cycle's metrics, the models, the ideal limits, the
/// counters.
pub fn summary_values(o: &CycleOutcome) -> Vec<(String, Value)> {
    let r = &o.run;
    let mut out = vec![
        ("cycles".to_string(), Value::from(r.cycles.len())),
        ("periodic".to_string(), Value::Bool(r.periodic)),
        (
            "period_cycles".to_string(),
            r.period.map_or(Value::Null, Value::from),
        ),
        ("residual".to_string(), num(r.residual)),
    ];
    out.extend(metric_values(r.cycles.last()));
    let more: [(&str, Value); 13] = [
        ("gas_model", o.gas_model.clone().into()),
        (
            "gas_fluid",
            o.gas_fluid.clone().map_or(Value::Null, Value::from),
        ),
        ("suction_film_model", o.suction_model.clone().into()),
        ("discharge_film_model", o.discharge_model.clone().into()),
        ("suction_viscosity_cst", opt(o.viscosity_cst[0])),
        ("discharge_viscosity_cst", opt(o.viscosity_cst[1])),
        ("clearance_mass_kg", num(r.clearance_mass)),
        (
            "ideal_volumetric_efficiency",
            num(r.ideal_volumetric_efficiency),
        ),
        ("ideal_indicated_work_j", num(r.ideal_work)),
        ("steps", r.stats.steps.into()),
        ("rejected_steps", r.stats.rejected.into()),
        ("events", r.events.into()),
        ("wall_time_s", num(o.wall_time_s)),
    ];
    out.extend(more.into_iter().map(|(k, v)| (k.to_string(), v)));
    out.push((
        "error".into(),
        o.error
            .as_ref()
            .map_or(Value::Null, |e| e.to_string().into()),
    ));
    out
}

/// A value as a table cell: numbers as plain shortest decimals
/// ([`decimal`]), null empty.
pub fn cell(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::Number(n) => match (n.as_u64(), n.as_f64()) {
            (Some(i), _) if !n.is_f64() => i.to_string(),
            (_, Some(x)) => decimal(x),
            _ => n.to_string(),
        },
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Keys and values in their order, as a JSON object.
pub struct Ordered<'a>(pub &'a [(String, Value)]);

impl Serialize for Ordered<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

fn write_err(path: &Path) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |source| CliError::Write {
        path: path.display().to_string(),
        source,
    }
}

/// The table of `cycles.csv`: a row per cycle, `cycle`, the metrics and
/// the residual.
pub fn cycles_table(run: &CycleRun) -> (Vec<String>, Vec<Vec<String>>) {
    let mut header = vec!["cycle".to_string()];
    header.extend(metric_values(None).into_iter().map(|(k, _)| k));
    header.push("residual".into());
    let rows = run
        .cycles
        .iter()
        .map(|m| {
            let mut row = vec![m.cycle.to_string()];
            row.extend(metric_values(Some(m)).iter().map(|(_, v)| cell(v)));
            row.push(decimal(m.residual));
            row
        })
        .collect();
    (header, rows)
}

/// `cycles.csv`.
fn write_cycles(path: &Path, run: &CycleRun) -> Result<(), CliError> {
    let csv_err = |source| CliError::Csv {
        path: path.display().to_string(),
        source,
    };
    let mut w = csv::Writer::from_path(path).map_err(csv_err)?;
    let (header, rows) = cycles_table(run);
    w.write_record(&header).map_err(csv_err)?;
    for row in rows {
        w.write_record(&row).map_err(csv_err)?;
    }
    w.flush().map_err(write_err(path))
}

/// The columns of the cycle's `timeseries.csv` for `case`: the cylinder's
/// and each valve's, then each reed's tip and modes (suction, then
/// discharge; `modes` of each, 0 for a plate) and, for a real gas
/// (`real`), the cylinder's quality.
pub fn last_cycle_columns(case: &Case) -> Result<(Vec<String>, [usize; 2], bool), CliError> {
    let mut columns = cycle_columns();
    let modes_of = |b: Body| b.reed().map_or(0, |r| r.modes());
    let discharge = match case.discharge_kind()? {
        stiction_solver::case::DischargeKind::Ideal => 0,
        stiction_solver::case::DischargeKind::Dynamic => modes_of(case.discharge_body()?),
    };
    let modes = [modes_of(case.suction_body()?), discharge];
    for (side, n) in ["suction_", "discharge_"].iter().zip(modes) {
        if n > 0 {
            columns.extend(reed_columns(side, n));
        }
    }
    let real = case.gas.model == "coolprop";
    if real {
        columns.push("quality".into());
    }
    Ok((columns, modes, real))
}

/// `timeseries.csv` and `profiles.csv` of the last cycle, times and
/// angles from its TDC.
fn write_last_cycle(out: &Path, case: &Case, run: &CycleRun) -> Result<(), CliError> {
    let (columns, modes, real) = last_cycle_columns(case)?;
    let mut ts = NumericCsv::create_with_reeds(&out.join("timeseries.csv"), &columns, modes, real)?;
    let deg0 = 360.0 * run.cycles.len().saturating_sub(1) as f64;
    for r in &run.rows {
        ts.write(|w| w.cycle_row(r, run.origin, deg0))
            .map_err(|e| ts.error(e))?;
    }
    ts.finish()?;
    let mut pr = NumericCsv::create(&out.join("profiles.csv"), &CYCLE_PROFILE_COLUMNS)?;
    let radii = [case.valve.port_radius_m, case.discharge_valve.port_radius_m];
    for (k, deg, p) in &run.profiles {
        let name = ["suction", "discharge"][*k];
        pr.write(|w| w.cycle_profile(name, deg - deg0, p, radii[*k]))
            .map_err(|e| pr.error(e))?;
    }
    pr.finish()
}

pub fn run(args: &CycleArgs) -> Result<ExitCode, CliError> {
    let case = args.case.load()?;
    case.validate_cycle()?;
    crate::error::create_out_dir(&args.out)?;
    let start = Instant::now();
    let mut last = start;
    let mut progress = |k: usize, residual: f64| {
        if last.elapsed().as_secs_f64() > 1.0 {
            last = Instant::now();
            eprintln!("cycle: cycle {k} ended, residual {residual:.2e}");
        }
    };
    let outcome = run_cycle(&case, &mut progress)?;
    let run = &outcome.run;
    write_cycles(&args.out.join("cycles.csv"), run)?;
    write_last_cycle(&args.out, &case, run)?;
    let values = summary_values(&outcome);
    let sum_path = args.out.join("summary.json");
    let json = serde_json::to_string_pretty(&Ordered(&values))?;
    std::fs::write(&sum_path, json).map_err(write_err(&sum_path))?;
    if let Some(e) = &outcome.error {
        return Err(CliError::Input(format!(
            "the cycle stopped: {e} (outputs so far are in {})",
            args.out.display()
        )));
    }
    if args.plot {
        crate::cycle_plots::draw(&args.out, &case, run)?;
    }
    print_summary(&outcome, &case, &args.out);
    if args.plot {
        crate::plot::print_written(&args.out, &crate::cycle_plots::FIGURES);
    }
    if run.period == Some(2) {
        eprintln!(
            "warning: the cycle alternates between two cycles (a period-2 steady state): the TDC \
             state repeats every second cycle to cycle.tolerance = {:e} while consecutive cycles \
             differ by {:.2e}; the summary is the last cycle's, cycles.csv has both",
            case.cycle.tolerance, run.residual
        );
    } else if !run.periodic {
        eprintln!(
            "warning: no periodic steady state after cycle.max_cycles = {} cycles (residual {:.2e} > \
             cycle.tolerance = {:e}); raise cycle.max_cycles",
            case.cycle.max_cycles, run.residual, case.cycle.tolerance
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn print_summary(o: &CycleOutcome, case: &Case, out: &Path) {
    let r = &o.run;
    let f = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.2}"));
    println!(
        "stiction cycle ({} suction film, {} discharge, {} film memory) -> {}",
        o.suction_model,
        o.discharge_model,
        case.cycle.film_reform,
        out.display()
    );
    println!(
        "  cycles {}, periodic {} (residual {:.2e}, tolerance {:e})",
        r.cycles.len(),
        match r.period {
            Some(1) => "yes",
            Some(_) => "no: it alternates (period 2)",
            None => "no",
        },
        r.residual,
        case.cycle.tolerance
    );
    let Some(m) = r.cycles.last() else { return };
    println!(
        "  volumetric efficiency {:.4} (ideal {:.4}); inducted {:.4e} kg, delivered {:.4e} kg",
        m.volumetric_efficiency, r.ideal_volumetric_efficiency, m.inducted_mass, m.delivered_mass
    );
    println!(
        "  indicated work {:.4} J (ideal {:.4}), power {:.1} W, isentropic efficiency {:.4}",
        m.indicated_work, r.ideal_work, m.indicated_power, m.isentropic_efficiency
    );
    for (name, v) in [("suction", &m.suction), ("discharge", &m.discharge)] {
        println!(
            "  {name:<9} lift-off {} / rupture {} deg (delay {}), closed {} deg, {} impacts, loss {:.4} J",
            f(v.lift_off_deg),
            f(v.rupture_deg),
            f(v.delay_deg),
            f(v.closing_deg),
            v.impacts.map_or("-".into(), |n| n.to_string()),
            v.loss_j
        );
    }
    println!(
        "  energy balance {:.1e}, mass balance {:.1e}; {} steps ({} rejected), {:.3} s",
        m.energy_balance_error,
        m.mass_balance_error,
        r.stats.steps,
        r.stats.rejected,
        o.wall_time_s
    );
}
