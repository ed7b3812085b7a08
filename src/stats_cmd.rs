//! `stiction stats TABLE.csv [--out stats.json]`: the statistics of every
//! numeric column of a study table (a sweep's `sweep.csv`, merged shards, a
//! Monte Carlo sample table) over the rows that succeeded.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use serde::Serialize;
use stiction_solver::study::stats::Stats;

use crate::CliError;

#[derive(Debug, Args)]
pub struct StatsArgs {
    /// A study table with a header row; rows with a non-empty `error`
    /// column count as failed.
    table: PathBuf,
    /// Also write the statistics as JSON here.
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
struct StatsJson {
    table: String,
    rows: usize,
    failed: usize,
    /// Per numeric column: n, failed, mean, sd (n - 1), se, q05, q50, q95
    /// (numpy's linear quantiles).
    metrics: BTreeMap<String, Stats>,
}

/// Columns that index the study rather than measure it.
const INDEX_COLUMNS: [&str; 2] = ["case", "sample"];

pub fn run(args: &StatsArgs) -> Result<ExitCode, CliError> {
    let path = args.table.display().to_string();
    let csv_err = |source| CliError::Csv {
        path: path.clone(),
        source,
    };
    let mut reader = csv::Reader::from_path(&args.table).map_err(csv_err)?;
    let header: Vec<String> = reader
        .headers()
        .map_err(csv_err)?
        .iter()
        .map(str::to_string)
        .collect();
    let error_col = header.iter().position(|h| h == "error");
    let mut columns: Vec<Vec<Option<f64>>> = vec![Vec::new(); header.len()];
    let mut numeric = vec![true; header.len()];
    let (mut rows, mut failed) = (0, 0);
    for record in reader.records() {
        let record = record.map_err(csv_err)?;
        rows += 1;
        if error_col.is_some_and(|c| record.get(c).is_some_and(|e| !e.trim().is_empty())) {
            failed += 1;
            continue;
        }
        for (k, field) in record.iter().enumerate().take(header.len()) {
            let field = field.trim();
            if field.is_empty() {
                columns[k].push(None);
            } else {
                match field.parse::<f64>() {
                    Ok(v) => columns[k].push(Some(v)),
                    Err(_) => numeric[k] = false,
                }
            }
        }
    }
    if rows == 0 {
        return Err(CliError::Input(format!("{path} has no rows")));
    }
    let mut metrics = BTreeMap::new();
    println!(
        "{:<36} {:>6} {:>13} {:>11} {:>11} {:>13} {:>13} {:>13}",
        "metric", "n", "mean", "sd", "se", "q05", "q50", "q95"
    );
    for (k, name) in header.iter().enumerate() {
        if !numeric[k] || Some(k) == error_col || INDEX_COLUMNS.contains(&name.as_str()) {
            continue;
        }
        let values: Vec<f64> = columns[k].iter().flatten().copied().collect();
        if values.is_empty() {
            continue;
        }
        let s = Stats::of(&values, failed);
        let f = |v: Option<f64>| v.map_or("-".into(), |x| format!("{x:.6e}"));
        println!(
            "{name:<36} {:>6} {:>13} {:>11} {:>11} {:>13} {:>13} {:>13}",
            s.n,
            f(s.mean),
            f(s.sd),
            f(s.se),
            f(s.q05),
            f(s.q50),
            f(s.q95)
        );
        metrics.insert(name.clone(), s);
    }
    println!("{rows} rows, {failed} failed");
    if let Some(out) = &args.out {
        let json = StatsJson {
            table: path.clone(),
            rows,
            failed,
            metrics,
        };
        std::fs::write(out, serde_json::to_string_pretty(&json)?).map_err(|source| {
            CliError::Write {
                path: out.display().to_string(),
                source,
            }
        })?;
    }
    Ok(ExitCode::SUCCESS)
}
