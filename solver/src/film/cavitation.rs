//! Cavitation in the film as a complementarity problem (docs/model.md, cavitation).
//!
//! At every interior node `p >= p_cav`, `theta_f <= 1` and
//! `(p - p_cav)(1 - theta_f) = 0`. With `w = p - p_cav` both models are the
//! bound-constrained QP of [`crate::film::qp`], `min 1/2 w^T K w + q^T w, w >= 0`,
//! whose multiplier `lambda = K w + q >= 0` is the flux defect of the
//! cavitated nodes:
//!
//! * `reynolds` (Swift–Stieber): `q = K p_cav 1 + (Dirichlet terms) + b`,
//!   `b = hdot w_i`, the squeeze load. `theta_f = 1` in the flux balance; the
//!   model does not conserve oil (the defect is `2 pi sum lambda`).
//! * `jfo` (Jakobsson–Floberg–Olsson / Elrod–Adams): `theta_f h` advanced
//!   in time ([`crate::film::jfo`]: variable-step BDF2, or implicit Euler)
//!   with the lumped volumes `V_i = integral r phi_i h dr`:
//!   `(K p)_i + a0 theta_i^{n+1} V_i^{n+1} + a1 m_i^n + a2 m_i^{n-1} = 0`
//!   (`m = theta V`), so `q = K p_cav 1 + (Dirichlet terms) + a0 V^{n+1} +
//!   a1 m^n + a2 m^{n-1}` and `theta^{n+1} = 1 - lambda / (a0 V^{n+1})`.
//!   The oil balance `a0 M^{n+1} + a1 M^n + a2 M^{n-1} = ` the boundary
//!   inflow `2 pi sum_D (K p)_D` holds to round-off (rows of `K` sum to
//!   zero), whatever the accuracy of the QP solve, because `theta` is
//!   recovered from the exact residual.
//!
//! Only P1 elements: their stiffness is an M-matrix, which makes the QP's
//! solution order-preserving and `theta_f >= 0`; the condensed P2 operator
//! has no such property.
//!
//! The Dirichlet term is written without cancellation: rows of the full `K`
//! sum to zero, so `(K p_cav 1 + K_ID p_D)_i = K_i0 (p_0 - p_cav) + K_iN
//! (p_N - p_cav)`, non-zero only next to the rims.

use std::f64::consts::PI;

use stiction_mesh::assembly::Tridiagonal;
use stiction_mesh::ElementOrder;

use crate::error::check;
use crate::film::jfo::{line_neighbours, JfoHistory, JfoScheme, StepWeights};
use crate::film::qp::{BoundQp, QpSettings, QpSolver};
use crate::film::step_cache::StepCache;
use crate::{FilmParams, FilmSettings, FilmSolver, FilmState, SolverError};

/// A film fraction below zero by more than this is a lost positivity, not
/// round-off of the QP's residual.
const THETA_ROUND_OFF: f64 = 1e-12;

/// The stiffness of a solve: the flat seat's reference one when a scale
/// is set (`CavitatingFilm::flat_k`), else the film's assembled one.
fn stiffness<'a>(
    flat_k: &'a Option<(f64, Tridiagonal)>,
    scale: Option<f64>,
    film: &'a FilmSolver,
) -> &'a Tridiagonal {
    match (flat_k, scale) {
        (Some((_, k)), Some(_)) => k,
        _ => &film.assembled().vertex,
    }
}

/// Cavitation model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CavitationModel {
    /// Full film, no cavitation (the linear solve of [`FilmSolver`]).
    #[default]
    None,
    /// Swift–Stieber, non-mass-conserving.
    Reynolds,
    /// Jakobsson–Floberg–Olsson, mass-conserving (second order in time
    /// with [`JfoScheme::Bdf2`]).
    Jfo,
}

impl CavitationModel {
    /// Name as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            CavitationModel::None => "none",
            CavitationModel::Reynolds => "reynolds",
            CavitationModel::Jfo => "jfo",
        }
    }
}

impl std::str::FromStr for CavitationModel {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "none" => Ok(CavitationModel::None),
            "reynolds" => Ok(CavitationModel::Reynolds),
            "jfo" => Ok(CavitationModel::Jfo),
            _ => Err(format!(
                "cavitation model must be none, reynolds or jfo, got {s:?}"
            )),
        }
    }
}

/// Result of a cavitating solve or step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CavitationSolution {
    /// Nodal pressure, Pa absolute (>= `p_cav` at every interior node).
    pub pressure: Vec<f64>,
    /// Film fraction at every node (1 at the rims; 1 throughout for `reynolds`).
    pub theta: Vec<f64>,
    /// `F_film = A_p (P_s - P_c) + integral 2 pi r (p - P_c) dr`, N: not
    /// separable into gas, surface and viscous parts once the film cavitates.
    pub f_film: f64,
    /// Minimum film pressure, Pa, and its radius, m.
    pub p_min: f64,
    pub p_min_radius: f64,
    /// Inner and outer edge of the cavitated zone, m (None: full film).
    pub cavity_inner: Option<f64>,
    pub cavity_outer: Option<f64>,
    /// Number of interior nodes at `p = p_cav` (reynolds) or `theta_f < 1` (jfo).
    pub cavitated_nodes: usize,
    /// QP iterations of this solve.
    pub qp_iterations: u32,
    /// A boundary pressure was below `p_cav` and was raised to it.
    pub dirichlet_raised: bool,
    /// Oil volume on the whole land, m^3: `2 pi sum theta_i V_i` over the
    /// interior nodes and the rims' half cells (flooded: `theta = 1`).
    pub oil_volume: f64,
    /// Its interior part, the one the boundary inflow balances, m^3.
    pub interior_oil_volume: f64,
    /// Boundary inflow `2 pi sum_D (K p)_D`, m^3/s.
    pub boundary_inflow: f64,
    /// `jfo`: the step's oil balance, `dt (a0 M^{n+1} + a1 M^n + a2 M^{n-1}
    /// - inflow)` with `M` the oil volume, m^3 (round-off).
    pub balance_error: f64,
    /// `jfo`: the order of the step (1 Euler, 2 BDF2; 0 for a quasi-static
    /// solve), and whether a BDF2 step left `theta_f < 0` and was taken
    /// again by Euler.
    pub step_order: u8,
    pub positivity_fallback: bool,
    /// Smallest film fraction of the interior nodes (1 for a full film).
    pub theta_min: f64,
}

/// The cavitating film: a P1 [`FilmSolver`] for the operator, a QP solver,
/// and (for `jfo`) the committed film state `(theta^n, V^n)`.
#[derive(Debug)]
pub struct CavitatingFilm {
    film: FilmSolver,
    p_cav: f64,
    qp: QpSolver,
    q: Vec<f64>,
    w: Vec<f64>,
    lambda: Vec<f64>,
    /// Lumped volumes at the current step's gap, all vertices.
    volume: Vec<f64>,
    /// The committed JFO contents and steps.
    history: JfoHistory,
    /// Workspaces of a step: its JFO contents and cavitated nodes.
    mass_pending: Vec<f64>,
    cavitated_pending: Vec<bool>,
    /// The two latest steps by length and state `(gap, p_s, p_c)`: a step
    /// asked again costs no second QP; the front one is committed.
    steps: StepCache<(f64, [f64; 3]), CavitationSolution>,
    /// A flat seat's stiffness at a reference gap, `(h_ref, K(h_ref))`:
    /// there `K(h) = s K(h_ref)` with `s = (h/h_ref)^3` exactly, and the
    /// QP `min 1/2 w' K w + q' w` has the minimiser of
    /// `min 1/2 w' K_ref w + (q/s)' w`, so the `jfo` steps solve with one matrix: no assembly,
    /// and the QP's factors serve every step whose active set repeats.
    flat_k: Option<(f64, Tridiagonal)>,
    /// The matrix of the current solve: `flat_k`'s, scaled by this (its
    /// `s`), or the assembled one (None).
    k_scale: Option<f64>,
}

impl CavitatingFilm {
    /// Builds the solver; `settings.order` must be P1.
    pub fn new(
        params: FilmParams,
        settings: FilmSettings,
        p_cav: f64,
        qp: QpSettings,
    ) -> Result<Self, SolverError> {
        check(
            "cavitation pressure p_cav (Pa)",
            p_cav,
            "finite and >= 0 (absolute)",
            |v| v >= 0.0,
        )?;
        if settings.order != ElementOrder::Linear {
            return Err(SolverError::Parameter {
                name: "element order with cavitation",
                requirement: "P1 (the M-matrix property of the cavitation QP; use --order p1)",
                value: 2.0,
            });
        }
        let film = FilmSolver::new(params, settings)?;
        let n = film.mesh().elements();
        let m = n - 1;
        Ok(Self {
            qp: QpSolver::new(qp, m)?,
            p_cav,
            q: vec![0.0; m],
            w: vec![0.0; m],
            lambda: vec![0.0; m],
            volume: vec![0.0; n + 1],
            history: JfoHistory::new(JfoScheme::default(), m),
            mass_pending: vec![0.0; m],
            cavitated_pending: vec![false; m],
            steps: StepCache::default(),
            flat_k: None,
            k_scale: None,
            film,
        })
    }

    /// The `jfo` film's time scheme (default BDF2); resets its history.
    pub fn with_scheme(mut self, scheme: JfoScheme) -> Self {
        self.history = JfoHistory::new(scheme, self.mass_pending.len());
        self.steps.clear();
        self
    }

    /// The underlying full-film solver (mesh, operator, parameters).
    pub fn film(&self) -> &FilmSolver {
        &self.film
    }

    /// Mutable access, for full-film solves on the same mesh.
    pub fn film_mut(&mut self) -> &mut FilmSolver {
        &mut self.film
    }

    /// The cavitation pressure, Pa.
    pub fn p_cav(&self) -> f64 {
        self.p_cav
    }

    /// Boundary values of the film at the port edge and the rim, raised to
    /// `p_cav` where below it; an error when both are below.
    fn boundary_values(&self, state: &FilmState) -> Result<(f64, f64, bool), SolverError> {
        let p = self.film.params();
        let p0 = state.p_suction
            + if p.inner_meniscus {
                p.meniscus_jump(p.gap_at(state.gap, p.r_inner))
            } else {
                0.0
            };
        let pn = state.p_cylinder + p.meniscus_jump(p.gap_at(state.gap, p.r_outer));
        if p0 < self.p_cav && pn < self.p_cav {
            return Err(SolverError::Parameter {
                name: "cavitation pressure p_cav (Pa)",
                requirement:
                    "at most one of the film's boundary pressures (port edge, rim) may lie below it",
                value: self.p_cav,
            });
        }
        Ok((
            p0.max(self.p_cav),
            pn.max(self.p_cav),
            p0 < self.p_cav || pn < self.p_cav,
        ))
    }

    /// The stiffness of the current solve (see `flat_k`): the reference
    /// one when `k_scale` is set, else the assembled one.
    fn k(&self) -> &Tridiagonal {
        stiffness(&self.flat_k, self.k_scale, &self.film)
    }

    /// Adds the Dirichlet terms to `q` (interior, length N-1).
    fn add_boundary_terms(&mut self, p0: f64, pn: f64) {
        let k = self.k();
        let n = k.order() - 1;
        let (first, last) = (k.upper[0], k.upper[n - 1]);
        self.q[0] += first * (p0 - self.p_cav);
        self.q[n - 2] += last * (pn - self.p_cav);
    }

    fn solve_qp(&mut self) -> Result<u32, SolverError> {
        // Field by field: the QP solver and `w` are borrowed mutably below.
        let k = stiffness(&self.flat_k, self.k_scale, &self.film);
        let n = k.order() - 1;
        let qp = BoundQp {
            diag: &k.diag[1..n],
            upper: &k.upper[1..n - 1],
            q: &self.q,
        };
        let info = self.qp.solve(&qp, &mut self.w)?;
        qp.multiplier(&self.w, &mut self.lambda);
        Ok(info.iterations)
    }

    /// Quasi-static `reynolds` solve at `state` (its `gap_rate` is the squeeze).
    pub fn solve_reynolds(&mut self, state: &FilmState) -> Result<CavitationSolution, SolverError> {
        state.validate()?;
        let (p0, pn, raised) = self.boundary_values(state)?;
        self.film.assemble(state.gap)?;
        self.k_scale = None;
        let n = self.q.len() + 1;
        for (q, w) in self
            .q
            .iter_mut()
            .zip(&self.film.assembled().vertex_load[1..n])
        {
            *q = state.gap_rate * w;
        }
        self.add_boundary_terms(p0, pn);
        let iterations = self.solve_qp()?;
        self.film
            .operator()
            .nodal_volume(state.gap, &mut self.volume);
        let mut sol = self.finish(state, p0, pn, raised, iterations);
        sol.interior_oil_volume = 2.0 * PI * self.volume[1..n].iter().sum::<f64>();
        sol.oil_volume = 2.0 * PI * self.volume.iter().sum::<f64>();
        // Cavitated: p = p_cav, exactly for the active-set solver, to the
        // interior-point tolerance for clarabel (measured agreement 1e-10).
        let wmax = self.w.iter().fold(0.0f64, |m, v| m.max(*v));
        let cav: Vec<bool> = self.w.iter().map(|&x| x <= 1e-9 * wmax).collect();
        self.set_cavity(&mut sol, &cav, Some(state.gap_rate));
        Ok(sol)
    }

    /// Sets the committed JFO state to a full film at `gap`, with no step
    /// before it.
    pub fn reset_full_film(&mut self, gap: f64) -> Result<(), SolverError> {
        check("film gap h (m)", gap, "finite and > 0", |v| v > 0.0)?;
        self.film.operator().nodal_volume(gap, &mut self.volume);
        let n = self.volume.len() - 1;
        self.history.reset(&self.volume[1..n]);
        self.steps.clear();
        self.qp.reset();
        Ok(())
    }

    /// One `jfo` step of length `dt` from the committed state to
    /// `state.gap` (the state's `gap_rate` is not used: the step sees the
    /// change of the lumped volumes), by the film's scheme: BDF2 once a
    /// step has been committed, Euler for the first and for a BDF2 step
    /// that would leave `theta_f < 0`. Call [`Self::commit`] to accept it;
    /// without that, the next step starts from the same state.
    pub fn step_jfo(
        &mut self,
        state: &FilmState,
        dt: f64,
    ) -> Result<&CavitationSolution, SolverError> {
        check("time step dt (s)", dt, "finite and > 0", |v| v > 0.0)?;
        state.validate()?;
        let key = (dt, [state.gap, state.p_suction, state.p_cylinder]);
        if self.steps.touch(&key) {
            return self.steps.front_solution().ok_or_else(|| {
                SolverError::Qp("the jfo film's step cache lost a step it holds".into())
            });
        }
        let sol = self.new_step(state, dt)?;
        Ok(self
            .steps
            .insert(key, sol, &self.mass_pending, &self.cavitated_pending))
    }

    /// The local error of the step [`Self::step_jfo`] takes to `state`
    /// in `dt` (Milne's estimate relative to the full film,
    /// [`crate::film::jfo`]) and the step's order; None while the history
    /// is too short for a predictor of the step's order. Computed here, not
    /// with every step: only the integrator's error check needs it, not its
    /// Newton iterations and Jacobian columns.
    pub fn step_error(
        &mut self,
        state: &FilmState,
        dt: f64,
    ) -> Result<Option<(f64, u8)>, SolverError> {
        let euler = self.step_jfo(state, dt)?.positivity_fallback;
        let w = self.history.weights(dt, euler);
        self.film
            .operator()
            .nodal_volume(state.gap, &mut self.volume);
        let Some((_, mass, cavitated)) = self.steps.front() else {
            return Ok(None);
        };
        let n = self.volume.len() - 1;
        let e = self.history.error(
            &w,
            mass,
            &self.volume[1..n],
            cavitated,
            line_neighbours(n - 1),
        );
        Ok(e.map(|e| (e, w.order)))
    }

    /// The step of [`Self::step_jfo`], not kept.
    fn new_step(&mut self, state: &FilmState, dt: f64) -> Result<CavitationSolution, SolverError> {
        let (p0, pn, raised) = self.boundary_values(state)?;
        if self.film.params().seat.is_flat() && self.flat_k.is_none() {
            let h_ref = state.gap;
            self.flat_k = Some((h_ref, self.film.assemble(h_ref)?.vertex.clone()));
        }
        self.k_scale = match &self.flat_k {
            Some((h_ref, _)) => Some((state.gap / h_ref).powi(3)),
            None => {
                self.film.assemble(state.gap)?;
                None
            }
        };
        self.film
            .operator()
            .nodal_volume(state.gap, &mut self.volume);
        let mut sol = self.step_with(state, self.history.weights(dt, false), (p0, pn, raised))?;
        if sol.theta_min < -THETA_ROUND_OFF {
            // BDF2 is not positivity-preserving; Euler is (M-matrix).
            sol = self.step_with(state, self.history.weights(dt, true), (p0, pn, raised))?;
            sol.positivity_fallback = true;
        }
        Ok(sol)
    }

    /// The step with weights `w` at the assembled gap and its volumes.
    fn step_with(
        &mut self,
        state: &FilmState,
        w: StepWeights,
        (p0, pn, raised): (f64, f64, bool),
    ) -> Result<CavitationSolution, SolverError> {
        let n = self.q.len() + 1;
        // With the reference stiffness the QP's load is divided by s, its
        // multiplier comes out divided by s.
        let s = self.k_scale.unwrap_or(1.0);
        for (i, q) in self.q.iter_mut().enumerate() {
            *q = (w.a[0] * self.volume[i + 1] + self.history.known_rate(&w, i)) / s;
        }
        self.add_boundary_terms(p0, pn);
        let iterations = self.solve_qp()?;
        if s != 1.0 {
            self.lambda.iter_mut().for_each(|l| *l *= s);
        }
        let mut sol = self.finish(state, p0, pn, raised, iterations);
        let (mut oil, mut theta_min) = (0.0, 1.0f64);
        for i in 1..n {
            let theta = 1.0 - self.lambda[i - 1] / (w.a[0] * self.volume[i]);
            sol.theta[i] = theta;
            theta_min = theta_min.min(theta);
            self.mass_pending[i - 1] = theta * self.volume[i];
            oil += self.mass_pending[i - 1];
        }
        sol.interior_oil_volume = 2.0 * PI * oil;
        sol.oil_volume = 2.0 * PI * (oil + self.volume[0] + self.volume[n]);
        sol.theta_min = theta_min;
        sol.step_order = w.order;
        sol.balance_error =
            w.dt * (2.0 * PI * (w.a[0] * oil + self.history.known_total(&w)) - sol.boundary_inflow);
        // Cavitated: film fraction below one by more than the solver noise.
        for (c, t) in self.cavitated_pending.iter_mut().zip(&sol.theta[1..n]) {
            *c = *t < 1.0 - 1e-9;
        }
        self.set_cavity(&mut sol, &self.cavitated_pending, None);
        Ok(sol)
    }

    /// Accepts the last [`Self::step_jfo`]: its film state becomes the
    /// committed one.
    pub fn commit(&mut self) {
        self.steps.commit_front(&mut self.history);
    }

    /// Oil volume of the committed JFO state's interior nodes (the
    /// balanced part; a solution's `oil_volume` adds the rims'), m^3.
    pub fn committed_oil_volume(&self) -> f64 {
        2.0 * PI * self.history.mass().iter().sum::<f64>()
    }

    /// Pressure, force, minimum and boundary inflow from the QP solution.
    fn finish(
        &self,
        state: &FilmState,
        p0: f64,
        pn: f64,
        raised: bool,
        iterations: u32,
    ) -> CavitationSolution {
        let k = self.k();
        let n = k.order() - 1;
        let mut pressure = vec![0.0; n + 1];
        pressure[0] = p0;
        pressure[n] = pn;
        for i in 1..n {
            pressure[i] = self.p_cav + self.w[i - 1];
        }
        let op = self.film.operator();
        let params = self.film.params();
        let f_film = params.port_area() * (state.p_suction - state.p_cylinder)
            + 2.0 * PI * op.integrate_r_shifted(&pressure, state.p_cylinder);
        let (p_min, p_min_radius) = op.minimum(&pressure);
        let inflow = 2.0
            * PI
            * self.k_scale.unwrap_or(1.0)
            * (k.row_times(0, &pressure) + k.row_times(n, &pressure));
        CavitationSolution {
            theta: vec![1.0; n + 1],
            pressure,
            f_film,
            p_min,
            p_min_radius,
            cavity_inner: None,
            cavity_outer: None,
            cavitated_nodes: 0,
            qp_iterations: iterations,
            dirichlet_raised: raised,
            oil_volume: 0.0,
            interior_oil_volume: 0.0,
            boundary_inflow: inflow,
            balance_error: 0.0,
            step_order: 0,
            positivity_fallback: false,
            theta_min: 1.0,
        }
    }

    /// Cavity edges from the cavitated interior nodes `cav`.
    ///
    /// `reynolds`: inside the cavity the flux vanishes, so the multiplier of
    /// a cavitated node is the whole squeeze load of its dual cell,
    /// `lambda_i = hdot w_i`, and at an edge node the fraction
    /// `f = lambda_i / (hdot w_i)` of the cell that is cavitated. The edge is
    /// placed that fraction into the cell (cells `[r_{i-1/2}, r_{i+1/2}]`,
    /// measured with the `r` weight), which resolves it below the mesh size.
    /// With `hdot <= 0` (no squeeze load), and for `jfo`, the edge is the
    /// midpoint between the last full-film and the first cavitated node.
    fn set_cavity(&self, sol: &mut CavitationSolution, cav: &[bool], squeeze: Option<f64>) {
        sol.cavitated_nodes = cav.iter().filter(|&&c| c).count();
        let (Some(first), Some(last)) = (cav.iter().position(|&c| c), cav.iter().rposition(|&c| c))
        else {
            return;
        };
        let r = self.film.mesh().nodes();
        let load = &self.film.assembled().vertex_load;
        // Interior index k is node k + 1.
        let (i1, i2) = (first + 1, last + 1);
        let fraction = |i: usize| -> Option<f64> {
            let rate = squeeze.filter(|v| *v > 0.0)?;
            Some((self.lambda[i - 1] / (rate * load[i])).clamp(0.0, 1.0))
        };
        // A point splitting the r-weighted cell [lo, hi] so that the part
        // toward `hi` carries the fraction f of its integral of r.
        let split = |lo: f64, hi: f64, f: f64| -> f64 {
            (hi * hi - f * (hi * hi - lo * lo)).max(0.0).sqrt()
        };
        let inner = match fraction(i1) {
            Some(f) => split(0.5 * (r[i1 - 1] + r[i1]), 0.5 * (r[i1] + r[i1 + 1]), f),
            None => 0.5 * (r[i1 - 1] + r[i1]),
        };
        let outer = match fraction(i2) {
            // Mirror: the cavitated part lies toward the inner end of the cell.
            Some(f) => {
                let (lo, hi) = (0.5 * (r[i2 - 1] + r[i2]), 0.5 * (r[i2] + r[i2 + 1]));
                (lo * lo + f * (hi * hi - lo * lo)).sqrt()
            }
            None => 0.5 * (r[i2] + r[i2 + 1]),
        };
        sol.cavity_inner = Some(inner);
        sol.cavity_outer = Some(outer);
    }
}
