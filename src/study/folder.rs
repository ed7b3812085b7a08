//! The files of a study's output folder (see [`super::runner`]): the
//! partial table appended row by row, the rows read back for `--resume`,
//! the definition and its differences from another, the final table
//! written atomically.

use std::collections::{BTreeMap, HashSet};
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::Value;

use crate::CliError;

pub(super) fn write_err(path: &Path) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |source| CliError::Write {
        path: path.display().to_string(),
        source,
    }
}

/// The partial table, opened for appending: rows are flushed one by one.
pub(super) struct Appender {
    pub(super) file: File,
    pub(super) path: PathBuf,
    pub(super) last_sync: Instant,
    pub(super) busy_s: f64,
}

impl Appender {
    pub(super) fn append(&mut self, row: &[String]) -> Result<(), CliError> {
        let t0 = Instant::now();
        let mut w = csv::WriterBuilder::new().from_writer(Vec::with_capacity(512));
        w.write_record(row).map_err(|source| CliError::Csv {
            path: self.path.display().to_string(),
            source,
        })?;
        let bytes = w
            .into_inner()
            .map_err(|e| CliError::Input(format!("{}: {e}", self.path.display())))?;
        // One write per row: a kill leaves whole rows (or a torn last one,
        // which resuming discards).
        self.file.write_all(&bytes).map_err(write_err(&self.path))?;
        if self.last_sync.elapsed().as_secs_f64() >= 1.0 {
            self.file.sync_data().map_err(write_err(&self.path))?;
            self.last_sync = Instant::now();
        }
        self.busy_s += t0.elapsed().as_secs_f64();
        Ok(())
    }
}

/// The rows of a (partial or final) table whose index is one of `wanted`,
/// as long as its header is `header`. A torn last line is cut off the file
/// (`truncate`) so that appending continues on a line of its own.
pub(super) fn read_rows(
    path: &Path,
    header: &[String],
    wanted: &HashSet<usize>,
    truncate: bool,
) -> Result<BTreeMap<usize, Vec<String>>, CliError> {
    let mut rows = BTreeMap::new();
    if !path.exists() {
        return Ok(rows);
    }
    let mut file = OpenOptions::new()
        .read(true)
        .write(truncate)
        .open(path)
        .map_err(write_err(path))?;
    let mut text = Vec::new();
    file.read_to_end(&mut text).map_err(write_err(path))?;
    let whole = text.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
    if truncate && whole < text.len() {
        file.set_len(whole as u64).map_err(write_err(path))?;
        file.seek(SeekFrom::End(0)).map_err(write_err(path))?;
    }
    let mut reader = csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(&text[..whole]);
    let found: Vec<String> = reader
        .headers()
        .map_err(|source| CliError::Csv {
            path: path.display().to_string(),
            source,
        })?
        .iter()
        .map(str::to_string)
        .collect();
    if found != header {
        return Err(CliError::Input(format!(
            "{} has other columns than this study's table; was it written by another version of stiction?",
            path.display()
        )));
    }
    for rec in reader.records().flatten() {
        if rec.len() != header.len() {
            continue;
        }
        if let Some(i) = rec.get(0).and_then(|v| v.parse::<usize>().ok()) {
            if wanted.contains(&i) {
                rows.entry(i)
                    .or_insert_with(|| rec.iter().map(str::to_string).collect());
            }
        }
    }
    Ok(rows)
}

/// `a.b.c = value` for every leaf of a JSON value.
fn flatten(prefix: &str, v: &Value, out: &mut BTreeMap<String, String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&p, x, out);
            }
        }
        Value::Array(a) => {
            out.insert(format!("{prefix}.len"), a.len().to_string());
            for (i, x) in a.iter().enumerate() {
                flatten(&format!("{prefix}.{i}"), x, out);
            }
        }
        other => {
            out.insert(prefix.to_string(), other.to_string());
        }
    }
}

/// The differences between two study definitions, one line each.
pub(super) fn differences(old: &Value, new: &Value) -> Vec<String> {
    let (mut a, mut b) = (BTreeMap::new(), BTreeMap::new());
    flatten("", old, &mut a);
    flatten("", new, &mut b);
    let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
    keys.into_iter()
        .filter(|k| a.get(*k) != b.get(*k))
        .map(|k| {
            let show = |m: &BTreeMap<String, String>| m.get(k).cloned().unwrap_or("(none)".into());
            format!("{k}: {} in the folder, {} now", show(&a), show(&b))
        })
        .collect()
}

/// Writes `path` atomically: a synced temporary file renamed over it.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let mut f = File::create(&tmp).map_err(write_err(&tmp))?;
    f.write_all(bytes).map_err(write_err(&tmp))?;
    f.sync_all().map_err(write_err(&tmp))?;
    std::fs::rename(&tmp, path).map_err(write_err(path))
}

/// A table as CSV bytes.
pub fn csv_bytes(header: &[String], rows: &[Vec<String>]) -> Result<Vec<u8>, CliError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let err = |e: csv::Error| CliError::Input(format!("CSV: {e}"));
    w.write_record(header).map_err(err)?;
    for r in rows {
        w.write_record(r).map_err(err)?;
    }
    w.into_inner()
        .map_err(|e| CliError::Input(format!("CSV: {e}")))
}

/// Differences of two definitions for a message: the first few, then a
/// count.
pub(super) fn listed(diff: &[String]) -> String {
    const SHOWN: usize = 8;
    let more = diff.len().saturating_sub(SHOWN);
    let mut text = diff[..diff.len().min(SHOWN)].join("\n  ");
    if more > 0 {
        text.push_str(&format!("\n  ... and {more} more"));
    }
    text
}
