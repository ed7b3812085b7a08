//! Runs the cases of a study (a sweep, a Monte Carlo) so that no finished
//! case is ever lost.
//!
//! The output folder holds, while the study runs:
//!
//! * `study.json`: the study's definition (base case, varied or drawn keys,
//!   sample count, seed, shard), for `--resume` to check against;
//! * `TABLE.partial.csv`: one row per finished case, in the order they
//!   finish, each written and flushed to the operating system as its case
//!   ends (so a killed process loses only the cases still running) and
//!   synced to disk at most once a second (so a machine crash loses at most
//!   the last second).
//!
//! When every case has finished, the rows are written in case order to
//! `TABLE.csv.tmp`, synced, and renamed to `TABLE.csv` (readers never see a
//! half-written table), and the partial table is removed. SIGINT or SIGTERM
//! stops the study from starting new cases; it waits for the running ones,
//! keeps the partial table and returns [`Ending::Interrupted`] (the program
//! exits with 130). A second signal exits at once: the partial table holds
//! every case that had finished.

use std::collections::{BTreeMap, HashSet};
use std::fs::OpenOptions;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::Instant;

use rayon::prelude::*;
use serde_json::Value;
use stiction_solver::case::Case;

use super::folder::{
    csv_bytes, differences, listed, read_rows, write_atomically, write_err, Appender,
};
use crate::cycle_cmd::{cell, run_cycle, summary_values, CycleOutcome};
use crate::run_cmd::{simulate, summary_json, SummaryJson};
use crate::CliError;

/// What each case of a study runs: one suction stroke (`stiction run`,
/// the default) or the cycle to periodic steady state (`stiction cycle`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum StudyCommand {
    #[default]
    Run,
    Cycle,
}

impl StudyCommand {
    pub fn name(self) -> &'static str {
        match self {
            Self::Run => "run",
            Self::Cycle => "cycle",
        }
    }

    /// Checks a case for this command (everything is checked before a
    /// study starts).
    pub fn validate(self, case: &Case) -> Result<(), stiction_solver::SolverError> {
        match self {
            Self::Run => case.validate(),
            Self::Cycle => case.validate_cycle(),
        }
    }

    /// The summary columns of a row (after the index and the parameters,
    /// before `error`).
    pub fn columns(self) -> Vec<String> {
        match self {
            Self::Run => summary_json(&Case::default(), "", &Default::default(), 0.0, None)
                .columns()
                .into_iter()
                .map(|(k, _)| k.to_string())
                .collect(),
            Self::Cycle => cycle_values(None).into_iter().map(|(k, _)| k).collect(),
        }
    }

    /// One case's summary columns and error, whatever happens: a case that
    /// cannot start or fails part way is a row with its error.
    fn run_case(self, case: &Case) -> (Vec<String>, Option<String>) {
        match self {
            Self::Run => {
                let s = run_case(case);
                let err = s.error.clone();
                (s.columns().into_iter().map(|(_, v)| v).collect(), err)
            }
            Self::Cycle => {
                let mut case = case.clone();
                case.run.output = "none".into();
                let o = run_cycle(&case, &mut |_, _| {});
                let values = cycle_values(o.as_ref().ok());
                let err = match o {
                    Ok(o) => o.error.map(|e| e.to_string()),
                    Err(e) => Some(e.to_string()),
                };
                (values.iter().map(|(_, v)| cell(v)).collect(), err)
            }
        }
    }
}

/// The cycle's summary keys of a study row (those of its `summary.json`
/// but the error), null for a case that could not start.
fn cycle_values(o: Option<&CycleOutcome>) -> Vec<(String, Value)> {
    let mut v = match o {
        Some(o) => summary_values(o),
        None => {
            let blank = CycleOutcome {
                run: Default::default(),
                suction_model: String::new(),
                discharge_model: String::new(),
                viscosity_cst: [None; 2],
                gas_model: String::new(),
                gas_fluid: None,
                error: None,
                wall_time_s: 0.0,
            };
            summary_values(&blank)
                .into_iter()
                .map(|(k, _)| (k, Value::Null))
                .collect()
        }
    };
    v.retain(|(k, _)| k != "error");
    v
}

/// A study: what its rows are called and the cases it runs.
pub struct Study {
    /// "sweep" or "montecarlo".
    pub kind: &'static str,
    /// What each case runs.
    pub command: StudyCommand,
    /// The final table's file name ("sweep.csv", "samples.csv").
    pub table: &'static str,
    /// The first column: "case" or "sample".
    pub index_column: &'static str,
    /// The varied or drawn keys, one column each after the index.
    pub param_columns: Vec<String>,
    /// Everything that defines the rows, compared by `--resume`.
    pub definition: Value,
    /// The cases of this run (a shard's share of the study), by index.
    pub cases: Vec<StudyCase>,
}

/// One case of a study.
pub struct StudyCase {
    pub index: usize,
    /// The values of the varied or drawn keys, as set.
    pub params: Vec<String>,
    pub case: Case,
}

/// How a study run ended.
pub enum Ending {
    /// Every case has a row; the table is in place.
    Complete(Report),
    /// A signal stopped it; the partial table holds the finished cases.
    Interrupted(Report),
}

/// What a study run did.
pub struct Report {
    /// The final table (or, when interrupted, the partial one).
    pub table: PathBuf,
    /// Cases of this run: total, finished before this run, run now, failed
    /// (with an error in the table).
    pub cases: usize,
    pub resumed: usize,
    pub ran: usize,
    pub failed: usize,
    pub elapsed_s: f64,
    /// Time spent on durability: writing and flushing each row as its case
    /// finished, the syncs, and writing, syncing and renaming the final
    /// table.
    pub durability_s: f64,
    /// The table's header and rows in case order (complete runs only).
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

/// Set by the first SIGINT or SIGTERM.
static STOP: AtomicBool = AtomicBool::new(false);

fn install_signal_handler() -> Result<(), CliError> {
    static INSTALLED: OnceLock<Result<(), String>> = OnceLock::new();
    INSTALLED
        .get_or_init(|| {
            ctrlc::set_handler(|| {
                if STOP.swap(true, Ordering::SeqCst) {
                    // Second signal: every finished case is already on disk.
                    std::process::exit(130);
                }
                eprintln!(
                    "\nstopping: no new cases start; waiting for the running ones \
                     (signal again to stop at once)"
                );
            })
            .map_err(|e| e.to_string())
        })
        .clone()
        .map_err(|e| CliError::Input(format!("cannot install the signal handler: {e}")))
}

/// The columns of a study table.
pub fn header(index_column: &str, params: &[String], command: StudyCommand) -> Vec<String> {
    let mut h = vec![index_column.to_string()];
    h.extend(params.iter().cloned());
    h.extend(command.columns());
    h.push("error".into());
    h
}

/// One case's summary (no output rows), whatever happens: a case that
/// cannot start or fails part way is a row with its error.
fn run_case(case: &Case) -> SummaryJson {
    let t0 = Instant::now();
    let mut case = case.clone();
    case.run.output = "none".into();
    let result = simulate(&case, |_| Ok(()), |_, _| Ok(()));
    let wall = t0.elapsed().as_secs_f64();
    match result {
        Ok(o) => summary_json(
            &case,
            &o.model,
            &o.summary,
            wall,
            o.error.map(|e| e.to_string()),
        ),
        Err(e) => summary_json(
            &case,
            &case.film.model,
            &Default::default(),
            wall,
            Some(e.to_string()),
        ),
    }
}

/// The rows of `cases` in memory (no files, no signals), in case order, in
/// the current rayon pool: the Python package's studies.
pub fn rows_in_memory(cases: &[StudyCase], command: StudyCommand) -> Vec<Vec<String>> {
    cases
        .par_iter()
        .with_max_len(1)
        .map(|c| row(c, command))
        .collect()
}

/// The row of one case: index, parameters, summary columns, error.
fn row(c: &StudyCase, command: StudyCommand) -> Vec<String> {
    let (values, error) = command.run_case(&c.case);
    let mut r = vec![c.index.to_string()];
    r.extend(c.params.iter().cloned());
    r.extend(values);
    r.push(error.unwrap_or_default());
    r
}

/// Live progress: a bar on a terminal, a line every 2 s otherwise.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    done: AtomicUsize,
    total: usize,
    kind: &'static str,
    start: Instant,
    last_line: Mutex<Instant>,
}

impl Progress {
    fn new(kind: &'static str, total: usize) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(total as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template(&format!(
                    "{kind} [{{bar:40}}] {{pos}}/{{len}} cases, {{elapsed}} elapsed, eta {{eta}}"
                ))
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        });
        Self {
            bar,
            done: AtomicUsize::new(0),
            total,
            kind,
            start: Instant::now(),
            last_line: Mutex::new(Instant::now()),
        }
    }

    fn tick(&self) {
        let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(b) = &self.bar {
            b.inc(1);
        } else if let Ok(mut l) = self.last_line.lock() {
            if l.elapsed().as_secs_f64() > 2.0 || n == self.total {
                *l = Instant::now();
                eprintln!(
                    "{}: {n}/{} cases done, {:.1} s",
                    self.kind,
                    self.total,
                    self.start.elapsed().as_secs_f64()
                );
            }
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// Runs the cases of `study` that `out` lacks (all of them unless
/// `resume`), in the current rayon pool (see [`in_pool`]).
pub fn run(study: &Study, out: &Path, start: Start) -> Result<Ending, CliError> {
    let Start { resume, force } = start;
    install_signal_handler()?;
    crate::error::create_out_dir(out)?;
    let final_path = out.join(study.table);
    let partial_path = out.join(study.table.replace(".csv", ".partial.csv"));
    let def_path = out.join("study.json");
    let header = header(study.index_column, &study.param_columns, study.command);
    let wanted: HashSet<usize> = study.cases.iter().map(|c| c.index).collect();
    let definition = serde_json::json!({ "kind": study.kind, "definition": study.definition });

    let mut done: BTreeMap<usize, Vec<String>> = BTreeMap::new();
    let stored: Option<Value> = std::fs::read_to_string(&def_path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    match (resume, stored) {
        (true, Some(old)) => {
            let diff = differences(&old, &definition);
            if !diff.is_empty() {
                return Err(CliError::Input(format!(
                    "--resume: {} holds another study; what differs:\n  {}",
                    out.display(),
                    listed(&diff)
                )));
            }
            done = read_rows(&final_path, &header, &wanted, false)?;
            done.extend(read_rows(&partial_path, &header, &wanted, true)?);
        }
        (true, None) if partial_path.exists() || final_path.exists() => {
            return Err(CliError::Input(format!(
                "--resume: {} has no readable study.json, so its rows cannot be checked \
                 against this study; delete the folder's tables to start over",
                out.display()
            )));
        }
        (false, _) if partial_path.exists() && !force => {
            return Err(CliError::Input(format!(
                "{} holds an unfinished study ({}); pass --resume to finish it, or --force to start over",
                out.display(),
                partial_path.display()
            )));
        }
        (_, stored) => {
            if final_path.exists() && !force {
                // A finished study is not overwritten by another one.
                let diff = stored.as_ref().map(|old| differences(old, &definition));
                if diff.as_ref().is_none_or(|d| !d.is_empty()) {
                    return Err(CliError::Input(format!(
                        "{} holds a finished study ({}) {}; pass --force to overwrite it, or \
                         choose another --out{}",
                        out.display(),
                        final_path.display(),
                        match diff {
                            Some(_) => "of another definition",
                            None => "without a readable study.json",
                        },
                        match diff {
                            Some(d) => format!("; what differs:\n  {}", listed(&d)),
                            None => String::new(),
                        }
                    )));
                }
            }
            if final_path.exists() {
                std::fs::remove_file(&final_path).map_err(write_err(&final_path))?;
            }
            if partial_path.exists() {
                std::fs::remove_file(&partial_path).map_err(write_err(&partial_path))?;
            }
            write_atomically(
                &def_path,
                serde_json::to_string_pretty(&definition)?.as_bytes(),
            )?;
        }
    }
    let resumed = done.len();
    if !partial_path.exists() {
        write_atomically(&partial_path, &csv_bytes(&header, &[])?)?;
    }
    let file = OpenOptions::new()
        .append(true)
        .open(&partial_path)
        .map_err(write_err(&partial_path))?;
    let appender = Mutex::new(Appender {
        file,
        path: partial_path.clone(),
        last_sync: Instant::now(),
        busy_s: 0.0,
    });
    let todo: Vec<&StudyCase> = study
        .cases
        .iter()
        .filter(|c| !done.contains_key(&c.index))
        .collect();
    let progress = Progress::new(study.kind, todo.len());
    let work = || {
        todo.par_iter()
            // One case per task: run times differ by 10x between cases, and
            // chunks of adjacent cases would leave a core idle at the end.
            .with_max_len(1)
            .map(|c| {
                if STOP.load(Ordering::SeqCst) {
                    return Ok(None);
                }
                let r = row(c, study.command);
                appender
                    .lock()
                    .map_err(|_| CliError::Input("a study worker panicked".into()))?
                    .append(&r)?;
                progress.tick();
                Ok(Some((c.index, r)))
            })
            .collect::<Result<Vec<_>, CliError>>()
    };
    let new_rows = work();
    progress.finish();
    let new_rows = new_rows?;
    let app = appender
        .into_inner()
        .map_err(|_| CliError::Input("a study worker panicked".into()))?;
    let complete = done.len() + new_rows.iter().flatten().count() == study.cases.len();
    let t0 = Instant::now();
    if !complete {
        // What is kept for --resume must be on disk; a complete study's rows
        // go to disk in the final table instead.
        app.file.sync_data().map_err(write_err(&partial_path))?;
    }
    let busy_s = app.busy_s + t0.elapsed().as_secs_f64();
    let ran = new_rows.iter().flatten().count();
    done.extend(new_rows.into_iter().flatten());
    let error_col = header.len() - 1;
    let failed = done.values().filter(|r| !r[error_col].is_empty()).count();
    let mut report = Report {
        table: partial_path.clone(),
        cases: study.cases.len(),
        resumed,
        ran,
        failed,
        elapsed_s: progress.start.elapsed().as_secs_f64(),
        durability_s: busy_s,
        header,
        rows: Vec::new(),
    };
    if done.len() < study.cases.len() {
        return Ok(Ending::Interrupted(report));
    }
    report.rows = done.into_values().collect();
    let t0 = Instant::now();
    write_atomically(&final_path, &csv_bytes(&report.header, &report.rows)?)?;
    std::fs::remove_file(&partial_path).map_err(write_err(&partial_path))?;
    report.durability_s += t0.elapsed().as_secs_f64();
    report.elapsed_s = progress.start.elapsed().as_secs_f64();
    report.table = final_path;
    Ok(Ending::Complete(report))
}

/// How a study run starts in its folder.
#[derive(Debug, Clone, Copy, Default)]
pub struct Start {
    /// Finish the study the folder holds (`--resume`).
    pub resume: bool,
    /// Start over whatever the folder holds (`--force`).
    pub force: bool,
}

/// The command line of this process with `--resume`, for the message of an
/// interrupted study.
fn resume_command() -> String {
    let mut args: Vec<String> = std::env::args().collect();
    if !args.iter().any(|a| a == "--resume") {
        args.push("--resume".into());
    }
    args.iter()
        .map(|a| {
            if a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+".contains(c))
            {
                a.clone()
            } else {
                format!("'{}'", a.replace('\'', "'\\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Runs `body` on a pool of `threads` threads (default: rayon's global pool,
/// all cores): a study's setup, its cases and its figures all use the
/// threads the user gave it.
pub fn in_pool<T: Send>(
    threads: Option<usize>,
    body: impl FnOnce() -> Result<T, CliError> + Send,
) -> Result<T, CliError> {
    match threads {
        Some(0) => Err(CliError::Input("--threads must be at least 1".into())),
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|e| CliError::Input(format!("thread pool: {e}")))?
            .install(body),
        None => body(),
    }
}

/// Prints how a study run ended; 130 if a signal stopped it.
pub fn conclude(
    kind: &str,
    ending: &Ending,
    shard: Option<(usize, usize)>,
) -> std::process::ExitCode {
    let shard = shard
        .map(|(k, n)| format!(" (shard {k}/{n})"))
        .unwrap_or_default();
    match ending {
        Ending::Complete(r) if r.ran == 0 && r.resumed == r.cases && r.cases > 0 => {
            println!(
                "{kind}: the study{shard} is complete, all {} cases were in the folder; nothing \
                 to run -> {}",
                r.cases,
                r.table.display()
            );
            std::process::ExitCode::SUCCESS
        }
        Ending::Complete(r) => {
            println!(
                "{kind}: {} cases{shard}, {} run now{} in {:.2} s ({} failed; durability {:.1} ms) -> {}",
                r.cases,
                r.ran,
                if r.resumed > 0 {
                    format!(", {} from the interrupted run", r.resumed)
                } else {
                    String::new()
                },
                r.elapsed_s,
                r.failed,
                1e3 * r.durability_s,
                r.table.display()
            );
            std::process::ExitCode::SUCCESS
        }
        Ending::Interrupted(r) => {
            eprintln!(
                "{kind} interrupted: {} of {} cases{shard} finished, kept in {}\nresume with:\n  {}",
                r.resumed + r.ran,
                r.cases,
                r.table.display(),
                resume_command()
            );
            std::process::ExitCode::from(130)
        }
    }
}
