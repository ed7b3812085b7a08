//! The full-film Reynolds solve (docs/model.md, the film): the Reynolds assembly.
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
//! The discrete operator (exact integration, P1 or condensed P2) is in
//! [`crate::film::reynolds`]; this module applies the boundary conditions, solves
//! and integrates the forces.
//!
//! The film force against the back-face cylinder pressure,
//! `F_film = A_p (P_s - P_c) + integral 2 pi r (p - P_c) dr`, is split by
//! linearity into a gas part (`P_s - P_c`), a surface part (`delta`) and a
//! viscous part (`dh/dt`): three right-hand sides of one factorisation.

use std::f64::consts::PI;

use stiction_mesh::{ElementOrder, RadialMesh};

use crate::error::check;
use crate::film::linalg::{LinearSolver, TridiagonalSolver};
use crate::film::reynolds::{Assembled, ReynoldsOperator};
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
    /// Apply the meniscus jump at the port edge too (docs/model.md, the film).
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
        if self.surface_tension == 0.0 {
            return 0.0; // not -0.0 in the output
        }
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
    /// Element order: P1 (default, the M-matrix the cavitation models
    /// need) or P2 (statically condensed; forces converge at order 4).
    pub order: ElementOrder,
    /// Linear solver of the interior system: faer's sparse Cholesky
    /// (default) or the Thomas sweep (benchmark floor, cross-check).
    pub linear_solver: LinearSolver,
}

impl Default for FilmSettings {
    fn default() -> Self {
        Self {
            elements: 200,
            grading: 1.0,
            order: ElementOrder::Linear,
            linear_solver: LinearSolver::Cholesky,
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

    /// Builder: linear solver.
    pub fn linear_solver(mut self, kind: LinearSolver) -> Self {
        self.linear_solver = kind;
        self
    }

    /// Builder: element order.
    pub fn order(mut self, order: ElementOrder) -> Self {
        self.order = order;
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
    /// The state `(h_v, dh_v/dt, P_s, P_c)`.
    pub fn new(gap: f64, gap_rate: f64, p_suction: f64, p_cylinder: f64) -> Self {
        Self {
            gap,
            gap_rate,
            p_suction,
            p_cylinder,
        }
    }

    pub(crate) fn validate(&self) -> Result<(), SolverError> {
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
    /// Nodal pressure, Pa absolute, at [`FilmSolver::radii`] (the vertices,
    /// and for P2 the element midpoints between them).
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

/// The full-film solver: owns the Reynolds operator, its assembled values,
/// the Cholesky factor and every workspace, so that repeated solves
/// allocate nothing (use [`FilmSolver::solve_into`]).
#[derive(Debug)]
pub struct FilmSolver {
    params: FilmParams,
    settings: FilmSettings,
    op: ReynoldsOperator,
    asm: Assembled,
    chol: TridiagonalSolver,
    /// Three interior right-hand-side columns: gas, surface, unit viscous.
    rhs: Vec<f64>,
    /// Vertex values of the three fields.
    vertex: [Vec<f64>; 3],
    /// All-node values of the three fields.
    fields: [Vec<f64>; 3],
    /// True when `chol` factors `asm` at `asm.gap`.
    factored: bool,
}

impl FilmSolver {
    /// Builds the mesh (with a node on each of the seat's breakpoints), the
    /// operator's quadrature data and the symbolic factorisation.
    pub fn new(params: FilmParams, settings: FilmSettings) -> Result<Self, SolverError> {
        params.validate()?;
        if settings.elements < 2 {
            return Err(SolverError::Parameter {
                name: "number of elements N",
                requirement: "at least 2",
                value: settings.elements as f64,
            });
        }
        let mesh = RadialMesh::piecewise(
            params.r_inner,
            params.r_outer,
            settings.elements,
            settings.grading,
            &params.seat.breakpoints(),
        )?;
        let n = mesh.elements();
        let op = ReynoldsOperator::new(
            mesh,
            params.seat,
            params.r_inner,
            params.viscosity,
            settings.order,
        );
        let asm = op.workspace();
        let nodes = op.radii().len();
        Ok(Self {
            params,
            settings,
            asm,
            chol: TridiagonalSolver::new(settings.linear_solver, n - 1)?,
            rhs: vec![0.0; 3 * (n - 1)],
            vertex: std::array::from_fn(|_| vec![0.0; n + 1]),
            fields: std::array::from_fn(|_| vec![0.0; nodes]),
            op,
            factored: false,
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

    /// The radial mesh (vertices).
    pub fn mesh(&self) -> &RadialMesh {
        self.op.mesh()
    }

    /// The discrete Reynolds operator.
    pub fn operator(&self) -> &ReynoldsOperator {
        &self.op
    }

    /// Radii of the values in [`FilmSolution::pressure`], m.
    pub fn radii(&self) -> &[f64] {
        self.op.radii()
    }

    /// The operator assembled at the gap of the last solve.
    pub fn assembled(&self) -> &Assembled {
        &self.asm
    }

    /// Assembles the operator at `gap` without factoring it (the cavitation
    /// models factor modified systems of their own) and returns it.
    pub fn assemble(&mut self, gap: f64) -> Result<&Assembled, SolverError> {
        check("film gap h (m)", gap, "finite and > 0", |v| v > 0.0)?;
        if self.asm.gap != gap {
            self.factored = false;
            self.op.assemble_into(gap, &mut self.asm);
        }
        Ok(&self.asm)
    }

    /// Assembles and factors `K_II(h_v)` unless the factor already is for
    /// this exact gap (the pressure is affine in `P_s`, `P_c`, `delta` and
    /// `hdot` at a given gap, so many states share one factorisation).
    fn prepare(&mut self, gap: f64) -> Result<(), SolverError> {
        if self.factored && self.asm.gap == gap {
            return Ok(());
        }
        self.factored = false;
        if self.asm.gap != gap {
            self.op.assemble_into(gap, &mut self.asm);
        }
        let n = self.op.mesh().elements();
        self.chol.factorize(
            &self.asm.vertex.diag[1..n],
            &self.asm.vertex.upper[1..n - 1],
        )?;
        self.factored = true;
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
        let n = self.op.mesh().elements();
        let m = n - 1;
        let p = self.params;
        let dp = state.p_suction - state.p_cylinder;
        let delta_o = p.meniscus_jump(p.gap_at(state.gap, p.r_outer));
        let delta_i = if p.inner_meniscus {
            p.meniscus_jump(p.gap_at(state.gap, p.r_inner))
        } else {
            0.0
        };
        // Dirichlet values of the three fields at (port edge, rim) and the
        // scale of the unit-hdot load each carries.
        let bc = [(dp, 0.0, 0.0), (delta_i, delta_o, 0.0), (0.0, 0.0, 1.0)];
        let k_first = self.asm.vertex.upper[0];
        let k_last = self.asm.vertex.upper[n - 1];
        for (col, &(g0, gn, load)) in self.rhs.chunks_exact_mut(m).zip(&bc) {
            for (v, w) in col.iter_mut().zip(&self.asm.vertex_load[1..n]) {
                *v = -load * w;
            }
            col[0] -= k_first * g0;
            col[m - 1] -= k_last * gn;
        }
        self.chol.solve_in_place(&mut self.rhs, 3);
        let mut integral = [0.0; 3];
        for (k, &(g0, gn, load)) in bc.iter().enumerate() {
            let u = &mut self.vertex[k];
            u[0] = g0;
            u[n] = gn;
            u[1..n].copy_from_slice(&self.rhs[k * m..(k + 1) * m]);
            self.op.expand(&self.asm, u, load, &mut self.fields[k]);
            integral[k] = self.op.integrate_r(&self.fields[k]);
        }

        let two_pi = 2.0 * PI;
        out.f_gas = p.port_area() * dp + two_pi * integral[0];
        out.f_surface = two_pi * integral[1];
        let f_v_unit = two_pi * integral[2];
        out.damping = -f_v_unit;
        out.f_viscous = state.gap_rate * f_v_unit;
        out.f_film = out.f_gas + out.f_surface + out.f_viscous;
        out.delta_outer = delta_o;
        out.delta_inner = delta_i;

        let [gas, surf, visc] = &self.fields;
        out.pressure.clear();
        out.pressure.extend(
            gas.iter()
                .zip(surf)
                .zip(visc)
                .map(|((g, s), v)| state.p_cylinder + g + s + state.gap_rate * v),
        );
        // Exact boundary values (the sum above may round in the last bit).
        out.pressure[0] = state.p_suction + delta_i;
        let last = out.pressure.len() - 1;
        out.pressure[last] = state.p_cylinder + delta_o;
        (out.p_min, out.p_min_radius) = self.op.minimum(&out.pressure);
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
    fn thomas_and_cholesky_agree_to_round_off() {
        let params = representative()
            .meniscus(0.03, 20.0)
            .seat(Seat::Cone { angle_deg: 2.0 });
        for order in [ElementOrder::Linear, ElementOrder::Quadratic] {
            let base = FilmSettings::default().elements(300).order(order);
            let a = FilmSolver::new(params, base)
                .unwrap()
                .solve(&state(1e-3))
                .unwrap();
            let b = FilmSolver::new(params, base.linear_solver(LinearSolver::Thomas))
                .unwrap()
                .solve(&state(1e-3))
                .unwrap();
            assert!((a.f_film - b.f_film).abs() <= 1e-12 * a.f_film.abs());
            assert!((a.damping - b.damping).abs() <= 1e-12 * a.damping);
            // Two factorisations of one matrix differ by up to eps cond(K),
            // cond ~ N^2 = 1e5; measured 6e-15 relative.
            for (x, y) in a.pressure.iter().zip(&b.pressure) {
                assert!((x - y).abs() <= 1e-12 * x.abs(), "{x} vs {y}");
            }
        }
    }

    #[test]
    fn refactorises_only_when_the_gap_changes() {
        let mut s =
            FilmSolver::new(representative(), FilmSettings::default().elements(32)).unwrap();
        let a = s.solve(&state(1e-3)).unwrap();
        let b = s
            .solve(&FilmState {
                gap: 30e-6,
                ..state(1e-3)
            })
            .unwrap();
        let c = s.solve(&state(1e-3)).unwrap();
        assert_eq!(a, c);
        // damping scales as h^-3 for the flat seat
        let ratio = a.damping / b.damping;
        assert!((ratio - (30.0f64 / 25.4).powi(3)).abs() < 1e-12 * ratio);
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
