//! The `reynolds` cavitation model on the 2-D film: with `w = p - p_cav` at
//! the unknowns, the bound-constrained convex QP
//!
//! `min 1/2 w^T K w + q^T w  subject to  w >= 0`,  `q = K (p_cav 1) - f`,
//!
//! `f = -K_ID p_D - b(rates)` the full film's right-hand side, so that
//! `lambda = K w + q = K p - f >= 0` on the cavity and `w > 0` elsewhere.
//! The Dirichlet pressures are floored at `p_cav`.
//!
//! Two solvers:
//! * [`QpMethod::Clarabel`] (reference): clarabel's interior point on the
//!   problem scaled to unit mean diagonal and an O(1) solution, then up to
//!   four active-set corrections from its active set; any status but
//!   `Solved` is an error.
//! * [`QpMethod::ActiveSet`]: the primal–dual active set, warm-started
//!   from the previous solve's set. The pinned rows and columns become the
//!   identity: same pattern, so every sweep reuses the symbolic
//!   factorisation. Q1 on stretched polar cells is not an M-matrix (the
//!   coupling along `phi` turns positive above an aspect ratio of sqrt 2),
//!   so finite termination is not guaranteed: a sweep cap turns a cycling
//!   set into an error, never a wrong pressure.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};

use super::{Film2dSolver, Pose};
use crate::film::qp::{kkt_holds, update_active_set, QpMethod};
use crate::SolverError;

/// A cavitating solve at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Cavitating2dSolution {
    /// Nodal pressures, Pa (`>= p_cav`).
    pub pressure: Vec<f64>,
    pub force: f64,
    pub moment_x: f64,
    pub moment_y: f64,
    pub p_min: f64,
    /// Lumped nodal area of the nodes at `p_cav` over the land area.
    pub cavitated_area_fraction: f64,
    /// Interior-point iterations (clarabel) or sweeps (active set).
    pub qp_iterations: u32,
}

/// Active-set corrections after clarabel.
const POLISH_SWEEPS: usize = 4;

impl Film2dSolver {
    /// `y = K x` with `K` stored as its upper triangle.
    pub(super) fn k_times(&self, x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for c in 0..self.n {
            for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                let (r, v) = (self.row_idx[k], self.values[k]);
                y[r] += v * x[c];
                if r != c {
                    y[c] += v * x[r];
                }
            }
        }
    }

    /// Factorises `K` with the rows and columns of `active` replaced by the
    /// identity and solves for `rhs` in place.
    fn solve_pinned(&mut self, active: &[bool], rhs: &mut [f64]) -> Result<(), SolverError> {
        self.factorize(Some(active))?;
        self.solve_factored(rhs, 1);
        Ok(())
    }

    /// One sweep: `w` on the free nodes from `K w + q = 0`, 0 on the active
    /// ones; then `lambda = K w + q`.
    fn sweep(
        &mut self,
        q: &[f64],
        active: &[bool],
        w: &mut [f64],
        lambda: &mut [f64],
    ) -> Result<(), SolverError> {
        for i in 0..self.n {
            w[i] = if active[i] { 0.0 } else { -q[i] };
        }
        self.solve_pinned(active, w)?;
        self.k_times(w, lambda);
        lambda.iter_mut().zip(q).for_each(|(l, q)| *l += q);
        Ok(())
    }

    /// Active-set sweeps from `active` until the set settles.
    pub(super) fn active_set(
        &mut self,
        q: &[f64],
        active: &mut [bool],
        w: &mut [f64],
        max_sweeps: u32,
    ) -> Result<u32, SolverError> {
        let mut lambda = vec![0.0; self.n];
        for sweep in 1..=max_sweeps {
            self.sweep(q, active, w, &mut lambda)?;
            if !update_active_set(q, w, &lambda, active) {
                w.iter_mut().for_each(|v| *v = v.max(0.0));
                return Ok(sweep);
            }
        }
        Err(SolverError::QpNotSolved {
            solver: "active-set",
            status: "MaxIterations".into(),
            iterations: max_sweeps,
            detail: "the active set kept changing (the 2-D Q1 stiffness is not an M-matrix); use --qp clarabel".into(),
        })
    }

    /// clarabel on the scaled problem, polished by active-set sweeps.
    pub(super) fn clarabel(
        &mut self,
        q: &[f64],
        active: &mut [bool],
        w: &mut [f64],
    ) -> Result<u32, SolverError> {
        let n = self.n;
        // Scale as the 1-D QP: K' = K/kappa (unit mean diagonal) and
        // w = p0 w', p0 the size of the unconstrained minimiser.
        let mut kappa = 0.0;
        for c in 0..n {
            let last = self.col_ptr[c + 1] - 1;
            kappa += self.values[last];
        }
        kappa /= n as f64;
        let mut u: Vec<f64> = q.iter().map(|v| -v).collect();
        self.solve_pinned(&vec![false; n], &mut u)?;
        let umax = u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let p0 = if umax > 0.0 { umax } else { 1.0 };
        let p = CscMatrix::new(
            n,
            n,
            self.col_ptr.clone(),
            self.row_idx.clone(),
            self.values.iter().map(|v| v / kappa).collect(),
        );
        let qs: Vec<f64> = q.iter().map(|v| v / (kappa * p0)).collect();
        let mut a = CscMatrix::identity(n);
        a.nzval.iter_mut().for_each(|v| *v = -1.0);
        let t = 1e-10;
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .equilibrate_enable(false)
            .presolve_enable(false)
            .tol_gap_abs(t)
            .tol_gap_rel(t)
            .tol_feas(t)
            .max_iter(200)
            .build()
            .map_err(|e| SolverError::Qp(format!("clarabel settings: {e}")))?;
        let mut solver =
            DefaultSolver::new(&p, &qs, &a, &vec![0.0; n], &[NonnegativeConeT(n)], settings)
                .map_err(|e| SolverError::Qp(format!("clarabel setup: {e}")))?;
        solver.solve();
        let sol = &solver.solution;
        if sol.status != SolverStatus::Solved {
            return Err(SolverError::QpNotSolved {
                solver: "clarabel",
                status: format!("{:?}", sol.status),
                iterations: sol.iterations,
                detail: format!(
                    "primal residual {:.3e}, dual residual {:.3e}",
                    sol.r_prim, sol.r_dual
                ),
            });
        }
        let iterations = sol.iterations;
        for (i, (x, z)) in sol.x.iter().zip(&sol.z).enumerate() {
            w[i] = (x * p0).max(0.0);
            active[i] = x < z;
        }
        // Cavity-edge nodes carry x and z both near zero: settle them.
        let mut polished = vec![0.0; n];
        let mut lambda = vec![0.0; n];
        for _ in 0..POLISH_SWEEPS {
            self.sweep(q, active, &mut polished, &mut lambda)?;
            if kkt_holds(q, &polished, &lambda, active) {
                for (wi, p) in w.iter_mut().zip(&polished) {
                    *wi = p.max(0.0);
                }
                break;
            }
            update_active_set(q, &polished, &lambda, active);
        }
        Ok(iterations)
    }

    /// The `reynolds` film of the assembled matrix with the right-hand
    /// side `f` (the lift and the squeeze terms): the QP `q = K (p_cav 1) -
    /// f` by `method`, warm-started from `active`; the nodal pressures (the
    /// boundary's floored at `p_cav`), the cavitated area (m^2) and the QP's
    /// iterations.
    pub(super) fn cavitating_pressure(
        &mut self,
        f: &[f64],
        p_cav: f64,
        method: QpMethod,
        active: &mut Vec<bool>,
    ) -> Result<(Vec<f64>, f64, u32), SolverError> {
        let n = self.n;
        let mut q = vec![0.0; n];
        self.k_times(&vec![p_cav; n], &mut q);
        q.iter_mut().zip(f).for_each(|(q, f)| *q -= f);
        active.resize(n, false);
        let mut w = vec![0.0; n];
        let qp_iterations = match method {
            QpMethod::ActiveSet => self.active_set(&q, active, &mut w, n as u32 + 2)?,
            QpMethod::Clarabel => self.clarabel(&q, active, &mut w)?,
        };
        let n_phi = self.mesh.n_phi();
        let nodes = self.mesh.nodes();
        let mut pressure = vec![0.0; nodes];
        let mut cavitated_area = 0.0;
        let wmax = w.iter().fold(0.0f64, |m, v| m.max(*v));
        for node in 0..nodes {
            let ring = node / n_phi;
            if ring == 0 || ring == self.mesh.n_r() {
                pressure[node] = self.bc_of(node).max(p_cav);
            } else {
                let wi = w[node - n_phi];
                pressure[node] = p_cav + wi;
                if wi <= 1e-9 * wmax {
                    cavitated_area += self.load[0][node];
                }
            }
        }
        Ok((pressure, cavitated_area, qp_iterations))
    }

    /// The `reynolds` cavitating film at `pose` with cavitation pressure
    /// `p_cav` (Pa), by `method`. `active` carries the active set from one
    /// call to the next (resize to the unknowns; false = full film start).
    pub fn solve_reynolds(
        &mut self,
        pose: &Pose,
        p_cav: f64,
        method: QpMethod,
        active: &mut Vec<bool>,
    ) -> Result<Cavitating2dSolution, SolverError> {
        super::check_p_cav(p_cav)?;
        pose.validate(self.params.r_outer)?;
        self.bc_floor = p_cav;
        self.assemble(pose);
        self.bc_floor = f64::NEG_INFINITY;
        let n = self.n;
        // f = lift + sum rate_k (-b_k); q = K (p_cav 1) - f.
        let rates = [pose.gap_rate, pose.tilt_rate_x, pose.tilt_rate_y];
        let mut f = self.rhs[..n].to_vec();
        for k in 0..3 {
            for i in 0..n {
                f[i] += rates[k] * self.rhs[(k + 1) * n + i];
            }
        }
        let (pressure, cavitated_area, qp_iterations) =
            self.cavitating_pressure(&f, p_cav, method, active)?;
        let land: f64 = self.load[0].iter().sum();
        let loads: Vec<f64> = (0..3)
            .map(|k| {
                self.load[k]
                    .iter()
                    .zip(&pressure)
                    .map(|(g, p)| g * (p - pose.p_cylinder))
                    .sum::<f64>()
            })
            .collect();
        let gas = self.params.port_area() * (pose.p_suction - pose.p_cylinder);
        Ok(Cavitating2dSolution {
            p_min: pressure.iter().copied().fold(f64::INFINITY, f64::min),
            pressure,
            force: gas + loads[0],
            moment_x: loads[1],
            moment_y: loads[2],
            cavitated_area_fraction: cavitated_area / land,
            qp_iterations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film2d::{Film2dParams, Film2dSettings};
    use crate::{CavitatingFilm, FilmParams, FilmSettings, FilmState, QpSettings};

    fn params() -> Film2dParams {
        Film2dParams::default()
    }

    fn opening(tilt_x: f64) -> Pose {
        Pose {
            gap: 25.4e-6,
            tilt_x,
            gap_rate: 5e-3,
            p_suction: 2e5,
            p_cylinder: 2e5,
            ..Default::default()
        }
    }

    /// A level valve: the 2-D cavity is the 1-D one on every ray.
    #[test]
    fn level_cavity_equals_the_one_dimensional_solution() {
        let mut s2 = Film2dSolver::new(
            params(),
            Film2dSettings {
                n_r: 40,
                n_phi: 16,
                ..Default::default()
            },
        )
        .unwrap();
        let mut active = Vec::new();
        let sol2 = s2
            .solve_reynolds(&opening(0.0), 30e3, QpMethod::ActiveSet, &mut active)
            .unwrap();
        let mut s1 = CavitatingFilm::new(
            FilmParams::new(7e-3, 8.4e-3, 0.38),
            FilmSettings::default().elements(40),
            30e3,
            QpSettings {
                method: QpMethod::ActiveSet,
                ..Default::default()
            },
        )
        .unwrap();
        let sol1 = s1
            .solve_reynolds(&FilmState {
                gap: 25.4e-6,
                gap_rate: 5e-3,
                p_suction: 2e5,
                p_cylinder: 2e5,
            })
            .unwrap();
        assert!(sol1.cavitated_nodes > 0, "the case must cavitate");
        for (i, p1) in sol1.pressure.iter().enumerate() {
            for j in 0..16 {
                let p2 = sol2.pressure[i * 16 + j];
                assert!((p2 - p1).abs() < 1e-9 * 2e5, "ring {i}: {p2} vs {p1}");
            }
        }
        assert!((sol2.force / sol1.f_film - 1.0).abs() < 1e-9);
        assert!(sol2.cavitated_area_fraction > 0.0 && sol2.p_min == 30e3);
    }

    /// Tilted: clarabel and the active set agree to 1e-9 of the pressure
    /// scale; the cavity sits on the thin side; warm starts take few sweeps.
    #[test]
    fn clarabel_and_the_active_set_agree_on_a_tilted_cavity() {
        let mut s = Film2dSolver::new(
            params(),
            Film2dSettings {
                n_r: 16,
                n_phi: 64,
                ..Default::default()
            },
        )
        .unwrap();
        let pose = opening(1e-3);
        let (mut a1, mut a2) = (Vec::new(), Vec::new());
        let c = s
            .solve_reynolds(&pose, 30e3, QpMethod::Clarabel, &mut a1)
            .unwrap();
        let a = s
            .solve_reynolds(&pose, 30e3, QpMethod::ActiveSet, &mut a2)
            .unwrap();
        let scale = 2e5 - 30e3;
        let worst = c
            .pressure
            .iter()
            .zip(&a.pressure)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9 * scale, "{worst:e}");
        assert!(c.cavitated_area_fraction > 0.0 && c.cavitated_area_fraction < 0.5);
        assert_eq!(c.cavitated_area_fraction, a.cavitated_area_fraction);
        // Thin side at -x: the cavity pulls the moment the same way.
        assert!(a.moment_x > 0.0);
        let warm = s
            .solve_reynolds(&opening(1.02e-3), 30e3, QpMethod::ActiveSet, &mut a2)
            .unwrap();
        assert!(warm.qp_iterations <= 4, "{}", warm.qp_iterations);
    }
}
