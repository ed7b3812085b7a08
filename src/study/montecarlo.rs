//! `stiction montecarlo`: a case's keys drawn from distributions, one row
//! per sample in `samples.csv`, run durably (see [`super::runner`]), with
//! the statistics (`stats.json`) and the distributions of the main metrics
//! (histogram and empirical distribution function, PNG, SVG and CSV).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use rayon::prelude::*;
use stiction_solver::case::Case;
use stiction_solver::decimal;
use stiction_solver::study::dist::Distribution;
use stiction_solver::study::montecarlo::MonteCarlo;

use super::runner::{self, Ending, Study, StudyCase, StudyCommand};
use super::stats::{print_stats, table_stats, write_stats, Lost};
use super::sweep::parse_shard;
use crate::plot::{histogram, histogram_chart};
use crate::run_cmd::CaseArgs;
use crate::CliError;

/// The metrics whose distributions are drawn, with their axis labels:
/// those of a stroke's table, and of a cycle's (`--command cycle`); a
/// table draws those it has.
pub const FIGURE_METRICS: [(&str, &str); 5] = [
    ("delay_deg", "opening delay (crank deg)"),
    (
        "suction_delay_deg",
        "suction valve's opening delay (crank deg)",
    ),
    (
        "max_velocity_first_opening_m_s",
        "peak valve velocity, first opening (m/s)",
    ),
    ("volumetric_efficiency", "volumetric efficiency"),
    ("indicated_power_w", "indicated power (W)"),
];

#[derive(Debug, Args)]
pub struct MonteCarloArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// `table.key=DIST`: DIST is `uniform:LO:HI`, `normal:MEAN:SD`,
    /// `lognormal:MEDIAN:S` (ln x ~ N(ln MEDIAN, S^2)) or
    /// `truncnormal:MEAN:SD:LO:HI`. Repeatable; adds to (or replaces a key
    /// of) the case file's [montecarlo.dist] table. Every value a
    /// distribution can draw must be valid for its key.
    #[arg(long = "dist", value_name = "TABLE.KEY=DIST")]
    dist: Vec<String>,
    /// Number of samples (default: montecarlo.samples of the case, 1000).
    #[arg(long)]
    samples: Option<usize>,
    /// Seed: sample i is drawn from the stream (seed, i) alone (default:
    /// montecarlo.seed of the case, 0).
    #[arg(long)]
    seed: Option<u64>,
    /// Run only the samples i with i mod N = K (`K/N`), for batch arrays;
    /// `stiction merge` puts the shards' samples.csv together.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Worker threads (default: all cores); each sample runs on one thread.
    #[arg(long)]
    threads: Option<usize>,
    /// What each case runs: `run` (one suction stroke, the default) or
    /// `cycle` (the compressor cycle to periodic steady state; a row holds
    /// the periodic cycle's summary keys).
    #[arg(long, value_enum, default_value_t = StudyCommand::Run)]
    command: StudyCommand,
    /// Run only the samples the output folder lacks (after an
    /// interruption); the study must be the one the folder was started with.
    #[arg(long)]
    resume: bool,
    /// Start over in an output folder that holds another study (finished
    /// or not), overwriting it.
    #[arg(long, conflicts_with = "resume")]
    force: bool,
    /// Output directory: samples.csv, stats.json and the figures; while
    /// running, study.json and samples.partial.csv (the finished samples).
    #[arg(long, default_value = "out/montecarlo")]
    out: PathBuf,
}

/// `table.key=DIST`.
fn parse_dist(spec: &str) -> Result<(String, Distribution), CliError> {
    let (key, dist) = spec.split_once('=').ok_or_else(|| {
        CliError::Input(format!(
            "--dist {spec:?}: expected table.key=DIST, e.g. film.viscosity_cst=uniform:100:1000"
        ))
    })?;
    let d: Distribution = dist
        .parse()
        .map_err(|e| CliError::Input(format!("--dist {}: {e}", key.trim())))?;
    Ok((key.trim().to_string(), d))
}

/// The study's definition from the case's [montecarlo] table and the flags.
fn definition(args: &MonteCarloArgs, case: &Case) -> Result<MonteCarlo, CliError> {
    let mut dists = case.montecarlo_dists()?;
    for spec in &args.dist {
        let (key, d) = parse_dist(spec)?;
        dists.retain(|(k, _)| *k != key);
        dists.push((key, d));
    }
    Ok(MonteCarlo::new(
        args.samples.unwrap_or(case.montecarlo.samples),
        args.seed.unwrap_or(case.montecarlo.seed),
        dists,
    )?)
}

pub fn run(args: &MonteCarloArgs) -> Result<ExitCode, CliError> {
    runner::in_pool(args.threads, || montecarlo(args))
}

fn montecarlo(args: &MonteCarloArgs) -> Result<ExitCode, CliError> {
    // Everything is checked before anything runs: the definition, every
    // distribution's support against its key, and every sample's case.
    let mut base = args.case.load()?;
    let mc = definition(args, &base)?;
    base.montecarlo = Default::default();
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    let cases = sample_cases(&mc, &base, shard, args.command)?;
    let definition = serde_json::json!({
        "case": serde_json::to_value(&base)?,
        "samples": mc.samples(),
        "seed": mc.seed(),
        "dist": mc.dists().iter().map(|(k, d)| (k.clone(), serde_json::Value::String(d.to_string()))).collect::<serde_json::Map<_, _>>(),
        "shard": shard.map(|(k, n)| format!("{k}/{n}")),
        "command": args.command.name(),
    });
    let study = Study {
        kind: "montecarlo",
        command: args.command,
        table: "samples.csv",
        index_column: "sample",
        param_columns: mc.dists().iter().map(|(k, _)| k.clone()).collect(),
        definition,
        cases,
    };
    let start = runner::Start {
        resume: args.resume,
        force: args.force,
    };
    let ending = runner::run(&study, &args.out, start)?;
    let code = runner::conclude("montecarlo", &ending, shard);
    if let Ending::Complete(report) = &ending {
        let stats = table_stats(
            &report.table.display().to_string(),
            &report.header,
            &report.rows,
        )?;
        print_stats(&stats);
        write_stats(&args.out.join("stats.json"), &stats)?;
        distribution_figures(
            &args.out,
            &report.header,
            &report.rows,
            "",
            stats.lost().as_ref(),
        )?;
    }
    Ok(code)
}

/// The cases of the samples `i` of `shard` (every sample without one),
/// built from `base` (its [montecarlo] table cleared by the caller) and
/// checked in parallel for `command`, after the supports are checked
/// against the keys.
pub fn sample_cases(
    mc: &MonteCarlo,
    base: &Case,
    shard: Option<(usize, usize)>,
    command: StudyCommand,
) -> Result<Vec<StudyCase>, CliError> {
    command.validate(base)?;
    mc.check_support(base)?;
    let selected: Vec<usize> = (0..mc.samples())
        .filter(|&i| super::sweep::in_shard(i, shard))
        .collect();
    Ok(selected
        .into_par_iter()
        .map(|i| {
            let (params, case) = mc.case(base, i)?;
            command.validate(&case).map_err(|e| {
                stiction_solver::SolverError::Case(format!(
                    "sample {i} ({}): {e}",
                    params.join(", ")
                ))
            })?;
            Ok(StudyCase {
                index: i,
                params,
                case,
            })
        })
        .collect::<Result<Vec<_>, stiction_solver::SolverError>>()?)
}

/// For each of [`FIGURE_METRICS`]: `NAME.csv` (series `count` at the bin
/// centres, series `ecdf` at the sorted values) and the chart, over the
/// rows without an error; with failed rows (`lost`, the table's
/// statistics say what) the title says how many and why. `prefix` starts
/// each file name.
pub fn distribution_figures(
    dir: &Path,
    header: &[String],
    rows: &[Vec<String>],
    prefix: &str,
    lost: Option<&Lost>,
) -> Result<(), CliError> {
    let error_col = header.iter().position(|h| h == "error");
    // The samples that ran, for every figure.
    let ok: Vec<&Vec<String>> = rows
        .iter()
        .filter(|r| error_col.is_none_or(|c| r[c].is_empty()))
        .collect();
    dome_figures(dir, header, &ok, prefix, lost)?;
    FIGURE_METRICS.par_iter().try_for_each(|(metric, label)| {
        let Some(col) = header.iter().position(|h| h == metric) else {
            return Ok(());
        };
        let values: Vec<f64> = ok
            .iter()
            .filter_map(|r| r[col].parse::<f64>().ok())
            .collect();
        distribution_figure(
            dir,
            &format!("{prefix}{metric}"),
            label,
            label,
            &values,
            lost,
        )
    })
}

/// With samples whose cylinder entered the vapour dome (a real gas held
/// shut by a cold film: a non-empty `dome_entry_deg`), the delay's
/// distribution also over the samples that stayed out of it,
/// `{prefix}{metric}_outside_dome`, beside the whole one: what the dome's
/// samples add to the long-delay tail. `ok` holds the samples that ran.
fn dome_figures(
    dir: &Path,
    header: &[String],
    ok: &[&Vec<String>],
    prefix: &str,
    lost: Option<&Lost>,
) -> Result<(), CliError> {
    let col = |name: &str| header.iter().position(|h| h == name);
    let Some(dome) = col("dome_entry_deg") else {
        return Ok(());
    };
    let entered = ok.iter().filter(|r| !r[dome].is_empty()).count();
    if entered == 0 {
        return Ok(());
    }
    for (metric, label) in &FIGURE_METRICS[..2] {
        let Some(c) = col(metric) else { continue };
        let values: Vec<f64> = ok
            .iter()
            .filter(|r| r[dome].is_empty())
            .filter_map(|r| r[c].parse::<f64>().ok())
            .collect();
        let title = format!("{label} without the dome's {entered}");
        distribution_figure(
            dir,
            &format!("{prefix}{metric}_outside_dome"),
            &title,
            label,
            &values,
            lost,
        )?;
    }
    Ok(())
}

/// `name.csv` (series `count` at the bin centres, series `ecdf` at the
/// sorted values, numbers in plain decimals as the study tables write
/// them) and `name.png`/`name.svg`: the histogram of the finite `values`
/// above their empirical distribution function, titled with the samples
/// drawn and, when the study `lost` some, how many and why. Nothing is
/// drawn without a finite value.
pub fn distribution_figure(
    dir: &Path,
    name: &str,
    title: &str,
    x_label: &str,
    values: &[f64],
    lost: Option<&Lost>,
) -> Result<(), CliError> {
    let mut values: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if values.is_empty() {
        return Ok(());
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    let ecdf: Vec<(f64, f64)> = values
        .iter()
        .enumerate()
        .map(|(i, &x)| (x, (i + 1) as f64 / n as f64))
        .collect();
    let bins = histogram(&values);
    let path = dir.join(format!("{name}.csv"));
    let csv_err = |source| CliError::Csv {
        path: path.display().to_string(),
        source,
    };
    let mut w = csv::Writer::from_path(&path).map_err(csv_err)?;
    w.write_record(["series", "x", "y"]).map_err(csv_err)?;
    for &(a, b, c) in &bins {
        w.write_record(["count".into(), decimal(0.5 * (a + b)), c.to_string()])
            .map_err(csv_err)?;
    }
    for &(x, f) in &ecdf {
        w.write_record(["ecdf".into(), decimal(x), decimal(f)])
            .map_err(csv_err)?;
    }
    w.flush().map_err(|source| CliError::Write {
        path: path.display().to_string(),
        source,
    })?;
    let (title, subtitle) = match lost {
        Some(l) => (
            format!("{title}: {n} of {} samples", l.samples),
            Some(l.subtitle()),
        ),
        None => (format!("{title}: {n} samples"), None),
    };
    histogram_chart(
        &dir.join(name),
        &title,
        subtitle.as_deref(),
        x_label,
        &bins,
        &ecdf,
    )
}
