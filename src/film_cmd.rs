use std::process::ExitCode;

use clap::Args;
use serde::Serialize;
use stiction_solver::{
    CavitatingFilm, CavitationModel, FilmParams, FilmSolution, FilmSolver, FilmState, QpMethod,
    QpSettings,
};
use stiction_validation::closed_form::FlatFilm;

use crate::land::LandArgs;
use crate::CliError;

/// One film solve. Defaults are the representative case of docs/model.md, the representative case
/// (R_i = 7 mm, X = 1.2, h = 25.4 um, 400 cSt oil at 950 kg/m^3) squeezed
/// open at 1 mm/s with equal port and cylinder pressures of 0.2 MPa.
#[derive(Debug, Args)]
pub struct FilmArgs {
    #[command(flatten)]
    land: LandArgs,
    /// Valve gap over a flat seat h_v, m.
    #[arg(long, default_value_t = 25.4e-6, allow_hyphen_values = true)]
    h: f64,
    /// Gap rate dh/dt, m/s (> 0: opening).
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    hdot: f64,
    /// Suction (port) pressure P_s, Pa absolute.
    #[arg(long, default_value_t = 2e5, allow_hyphen_values = true)]
    ps: f64,
    /// Cylinder pressure P_c, Pa absolute.
    #[arg(long, default_value_t = 2e5, allow_hyphen_values = true)]
    pc: f64,
    /// Print one JSON object instead of the human-readable report.
    #[arg(long)]
    json: bool,
    /// Write the pressure profile as CSV (r_m,xi,p_pa,theta_f[,p_closed_form_pa]).
    #[arg(long, value_name = "FILE.csv")]
    profile: Option<String>,
    /// Cavitation model: none (full film) or reynolds (Swift–Stieber, p >= p_cav).
    /// The mass-conserving jfo model needs a time history: see `stiction squeeze`.
    #[arg(long, default_value = "none")]
    cavitation: String,
    /// Cavitation pressure p_cav, Pa absolute (used with --cavitation reynolds).
    #[arg(long, default_value_t = 30e3, allow_hyphen_values = true)]
    p_cav: f64,
    /// QP solver of the cavitation problem: active-set (default: fast, exact) or clarabel (reference).
    #[arg(long, default_value = "active-set")]
    qp: String,
}

#[derive(Debug, Serialize)]
pub struct Forces {
    f_gas_n: f64,
    f_surface_n: f64,
    f_viscous_n: f64,
    f_film_n: f64,
    damping_n_s_m: f64,
}

/// What `stiction film --json` prints.
#[derive(Debug, Serialize)]
pub struct Output {
    elements: usize,
    order: String,
    grading: f64,
    seat: String,
    land_ratio: f64,
    r_inner_m: f64,
    r_outer_m: f64,
    cavitation: String,
    p_cav_pa: Option<f64>,
    /// Null under cavitation: the split holds for the full film only.
    f_gas_n: Option<f64>,
    f_surface_n: Option<f64>,
    f_viscous_n: Option<f64>,
    f_film_n: f64,
    damping_n_s_m: Option<f64>,
    p_min_pa: f64,
    p_min_radius_m: f64,
    delta_outer_pa: f64,
    delta_inner_pa: f64,
    cavity_inner_m: Option<f64>,
    cavity_outer_m: Option<f64>,
    cavitated_nodes: usize,
    qp_iterations: u32,
    boundary_raised_to_p_cav: bool,
    closed_form: Option<Forces>,
}

fn closed_form(params: &FilmParams, state: &FilmState, sol: &FilmSolution) -> Option<FlatFilm> {
    params
        .seat
        .is_flat()
        .then(|| FlatFilm::matching(params, state, sol))
}

/// Pressures and film fractions at `radii`, from whichever model ran.
struct Profile<'a> {
    radii: &'a [f64],
    pressure: &'a [f64],
    theta: Option<&'a [f64]>,
}

pub fn run(args: &FilmArgs) -> Result<ExitCode, CliError> {
    let out = solve(args)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print_human(&out);
    }
    Ok(ExitCode::SUCCESS)
}

/// The film solve of `args` (and its profile file, if asked for).
pub fn solve(args: &FilmArgs) -> Result<Output, CliError> {
    let (params, settings) = args.land.film()?;
    let model: CavitationModel = args.cavitation.parse().map_err(CliError::Input)?;
    let method: QpMethod = args.qp.parse().map_err(CliError::Input)?;
    if model == CavitationModel::Jfo {
        return Err(CliError::Input(
            "--cavitation jfo is a time-stepping model (it needs the film's history): use `stiction squeeze --cavitation jfo`".into(),
        ));
    }
    let state = FilmState {
        gap: args.h,
        gap_rate: args.hdot,
        p_suction: args.ps,
        p_cylinder: args.pc,
    };
    let mut solver = FilmSolver::new(params, settings)?;
    let full = solver.solve(&state)?;
    let mut out = Output {
        elements: solver.mesh().elements(),
        order: settings.order.to_string(),
        grading: settings.grading,
        seat: params.seat.to_string(),
        land_ratio: params.land_ratio(),
        r_inner_m: params.r_inner,
        r_outer_m: params.r_outer,
        cavitation: model.name().into(),
        p_cav_pa: None,
        f_gas_n: Some(full.f_gas),
        f_surface_n: Some(full.f_surface),
        f_viscous_n: Some(full.f_viscous),
        f_film_n: full.f_film,
        damping_n_s_m: Some(full.damping),
        p_min_pa: full.p_min,
        p_min_radius_m: full.p_min_radius,
        delta_outer_pa: full.delta_outer,
        delta_inner_pa: full.delta_inner,
        cavity_inner_m: None,
        cavity_outer_m: None,
        cavitated_nodes: 0,
        qp_iterations: 0,
        boundary_raised_to_p_cav: false,
        closed_form: None,
    };
    let cf = closed_form(&params, &state, &full);
    if model == CavitationModel::None {
        out.closed_form = cf.map(|f| Forces {
            f_gas_n: f.gas_force(),
            f_surface_n: f.surface_force(),
            f_viscous_n: f.viscous_force(),
            f_film_n: f.film_force(),
            damping_n_s_m: f.damping(),
        });
        if let Some(path) = &args.profile {
            let prof = Profile {
                radii: solver.radii(),
                pressure: &full.pressure,
                theta: None,
            };
            write_profile(path, &prof, params.r_inner, cf.as_ref())?;
        }
    } else {
        let qp = QpSettings {
            method,
            ..Default::default()
        };
        let mut cav = CavitatingFilm::new(params, settings, args.p_cav, qp)?;
        let sol = cav.solve_reynolds(&state)?;
        out.p_cav_pa = Some(args.p_cav);
        out.f_gas_n = None;
        out.f_surface_n = None;
        out.f_viscous_n = None;
        out.damping_n_s_m = None;
        out.f_film_n = sol.f_film;
        out.p_min_pa = sol.p_min;
        out.p_min_radius_m = sol.p_min_radius;
        out.cavity_inner_m = sol.cavity_inner;
        out.cavity_outer_m = sol.cavity_outer;
        out.cavitated_nodes = sol.cavitated_nodes;
        out.qp_iterations = sol.qp_iterations;
        out.boundary_raised_to_p_cav = sol.dirichlet_raised;
        if let Some(path) = &args.profile {
            let prof = Profile {
                radii: cav.film().radii(),
                pressure: &sol.pressure,
                theta: Some(&sol.theta),
            };
            write_profile(path, &prof, params.r_inner, None)?;
        }
    }
    Ok(out)
}

fn print_human(o: &Output) {
    println!(
        "film: R_i = {:.4e} m, R_o = {:.4e} m (X = {}), seat {}, {} {} elements (grading {}), cavitation {}",
        o.r_inner_m, o.r_outer_m, o.land_ratio, o.seat, o.elements, o.order, o.grading, o.cavitation
    );
    let cf = o.closed_form.as_ref();
    let row = |name: &str, unit: &str, fem: Option<f64>, exact: Option<f64>| match (fem, exact) {
        (Some(fem), Some(e)) => {
            let rel = if e != 0.0 {
                format!("{:.2e}", ((fem - e) / e).abs())
            } else {
                format!("{:.2e} abs", (fem - e).abs())
            };
            println!(
                "  {name:<10} {fem:>+16.9e} {unit:<6} closed form {e:>+16.9e}  rel. diff {rel}"
            )
        }
        (Some(fem), None) => println!("  {name:<10} {fem:>+16.9e} {unit}"),
        (None, _) => {}
    };
    row("F_gas", "N", o.f_gas_n, cf.map(|c| c.f_gas_n));
    row("F_surface", "N", o.f_surface_n, cf.map(|c| c.f_surface_n));
    row("F_viscous", "N", o.f_viscous_n, cf.map(|c| c.f_viscous_n));
    row("F_film", "N", Some(o.f_film_n), cf.map(|c| c.f_film_n));
    row(
        "damping",
        "N s/m",
        o.damping_n_s_m,
        cf.map(|c| c.damping_n_s_m),
    );
    println!(
        "  p_min      {:>+16.9e} Pa     at r = {:.6e} m",
        o.p_min_pa, o.p_min_radius_m
    );
    if let Some(pc) = o.p_cav_pa {
        match (o.cavity_inner_m, o.cavity_outer_m) {
            (Some(a), Some(b)) => println!(
                "  cavity     {a:.6e} m to {b:.6e} m ({} nodes at p_cav = {pc} Pa; {} QP iterations)",
                o.cavitated_nodes, o.qp_iterations
            ),
            _ => println!("  full film: p >= p_cav = {pc} Pa everywhere ({} QP iterations)", o.qp_iterations),
        }
        println!(
            "  (with cavitation the force is not separable into gas, surface and viscous parts)"
        );
        if o.boundary_raised_to_p_cav {
            println!("  note: a boundary pressure below p_cav was raised to p_cav");
        }
    } else if o.closed_form.is_none() {
        println!("  (no closed form for a non-flat seat)");
    }
}

fn write_profile(
    path: &str,
    prof: &Profile,
    r_inner: f64,
    cf: Option<&FlatFilm>,
) -> Result<(), CliError> {
    let csv_err = |source| CliError::Csv {
        path: path.to_string(),
        source,
    };
    let mut w = csv::Writer::from_path(path).map_err(csv_err)?;
    let mut header = vec!["r_m", "xi", "p_pa", "theta_f"];
    if cf.is_some() {
        header.push("p_closed_form_pa");
    }
    w.write_record(&header).map_err(csv_err)?;
    for (k, (r, p)) in prof.radii.iter().zip(prof.pressure).enumerate() {
        let theta = prof.theta.map_or(1.0, |t| t[k]);
        let mut rec = vec![
            format!("{r:e}"),
            format!("{:e}", r / r_inner),
            format!("{p:e}"),
            format!("{theta:e}"),
        ];
        if let Some(f) = cf {
            rec.push(format!("{:e}", f.pressure(*r)));
        }
        w.write_record(&rec).map_err(csv_err)?;
    }
    w.flush().map_err(|source| CliError::Write {
        path: path.to_string(),
        source,
    })?;
    Ok(())
}
