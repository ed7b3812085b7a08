use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;
use serde::Serialize;
use stiction_solver::case::Case;
use stiction_solver::decimal;
use stiction_solver::stroke::{Record, ShapeCallback, Simulation, Summary};
use stiction_solver::valve::coupling::{FilmForceModel, Profile};
use stiction_solver::SolverError;
use stiction_validation::closed_form_film::film_for_case;

use crate::run_plot::{plot_run, Trace};
use crate::timeseries::{
    reed_columns, NumericCsv, PROFILE_COLUMNS, SHAPE_COLUMNS, TIMESERIES_COLUMNS,
};
use crate::CliError;
use stiction_solver::machine::output::ReedShape;
use stiction_solver::valve::Body;

/// Arguments shared by `run` and `case`.
#[derive(Debug, Args)]
pub struct CaseArgs {
    /// A TOML case file (default: the embedded case of docs/model.md, the representative case).
    case: Option<PathBuf>,
    /// Override one value: `table.key=value` (a TOML value; a bare word is a string). Repeatable.
    #[arg(long = "set", value_name = "TABLE.KEY=VALUE")]
    set: Vec<String>,
}

impl CaseArgs {
    /// The case, with the overrides applied and checked.
    pub fn load(&self) -> Result<Case, CliError> {
        load_case(self.case.as_deref(), &self.set)
    }
}

/// The case of a TOML file (default: the embedded case) with `table.key=value`
/// overrides applied, checked.
pub fn load_case(path: Option<&Path>, sets: &[String]) -> Result<Case, CliError> {
    // Before the case file: `--set key value` makes the value the case
    // file's name, and "cannot read case file 3" would hide the slip.
    if let Some(s) = sets.iter().find(|s| !s.contains('=')) {
        return Err(CliError::Input(format!(
            "--set {s} has no '=': write --set {s}=VALUE (one argument){}",
            path.map_or(String::new(), |p| format!(
                "; {} was taken as the case file",
                p.display()
            ))
        )));
    }
    let mut case = match path {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                CliError::Input(format!("cannot read case file {}: {e}", path.display()))
            })?;
            Case::from_toml(&text)
                .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?
        }
        None => Case::default(),
    };
    for s in sets {
        case.set(s)?;
    }
    case.validate()?;
    Ok(case)
}

#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// Output directory for timeseries.csv, profiles.csv and summary.json.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Also draw run.png / run.svg: lift, velocity and cylinder pressure over the stroke.
    #[arg(long)]
    plot: bool,
}

impl SummaryJson {
    /// The metrics as (column, value) in a fixed order, for sweep tables.
    pub fn columns(&self) -> Vec<(&'static str, String)> {
        let o = |v: Option<f64>| v.map(decimal).unwrap_or_default();
        let f = decimal;
        let mut cols = vec![
            ("film_model", self.film_model.clone()),
            ("viscosity_cst", o(self.viscosity_cst)),
            ("rupture_deg", o(self.rupture_deg)),
            ("tilt_at_rupture_rad", o(self.tilt_at_rupture_rad)),
            ("edge_contact_deg", o(self.edge_contact_deg)),
            ("edge_contacts", self.edge_contacts.to_string()),
            ("pivot_time_s", f(self.pivot_time_s)),
            ("pivot_release_deg", o(self.pivot_release_deg)),
            ("ideal_opening_deg", f(self.ideal_opening_deg)),
            ("lift_off_deg", o(self.lift_off_deg)),
            ("delay_deg", o(self.delay_deg)),
            ("first_impact_deg", o(self.first_impact_deg)),
            (
                "max_velocity_first_opening_m_s",
                f(self.max_velocity_first_opening_m_s),
            ),
            (
                "max_spring_force_first_opening_n",
                f(self.max_spring_force_first_opening_n),
            ),
            ("max_spring_force_n", f(self.max_spring_force_n)),
            ("min_cylinder_pressure_pa", f(self.min_cylinder_pressure_pa)),
            (
                "cylinder_pressure_at_bdc_pa",
                o(self.cylinder_pressure_at_bdc_pa),
            ),
            ("min_quality", f(self.min_quality)),
            ("dome_entry_deg", o(self.dome_entry_deg)),
            ("dome_exit_deg", o(self.dome_exit_deg)),
            ("closing_deg", o(self.closing_deg)),
            ("impacts", self.impacts.to_string()),
            ("steps", self.steps.to_string()),
            ("rejected_steps", self.rejected_steps.to_string()),
            ("events", self.events.to_string()),
            ("newton_iterations", self.newton_iterations.to_string()),
            ("rhs_evaluations", self.rhs_evaluations.to_string()),
            (
                "jacobian_evaluations",
                self.jacobian_evaluations.to_string(),
            ),
            ("mass_balance_error", f(self.mass_balance_error)),
            ("trapped_mass_kg", f(self.trapped_mass_kg)),
            ("clearance_mass_kg", f(self.clearance_mass_kg)),
            ("inducted_mass_kg", f(self.inducted_mass_kg)),
            ("volumetric_efficiency", f(self.volumetric_efficiency)),
            (
                "ideal_volumetric_efficiency",
                f(self.ideal_volumetric_efficiency),
            ),
            ("suction_loss_j", f(self.suction_loss_j)),
            ("end_deg", f(self.end_deg)),
            ("wall_time_s", f(self.wall_time_s)),
        ];
        // A reed's keys, empty for a plate: every row of a study has the
        // same columns, whichever valve.kind it takes.
        let r = self.reed.as_ref();
        cols.extend([
            (
                "port_lift_at_rupture_m",
                o(r.and_then(|r| r.port_lift_at_rupture_m)),
            ),
            (
                "tip_deflection_at_rupture_m",
                o(r.and_then(|r| r.tip_deflection_at_rupture_m)),
            ),
            ("max_tip_deflection_m", o(r.map(|r| r.max_tip_deflection_m))),
            ("stop_contact_s", o(r.map(|r| r.stop_contact_s))),
        ]);
        cols
    }
}

#[derive(Debug, Args)]
pub struct ShowCaseArgs {
    #[command(flatten)]
    case: CaseArgs,
}

/// `stiction case`: prints the (overridden) case as TOML.
pub fn show(args: &ShowCaseArgs) -> Result<ExitCode, CliError> {
    print!("{}", args.case.load()?.to_toml());
    Ok(ExitCode::SUCCESS)
}

#[derive(Debug, Serialize)]
pub struct SummaryJson {
    film_model: String,
    /// The film's viscosity (kinematic, the dynamic one over the oil's
    /// density), cSt: `film.viscosity_cst`, or the oil's at its
    /// temperature and dilution (`film.viscosity_model = "astm-d341"`).
    viscosity_cst: Option<f64>,
    /// `gas.model` ("perfect" or "coolprop") and the fluid (null for the
    /// perfect gas).
    gas_model: String,
    gas_fluid: Option<String>,
    rupture_deg: Option<f64>,
    tilt_at_rupture_rad: Option<f64>,
    /// A tilting plate's edge contact: the first arrival of its thin edge
    /// at the seat (null without contact), the arrivals, the time pivoting
    /// on the edge, s, and the first release by the contact force falling
    /// through zero (null if none).
    edge_contact_deg: Option<f64>,
    edge_contacts: usize,
    pivot_time_s: f64,
    pivot_release_deg: Option<f64>,
    ideal_opening_deg: f64,
    lift_off_deg: Option<f64>,
    delay_deg: Option<f64>,
    first_impact_deg: Option<f64>,
    max_velocity_first_opening_m_s: f64,
    max_spring_force_first_opening_n: f64,
    max_spring_force_n: f64,
    min_cylinder_pressure_pa: f64,
    cylinder_pressure_at_bdc_pa: Option<f64>,
    /// The cylinder's passage through the vapour dome: its lowest quality
    /// (1: never inside), the first entry and the last exit (null: never).
    min_quality: f64,
    dome_entry_deg: Option<f64>,
    dome_exit_deg: Option<f64>,
    closing_deg: Option<f64>,
    impacts: usize,
    steps: usize,
    rejected_steps: usize,
    events: usize,
    newton_iterations: usize,
    rhs_evaluations: usize,
    jacobian_evaluations: usize,
    mass_balance_error: f64,
    trapped_mass_kg: f64,
    clearance_mass_kg: f64,
    inducted_mass_kg: f64,
    volumetric_efficiency: f64,
    ideal_volumetric_efficiency: f64,
    suction_loss_j: f64,
    end_deg: f64,
    wall_time_s: f64,
    /// A reed valve's keys (absent for a plate).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    reed: Option<ReedJson>,
    pub error: Option<String>,
}

/// What a reed adds to the summary: its frequencies `omega_n / 2 pi`
/// (Hz), `w(x_p)` and `w(L)` at rupture (m; the slope `w'(x_p)` is
/// `tilt_at_rupture_rad`), the largest `w(L)` (m), the time against the
/// stop (s).
#[derive(Debug, Serialize)]
struct ReedJson {
    reed_frequencies_hz: Vec<f64>,
    port_lift_at_rupture_m: Option<f64>,
    tip_deflection_at_rupture_m: Option<f64>,
    max_tip_deflection_m: f64,
    stop_contact_s: f64,
}

/// The viscosity a case's film has, cSt (None when the case cannot tell).
pub fn viscosity_cst(case: &Case) -> Option<f64> {
    case.viscosity()
        .ok()
        .map(|mu| mu / case.film.oil_density_kg_m3 * 1e6)
}

pub fn summary_json(
    case: &Case,
    model: &str,
    s: &Summary,
    wall: f64,
    error: Option<String>,
) -> SummaryJson {
    SummaryJson {
        film_model: model.into(),
        viscosity_cst: viscosity_cst(case),
        gas_model: case.gas.model.clone(),
        gas_fluid: (case.gas.model == "coolprop").then(|| case.gas.fluid.clone()),
        rupture_deg: s.rupture_deg,
        tilt_at_rupture_rad: s.tilt_at_rupture,
        edge_contact_deg: s.edge_contact_deg,
        edge_contacts: s.edge_contacts,
        pivot_time_s: s.pivot_time,
        pivot_release_deg: s.pivot_release_deg,
        ideal_opening_deg: s.ideal_opening_deg,
        lift_off_deg: s.lift_off_deg,
        delay_deg: s.delay_deg,
        first_impact_deg: s.first_impact_deg,
        max_velocity_first_opening_m_s: s.max_velocity_first_opening,
        max_spring_force_first_opening_n: s.max_spring_force_first_opening,
        max_spring_force_n: s.max_spring_force,
        min_cylinder_pressure_pa: s.min_cylinder_pressure,
        cylinder_pressure_at_bdc_pa: s.cylinder_pressure_at_bdc,
        min_quality: s.dome.min_quality,
        dome_entry_deg: s.dome.entry_deg,
        dome_exit_deg: s.dome.exit_deg,
        closing_deg: s.closing_deg,
        impacts: s.impacts,
        steps: s.steps,
        rejected_steps: s.rejected_steps,
        events: s.events,
        newton_iterations: s.newton_iterations,
        rhs_evaluations: s.rhs_evaluations,
        jacobian_evaluations: s.jacobian_evaluations,
        mass_balance_error: s.mass_balance_error,
        trapped_mass_kg: s.trapped_mass,
        clearance_mass_kg: s.clearance_mass,
        inducted_mass_kg: s.inducted_mass,
        volumetric_efficiency: s.volumetric_efficiency,
        ideal_volumetric_efficiency: s.ideal_volumetric_efficiency,
        suction_loss_j: s.suction_loss,
        end_deg: s.end_deg,
        wall_time_s: wall,
        reed: s.reed.as_ref().map(|r| ReedJson {
            reed_frequencies_hz: r.frequencies_hz.clone(),
            port_lift_at_rupture_m: r.port_lift_at_rupture,
            tip_deflection_at_rupture_m: r.tip_deflection_at_rupture,
            max_tip_deflection_m: r.max_tip_deflection,
            stop_contact_s: r.stop_contact,
        }),
        error,
    }
}

/// Rows handed to the writer thread at a time.
const ROW_BATCH: usize = 256;

/// What a run produced: the film model's name, the summary (partial when
/// the run failed) and the failure.
pub struct Outcome {
    pub model: String,
    pub summary: Summary,
    pub error: Option<SolverError>,
}

/// Runs a case, streaming records and profiles. An error here is a case
/// that cannot start; a run that fails part way is an [`Outcome`] with the
/// error and the summary up to it.
pub fn simulate(
    case: &Case,
    on_record: impl FnMut(&Record) -> Result<(), SolverError>,
    on_profile: impl FnMut(f64, &Profile) -> Result<(), SolverError>,
) -> Result<Outcome, SolverError> {
    simulate_with_shapes(case, on_record, on_profile, None)
}

/// As [`simulate`], with a reed's shape at the profile angles to `on_shape`.
pub fn simulate_with_shapes(
    case: &Case,
    on_record: impl FnMut(&Record) -> Result<(), SolverError>,
    on_profile: impl FnMut(f64, &Profile) -> Result<(), SolverError>,
    on_shape: Option<ShapeCallback>,
) -> Result<Outcome, SolverError> {
    let mut model = film_for_case(case)?;
    let name = model
        .as_ref()
        .map_or("none (zero viscosity)", |m| m.name())
        .to_string();
    let mut sim = Simulation::from_case(
        case,
        model.as_deref_mut().map(|m| m as &mut dyn FilmForceModel),
    )?;
    let (summary, result) = sim.run_with_shapes(on_record, on_profile, on_shape);
    Ok(Outcome {
        model: name,
        summary,
        error: result.err(),
    })
}

pub fn run(args: &RunArgs) -> Result<ExitCode, CliError> {
    let case = args.case.load()?;
    crate::error::create_out_dir(&args.out)?;
    let modes = match case.suction_body()? {
        Body::Reed(r) => r.modes(),
        Body::Plate => 0,
    };
    let mut columns: Vec<String> = TIMESERIES_COLUMNS.iter().map(|s| s.to_string()).collect();
    if modes > 0 {
        columns.extend(reed_columns("", modes));
    }
    let real = case.gas.model == "coolprop";
    if real {
        columns.push("quality".into());
    }
    let ts = NumericCsv::create_with_reeds(
        &args.out.join("timeseries.csv"),
        &columns,
        [modes, 0],
        real,
    )?;
    let mut pr = NumericCsv::create(&args.out.join("profiles.csv"), &PROFILE_COLUMNS)?;
    // A reed's shape at the profile angles.
    let mut shapes = match modes {
        0 => None,
        _ => Some(NumericCsv::create(
            &args.out.join("reed_shape.csv"),
            &SHAPE_COLUMNS,
        )?),
    };
    let mut shape_err: Option<std::io::Error> = None;
    let mut on_shape = |deg: f64, w: &ReedShape| {
        if let Some(csv) = shapes.as_mut() {
            if let Err(e) = csv.write(|rows| rows.shape(&[], deg, w)) {
                shape_err = Some(e);
                return Err(SolverError::Case("output stopped".into()));
            }
        }
        Ok(())
    };
    let start = Instant::now();
    let mut last = start;
    let r_i = case.valve.port_radius_m;
    let mut trace = Trace::default();
    trace.reed = modes > 0;
    let mut pr_err: Option<std::io::Error> = None;
    let mut rows = 0u64;
    // What every row does besides being written: the plot's trace and the
    // progress line.
    let mut on_row = |rec: &Record| {
        if args.plot {
            trace.push(rec);
        }
        rows += 1;
        if rows % 1024 == 0 && last.elapsed().as_secs_f64() > 1.0 {
            last = Instant::now();
            eprintln!(
                "run: crank {:.1} deg of {}",
                rec.crank_deg, case.run.end_deg
            );
        }
    };
    let on_profile = |deg: f64, p: &Profile| {
        if let Err(e) = pr.profile(deg, p, r_i) {
            pr_err = Some(e);
            return Err(SolverError::Case("output stopped".into()));
        }
        Ok(())
    };
    let (outcome, written) = if case.run.output == "none" {
        // No rows: a writer thread would cost only its start and its join
        // (0.3-0.4 ms on this 2-core machine against a 1 ms stroke).
        let mut ts = ts;
        let mut ts_err = None;
        let outcome = simulate_with_shapes(
            &case,
            |rec| {
                on_row(rec);
                if let Err(e) = ts.record(rec) {
                    ts_err = Some(e);
                    return Err(SolverError::Case("output stopped".into()));
                }
                Ok(())
            },
            on_profile,
            Some(&mut on_shape),
        );
        let written = match ts_err {
            Some(e) => Err(ts.error(e)),
            None => ts.finish(),
        };
        (outcome, written)
    } else {
        // Rows are formatted and written on a second thread while the
        // stroke is integrated (formatting 70k floats costs more than the
        // stroke).
        let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<Record>>(64);
        std::thread::scope(|scope| {
            let writer = scope.spawn(move || -> Result<(), CliError> {
                let mut ts = ts;
                for batch in rx {
                    for rec in &batch {
                        ts.record(rec).map_err(|e| ts.error(e))?;
                    }
                }
                ts.finish()
            });
            let mut batch = Vec::with_capacity(ROW_BATCH);
            let outcome = simulate_with_shapes(
                &case,
                |rec| {
                    batch.push(*rec);
                    if batch.len() == ROW_BATCH {
                        let full = std::mem::replace(&mut batch, Vec::with_capacity(ROW_BATCH));
                        if tx.send(full).is_err() {
                            // The writer stopped on an error: it is reported below.
                            return Err(SolverError::Case("output stopped".into()));
                        }
                    }
                    on_row(rec);
                    Ok(())
                },
                on_profile,
                Some(&mut on_shape),
            );
            let _ = tx.send(batch);
            drop(tx);
            let written = writer
                .join()
                .unwrap_or_else(|_| Err(CliError::Input("the timeseries writer panicked".into())));
            (outcome, written)
        })
    };
    written?;
    if let Some(e) = pr_err {
        return Err(pr.error(e));
    }
    pr.finish()?;
    if let Some(csv) = shapes {
        match shape_err {
            Some(e) => return Err(csv.error(e)),
            None => csv.finish()?,
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let sum_path = args.out.join("summary.json");
    let (name, summary, error) = match outcome {
        Ok(o) => (o.model, o.summary, o.error.map(|e| e.to_string())),
        Err(e) => (
            case.film.model.clone(),
            Summary::default(),
            Some(e.to_string()),
        ),
    };
    let json = summary_json(&case, &name, &summary, wall, error.clone());
    std::fs::write(&sum_path, serde_json::to_string_pretty(&json)?).map_err(|source| {
        CliError::Write {
            path: sum_path.display().to_string(),
            source,
        }
    })?;
    if let Some(e) = error {
        return Err(CliError::Input(format!(
            "the run stopped: {e} (outputs so far are in {})",
            args.out.display()
        )));
    }
    if args.plot {
        plot_run(
            &args.out.join("run"),
            &trace,
            case.compressor.suction_pressure_pa,
            json.rupture_deg,
            case.film.model == "fem2d",
        )?;
    }
    print_summary(&json, &case, &args.out);
    if args.plot {
        crate::plot::print_written(&args.out, &["run"]);
    }
    Ok(ExitCode::SUCCESS)
}

fn print_summary(s: &SummaryJson, case: &Case, out: &Path) {
    let f = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.2}"));
    // The models in the header: the film, its cavitation and QP solver.
    let models = match case.film.cavitation.as_str() {
        "none" => format!("{} film", s.film_model),
        c => format!("{} film, {c} cavitation, {} QP", s.film_model, case.film.qp),
    };
    println!("stiction run ({models}) -> {}", out.display());
    println!(
        "  ideal opening (Eq. 18)     {:.2} deg",
        s.ideal_opening_deg
    );
    println!(
        "  lift-off / rupture         {} / {} deg (delay {} deg)",
        f(s.lift_off_deg),
        f(s.rupture_deg),
        f(s.delay_deg)
    );
    println!("  first impact               {} deg", f(s.first_impact_deg));
    println!(
        "  first opening: max velocity {:.3} m/s, max spring force {:.2} N",
        s.max_velocity_first_opening_m_s, s.max_spring_force_first_opening_n
    );
    println!(
        "  max spring force           {:.2} N; impacts {}; closed at {} deg",
        s.max_spring_force_n,
        s.impacts,
        f(s.closing_deg)
    );
    println!(
        "  min cylinder pressure      {:.0} Pa; at BDC {} Pa",
        s.min_cylinder_pressure_pa,
        f(s.cylinder_pressure_at_bdc_pa)
    );
    println!(
        "  {} steps ({} rejected), {} events, mass balance {:.1e}, {:.3} s",
        s.steps, s.rejected_steps, s.events, s.mass_balance_error, s.wall_time_s
    );
}
