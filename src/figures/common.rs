//! What the figure commands share: a stroke's trace, the case with
//! overrides, and the series CSV each figure is drawn from.

use std::path::Path;

use stiction_solver::case::Case;
use stiction_solver::stroke::{Record, Summary};
use stiction_solver::valve::coupling::Profile;

use crate::plot::{line_chart, Series};
use crate::run_cmd::simulate;
use crate::CliError;

pub(crate) struct Trace {
    pub summary: Summary,
    pub records: Vec<Record>,
    pub profiles: Vec<(f64, Profile)>,
}

pub(crate) fn trace(case: &Case) -> Result<Trace, CliError> {
    let mut records = Vec::new();
    let mut profiles = Vec::new();
    let outcome = simulate(
        case,
        |r| {
            records.push(*r);
            Ok(())
        },
        |deg, p| {
            profiles.push((deg, p.clone()));
            Ok(())
        },
    )?;
    if let Some(e) = outcome.error {
        return Err(e.into());
    }
    Ok(Trace {
        summary: outcome.summary,
        records,
        profiles,
    })
}

/// Writes `name.csv`: columns `series`, `x`, `y`, a row per point of each
/// named curve.
pub(crate) fn write_series_csv(
    dir: &Path,
    name: &str,
    x: &str,
    y: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<(), CliError> {
    let path = dir.join(format!("{name}.csv"));
    let csv_err = |source| CliError::Csv {
        path: path.display().to_string(),
        source,
    };
    let mut w = csv::Writer::from_path(&path).map_err(csv_err)?;
    w.write_record(["series", x, y]).map_err(csv_err)?;
    for (label, pts) in series {
        for (a, b) in pts {
            w.write_record([label.clone(), format!("{a:e}"), format!("{b:e}")])
                .map_err(csv_err)?;
        }
    }
    w.flush().map_err(|source| CliError::Write {
        path: path.display().to_string(),
        source,
    })
}

/// Writes `name.csv` (series, x, y) and the chart.
pub(crate) fn figure(
    dir: &Path,
    name: &str,
    title: &str,
    x: &str,
    y: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<(), CliError> {
    write_series_csv(dir, name, x, y, series)?;
    let s: Vec<Series> = series
        .iter()
        .map(|(l, p)| Series {
            label: l,
            points: p,
            dashed: false,
            marked: false,
        })
        .collect();
    line_chart(&dir.join(name), title, x, y, &s)
}

pub(crate) fn with(base: &Case, sets: &[String]) -> Result<Case, CliError> {
    let mut c = base.clone();
    for s in sets {
        c.set(s)?;
    }
    c.validate()?;
    Ok(c)
}
