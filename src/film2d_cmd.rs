//! `stiction film2d`: one solve of the film under a tilting valve (flat
//! seat, full film): loads, moments, the 3 x 3 damping matrix, and the
//! closed forms where they exist.

use std::io::Write;
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;
use serde::Serialize;
use stiction_solver::film2d::{Film2dParams, Film2dSettings, Film2dSolver, Pose};
use stiction_solver::QpMethod;
use stiction_validation::closed_form::FlatFilm;

use crate::land::LandGeometryArgs;
use crate::CliError;

/// One 2-D film solve. Defaults are the representative case's land and oil
/// (R_i = 7 mm, X = 1.2, h = 25.4 um, mu = 0.38 Pa s), level, squeezed open
/// at 1 mm/s with equal port and cylinder pressures of 0.2 MPa.
#[derive(Debug, Args)]
pub struct Film2dArgs {
    #[command(flatten)]
    land: LandGeometryArgs,
    /// Centre gap h_v, m (the gap is h_v + a_x x + a_y y).
    #[arg(long, default_value_t = 25.4e-6, allow_hyphen_values = true)]
    h: f64,
    /// Tilt slope a_x, rad.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    ax: f64,
    /// Tilt slope a_y, rad.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    ay: f64,
    /// Centre gap rate dh_v/dt, m/s (> 0: opening).
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    hdot: f64,
    /// Tilt rate da_x/dt, rad/s.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    axdot: f64,
    /// Tilt rate da_y/dt, rad/s.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    aydot: f64,
    /// Port (suction) pressure P_s, Pa absolute.
    #[arg(long, default_value_t = 2e5, allow_hyphen_values = true)]
    ps: f64,
    /// Cylinder pressure P_c, Pa absolute.
    #[arg(long, default_value_t = 2e5, allow_hyphen_values = true)]
    pc: f64,
    /// Radial cells n_r (>= 2).
    #[arg(long, default_value_t = 32)]
    nr: usize,
    /// Angular cells n_phi (>= 8).
    #[arg(long, default_value_t = 128)]
    nphi: usize,
    /// Cavitation model: none (full film) or reynolds (Swift–Stieber,
    /// p >= p_cav at every node, the bound-constrained QP).
    #[arg(long, default_value = "none")]
    cavitation: String,
    /// Cavitation pressure p_cav, Pa absolute (with --cavitation reynolds).
    #[arg(long, default_value_t = 30e3, allow_hyphen_values = true)]
    p_cav: f64,
    /// QP solver of the cavitation problem: active-set (default, exact) or clarabel (reference).
    #[arg(long, default_value = "active-set")]
    qp: String,
    /// Print one JSON object instead of the human-readable report.
    #[arg(long)]
    json: bool,
    /// Write the nodal pressures as CSV (x_m,y_m,r_m,phi_rad,p_pa).
    #[arg(long, value_name = "FILE.csv")]
    profile: Option<String>,
}

/// The closed forms of a level, flat, full film (any rates).
#[derive(Debug, Serialize)]
pub struct ClosedForm2d {
    pub f_film_n: f64,
    pub c_lift_n_s_m: f64,
    pub c_tilt_n_m_s: f64,
}

/// What `stiction film2d --json` prints.
#[derive(Debug, Serialize)]
pub struct Output2d {
    pub n_r: usize,
    pub n_phi: usize,
    pub r_inner_m: f64,
    pub r_outer_m: f64,
    pub cavitation: String,
    pub f_film_n: f64,
    pub moment_x_n_m: f64,
    pub moment_y_n_m: f64,
    /// Rows F, M_x, M_y; columns hdot_v, adot_x, adot_y.
    pub damping_matrix: Option<[[f64; 3]; 3]>,
    pub p_min_pa: f64,
    pub unknowns: usize,
    pub factor_nnz: usize,
    /// The fill-reducing ordering and faer's choice of factorisation.
    pub ordering: &'static str,
    pub factorization: &'static str,
    pub cavitated_area_fraction: Option<f64>,
    pub qp_iterations: u32,
    pub closed_form: Option<ClosedForm2d>,
    /// Setup (mesh, pattern, symbolic analysis) and one solve, s.
    pub setup_s: f64,
    pub solve_s: f64,
}

pub fn run(args: &Film2dArgs) -> Result<ExitCode, CliError> {
    let out = solve(args)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print_human(&out);
    }
    Ok(ExitCode::SUCCESS)
}

/// The solve of `args` (and its profile file, if asked for).
pub fn solve(args: &Film2dArgs) -> Result<Output2d, CliError> {
    let cavitating = match args.cavitation.as_str() {
        "none" => false,
        "reynolds" => true,
        other => {
            return Err(CliError::Input(format!(
                "--cavitation must be none or reynolds, got {other:?} (jfo needs a time history: see stiction squeeze)"
            )))
        }
    };
    let method: QpMethod = args.qp.parse().map_err(CliError::Input)?;
    let g = &args.land;
    let params = Film2dParams {
        r_inner: g.r_inner(),
        r_outer: g.r_outer(),
        viscosity: g.viscosity(),
        surface_tension: g.sigma(),
        contact_angle_deg: g.beta(),
        inner_meniscus: g.inner_meniscus,
    };
    let settings = Film2dSettings {
        n_r: args.nr,
        n_phi: args.nphi,
        ..Default::default()
    };
    let pose = Pose {
        gap: args.h,
        tilt_x: args.ax,
        tilt_y: args.ay,
        gap_rate: args.hdot,
        tilt_rate_x: args.axdot,
        tilt_rate_y: args.aydot,
        p_suction: args.ps,
        p_cylinder: args.pc,
    };
    // The pose is checked before the mesh is built, and the cells under
    // the flags' names (the mesh would name its own counts).
    for (flag, value, least) in [("--nr", args.nr, 2), ("--nphi", args.nphi, 8)] {
        if value < least {
            return Err(CliError::Input(format!(
                "{flag} must be a whole number >= {least}, got {value}"
            )));
        }
    }
    params.validate()?;
    pose.validate(params.r_outer)?;
    let t0 = Instant::now();
    let mut solver = Film2dSolver::new(params, settings)?;
    let setup_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let sol = solver.solve(&pose)?;
    let cav = if cavitating {
        Some(solver.solve_reynolds(&pose, args.p_cav, method, &mut Vec::new())?)
    } else {
        None
    };
    let solve_s = t1.elapsed().as_secs_f64();
    let level = args.ax == 0.0 && args.ay == 0.0 && !cavitating;
    let closed_form = level.then(|| {
        let delta = -params.meniscus() / args.h;
        let f = FlatFilm {
            r_inner: params.r_inner,
            land_ratio: params.r_outer / params.r_inner,
            viscosity: params.viscosity,
            gap: args.h,
            gap_rate: args.hdot,
            p_suction: args.ps,
            p_cylinder: args.pc,
            delta_outer: delta,
            delta_inner: if g.inner_meniscus { delta } else { 0.0 },
        };
        let span = params.r_outer.powi(2) - params.r_inner.powi(2);
        ClosedForm2d {
            f_film_n: f.film_force(),
            c_lift_n_s_m: f.damping(),
            c_tilt_n_m_s: std::f64::consts::PI * params.viscosity * span.powi(3)
                / (8.0 * args.h.powi(3)),
        }
    });
    if let Some(path) = &args.profile {
        let p = cav.as_ref().map_or(&sol.pressure, |c| &c.pressure);
        write_profile(path, &solver, p)?;
    }
    if let Some(c) = cav {
        return Ok(Output2d {
            n_r: args.nr,
            n_phi: args.nphi,
            r_inner_m: params.r_inner,
            r_outer_m: params.r_outer,
            cavitation: "reynolds".into(),
            f_film_n: c.force,
            moment_x_n_m: c.moment_x,
            moment_y_n_m: c.moment_y,
            damping_matrix: None,
            p_min_pa: c.p_min,
            unknowns: solver.unknowns(),
            factor_nnz: solver.factor_nnz(),
            ordering: solver.settings().ordering.name(),
            factorization: solver.factorization_kind(),
            cavitated_area_fraction: Some(c.cavitated_area_fraction),
            qp_iterations: c.qp_iterations,
            closed_form: None,
            setup_s,
            solve_s,
        });
    }
    Ok(Output2d {
        n_r: args.nr,
        n_phi: args.nphi,
        r_inner_m: params.r_inner,
        r_outer_m: params.r_outer,
        cavitation: "none".into(),
        f_film_n: sol.force,
        moment_x_n_m: sol.moment_x,
        moment_y_n_m: sol.moment_y,
        damping_matrix: Some(sol.damping),
        p_min_pa: sol.p_min,
        unknowns: solver.unknowns(),
        factor_nnz: solver.factor_nnz(),
        ordering: solver.settings().ordering.name(),
        factorization: solver.factorization_kind(),
        cavitated_area_fraction: None,
        qp_iterations: 0,
        closed_form,
        setup_s,
        solve_s,
    })
}

fn write_profile(path: &str, solver: &Film2dSolver, p: &[f64]) -> Result<(), CliError> {
    let err = |source| CliError::Write {
        path: path.to_string(),
        source,
    };
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).map_err(err)?);
    writeln!(w, "x_m,y_m,r_m,phi_rad,p_pa").map_err(err)?;
    for (node, p) in p.iter().enumerate() {
        let (r, phi) = solver.mesh().position(node);
        writeln!(
            w,
            "{:e},{:e},{:e},{:e},{:e}",
            r * phi.cos(),
            r * phi.sin(),
            r,
            phi,
            p
        )
        .map_err(err)?;
    }
    w.flush().map_err(err)
}

fn print_human(o: &Output2d) {
    println!(
        "2-D film, {} x {} cells (r x phi), R_i = {:e} m, R_o = {:e} m, cavitation {}",
        o.n_r, o.n_phi, o.r_inner_m, o.r_outer_m, o.cavitation
    );
    if let Some(f) = o.cavitated_area_fraction {
        println!(
            "  cavitated area fraction {f:.6} ({} QP iterations)",
            o.qp_iterations
        );
    }
    println!(
        "  {} unknowns, factor nnz {} ({} ordering, {})",
        o.unknowns, o.factor_nnz, o.ordering, o.factorization
    );
    println!("  F    = {:+.9e} N", o.f_film_n);
    println!("  M_x  = {:+.9e} N m", o.moment_x_n_m);
    println!("  M_y  = {:+.9e} N m", o.moment_y_n_m);
    println!("  p_min = {:.6e} Pa", o.p_min_pa);
    if let Some(c) = &o.damping_matrix {
        println!("  damping (rows F, M_x, M_y; columns hdot_v, adot_x, adot_y):");
        for row in c {
            println!("    {:+.6e} {:+.6e} {:+.6e}", row[0], row[1], row[2]);
        }
    }
    if let Some(cf) = &o.closed_form {
        println!(
            "  closed form (level, flat, full film): F = {:+.9e} N, C_11 = {:.6e} N s/m, C_22 = C_33 = {:.6e} N m s",
            cf.f_film_n, cf.c_lift_n_s_m, cf.c_tilt_n_m_s
        );
    }
    println!(
        "  setup {:.1} ms, solve {:.1} ms",
        1e3 * o.setup_s,
        1e3 * o.solve_s
    );
}
