//! `stiction stats TABLE.csv [--out stats.json]`: the statistics of every
//! numeric column of a study table (a sweep's `sweep.csv`, merged shards, a
//! Monte Carlo sample table) over the rows that succeeded.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use serde::Serialize;
use stiction_solver::significant;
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
pub struct StatsJson {
    pub table: String,
    pub rows: usize,
    pub failed: usize,
    /// The commonest reason of the failed rows (the messages grouped with
    /// their numbers left out), and how many failed of it; null without a
    /// failure.
    pub commonest_failure: Option<String>,
    pub commonest_failure_count: Option<usize>,
    /// Per numeric column: n, failed, mean, sd (n - 1), se, q05, q50, q95
    /// (numpy's linear quantiles).
    pub metrics: BTreeMap<String, Stats>,
}

impl StatsJson {
    /// What the table lost, from its counts and commonest failure (None
    /// when every row succeeded).
    pub fn lost(&self) -> Option<Lost> {
        Some(Lost {
            failed: self.failed,
            samples: self.rows,
            reason: self.commonest_failure.clone()?,
            reason_count: self.commonest_failure_count?,
        })
    }
}

/// Columns that index the study rather than measure it.
const INDEX_COLUMNS: [&str; 2] = ["case", "sample"];

pub fn run(args: &StatsArgs) -> Result<ExitCode, CliError> {
    let path = args.table.display().to_string();
    let csv_err = |source| CliError::CsvRead {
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
    let mut rows = Vec::new();
    for record in reader.records() {
        rows.push(
            record
                .map_err(csv_err)?
                .iter()
                .map(str::to_string)
                .collect(),
        );
    }
    let stats = table_stats(&path, &header, &rows)?;
    print_stats(&stats);
    if let Some(out) = &args.out {
        write_stats(out, &stats)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The statistics of every numeric metric column of a table (index
/// columns, text columns and `error` excluded) over its rows without an
/// error. `name` is recorded as the table's.
pub fn table_stats(
    name: &str,
    header: &[String],
    rows: &[Vec<String>],
) -> Result<StatsJson, CliError> {
    if rows.is_empty() {
        return Err(CliError::Input(format!("{name} has no rows")));
    }
    let error_col = header.iter().position(|h| h == "error");
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    let mut numeric = vec![true; header.len()];
    let mut failed = 0;
    for record in rows {
        if error_col.is_some_and(|c| record.get(c).is_some_and(|e| !e.trim().is_empty())) {
            failed += 1;
            continue;
        }
        for (k, field) in record.iter().enumerate().take(header.len()) {
            let field = field.trim();
            if field.is_empty() {
                continue;
            }
            match field.parse::<f64>() {
                Ok(v) => columns[k].push(v),
                Err(_) => numeric[k] = false,
            }
        }
    }
    let lost = error_col.and_then(|c| {
        let errors: Vec<&str> = rows
            .iter()
            .map(|r| r.get(c).map_or("", |e| e.trim()))
            .collect();
        Lost::of(&errors)
    });
    let mut metrics = BTreeMap::new();
    for (k, name) in header.iter().enumerate() {
        if !numeric[k] || Some(k) == error_col || INDEX_COLUMNS.contains(&name.as_str()) {
            continue;
        }
        if columns[k].is_empty() {
            continue;
        }
        metrics.insert(name.clone(), Stats::of(&columns[k], failed));
    }
    Ok(StatsJson {
        table: name.to_string(),
        rows: rows.len(),
        failed,
        commonest_failure: lost.as_ref().map(|l| l.reason.clone()),
        commonest_failure_count: lost.map(|l| l.reason_count),
        metrics,
    })
}

/// The statistics as a table on stdout.
pub fn print_stats(stats: &StatsJson) {
    println!(
        "{:<36} {:>6} {:>13} {:>11} {:>11} {:>13} {:>13} {:>13}",
        "metric", "n", "mean", "sd", "se", "q05", "q50", "q95"
    );
    // Seven significant digits in plain decimals, as the study tables
    // write numbers (an exponent only below 1e-5 or from 1e16).
    let f = |v: Option<f64>| v.map_or("-".into(), |x| significant(x, 7));
    for (name, s) in &stats.metrics {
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
    }
    match (&stats.commonest_failure, stats.commonest_failure_count) {
        (Some(reason), Some(k)) => println!(
            "{} rows, {} failed ({k} of them: {reason})",
            stats.rows, stats.failed
        ),
        _ => println!("{} rows, {} failed", stats.rows, stats.failed),
    }
    // A count below the rows that succeeded: cells left empty, a metric the
    // run had no value for (no closing within the run, no rupture).
    let succeeded = stats.rows - stats.failed;
    let short: Vec<String> = stats
        .metrics
        .iter()
        .filter(|(_, s)| s.n < succeeded)
        .map(|(name, s)| format!("{name} {}", succeeded - s.n))
        .collect();
    if !short.is_empty() {
        println!(
            "n counts the rows with a value; of the {succeeded} rows that succeeded, these have \
             none (an empty cell: the run had no such event, e.g. no closing before its end): {}",
            short.join(", ")
        );
    }
}

/// What a study lost: its failed samples, of how many, and the commonest
/// reason (the failures' messages grouped with their numbers left out).
#[derive(Debug, Clone, PartialEq)]
pub struct Lost {
    pub failed: usize,
    pub samples: usize,
    pub reason: String,
    /// The failures of the commonest reason's kind.
    pub reason_count: usize,
}

impl Lost {
    /// From a study table's `error` column (empty: the sample succeeded).
    pub fn of(errors: &[&str]) -> Option<Self> {
        let failed: Vec<&str> = errors.iter().copied().filter(|e| !e.is_empty()).collect();
        if failed.is_empty() {
            return None;
        }
        // The kind of a message: its text without the digits that differ
        // from sample to sample (angles, states).
        let kind = |e: &str| -> String {
            e.chars()
                .filter(|c| !c.is_ascii_digit() && *c != '.')
                .collect()
        };
        let mut counts: std::collections::BTreeMap<String, (usize, &str)> = Default::default();
        for e in &failed {
            counts.entry(kind(e)).or_insert((0, e)).0 += 1;
        }
        let (_, (count, example)) = counts.iter().max_by_key(|(_, (n, _))| *n)?;
        Some(Lost {
            failed: failed.len(),
            samples: errors.len(),
            reason: short_reason(example),
            reason_count: *count,
        })
    }

    /// `k failed (j of them: reason)`, under a figure's `n of N samples`.
    pub fn subtitle(&self) -> String {
        format!(
            "{} failed ({} of them: {})",
            self.failed, self.reason_count, self.reason
        )
    }
}

/// A failure's message cut for a title: after its first ": " (the
/// solver's messages say where, then why), before a parenthesis of the
/// sample's own numbers, at most 70 characters.
fn short_reason(message: &str) -> String {
    let why = message
        .split_once(": ")
        .map_or(message, |(_, why)| why)
        .trim();
    // A reason's numbers in parentheses after it are the sample's, not
    // the reason's.
    let why = match why.find(" (") {
        Some(i) if i >= 10 => &why[..i],
        _ => why,
    };
    match why.char_indices().nth(70) {
        Some((i, _)) => format!("{}...", &why[..i]),
        None => why.to_string(),
    }
}

/// Writes the statistics as JSON.
pub fn write_stats(out: &Path, stats: &StatsJson) -> Result<(), CliError> {
    std::fs::write(out, serde_json::to_string_pretty(stats)?).map_err(|source| CliError::Write {
        path: out.display().to_string(),
        source,
    })
}
