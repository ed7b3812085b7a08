use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;
use serde::Serialize;
use stiction_solver::case::Case;
use stiction_solver::stroke::film_model::FilmForceModel;
use stiction_solver::stroke::simulation::{Record, Simulation, Summary};
use stiction_solver::SolverError;
use stiction_validation::closed_form_film::film_for_case;

use crate::CliError;

/// Arguments shared by `run` and `case`.
#[derive(Debug, Args)]
pub struct CaseArgs {
    /// A TOML case file (default: the embedded case of SPEC section 7).
    case: Option<PathBuf>,
    /// Override one value: `table.key=value` (a TOML value; a bare word is a string). Repeatable.
    #[arg(long = "set", value_name = "TABLE.KEY=VALUE")]
    set: Vec<String>,
}

impl CaseArgs {
    /// The case, with the overrides applied and checked.
    pub fn load(&self) -> Result<Case, CliError> {
        let mut case = match &self.case {
            Some(path) => {
                let text = std::fs::read_to_string(path).map_err(|e| {
                    CliError::Input(format!("cannot read case file {}: {e}", path.display()))
                })?;
                Case::from_toml(&text)
                    .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?
            }
            None => Case::default(),
        };
        for s in &self.set {
            case.set(s)?;
        }
        case.validate()?;
        Ok(case)
    }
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
        let o = |v: Option<f64>| v.map(|x| format!("{x:e}")).unwrap_or_default();
        let f = |x: f64| format!("{x:e}");
        vec![
            ("film_model", self.film_model.clone()),
            ("rupture_deg", o(self.rupture_deg)),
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
            ("end_deg", f(self.end_deg)),
            ("wall_time_s", f(self.wall_time_s)),
        ]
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
    rupture_deg: Option<f64>,
    ideal_opening_deg: f64,
    lift_off_deg: Option<f64>,
    delay_deg: Option<f64>,
    first_impact_deg: Option<f64>,
    max_velocity_first_opening_m_s: f64,
    max_spring_force_first_opening_n: f64,
    max_spring_force_n: f64,
    min_cylinder_pressure_pa: f64,
    cylinder_pressure_at_bdc_pa: Option<f64>,
    closing_deg: Option<f64>,
    impacts: usize,
    steps: usize,
    rejected_steps: usize,
    events: usize,
    newton_iterations: usize,
    rhs_evaluations: usize,
    jacobian_evaluations: usize,
    mass_balance_error: f64,
    end_deg: f64,
    wall_time_s: f64,
    pub error: Option<String>,
}

pub fn summary_json(model: &str, s: &Summary, wall: f64, error: Option<String>) -> SummaryJson {
    SummaryJson {
        film_model: model.into(),
        rupture_deg: s.rupture_deg,
        ideal_opening_deg: s.ideal_opening_deg,
        lift_off_deg: s.lift_off_deg,
        delay_deg: s.delay_deg,
        first_impact_deg: s.first_impact_deg,
        max_velocity_first_opening_m_s: s.max_velocity_first_opening,
        max_spring_force_first_opening_n: s.max_spring_force_first_opening,
        max_spring_force_n: s.max_spring_force,
        min_cylinder_pressure_pa: s.min_cylinder_pressure,
        cylinder_pressure_at_bdc_pa: s.cylinder_pressure_at_bdc,
        closing_deg: s.closing_deg,
        impacts: s.impacts,
        steps: s.steps,
        rejected_steps: s.rejected_steps,
        events: s.events,
        newton_iterations: s.newton_iterations,
        rhs_evaluations: s.rhs_evaluations,
        jacobian_evaluations: s.jacobian_evaluations,
        mass_balance_error: s.mass_balance_error,
        end_deg: s.end_deg,
        wall_time_s: wall,
        error,
    }
}

/// Runs a case to completion, streaming records and profiles.
pub fn simulate(
    case: &Case,
    on_record: impl FnMut(&Record) -> Result<(), SolverError>,
    on_profile: impl FnMut(
        f64,
        &stiction_solver::stroke::film_model::Profile,
    ) -> Result<(), SolverError>,
) -> Result<(String, Summary), SolverError> {
    let mut model = film_for_case(case)?;
    let name = model
        .as_ref()
        .map_or("none (zero viscosity)", |m| m.name())
        .to_string();
    let mut sim = Simulation::from_case(
        case,
        model.as_deref_mut().map(|m| m as &mut dyn FilmForceModel),
    )?;
    let summary = sim.run(on_record, on_profile)?;
    Ok((name, summary))
}

fn create(path: &Path) -> Result<csv::Writer<std::fs::File>, CliError> {
    csv::Writer::from_path(path).map_err(|source| CliError::Csv {
        path: path.display().to_string(),
        source,
    })
}

pub fn run(args: &RunArgs) -> Result<ExitCode, CliError> {
    let case = args.case.load()?;
    std::fs::create_dir_all(&args.out).map_err(|source| CliError::Write {
        path: args.out.display().to_string(),
        source,
    })?;
    let ts_path = args.out.join("timeseries.csv");
    let pr_path = args.out.join("profiles.csv");
    let mut ts = create(&ts_path)?;
    let mut pr = create(&pr_path)?;
    fn csv_err(p: &Path) -> impl Fn(csv::Error) -> CliError + '_ {
        move |source| CliError::Csv {
            path: p.display().to_string(),
            source,
        }
    }
    ts.write_record([
        "t_s",
        "crank_deg",
        "lift_m",
        "velocity_m_s",
        "film_gap_m",
        "p_cyl_pa",
        "m_cyl_kg",
        "f_gas_n",
        "f_surface_n",
        "f_viscous_n",
        "f_spring_n",
        "mdot_kg_s",
        "film_intact",
        "cavity_fraction",
    ])
    .map_err(csv_err(&ts_path))?;
    pr.write_record(["crank_deg", "r_m", "xi", "p_pa", "theta_f"])
        .map_err(csv_err(&pr_path))?;
    let start = Instant::now();
    let mut last = start;
    let r_i = case.valve.port_radius_m;
    let mut trace: Vec<(f64, f64, f64, f64)> = Vec::new();
    let want_plot = args.plot;
    let io_error: Option<csv::Error>;
    let result = {
        let ts = &mut ts;
        let pr = &mut pr;
        let mut ts_err: Option<csv::Error> = None;
        let mut pr_err: Option<csv::Error> = None;
        let r = simulate(
            &case,
            |rec| {
                let row = [
                    format!("{:e}", rec.t),
                    format!("{:.6}", rec.crank_deg),
                    format!("{:e}", rec.lift),
                    format!("{:e}", rec.velocity),
                    format!("{:e}", rec.film_gap),
                    format!("{:e}", rec.p_cyl),
                    format!("{:e}", rec.m_cyl),
                    format!("{:e}", rec.f_gas),
                    format!("{:e}", rec.f_surface),
                    format!("{:e}", rec.f_viscous),
                    format!("{:e}", rec.f_spring),
                    format!("{:e}", rec.mdot),
                    (rec.film_intact as u8).to_string(),
                    format!("{:e}", rec.cavity_fraction),
                ];
                if want_plot {
                    trace.push((
                        rec.crank_deg,
                        rec.lift * 1e3,
                        rec.velocity,
                        rec.p_cyl * 1e-5,
                    ));
                }
                if let Err(e) = ts.write_record(&row) {
                    ts_err = Some(e);
                    return Err(SolverError::Case("output stopped".into()));
                }
                if last.elapsed().as_secs_f64() > 1.0 {
                    last = Instant::now();
                    eprintln!(
                        "run: crank {:.1} deg of {}",
                        rec.crank_deg, case.run.end_deg
                    );
                }
                Ok(())
            },
            |deg, p| {
                for k in 0..p.radii.len() {
                    let row = [
                        format!("{deg:.6}"),
                        format!("{:e}", p.radii[k]),
                        format!("{:e}", p.radii[k] / r_i),
                        format!("{:e}", p.pressure[k]),
                        format!("{:e}", p.theta[k]),
                    ];
                    if let Err(e) = pr.write_record(&row) {
                        pr_err = Some(e);
                        return Err(SolverError::Case("output stopped".into()));
                    }
                }
                Ok(())
            },
        );
        io_error = ts_err.or(pr_err);
        r
    };
    ts.flush().map_err(|source| CliError::Write {
        path: ts_path.display().to_string(),
        source,
    })?;
    pr.flush().map_err(|source| CliError::Write {
        path: pr_path.display().to_string(),
        source,
    })?;
    if let Some(e) = io_error {
        return Err(csv_err(&ts_path)(e));
    }
    let wall = start.elapsed().as_secs_f64();
    let sum_path = args.out.join("summary.json");
    let (name, summary, error) = match result {
        Ok((n, s)) => (n, s, None),
        Err(e) => (
            case.film.model.clone(),
            Summary::default(),
            Some(e.to_string()),
        ),
    };
    let json = summary_json(&name, &summary, wall, error.clone());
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
        let pick = |k: usize| -> Vec<(f64, f64)> {
            trace.iter().map(|t| (t.0, [t.1, t.2, t.3][k])).collect()
        };
        let (l, v, p) = (pick(0), pick(1), pick(2));
        crate::plot::line_chart(
            &args.out.join("run"),
            "Suction stroke",
            "crank angle (deg)",
            "lift (mm); velocity (m/s); cylinder pressure (bar)",
            &[
                crate::plot::Series {
                    label: "lift (mm)",
                    points: &l,
                },
                crate::plot::Series {
                    label: "velocity (m/s)",
                    points: &v,
                },
                crate::plot::Series {
                    label: "cylinder pressure (bar)",
                    points: &p,
                },
            ],
        )?;
    }
    print_summary(&json, &args.out);
    Ok(ExitCode::SUCCESS)
}

fn print_summary(s: &SummaryJson, out: &Path) {
    let f = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.2}"));
    println!("stiction run ({} film) -> {}", s.film_model, out.display());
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
