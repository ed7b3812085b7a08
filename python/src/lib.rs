//! `stiction._native`: the library crates behind the Python package. The
//! public API (and its documentation) is `stiction/__init__.py`; this layer
//! runs the same code as the command line and hands back JSON text (the
//! exact keys of the CLI's files) and numpy arrays (the time series, with no
//! Python object per element). Every computation runs with the GIL
//! released, and every error is a Python exception: nothing panics across
//! the boundary.

use std::path::Path;
use std::time::Instant;

use clap::Parser;
use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use stiction::cycle_cmd::{cycles_table, last_cycle_columns, run_cycle, summary_values, Ordered};
use stiction::film2d_cmd::{self, Film2dArgs};
use stiction::film_cmd::{self, FilmArgs};
use stiction::run_cmd::{load_case, simulate, summary_json};
use stiction::study::montecarlo::sample_cases;
use stiction::study::runner::{header, in_pool, rows_in_memory, StudyCase, StudyCommand};
use stiction::study::sweep::{axis, in_shard, product, Axis};
use stiction::timeseries::{CYCLE_PROFILE_COLUMNS, PROFILE_COLUMNS, TIMESERIES_COLUMNS};
use stiction::CliError;
use stiction_solver::case::Case;
use stiction_solver::stroke::Record;
use stiction_solver::study::dist::Distribution;
use stiction_solver::study::montecarlo::MonteCarlo;
use stiction_solver::valve::coupling::Profile;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A JSON value as the TOML value `--set` would be given.
fn toml_literal(key: &str, v: &serde_json::Value) -> Result<String, CliError> {
    let bad = || CliError::Input(format!("{key}: {v} is not a case value"));
    let t: toml::Value = match v {
        serde_json::Value::Null | serde_json::Value::Object(_) => return Err(bad()),
        other => toml::Value::try_from(other).map_err(|_| bad())?,
    };
    Ok(t.to_string())
}

/// `{"table.key": value}` as `table.key=value` assignments.
fn assignments(json: Option<&str>) -> Result<Vec<String>, CliError> {
    let Some(json) = json else {
        return Ok(Vec::new());
    };
    let map: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(json).map_err(|e| CliError::Input(format!("set: {e}")))?;
    map.iter()
        .map(|(k, v)| Ok(format!("{k}={}", toml_literal(k, v)?)))
        .collect()
}

/// The case: a dict (as JSON), a TOML file, or the default; then the
/// overrides, then the checks, as `--set` on the command line.
fn case_of(
    case_json: Option<&str>,
    case_path: Option<&str>,
    sets_json: Option<&str>,
) -> Result<Case, CliError> {
    let sets = assignments(sets_json)?;
    match case_json {
        Some(json) => {
            let mut case: Case =
                serde_json::from_str(json).map_err(|e| CliError::Input(format!("case: {e}")))?;
            for s in &sets {
                case.set(s)?;
            }
            case.validate()?;
            Ok(case)
        }
        None => load_case(case_path.map(Path::new), &sets),
    }
}

/// The default case as JSON (the tables and keys of the TOML case file).
#[pyfunction]
fn default_case_json() -> PyResult<String> {
    serde_json::to_string(&Case::default()).map_err(value_error)
}

/// A TOML case file as JSON, checked.
#[pyfunction]
fn load_case_json(path: &str) -> PyResult<String> {
    let case = load_case(Some(Path::new(path)), &[]).map_err(value_error)?;
    serde_json::to_string(&case).map_err(value_error)
}

/// A case (as JSON) as TOML, checked.
#[pyfunction]
fn case_toml(case_json: &str) -> PyResult<String> {
    let case = case_of(Some(case_json), None, None).map_err(value_error)?;
    Ok(case.to_toml())
}

type Columns<'py> = Vec<(&'static str, Bound<'py, PyAny>)>;

/// The time series, gathered column by column as the run goes (no record
/// buffer beside them); the vectors become the numpy arrays' buffers.
struct TimeSeries {
    /// The numeric columns of timeseries.csv but film_intact, in order.
    cols: [Vec<f64>; 17],
    intact: Vec<bool>,
    /// A reed's tip deflection and modal coordinates (empty for a plate).
    reed: Vec<Vec<f64>>,
    /// A real gas's cylinder quality (None for the perfect gas).
    quality: Option<Vec<f64>>,
}

/// The names of a reed's columns: its tip, then up to twelve modes.
const REED_COLUMNS: [&str; 13] = [
    "tip_m", "q_1_m", "q_2_m", "q_3_m", "q_4_m", "q_5_m", "q_6_m", "q_7_m", "q_8_m", "q_9_m",
    "q_10_m", "q_11_m", "q_12_m",
];

impl TimeSeries {
    /// Room for `n` rows, for a reed of `modes` modes (0: a plate) and,
    /// with `real`, for the cylinder's quality.
    fn with_capacity(n: usize, modes: usize, real: bool) -> Self {
        Self {
            cols: std::array::from_fn(|_| Vec::with_capacity(n)),
            intact: Vec::with_capacity(n),
            reed: match modes {
                0 => Vec::new(),
                m => vec![Vec::with_capacity(n); m + 1],
            },
            quality: real.then(|| Vec::with_capacity(n)),
        }
    }

    fn push(&mut self, r: &Record) {
        let row = [
            r.t,
            r.crank_deg,
            r.lift,
            r.velocity,
            r.film_gap,
            r.p_cyl,
            r.m_cyl,
            r.f_gas,
            r.f_surface,
            r.f_viscous,
            r.f_spring,
            r.mdot,
            r.cavity_fraction,
            r.tilt_x,
            r.tilt_y,
            r.contact_force,
            r.t_cyl,
        ];
        for (c, x) in self.cols.iter_mut().zip(row) {
            c.push(x);
        }
        self.intact.push(r.film_intact);
        if let Some((tip, modes)) = self.reed.split_first_mut() {
            tip.push(r.tip);
            for (c, q) in modes.iter_mut().zip(r.modes) {
                c.push(q);
            }
        }
        if let Some(x) = self.quality.as_mut() {
            x.push(r.quality);
        }
    }

    /// One numpy array per column of timeseries.csv (film_intact as bool).
    fn into_arrays(self, py: Python<'_>) -> Columns<'_> {
        let [t, crank, lift, vel, gap, p_cyl, m_cyl, f_gas, f_surf, f_visc, f_spring, mdot, cav, tilt_x, tilt_y, contact, t_cyl] =
            self.cols.map(|c| c.into_pyarray(py).into_any());
        let arrays = [
            t,
            crank,
            lift,
            vel,
            gap,
            p_cyl,
            m_cyl,
            f_gas,
            f_surf,
            f_visc,
            f_spring,
            mdot,
            self.intact.into_pyarray(py).into_any(),
            cav,
            tilt_x,
            tilt_y,
            contact,
            t_cyl,
        ];
        let mut out: Columns<'_> = TIMESERIES_COLUMNS.iter().copied().zip(arrays).collect();
        for (name, c) in REED_COLUMNS.iter().zip(self.reed) {
            out.push((name, c.into_pyarray(py).into_any()));
        }
        if let Some(x) = self.quality {
            out.push(("quality", x.into_pyarray(py).into_any()));
        }
        out
    }
}

/// The film profiles as numpy arrays, the columns of profiles.csv.
fn profiles<'py>(py: Python<'py>, profiles: &[(f64, Profile)], r_inner: f64) -> Columns<'py> {
    let mut cols: [Vec<f64>; 6] = Default::default();
    for (deg, p) in profiles {
        for k in 0..p.radii.len() {
            cols[0].push(*deg);
            cols[1].push(p.radii[k]);
            cols[2].push(p.radii[k] / r_inner);
            cols[3].push(p.pressure[k]);
            cols[4].push(p.theta[k]);
            cols[5].push(p.phi.get(k).copied().unwrap_or(0.0));
        }
    }
    PROFILE_COLUMNS
        .iter()
        .copied()
        .zip(cols.map(|c| c.into_pyarray(py).into_any()))
        .collect()
}

/// One stroke: (summary JSON, time series, profiles, the error of a run
/// that stopped part way).
#[pyfunction]
#[pyo3(signature = (case_json=None, case_path=None, sets_json=None))]
#[allow(clippy::type_complexity)] // one tuple the Python layer unpacks
fn run<'py>(
    py: Python<'py>,
    case_json: Option<&str>,
    case_path: Option<&str>,
    sets_json: Option<&str>,
) -> PyResult<(String, Columns<'py>, Columns<'py>, Option<String>)> {
    let (case, series, profs, summary, error) = py
        .detach(|| -> Result<_, CliError> {
            let case = case_of(case_json, case_path, sets_json)?;
            let start = Instant::now();
            // The grid's rows and a margin for the events: one allocation.
            let expected = case.run.end_deg / case.run.output_step_deg + 512.0;
            let modes = case.suction_body()?.reed().map_or(0, |r| r.modes());
            let rows = if case.run.output == "grid" {
                expected.min(1e7) as usize
            } else {
                1024
            };
            let real = case.gas.model == "coolprop";
            let mut series = TimeSeries::with_capacity(rows, modes, real);
            let mut profs: Vec<(f64, Profile)> = Vec::new();
            let outcome = simulate(
                &case,
                |r| {
                    series.push(r);
                    Ok(())
                },
                |deg, p| {
                    profs.push((deg, p.clone()));
                    Ok(())
                },
            )?;
            let wall = start.elapsed().as_secs_f64();
            let error = outcome.error.map(|e| e.to_string());
            let summary =
                summary_json(&case, &outcome.model, &outcome.summary, wall, error.clone());
            let summary = serde_json::to_string(&summary)?;
            Ok((case, series, profs, summary, error))
        })
        .map_err(value_error)?;
    Ok((
        summary,
        series.into_arrays(py),
        profiles(py, &profs, case.valve.port_radius_m),
        error,
    ))
}

/// The last cycle's rows as numpy arrays, the columns of the cycle's
/// timeseries.csv (times and angles from its TDC; `*_film_intact` as
/// bool): `names` with each valve's reed `modes` and, with `real`, the
/// cylinder's quality at the end ([`last_cycle_columns`]).
fn cycle_series<'py>(
    py: Python<'py>,
    run: &stiction_solver::cycle::CycleRun,
    (names, modes, real): (Vec<String>, [usize; 2], bool),
) -> Vec<(String, Bound<'py, PyAny>)> {
    let deg0 = 360.0 * run.cycles.len().saturating_sub(1) as f64;
    let mut cols: Vec<Vec<f64>> = vec![Vec::with_capacity(run.rows.len()); names.len()];
    let mut intact: [Vec<bool>; 2] = Default::default();
    for r in &run.rows {
        let mut row = vec![
            r.t - run.origin,
            r.crank_deg - deg0,
            r.volume,
            r.p_cyl,
            r.m_cyl,
            r.t_cyl,
        ];
        for (k, v) in r.valves.iter().enumerate() {
            row.extend(v.motion_and_forces());
            // film_intact's column holds a placeholder: it goes out as bool.
            row.extend([
                f64::NAN,
                v.cavity_fraction,
                v.tilt_x,
                v.tilt_y,
                v.contact_force,
            ]);
            intact[k].push(v.film_intact);
        }
        for (v, n) in r.valves.iter().zip(modes) {
            if n > 0 {
                row.push(v.tip);
                row.extend(&v.modes[..n]);
            }
        }
        if real {
            row.push(r.quality);
        }
        for (c, x) in cols.iter_mut().zip(row) {
            c.push(x);
        }
    }
    let mut intact = intact.into_iter();
    names
        .into_iter()
        .zip(cols)
        .map(|(name, c)| {
            let a = match name.ends_with("film_intact") {
                true => intact
                    .next()
                    .unwrap_or_default()
                    .into_pyarray(py)
                    .into_any(),
                false => c.into_pyarray(py).into_any(),
            };
            (name, a)
        })
        .collect()
}

/// The last cycle's film profiles, the columns of the cycle's profiles.csv.
fn cycle_profiles<'py>(
    py: Python<'py>,
    run: &stiction_solver::cycle::CycleRun,
    radii: [f64; 2],
) -> Vec<(String, Bound<'py, PyAny>)> {
    let deg0 = 360.0 * run.cycles.len().saturating_sub(1) as f64;
    let mut valve: Vec<String> = Vec::new();
    let mut cols: [Vec<f64>; 6] = Default::default();
    for (k, deg, p) in &run.profiles {
        for j in 0..p.radii.len() {
            valve.push(["suction", "discharge"][*k].to_string());
            cols[0].push(deg - deg0);
            cols[1].push(p.radii[j]);
            cols[2].push(p.radii[j] / radii[*k]);
            cols[3].push(p.pressure[j]);
            cols[4].push(p.theta[j]);
            cols[5].push(p.phi.get(j).copied().unwrap_or(0.0));
        }
    }
    let mut out = vec![(
        "valve".to_string(),
        pyo3::types::PyList::new(py, valve)
            .map(|l| l.into_any())
            .unwrap_or_else(|_| py.None().into_bound(py)),
    )];
    out.extend(
        CYCLE_PROFILE_COLUMNS[1..]
            .iter()
            .zip(cols)
            .map(|(n, c)| (n.to_string(), c.into_pyarray(py).into_any())),
    );
    out
}

/// The cycle to periodic steady state: (summary JSON, the cycles' table,
/// the last cycle's time series and profiles, the error of a cycle that
/// stopped part way).
#[pyfunction]
#[pyo3(signature = (case_json=None, case_path=None, sets_json=None))]
#[allow(clippy::type_complexity)] // one tuple the Python layer unpacks
fn cycle<'py>(
    py: Python<'py>,
    case_json: Option<&str>,
    case_path: Option<&str>,
    sets_json: Option<&str>,
) -> PyResult<(
    String,
    (Vec<String>, Vec<Vec<String>>),
    Vec<(String, Bound<'py, PyAny>)>,
    Vec<(String, Bound<'py, PyAny>)>,
    Option<String>,
)> {
    let (case, outcome) = py
        .detach(|| -> Result<_, CliError> {
            let case = case_of(case_json, case_path, sets_json)?;
            case.validate_cycle()?;
            let outcome = run_cycle(&case, &mut |_, _| {})?;
            Ok((case, outcome))
        })
        .map_err(value_error)?;
    let summary =
        serde_json::to_string(&Ordered(&summary_values(&outcome))).map_err(value_error)?;
    let error = outcome.error.as_ref().map(|e| e.to_string());
    let radii = [case.valve.port_radius_m, case.discharge_valve.port_radius_m];
    let columns = last_cycle_columns(&case).map_err(value_error)?;
    Ok((
        summary,
        cycles_table(&outcome.run),
        cycle_series(py, &outcome.run, columns),
        cycle_profiles(py, &outcome.run, radii),
        error,
    ))
}

/// A study's command from its name.
fn command(name: &str) -> Result<StudyCommand, CliError> {
    match name {
        "run" => Ok(StudyCommand::Run),
        "cycle" => Ok(StudyCommand::Cycle),
        other => Err(CliError::Input(format!(
            "command must be \"run\" or \"cycle\", got {other:?}"
        ))),
    }
}

#[derive(Parser)]
#[command(name = "stiction film", no_binary_name = true)]
struct FilmCli {
    #[command(flatten)]
    args: FilmArgs,
}

/// One film solve from command-line flags: `stiction film --json`'s object.
#[pyfunction]
fn film(py: Python<'_>, argv: Vec<String>) -> PyResult<String> {
    py.detach(|| -> Result<String, CliError> {
        let cli = FilmCli::try_parse_from(&argv).map_err(flag_error)?;
        Ok(serde_json::to_string(&film_cmd::solve(&cli.args)?)?)
    })
    .map_err(value_error)
}

#[derive(Parser)]
#[command(name = "stiction film2d", no_binary_name = true)]
struct Film2dCli {
    #[command(flatten)]
    args: Film2dArgs,
}

/// clap's message without its usage footer, as a CLI error.
fn flag_error(e: clap::Error) -> CliError {
    let text = e.to_string();
    let first = text
        .lines()
        .next()
        .unwrap_or("")
        .trim_start_matches("error: ");
    CliError::Input(first.to_string())
}

/// One 2-D film solve from command-line flags: `stiction film2d --json`'s object.
#[pyfunction]
fn film2d(py: Python<'_>, argv: Vec<String>) -> PyResult<String> {
    py.detach(|| -> Result<String, CliError> {
        let cli = Film2dCli::try_parse_from(&argv).map_err(flag_error)?;
        Ok(serde_json::to_string(&film2d_cmd::solve(&cli.args)?)?)
    })
    .map_err(value_error)
}

/// A study's rows: (header, rows as the strings of the CSV table).
type Table = (Vec<String>, Vec<Vec<String>>);

/// `shard` (`(k, n)`: the cases `i` with `i mod n = k`), checked.
fn checked_shard(shard: Option<(usize, usize)>) -> Result<Option<(usize, usize)>, CliError> {
    match shard {
        Some((k, n)) if n == 0 || k >= n => Err(CliError::Input(format!(
            "shard must be (k, n) with 0 <= k < n, got ({k}, {n})"
        ))),
        _ => Ok(shard),
    }
}

/// The study's table: its header and, for each case in order, its row
/// (with `plan`, nothing run: a row holding only the case index, for the
/// Python layer to split the study among an executor's workers).
fn study_table(
    index_column: &str,
    params: &[String],
    cases: &[StudyCase],
    command: StudyCommand,
    plan: bool,
) -> Table {
    let rows = if plan {
        cases.iter().map(|c| vec![c.index.to_string()]).collect()
    } else {
        rows_in_memory(cases, command)
    };
    (header(index_column, params, command), rows)
}

/// The product of `vary_json` (`{"table.key": [values]}`, in order),
/// its rows as in sweep.csv (of the cases of `shard` only, if given).
#[pyfunction]
#[pyo3(signature = (vary_json, case_json=None, case_path=None, sets_json=None, threads=None, command_name="run", shard=None, plan=false))]
#[allow(clippy::too_many_arguments)] // the keyword arguments of stiction.sweep
fn sweep(
    py: Python<'_>,
    vary_json: &str,
    case_json: Option<&str>,
    case_path: Option<&str>,
    sets_json: Option<&str>,
    threads: Option<usize>,
    command_name: &str,
    shard: Option<(usize, usize)>,
    plan: bool,
) -> PyResult<Table> {
    py.detach(|| {
        in_pool(threads, || {
            let command = command(command_name)?;
            let base = case_of(case_json, case_path, sets_json)?;
            let vary: serde_json::Map<String, serde_json::Value> = serde_json::from_str(vary_json)
                .map_err(|e| CliError::Input(format!("vary: {e}")))?;
            let mut axes = Vec::new();
            for (key, values) in &vary {
                // A string takes the command line's form: "V1,V2,..." or
                // "START:STOP:COUNT".
                if let Some(text) = values.as_str() {
                    axes.push(axis(key, text, &format!("vary {key}={text:?}"))?);
                    continue;
                }
                let list = values.as_array().ok_or_else(|| {
                    CliError::Input(format!(
                        "vary {key}: expected a list of values, got {values}"
                    ))
                })?;
                if list.is_empty() {
                    return Err(CliError::Input(format!("vary {key}: no values")));
                }
                let values = list
                    .iter()
                    .map(|v| toml_literal(key, v))
                    .collect::<Result<Vec<_>, _>>()?;
                axes.push(Axis {
                    key: key.clone(),
                    values,
                });
            }
            let cases: Vec<StudyCase> = product(&base, &axes, command)?
                .into_iter()
                .enumerate()
                .map(|(index, (params, case))| StudyCase {
                    index,
                    params,
                    case,
                })
                .collect();
            let shard = checked_shard(shard)?;
            let cases: Vec<StudyCase> = cases
                .into_iter()
                .filter(|c| in_shard(c.index, shard))
                .collect();
            let params: Vec<String> = axes.iter().map(|a| a.key.clone()).collect();
            Ok(study_table("case", &params, &cases, command, plan))
        })
    })
    .map_err(value_error)
}

/// A Monte Carlo study (`dist_json`: `{"table.key": "DIST"}`), its rows as
/// in samples.csv (of the samples of `shard` only, if given).
#[pyfunction]
#[pyo3(signature = (dist_json, samples, seed, case_json=None, case_path=None, sets_json=None, threads=None, command_name="run", shard=None, plan=false))]
#[allow(clippy::too_many_arguments)] // the keyword arguments of stiction.montecarlo
fn montecarlo(
    py: Python<'_>,
    dist_json: &str,
    samples: usize,
    seed: u64,
    case_json: Option<&str>,
    case_path: Option<&str>,
    sets_json: Option<&str>,
    threads: Option<usize>,
    command_name: &str,
    shard: Option<(usize, usize)>,
    plan: bool,
) -> PyResult<Table> {
    py.detach(|| {
        in_pool(threads, || {
            let command = command(command_name)?;
            let mut base = case_of(case_json, case_path, sets_json)?;
            let given: serde_json::Map<String, serde_json::Value> = serde_json::from_str(dist_json)
                .map_err(|e| CliError::Input(format!("dist: {e}")))?;
            let mut dists = Vec::new();
            for (key, d) in &given {
                let text = d.as_str().ok_or_else(|| {
                    CliError::Input(format!(
                        "dist {key}: expected a string such as \"uniform:100:1000\", got {d}"
                    ))
                })?;
                let d: Distribution = text
                    .parse()
                    .map_err(|e| CliError::Input(format!("dist {key}: {e}")))?;
                dists.push((key.clone(), d));
            }
            let mc = MonteCarlo::new(samples, seed, dists)?;
            base.montecarlo = Default::default();
            let cases = sample_cases(&mc, &base, checked_shard(shard)?, command)?;
            let params: Vec<String> = mc.dists().iter().map(|(k, _)| k.clone()).collect();
            Ok(study_table("sample", &params, &cases, command, plan))
        })
    })
    .map_err(value_error)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(default_case_json, m)?)?;
    m.add_function(wrap_pyfunction!(load_case_json, m)?)?;
    m.add_function(wrap_pyfunction!(case_toml, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(cycle, m)?)?;
    m.add_function(wrap_pyfunction!(film, m)?)?;
    m.add_function(wrap_pyfunction!(film2d, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo, m)?)?;
    Ok(())
}
