//! `stiction merge`: shard tables (of a sweep or a Monte Carlo) back into
//! one table in case order.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::folder::{csv_bytes, write_atomically};
use crate::CliError;

/// Puts shard tables back together in case order.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard tables (sweep.csv or samples.csv of each shard).
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// The merged CSV.
    #[arg(long)]
    out: PathBuf,
}

pub fn merge(args: &MergeArgs) -> Result<ExitCode, CliError> {
    let mut header: Option<csv::StringRecord> = None;
    let mut rows: Vec<(usize, csv::StringRecord)> = Vec::new();
    for p in &args.shards {
        let csv_err = |source| CliError::CsvRead {
            path: p.display().to_string(),
            source,
        };
        let mut r = csv::Reader::from_path(p).map_err(csv_err)?;
        let h = r.headers().map_err(csv_err)?.clone();
        match &header {
            None => header = Some(h),
            Some(first) if *first != h => {
                return Err(CliError::Input(format!(
                    "{} has other columns than {}",
                    p.display(),
                    args.shards[0].display()
                )));
            }
            _ => {}
        }
        for rec in r.records() {
            let rec = rec.map_err(csv_err)?;
            let i: usize = rec.get(0).and_then(|v| v.parse().ok()).ok_or_else(|| {
                CliError::Input(format!("{}: a row without a case index", p.display()))
            })?;
            rows.push((i, rec));
        }
    }
    rows.sort_by_key(|r| r.0);
    if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(CliError::Input(format!(
            "case {} appears in more than one shard",
            w[0].0
        )));
    }
    let header: Vec<String> = header
        .map(|h| h.iter().map(str::to_string).collect())
        .unwrap_or_default();
    let rows_out: Vec<Vec<String>> = rows
        .iter()
        .map(|(_, r)| r.iter().map(str::to_string).collect())
        .collect();
    write_atomically(&args.out, &csv_bytes(&header, &rows_out)?)?;
    let gaps = rows.last().map_or(0, |l| l.0 + 1 - rows.len());
    println!(
        "merge: {} rows from {} shards -> {}{}",
        rows.len(),
        args.shards.len(),
        args.out.display(),
        if gaps > 0 {
            format!(" ({gaps} case indices missing)")
        } else {
            String::new()
        }
    );
    Ok(ExitCode::SUCCESS)
}
