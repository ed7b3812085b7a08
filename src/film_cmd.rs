use std::process::ExitCode;

use clap::Args;
use serde::Serialize;
use stiction_solver::{
    ElementOrder, FilmParams, FilmSettings, FilmSolution, FilmSolver, FilmState, Seat,
};
use stiction_validation::closed_form::FlatFilm;

use crate::CliError;

/// One film solve. Defaults are the representative case of SPEC section 7
/// (R_i = 7 mm, X = 1.2, h = 25.4 um, 400 cSt oil at 950 kg/m^3) squeezed
/// open at 1 mm/s with equal port and cylinder pressures of 0.2 MPa.
#[derive(Debug, Args)]
pub struct FilmArgs {
    /// Port radius R_i, m.
    #[arg(long, default_value_t = 7e-3, allow_hyphen_values = true)]
    ri: f64,
    /// Land ratio X = R_o/R_i (> 1).
    #[arg(
        long,
        default_value_t = 1.2,
        conflicts_with = "ro",
        allow_hyphen_values = true
    )]
    x: f64,
    /// Outer land radius R_o, m (instead of --x).
    #[arg(long, allow_hyphen_values = true)]
    ro: Option<f64>,
    /// Valve gap over a flat seat h_v, m.
    #[arg(long, default_value_t = 25.4e-6, allow_hyphen_values = true)]
    h: f64,
    /// Gap rate dh/dt, m/s (> 0: opening).
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    hdot: f64,
    /// Dynamic viscosity mu, Pa s.
    #[arg(long, default_value_t = 0.38, allow_hyphen_values = true)]
    viscosity: f64,
    /// Suction (port) pressure P_s, Pa absolute.
    #[arg(long, default_value_t = 2e5, allow_hyphen_values = true)]
    ps: f64,
    /// Cylinder pressure P_c, Pa absolute.
    #[arg(long, default_value_t = 2e5, allow_hyphen_values = true)]
    pc: f64,
    /// Surface tension sigma, N/m.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    sigma: f64,
    /// Contact angle beta, degrees.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    beta: f64,
    /// Apply the meniscus jump at the port edge too.
    #[arg(long)]
    inner_meniscus: bool,
    /// Number of elements N (>= 2).
    #[arg(long, default_value_t = 200)]
    nodes: usize,
    /// Grading ratio G >= 1 (largest/smallest element, refined toward both rims).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    grading: f64,
    /// Element order: p1 (linear) or p2 (quadratic, statically condensed).
    #[arg(long, default_value = "p1")]
    order: String,
    /// Seat profile: flat, cone:DEG or groove:R1:R2:DEPTH (metres).
    #[arg(long, default_value = "flat")]
    seat: String,
    /// Print one JSON object instead of the human-readable report.
    #[arg(long)]
    json: bool,
    /// Write the pressure profile as CSV (r_m,xi,p_pa[,p_closed_form_pa]).
    #[arg(long, value_name = "FILE.csv")]
    profile: Option<String>,
}

#[derive(Debug, Serialize)]
struct Forces {
    f_gas_n: f64,
    f_surface_n: f64,
    f_viscous_n: f64,
    f_film_n: f64,
    damping_n_s_m: f64,
}

#[derive(Debug, Serialize)]
struct Output {
    elements: usize,
    order: String,
    grading: f64,
    seat: String,
    land_ratio: f64,
    r_inner_m: f64,
    r_outer_m: f64,
    f_gas_n: f64,
    f_surface_n: f64,
    f_viscous_n: f64,
    f_film_n: f64,
    damping_n_s_m: f64,
    p_min_pa: f64,
    p_min_radius_m: f64,
    delta_outer_pa: f64,
    delta_inner_pa: f64,
    closed_form: Option<Forces>,
}

fn closed_form(params: &FilmParams, state: &FilmState, sol: &FilmSolution) -> Option<FlatFilm> {
    params
        .seat
        .is_flat()
        .then(|| FlatFilm::matching(params, state, sol))
}

pub fn run(args: &FilmArgs) -> Result<ExitCode, CliError> {
    let seat: Seat = args.seat.parse()?;
    let r_outer = args.ro.unwrap_or(args.x * args.ri);
    let params = FilmParams::new(args.ri, r_outer, args.viscosity)
        .seat(seat)
        .meniscus(args.sigma, args.beta)
        .inner_meniscus(args.inner_meniscus);
    let order: ElementOrder = args.order.parse().map_err(CliError::Input)?;
    let settings = FilmSettings::default()
        .elements(args.nodes)
        .grading(args.grading)
        .order(order);
    let mut solver = FilmSolver::new(params, settings)?;
    let state = FilmState {
        gap: args.h,
        gap_rate: args.hdot,
        p_suction: args.ps,
        p_cylinder: args.pc,
    };
    let sol = solver.solve(&state)?;
    let cf = closed_form(&params, &state, &sol);

    if let Some(path) = &args.profile {
        write_profile(path, &solver, &sol, cf.as_ref())?;
    }
    let out = Output {
        elements: solver.mesh().elements(),
        order: order.to_string(),
        grading: args.grading,
        seat: seat.to_string(),
        land_ratio: params.land_ratio(),
        r_inner_m: params.r_inner,
        r_outer_m: params.r_outer,
        f_gas_n: sol.f_gas,
        f_surface_n: sol.f_surface,
        f_viscous_n: sol.f_viscous,
        f_film_n: sol.f_film,
        damping_n_s_m: sol.damping,
        p_min_pa: sol.p_min,
        p_min_radius_m: sol.p_min_radius,
        delta_outer_pa: sol.delta_outer,
        delta_inner_pa: sol.delta_inner,
        closed_form: cf.map(|f| Forces {
            f_gas_n: f.gas_force(),
            f_surface_n: f.surface_force(),
            f_viscous_n: f.viscous_force(),
            f_film_n: f.film_force(),
            damping_n_s_m: f.damping(),
        }),
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print_human(&out);
    }
    Ok(ExitCode::SUCCESS)
}

fn print_human(o: &Output) {
    println!(
        "film: R_i = {:.4e} m, R_o = {:.4e} m (X = {}), seat {}, {} {} elements (grading {})",
        o.r_inner_m, o.r_outer_m, o.land_ratio, o.seat, o.elements, o.order, o.grading
    );
    let cf = o.closed_form.as_ref();
    let row = |name: &str, unit: &str, fem: f64, exact: Option<f64>| match exact {
        Some(e) => {
            let rel = if e != 0.0 {
                format!("{:.2e}", ((fem - e) / e).abs())
            } else {
                format!("{:.2e} abs", (fem - e).abs())
            };
            println!(
                "  {name:<10} {fem:>+16.9e} {unit:<6} closed form {e:>+16.9e}  rel. diff {rel}"
            )
        }
        None => println!("  {name:<10} {fem:>+16.9e} {unit}"),
    };
    row("F_gas", "N", o.f_gas_n, cf.map(|c| c.f_gas_n));
    row("F_surface", "N", o.f_surface_n, cf.map(|c| c.f_surface_n));
    row("F_viscous", "N", o.f_viscous_n, cf.map(|c| c.f_viscous_n));
    row("F_film", "N", o.f_film_n, cf.map(|c| c.f_film_n));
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
    if o.closed_form.is_none() {
        println!("  (no closed form for a non-flat seat)");
    }
}

fn write_profile(
    path: &str,
    solver: &FilmSolver,
    sol: &FilmSolution,
    cf: Option<&FlatFilm>,
) -> Result<(), CliError> {
    let csv_err = |source| CliError::Csv {
        path: path.to_string(),
        source,
    };
    let mut w = csv::Writer::from_path(path).map_err(csv_err)?;
    let ri = solver.params().r_inner;
    if cf.is_some() {
        w.write_record(["r_m", "xi", "p_pa", "p_closed_form_pa"])
            .map_err(csv_err)?;
    } else {
        w.write_record(["r_m", "xi", "p_pa"]).map_err(csv_err)?;
    }
    for (r, p) in solver.radii().iter().zip(&sol.pressure) {
        let mut rec = vec![format!("{r:e}"), format!("{:e}", r / ri), format!("{p:e}")];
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
