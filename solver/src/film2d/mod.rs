//! The film under a tilting valve (docs/model.md, the 2-D film): Reynolds on
//! the whole annular land with the gap `h = h_v + a_x x + a_y y` of a flat
//! seat, Q1 elements on exact polar cells, and faer's sparse Cholesky.
//!
//! `div(h^3/(12 mu) grad p) = hdot_v + adot_x x + adot_y y` with `p = P_s`
//! (or `P_s - 2 sigma cos(beta)/h`) at the port edge and
//! `p = P_c - 2 sigma cos(beta)/h(R_o, phi)` at the rim. The weak form
//! `K p + b = 0` is solved at the interior nodes. One factorisation of
//! `K_II` per pose serves four right-hand sides: the boundary lift (rates
//! zero) and a unit rate of each of `hdot_v`, `adot_x`, `adot_y`; the
//! pressure at any rates, the loads and the damping matrix follow by
//! linearity.
//!
//! * [`Film2dParams`], [`Pose`]: the land, the oil and the valve's pose;
//! * [`Film2dSolver::solve_reynolds`]: the `reynolds` cavitating film as a
//!   bound-constrained QP (clarabel or the active set);
//! * [`Film2dSolver::solve_bent`]: the film under a bending reed, the gap
//!   `h_0 + w(x)` exact at the quadrature points (`bend`);
//! * [`Jfo2dFilm`]: the mass-conserving film, on an M-matrix operator (P1
//!   radially, two-point fluxes across the angular faces), under a tilting
//!   plate or a bending reed ([`FilmGap`]);
//! * [`Film2dSolver`]: the mesh, the sparsity pattern and the symbolic
//!   factorisation (geometric nested dissection) made once; every pose
//!   reuses them and the solver's workspaces;
//! * `split`: by default the ring is split in two halves whose
//!   factorisations run in parallel, joined through the dense Schur
//!   complement of their two interface lines.

mod bend;
mod cavitation;
mod cells;
mod jfo;
mod ordering;
mod solver;
mod split;
pub mod squeeze;

pub use bend::{BentSolution, BentState, Shapes, MAX_BEND_MODES};
pub use cavitation::Cavitating2dSolution;
pub use jfo::{FilmGap, Jfo2dFilm, Jfo2dSolution};
pub use ordering::{nested_dissection, Ordering2d};
pub use solver::{Film2dSettings, Film2dSolution, Film2dSolver};

use crate::error::check;
use crate::SolverError;

/// The land and the oil of the 2-D film (flat seat).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Film2dParams {
    /// Port radius R_i, m.
    pub r_inner: f64,
    /// Rim radius R_o, m.
    pub r_outer: f64,
    /// Dynamic viscosity mu, Pa s.
    pub viscosity: f64,
    /// Surface tension sigma, N/m.
    pub surface_tension: f64,
    /// Contact angle beta, degrees.
    pub contact_angle_deg: f64,
    /// The meniscus jump at the port edge too.
    pub inner_meniscus: bool,
}

impl Default for Film2dParams {
    /// The land and oil of the representative case (docs/model.md): R_i
    /// 7 mm, X = 1.2, mu = 0.38 Pa s, no meniscus.
    fn default() -> Self {
        Self {
            r_inner: 7e-3,
            r_outer: 8.4e-3,
            viscosity: 0.38,
            surface_tension: 0.0,
            contact_angle_deg: 0.0,
            inner_meniscus: false,
        }
    }
}

/// The cavitation pressure of a cavitating 2-D film, Pa absolute.
fn check_p_cav(p_cav: f64) -> Result<(), SolverError> {
    check(
        "cavitation pressure p_cav (Pa)",
        p_cav,
        "finite and >= 0",
        |v| v >= 0.0,
    )
    .map(|_| ())
}

impl From<&crate::FilmParams> for Film2dParams {
    /// The land, oil and meniscus of a 1-D film's parameters (its seat
    /// aside: the 2-D film's is flat).
    fn from(p: &crate::FilmParams) -> Self {
        Self {
            r_inner: p.r_inner,
            r_outer: p.r_outer,
            viscosity: p.viscosity,
            surface_tension: p.surface_tension,
            contact_angle_deg: p.contact_angle_deg,
            inner_meniscus: p.inner_meniscus,
        }
    }
}

impl Film2dParams {
    /// Checks the values, naming the parameter.
    pub fn validate(&self) -> Result<(), SolverError> {
        check("port radius R_i (m)", self.r_inner, "finite and > 0", |v| {
            v > 0.0
        })?;
        check(
            "rim radius R_o (m)",
            self.r_outer,
            "finite and > R_i",
            |v| v > self.r_inner,
        )?;
        check(
            "viscosity mu (Pa s)",
            self.viscosity,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        check(
            "surface tension sigma (N/m)",
            self.surface_tension,
            "finite and >= 0",
            |v| v >= 0.0,
        )?;
        check(
            "contact angle beta (deg)",
            self.contact_angle_deg,
            "in [0, 180]",
            |v| (0.0..=180.0).contains(&v),
        )?;
        Ok(())
    }

    /// `2 sigma cos(beta)`, N/m: the meniscus jump is minus this over the gap.
    pub fn meniscus(&self) -> f64 {
        2.0 * self.surface_tension * self.contact_angle_deg.to_radians().cos()
    }

    /// The port area `A_p = pi R_i^2`, m^2.
    pub fn port_area(&self) -> f64 {
        std::f64::consts::PI * self.r_inner * self.r_inner
    }
}

/// The valve's pose and rates, and the pressures at the two edges.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// Centre gap h_v, m.
    pub gap: f64,
    /// Tilt slopes a_x, a_y (rad): `h = h_v + a_x x + a_y y`.
    pub tilt_x: f64,
    pub tilt_y: f64,
    /// Rates hdot_v (m/s), adot_x, adot_y (rad/s).
    pub gap_rate: f64,
    pub tilt_rate_x: f64,
    pub tilt_rate_y: f64,
    /// Port (suction) pressure P_s, Pa.
    pub p_suction: f64,
    /// Cylinder pressure P_c, Pa.
    pub p_cylinder: f64,
}

impl Pose {
    /// The gap at `(r, phi)`, m.
    pub fn gap_at(&self, r: f64, phi: f64) -> f64 {
        let (s, c) = phi.sin_cos();
        self.gap + r * (self.tilt_x * c + self.tilt_y * s)
    }

    /// The pose is valid while the gap is positive on the whole land:
    /// `h_v > R_o sqrt(a_x^2 + a_y^2)` on a flat seat.
    pub fn validate(&self, r_outer: f64) -> Result<(), SolverError> {
        for (name, v) in [
            ("centre gap h_v (m)", self.gap),
            ("tilt a_x (rad)", self.tilt_x),
            ("tilt a_y (rad)", self.tilt_y),
            ("gap rate hdot_v (m/s)", self.gap_rate),
            ("tilt rate adot_x (rad/s)", self.tilt_rate_x),
            ("tilt rate adot_y (rad/s)", self.tilt_rate_y),
            ("port pressure P_s (Pa)", self.p_suction),
            ("cylinder pressure P_c (Pa)", self.p_cylinder),
        ] {
            check(name, v, "finite", |_| true)?;
        }
        let drop = r_outer * self.tilt_x.hypot(self.tilt_y);
        if self.gap <= drop {
            return Err(SolverError::Case(format!(
                "the valve touches the seat: the centre gap h_v = {:e} m must exceed R_o |a| = {:e} m \
                 (a_x = {:e}, a_y = {:e} rad)",
                self.gap, drop, self.tilt_x, self.tilt_y
            )));
        }
        Ok(())
    }
}
