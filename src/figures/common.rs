//! What the figure commands share: a stroke's trace, the case with
//! overrides, and the series CSV each figure is drawn from.

use std::path::Path;

use stiction_solver::case::Case;
use stiction_solver::stroke::{Record, Summary};
use stiction_solver::valve::coupling::Profile;

use crate::plot::{line_chart, Series};
use crate::run_cmd::simulate_with_shapes;
use crate::CliError;
use stiction_solver::machine::output::ReedShape;

pub(crate) struct Trace {
    pub summary: Summary,
    pub records: Vec<Record>,
    pub profiles: Vec<(f64, Profile)>,
}

pub(crate) fn trace(case: &Case) -> Result<Trace, CliError> {
    trace_with_shapes(case).map(|(t, _)| t)
}

/// A stroke's trace and, for a reed, its shapes at the profile angles.
pub(crate) fn trace_with_shapes(case: &Case) -> Result<(Trace, Vec<(f64, ReedShape)>), CliError> {
    let (mut records, mut profiles, mut shapes) = (Vec::new(), Vec::new(), Vec::new());
    let mut on_shape = |deg: f64, s: &ReedShape| {
        shapes.push((deg, *s));
        Ok(())
    };
    let outcome = simulate_with_shapes(
        case,
        |r| {
            records.push(*r);
            Ok(())
        },
        |deg, p| {
            profiles.push((deg, p.clone()));
            Ok(())
        },
        Some(&mut on_shape),
    )?;
    if let Some(e) = outcome.error {
        return Err(e.into());
    }
    let t = Trace {
        summary: outcome.summary,
        records,
        profiles,
    };
    Ok((t, shapes))
}

/// The output row nearest to `deg`, for a caption.
pub(crate) fn nearest_record(t: &Trace, deg: f64) -> Option<&Record> {
    t.records.iter().min_by(|a, b| {
        (a.crank_deg - deg)
            .abs()
            .total_cmp(&(b.crank_deg - deg).abs())
    })
}

/// A 2-D profile as a heat panel's data: the ring radii (mm), the
/// pressures (kPa) and the cavity (the nodes at the cavitation pressure).
pub(crate) fn heat_fields(p: &Profile, n_phi: usize) -> (Vec<f64>, Vec<f64>, Vec<bool>) {
    (
        p.radii.iter().step_by(n_phi).map(|r| r * 1e3).collect(),
        p.pressure.iter().map(|v| v * 1e-3).collect(),
        p.theta.iter().map(|t| *t == 0.0).collect(),
    )
}

/// Writes `name.csv`: columns `series`, `x`, `y`, a row per point of each
/// A CSV error of the figure file `path`.
pub(crate) fn csv_error(path: &Path) -> impl Fn(csv::Error) -> CliError + '_ {
    move |source| CliError::Csv {
        path: path.display().to_string(),
        source,
    }
}

/// Flushes the figure file `path`'s writer.
pub(crate) fn flush(w: &mut csv::Writer<std::fs::File>, path: &Path) -> Result<(), CliError> {
    w.flush().map_err(|source| CliError::Write {
        path: path.display().to_string(),
        source,
    })
}

/// named curve.
pub(crate) fn write_series_csv(
    dir: &Path,
    name: &str,
    x: &str,
    y: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<(), CliError> {
    let path = dir.join(format!("{name}.csv"));
    let csv_err = csv_error(&path);
    let mut w = csv::Writer::from_path(&path).map_err(&csv_err)?;
    w.write_record(["series", x, y]).map_err(&csv_err)?;
    for (label, pts) in series {
        for (a, b) in pts {
            w.write_record([label.clone(), format!("{a:e}"), format!("{b:e}")])
                .map_err(&csv_err)?;
        }
    }
    flush(&mut w, &path)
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
