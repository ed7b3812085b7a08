//! `stiction sweep`: the cartesian product of varied values, one row per
//! case in `sweep.csv`, run durably (see [`super::runner`]).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use stiction_solver::case::Case;

use super::runner::{self, Study, StudyCase, StudyCommand};
use crate::run_cmd::CaseArgs;
use crate::CliError;

/// A parameter study: the cartesian product of the varied values.
#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// `table.key=V1,V2,...` or `table.key=START:STOP:COUNT` (COUNT values,
    /// ends included). Repeatable: the product is taken, the last key varying
    /// fastest. Values are TOML values; bare words are strings.
    #[arg(long = "vary", value_name = "TABLE.KEY=VALUES", required = true)]
    vary: Vec<String>,
    /// Run only every N-th case starting at K (`K/N`, 0 <= K < N), for batch arrays.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Worker threads (default: all cores); each case runs on one thread.
    #[arg(long)]
    threads: Option<usize>,
    /// What each case runs: `run` (one suction stroke, the default) or
    /// `cycle` (the compressor cycle to periodic steady state; a row holds
    /// the periodic cycle's summary keys).
    #[arg(long, value_enum, default_value_t = StudyCommand::Run)]
    command: StudyCommand,
    /// Run only the cases the output folder lacks (after an interruption);
    /// the study must be the one the folder was started with.
    #[arg(long)]
    resume: bool,
    /// Start over in an output folder that holds another study (finished
    /// or not), overwriting it.
    #[arg(long, conflicts_with = "resume")]
    force: bool,
    /// Output directory: sweep.csv, and while running study.json and
    /// sweep.partial.csv (the finished cases).
    #[arg(long, default_value = "out/sweep")]
    out: PathBuf,
}

/// One varied key and its values (as --set right-hand sides).
#[derive(Debug, Clone)]
pub struct Axis {
    pub key: String,
    pub values: Vec<String>,
}

/// Parses `table.key=V1,V2` or `table.key=START:STOP:COUNT`.
pub fn parse_axis(spec: &str) -> Result<Axis, CliError> {
    let what = format!("--vary {spec:?}");
    let (key, list) = spec.split_once('=').ok_or_else(|| {
        CliError::Input(format!(
            "{what}: no '='; expected table.key=V1,V2,... or table.key=START:STOP:COUNT"
        ))
    })?;
    axis(key, list, &what)
}

/// The axis of `key` with the values `list`, `V1,V2,...` or
/// `START:STOP:COUNT` (COUNT values, ends included); errors begin with
/// `what` (the flag or argument that gave them).
pub fn axis(key: &str, list: &str, what: &str) -> Result<Axis, CliError> {
    let bad = |why: &str| {
        CliError::Input(format!(
            "{what}: {why}; expected table.key=V1,V2,... or table.key=START:STOP:COUNT"
        ))
    };
    let key = key.trim();
    if !key.contains('.') || key.starts_with('.') || key.ends_with('.') {
        return Err(bad("the key must be table.key"));
    }
    let list = list.trim();
    if list.is_empty() {
        return Err(bad("no values"));
    }
    let parts: Vec<&str> = list.split(':').collect();
    let values = if parts.len() == 3 && !list.contains(',') {
        let num = |t: &str| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| bad(&format!("{t:?} is not a number")))
        };
        let (a, b) = (num(parts[0])?, num(parts[1])?);
        let n: usize = parts[2]
            .trim()
            .parse()
            .map_err(|_| bad(&format!("count {:?} is not a whole number", parts[2])))?;
        if n < 1 || !a.is_finite() || !b.is_finite() {
            return Err(bad("the range needs finite ends and a count >= 1"));
        }
        (0..n)
            .map(|i| {
                let v = if n == 1 {
                    a
                } else {
                    a + (b - a) * i as f64 / (n - 1) as f64
                };
                // 12 significant digits: 1.1 + 0.05 is 1.15, not 1.1500000000000001.
                let rounded: f64 = format!("{v:.11e}").parse().unwrap_or(v);
                format!("{rounded:?}")
            })
            .collect()
    } else if parts.len() > 1 && !list.contains(',') {
        return Err(bad("a range has three parts"));
    } else {
        list.split(',')
            .map(|v| v.trim().to_string())
            .collect::<Vec<_>>()
    };
    if values.iter().any(|v| v.is_empty()) {
        return Err(bad("an empty value"));
    }
    Ok(Axis {
        key: key.to_string(),
        values,
    })
}

/// Whether case `i` belongs to `shard` (`(k, n)`: `i mod n = k`; every
/// case without one).
pub fn in_shard(i: usize, shard: Option<(usize, usize)>) -> bool {
    shard.is_none_or(|(k, n)| i % n == k)
}

/// Parses `K/N`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), CliError> {
    let bad = || CliError::Input(format!("--shard must be K/N with 0 <= K < N, got {s:?}"));
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || k >= n {
        return Err(bad());
    }
    Ok((k, n))
}

/// The cases of the product, in order (last axis fastest), each with its
/// values, checked for `command`.
pub fn product(
    base: &Case,
    axes: &[Axis],
    command: StudyCommand,
) -> Result<Vec<(Vec<String>, Case)>, CliError> {
    let mut out = vec![(Vec::new(), base.clone())];
    for axis in axes {
        let mut next = Vec::with_capacity(out.len() * axis.values.len());
        for (vals, case) in &out {
            for v in &axis.values {
                let mut c = case.clone();
                c.set(&format!("{}={}", axis.key, v))
                    .map_err(|e| CliError::Input(format!("--vary {}: {e}", axis.key)))?;
                let mut vv = vals.clone();
                vv.push(v.clone());
                next.push((vv, c));
            }
        }
        out = next;
    }
    for (vals, c) in &out {
        command
            .validate(c)
            .map_err(|e| CliError::Input(format!("case {vals:?}: {e}")))?;
    }
    Ok(out)
}

pub fn run(args: &SweepArgs) -> Result<ExitCode, CliError> {
    runner::in_pool(args.threads, || sweep(args))
}

fn sweep(args: &SweepArgs) -> Result<ExitCode, CliError> {
    // Everything is checked before anything runs.
    let base = args.case.load()?;
    let axes: Vec<Axis> = args
        .vary
        .iter()
        .map(|v| parse_axis(v))
        .collect::<Result<_, _>>()?;
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    let cases = product(&base, &axes, args.command)?;
    let definition = serde_json::json!({
        "case": serde_json::to_value(&base)?,
        "vary": axes.iter().map(|a| serde_json::json!({"key": a.key, "values": a.values})).collect::<Vec<_>>(),
        "shard": shard.map(|(k, n)| format!("{k}/{n}")),
        "command": args.command.name(),
    });
    let study = Study {
        kind: "sweep",
        command: args.command,
        table: "sweep.csv",
        index_column: "case",
        param_columns: axes.iter().map(|a| a.key.clone()).collect(),
        definition,
        cases: cases
            .into_iter()
            .enumerate()
            .filter(|(i, _)| in_shard(*i, shard))
            .map(|(index, (params, case))| StudyCase {
                index,
                params,
                case,
            })
            .collect(),
    };
    let start = runner::Start {
        resume: args.resume,
        force: args.force,
    };
    let ending = runner::run(&study, &args.out, start)?;
    Ok(runner::conclude("sweep", &ending, shard))
}
