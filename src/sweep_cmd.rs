use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use clap::Args;
use rayon::prelude::*;
use stiction_solver::case::Case;

use crate::run_cmd::{simulate, summary_json, CaseArgs};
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
    /// Output directory (sweep.csv).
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
    let bad = |why: &str| {
        CliError::Input(format!(
            "--vary {spec:?}: {why}; expected table.key=V1,V2,... or table.key=START:STOP:COUNT"
        ))
    };
    let (key, list) = spec.split_once('=').ok_or_else(|| bad("no '='"))?;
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

/// The cases of the product, in order (last axis fastest), each with its values.
fn product(base: &Case, axes: &[Axis]) -> Result<Vec<(Vec<String>, Case)>, CliError> {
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
        c.validate()
            .map_err(|e| CliError::Input(format!("case {vals:?}: {e}")))?;
    }
    Ok(out)
}

pub fn run(args: &SweepArgs) -> Result<ExitCode, CliError> {
    // Everything is checked before anything runs.
    let base = args.case.load()?;
    let axes: Vec<Axis> = args
        .vary
        .iter()
        .map(|v| parse_axis(v))
        .collect::<Result<_, _>>()?;
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    let cases = product(&base, &axes)?;
    let selected: Vec<usize> = (0..cases.len())
        .filter(|i| shard.is_none_or(|(k, n)| i % n == k))
        .collect();
    if let Some(t) = args.threads {
        if t == 0 {
            return Err(CliError::Input("--threads must be at least 1".into()));
        }
    }
    std::fs::create_dir_all(&args.out).map_err(|source| CliError::Write {
        path: args.out.display().to_string(),
        source,
    })?;
    let path = args.out.join("sweep.csv");

    let total = selected.len();
    let done = AtomicUsize::new(0);
    let start = Instant::now();
    let tty = std::io::stderr().is_terminal();
    let bar = tty.then(|| {
        let b = indicatif::ProgressBar::new(total as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "sweep [{bar:40}] {pos}/{len} cases, {elapsed} elapsed, eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let last_line = Mutex::new(Instant::now());
    let work = || {
        selected
            .par_iter()
            // One case per task: run times differ by 10x between cases, and
            // chunks of adjacent cases would leave a core idle at the end.
            .with_max_len(1)
            .map(|&i| {
                let t0 = Instant::now();
                // A sweep keeps summaries only: no output rows.
                let mut case = cases[i].1.clone();
                case.run.output = "none".into();
                let result = simulate(&case, |_| Ok(()), |_, _| Ok(()));
                let wall = t0.elapsed().as_secs_f64();
                let row = match result {
                    Ok(o) => {
                        summary_json(&o.model, &o.summary, wall, o.error.map(|e| e.to_string()))
                    }
                    Err(e) => summary_json(
                        &cases[i].1.film.model,
                        &Default::default(),
                        wall,
                        Some(e.to_string()),
                    ),
                };
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                if let Some(b) = &bar {
                    b.inc(1);
                } else if let Ok(mut l) = last_line.lock() {
                    if l.elapsed().as_secs_f64() > 2.0 || n == total {
                        *l = Instant::now();
                        eprintln!(
                            "sweep: {n}/{total} cases done, {:.1} s",
                            start.elapsed().as_secs_f64()
                        );
                    }
                }
                (i, row)
            })
            .collect::<Vec<_>>()
    };
    let rows = match args.threads {
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|e| CliError::Input(format!("thread pool: {e}")))?
            .install(work),
        None => work(),
    };
    if let Some(b) = bar {
        b.finish_and_clear();
    }

    let csv_err = |source| CliError::Csv {
        path: path.display().to_string(),
        source,
    };
    let mut w = csv::Writer::from_path(&path).map_err(csv_err)?;
    let mut header = vec!["case".to_string()];
    header.extend(axes.iter().map(|a| a.key.clone()));
    if let Some((_, r)) = rows.first() {
        header.extend(r.columns().into_iter().map(|(k, _)| k.to_string()));
    }
    header.push("error".into());
    w.write_record(&header).map_err(csv_err)?;
    let mut failed = 0;
    for (i, r) in &rows {
        let mut rec = vec![i.to_string()];
        rec.extend(cases[*i].0.iter().cloned());
        rec.extend(r.columns().into_iter().map(|(_, v)| v));
        rec.push(r.error.clone().unwrap_or_default());
        if r.error.is_some() {
            failed += 1;
        }
        w.write_record(&rec).map_err(csv_err)?;
    }
    w.flush().map_err(|source| CliError::Write {
        path: path.display().to_string(),
        source,
    })?;
    println!(
        "sweep: {} of {} cases{} in {:.2} s ({} failed) -> {}",
        rows.len(),
        cases.len(),
        shard
            .map(|(k, n)| format!(" (shard {k}/{n})"))
            .unwrap_or_default(),
        start.elapsed().as_secs_f64(),
        failed,
        path.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Puts shard tables back together in case order.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard CSV files (sweep.csv of each shard).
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
        let csv_err = |source| CliError::Csv {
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
    let csv_err = |source| CliError::Csv {
        path: args.out.display().to_string(),
        source,
    };
    let mut w = csv::Writer::from_path(&args.out).map_err(csv_err)?;
    if let Some(h) = &header {
        w.write_record(h).map_err(csv_err)?;
    }
    for (_, r) in &rows {
        w.write_record(r).map_err(csv_err)?;
    }
    w.flush().map_err(|source| CliError::Write {
        path: args.out.display().to_string(),
        source,
    })?;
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
