//! The full-film Reynolds solve (SPEC section 2): the Reynolds assembly.
//!
//! On `R_i < r < R_o` the incompressible film obeys
//! `dh/dt = (1/r) d/dr (r h^3/(12 mu) dp/dr)`. Multiplying by `r phi_i` and
//! integrating by parts gives, for continuous P1 elements,
//! `K p + b = 0` at the interior nodes with
//! `K_ij = integral r h^3/(12 mu) phi_i' phi_j' dr` and
//! `b_i = integral r (dh/dt) phi_i dr`, and Dirichlet values
//! `p(R_i) = P_s (+ delta_i)`, `p(R_o) = P_c + delta`,
//! `delta = -2 sigma cos(beta) / h(R_o)` (Eq. 11).
//!
//! Both integrals are evaluated exactly: `h = h_v + s(r)` is expanded as
//! `sum_k C(3,k) h_v^(3-k) s^k` and the moments `integral r s^k dr` are
//! computed once per mesh, so a new gap costs one pass over the elements.
//!
//! The film force against the back-face cylinder pressure,
//! `F_film = A_p (P_s - P_c) + integral 2 pi r (p - P_c) dr`, is split by
//! linearity into a gas part (`P_s - P_c`), a surface part (`delta`) and a
//! viscous part (`dh/dt`): three right-hand sides of one factorisation.

use std::f64::consts::PI;

use stiction_mesh::assembly::assemble_stiffness_into;
use stiction_mesh::quadrature::GaussLegendre;
use stiction_mesh::{weighted_load, RadialMesh, Tridiagonal};

use crate::error::check;
use crate::linalg::TridiagonalCholesky;
use crate::{Seat, SolverError};

/// Physical parameters of the film: everything but the instantaneous state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmParams {
    /// Port radius `R_i`, m.
    pub r_inner: f64,
    /// Outer radius of the seat land `R_o`, m.
    pub r_outer: f64,
    /// Seat profile `s(r)`.
    pub seat: Seat,
    /// Dynamic viscosity `mu`, Pa s.
    pub viscosity: f64,
    /// Surface tension `sigma`, N/m (0 switches the meniscus off).
    pub surface_tension: f64,
    /// Contact angle `beta`, degrees.
    pub contact_angle_deg: f64,
    /// Apply the meniscus jump at the port edge too (SPEC section 2).
    pub inner_meniscus: bool,
}

impl FilmParams {
    /// Land `[r_inner, r_outer]`, flat seat, no surface tension, the given
    /// viscosity (Pa s). Further fields are set with the builder methods.
    pub fn new(r_inner: f64, r_outer: f64, viscosity: f64) -> Self {
        Self {
            r_inner,
            r_outer,
            seat: Seat::Flat,
            viscosity,
            surface_tension: 0.0,
            contact_angle_deg: 0.0,
            inner_meniscus: false,
        }
    }

    /// Builder: the seat profile.
    pub fn seat(mut self, seat: Seat) -> Self {
        self.seat = seat;
        self
    }

    /// Builder: surface tension (N/m) and contact angle (degrees).
    pub fn meniscus(mut self, surface_tension: f64, contact_angle_deg: f64) -> Self {
        self.surface_tension = surface_tension;
        self.contact_angle_deg = contact_angle_deg;
        self
    }

    /// Builder: the inner-meniscus option.
    pub fn inner_meniscus(mut self, on: bool) -> Self {
        self.inner_meniscus = on;
        self
    }

    /// Land ratio `X = R_o / R_i`.
    pub fn land_ratio(&self) -> f64 {
        self.r_outer / self.r_inner
    }

    /// Port area `A_p = pi R_i^2`, m^2.
    pub fn port_area(&self) -> f64 {
        PI * self.r_inner * self.r_inner
    }

    /// Checks every field; the error names the parameter and the value.
    pub fn validate(&self) -> Result<(), SolverError> {
        check("port radius R_i (m)", self.r_inner, "finite and > 0", |v| {
            v > 0.0
        })?;
        check("outer radius R_o (m)", self.r_outer, "finite", |_| true)?;
        check("land ratio X = R_o/R_i", self.land_ratio(), "> 1", |v| {
            v > 1.0
        })?;
        check("viscosity (Pa s)", self.viscosity, "finite and > 0", |v| {
            v > 0.0
        })?;
        check(
            "surface tension (N/m)",
            self.surface_tension,
            "finite and >= 0",
            |v| v >= 0.0,
        )?;
        check(
            "contact angle (deg)",
            self.contact_angle_deg,
            "in [0, 180]",
            |v| (0.0..=180.0).contains(&v),
        )?;
        self.seat.validate(self.r_inner, self.r_outer)
    }

    /// Meniscus jump `-2 sigma cos(beta) / h` for a local gap `h`, Pa (Eq. 11).
    pub fn meniscus_jump(&self, h: f64) -> f64 {
        -2.0 * self.surface_tension * self.contact_angle_deg.to_radians().cos() / h
    }

    /// Film gap `h(r) = h_v + s(r)`, m.
    pub fn gap_at(&self, gap: f64, r: f64) -> f64 {
        gap + self.seat.offset(self.r_inner, r)
    }
}

/// Discretisation settings of the film solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmSettings {
    /// Number of elements `N` (>= 2).
    pub elements: usize,
    /// Grading ratio `G >= 1`: largest over smallest element, refined toward
    /// both rims (1 = uniform).
    pub grading: f64,
}

impl Default for FilmSettings {
    fn default() -> Self {
        Self {
            elements: 200,
            grading: 1.0,
        }
    }
}

impl FilmSettings {
    /// Builder: number of elements.
    pub fn elements(mut self, n: usize) -> Self {
        self.elements = n;
        self
    }

    /// Builder: grading ratio.
    pub fn grading(mut self, g: f64) -> Self {
        self.grading = g;
        self
    }
}

/// The instantaneous state the film responds to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmState {
    /// Rigid valve gap over a flat seat `h_v`, m (> 0).
    pub gap: f64,
    /// `dh_v/dt`, m/s (> 0 opening, the film dilates).
    pub gap_rate: f64,
    /// Suction (port) pressure `P_s`, Pa absolute.
    pub p_suction: f64,
    /// Cylinder pressure `P_c`, Pa absolute.
    pub p_cylinder: f64,
}

impl FilmState {
    fn validate(&self) -> Result<(), SolverError> {
        check("film gap h (m)", self.gap, "finite and > 0", |v| v > 0.0)?;
        check("gap rate hdot (m/s)", self.gap_rate, "finite", |_| true)?;
        check(
            "suction pressure P_s (Pa)",
            self.p_suction,
            "finite and > 0 (absolute)",
            |v| v > 0.0,
        )?;
        check(
            "cylinder pressure P_c (Pa)",
            self.p_cylinder,
            "finite and > 0 (absolute)",
            |v| v > 0.0,
        )?;
        Ok(())
    }
}

/// Result of one film solve. Forces are positive when they open the valve.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FilmSolution {
    /// Nodal pressure, Pa absolute, at the mesh nodes.
    pub pressure: Vec<f64>,
    /// Gas force `F_g` (from `P_s - P_c`), N.
    pub f_gas: f64,
    /// Surface-tension force `F_s` (from the meniscus jumps), N.
    pub f_surface: f64,
    /// Viscous force `F_v` (from `dh/dt`), N.
    pub f_viscous: f64,
    /// Total `F_film = F_g + F_s + F_v`, N.
    pub f_film: f64,
    /// Damping coefficient `c = -dF_v/dhdot`, N s/m.
    pub damping: f64,
    /// Minimum film pressure, Pa absolute.
    pub p_min: f64,
    /// Radius of the minimum, m.
    pub p_min_radius: f64,
    /// Meniscus jump at the rim `delta`, Pa.
    pub delta_outer: f64,
    /// Meniscus jump at the port edge (0 without `inner_meniscus`), Pa.
    pub delta_inner: f64,
}

/// The full-film solver: owns the mesh, the exact element moments, the
/// assembled stiffness, the Cholesky factor and every workspace, so that
/// repeated solves allocate nothing but the output they are asked for.
#[derive(Debug)]
pub struct FilmSolver {
    params: FilmParams,
    settings: FilmSettings,
    mesh: RadialMesh,
    /// `integral_e r s^k dr`, k = 0..=3, per element.
    moments: Vec<[f64; 4]>,
    /// `w_i = integral r phi_i dr` at every node.
    load: Vec<f64>,
    stiffness: Tridiagonal,
    chol: TridiagonalCholesky,
    /// Three interior right-hand-side columns: gas, surface, unit viscous.
    rhs: Vec<f64>,
    /// Gap of the current factorisation (None before the first).
    factored_gap: Option<f64>,
}

impl FilmSolver {
    /// Builds the mesh (fitted to the seat's breakpoints), the element
    /// moments and the symbolic factorisation.
    pub fn new(params: FilmParams, settings: FilmSettings) -> Result<Self, SolverError> {
        params.validate()?;
        if settings.elements < 2 {
            return Err(SolverError::Parameter {
                name: "elements",
                requirement: "at least 2",
                value: settings.elements as f64,
            });
        }
        let mesh = RadialMesh::graded(
            params.r_inner,
            params.r_outer,
            settings.elements,
            settings.grading,
        )?
        .fit_breakpoints(&params.seat.breakpoints())?;
        let rule = GaussLegendre::new(3);
        let moments = (0..mesh.elements())
            .map(|e| {
                let (a, b) = mesh.element(e);
                params.seat.moments(params.r_inner, a, b, &rule)
            })
            .collect();
        let load = weighted_load(&mesh);
        let n = mesh.elements();
        let chol = TridiagonalCholesky::new(n - 1)?;
        Ok(Self {
            params,
            settings,
            stiffness: Tridiagonal::zeros(n + 1),
            mesh,
            moments,
            load,
            chol,
            rhs: vec![0.0; 3 * (n - 1)],
            factored_gap: None,
        })
    }

    /// The physical parameters.
    pub fn params(&self) -> &FilmParams {
        &self.params
    }

    /// The discretisation settings.
    pub fn settings(&self) -> &FilmSettings {
        &self.settings
    }

    /// The radial mesh.
    pub fn mesh(&self) -> &RadialMesh {
        &self.mesh
    }

    /// `w_i = integral r phi_i dr` (m^2): the unit-`hdot` load and lumped mass.
    pub fn weighted_load(&self) -> &[f64] {
        &self.load
    }

    /// The stiffness over all nodes at the gap of the last solve.
    pub fn stiffness(&self) -> &Tridiagonal {
        &self.stiffness
    }

    /// Assembles `K(h_v)` over all nodes into `out` (no allocation).
    /// `integral_e r h^3/(12 mu) dr = (h_v^3 m0 + 3 h_v^2 m1 + 3 h_v m2 + m3) / (12 mu)`.
    pub fn assemble_into(&self, gap: f64, out: &mut Tridiagonal) {
        let inv = 1.0 / (12.0 * self.params.viscosity);
        let (h, h2, h3) = (gap, gap * gap, gap * gap * gap);
        assemble_stiffness_into(&self.mesh, out, |e, _, _| {
            let m = &self.moments[e];
            (h3 * m[0] + 3.0 * h2 * m[1] + 3.0 * h * m[2] + m[3]) * inv
        });
    }

    /// Assembles and factors `K_II(h_v)` unless the factor already is for
    /// this exact gap (the pressure is affine in `P_s`, `P_c`, `delta` and
    /// `hdot` at a given gap, so many states share one factorisation).
    fn prepare(&mut self, gap: f64) -> Result<(), SolverError> {
        if self.factored_gap == Some(gap) {
            return Ok(());
        }
        self.factored_gap = None;
        let mut k = std::mem::replace(&mut self.stiffness, Tridiagonal::zeros(0));
        self.assemble_into(gap, &mut k);
        self.stiffness = k;
        let n = self.mesh.elements();
        self.chol
            .factorize(&self.stiffness.diag[1..n], &self.stiffness.upper[1..n - 1])?;
        self.factored_gap = Some(gap);
        Ok(())
    }

    /// Solves the full film for `state`.
    pub fn solve(&mut self, state: &FilmState) -> Result<FilmSolution, SolverError> {
        let mut out = FilmSolution::default();
        self.solve_into(state, &mut out)?;
        Ok(out)
    }

    /// Solves the full film for `state` into `out`, reusing its storage.
    pub fn solve_into(
        &mut self,
        state: &FilmState,
        out: &mut FilmSolution,
    ) -> Result<(), SolverError> {
        state.validate()?;
        self.prepare(state.gap)?;
        let n = self.mesh.elements();
        let m = n - 1;
        let p = &self.params;
        let dp = state.p_suction - state.p_cylinder;
        let delta_o = p.meniscus_jump(p.gap_at(state.gap, p.r_outer));
        let delta_i = if p.inner_meniscus {
            p.meniscus_jump(p.gap_at(state.gap, p.r_inner))
        } else {
            0.0
        };
        // Coupling of the first and last interior nodes to the Dirichlet nodes.
        let k_first = self.stiffness.upper[0];
        let k_last = self.stiffness.upper[n - 1];
        let (gas, rest) = self.rhs.split_at_mut(m);
        let (surf, visc) = rest.split_at_mut(m);
        gas.fill(0.0);
        surf.fill(0.0);
        gas[0] = -k_first * dp;
        surf[0] -= k_first * delta_i;
        surf[m - 1] -= k_last * delta_o;
        for (v, w) in visc.iter_mut().zip(&self.load[1..n]) {
            *v = -w;
        }
        self.chol.solve_in_place(&mut self.rhs, 3);
        let (gas, rest) = self.rhs.split_at(m);
        let (surf, visc) = rest.split_at(m);

        let w = &self.load;
        let two_pi = 2.0 * PI;
        let dot = |x: &[f64]| -> f64 { x.iter().zip(&w[1..n]).map(|(a, b)| a * b).sum() };
        out.f_gas = p.port_area() * dp + two_pi * (w[0] * dp + dot(gas));
        out.f_surface = two_pi * (w[0] * delta_i + w[n] * delta_o + dot(surf));
        let f_v_unit = two_pi * dot(visc);
        out.damping = -f_v_unit;
        out.f_viscous = state.gap_rate * f_v_unit;
        out.f_film = out.f_gas + out.f_surface + out.f_viscous;
        out.delta_outer = delta_o;
        out.delta_inner = delta_i;

        out.pressure.resize(n + 1, 0.0);
        out.pressure[0] = state.p_suction + delta_i;
        out.pressure[n] = state.p_cylinder + delta_o;
        for i in 0..m {
            out.pressure[i + 1] = state.p_cylinder + gas[i] + surf[i] + state.gap_rate * visc[i];
        }
        let (imin, pmin) =
            out.pressure
                .iter()
                .enumerate()
                .fold(
                    (0, f64::INFINITY),
                    |acc, (i, &v)| if v < acc.1 { (i, v) } else { acc },
                );
        out.p_min = pmin;
        out.p_min_radius = self.mesh.nodes()[imin];
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn representative() -> FilmParams {
        FilmParams::new(7e-3, 8.4e-3, 0.38)
    }

    fn state(hdot: f64) -> FilmState {
        FilmState {
            gap: 25.4e-6,
            gap_rate: hdot,
            p_suction: 2e5,
            p_cylinder: 1.5e5,
        }
    }

    #[test]
    fn forces_add_up_and_pressure_hits_boundary_values() {
        let params = representative().meniscus(0.03, 20.0).inner_meniscus(true);
        let mut s = FilmSolver::new(params, FilmSettings::default().elements(64)).unwrap();
        let sol = s.solve(&state(1e-3)).unwrap();
        assert_eq!(sol.f_film, sol.f_gas + sol.f_surface + sol.f_viscous);
        assert_eq!(sol.pressure[0], 2e5 + sol.delta_inner);
        assert_eq!(sol.pressure[64], 1.5e5 + sol.delta_outer);
        assert!(sol.damping > 0.0);
        assert!(sol.p_min < 1.5e5);
    }

    #[test]
    fn bad_state_is_an_error() {
        let mut s = FilmSolver::new(representative(), FilmSettings::default().elements(8)).unwrap();
        let mut st = state(0.0);
        st.gap = 0.0;
        let e = s.solve(&st).unwrap_err().to_string();
        assert!(
            e.contains("film gap h (m) must be finite and > 0, got 0"),
            "{e}"
        );
        st.gap = 1e-5;
        st.gap_rate = f64::NAN;
        assert!(s.solve(&st).unwrap_err().to_string().contains("NaN"));
    }
}
