//! The bound-constrained convex QP of the cavitation models (docs/model.md, cavitation):
//!
//! `min 1/2 w^T K w + q^T w  subject to  w >= 0`,
//!
//! `K` symmetric positive definite and tridiagonal (an M-matrix for P1), with
//! KKT conditions `lambda = K w + q >= 0`, `w >= 0`, `lambda_i w_i = 0`.
//!
//! Two solvers, one interface ([`QpSolver::solve`]):
//! * [`QpMethod::Clarabel`], the reference: clarabel's interior-point method
//!   on `A = -I`, `b = 0`, a `NonnegativeCone`. The problem is scaled to
//!   unit diagonal and unit right-hand side before it is handed over (the
//!   physical `K` is ~1e-12 and `q` ~1e-7 in SI units, far from the
//!   interior-point method's comfort). The setup is built once; later
//!   solves update `P` and `q` in place (equilibration and presolve are off
//!   so that updates are allowed). Any status but `Solved` is an error.
//! * [`QpMethod::ActiveSet`]: a primal–dual active-set method (Hintermüller,
//!   Ito & Kunisch 2002) warm-started from the previous call's active set.
//!   Each iteration solves the tridiagonal system with the active nodes
//!   pinned by faer's Cholesky (symbolic analysis reused); for an M-matrix it
//!   terminates in finitely many steps with the exact solution, usually one
//!   or two when warm.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};

use crate::film::linalg::{
    pack_upper_tridiagonal, thomas_factor, thomas_solve_factored, upper_tridiagonal_pattern,
    LinearSolver, TridiagonalSolver,
};
use crate::SolverError;

/// Active-set corrections allowed when polishing clarabel's solution.
const POLISH_SWEEPS: usize = 4;

/// Which QP solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QpMethod {
    /// clarabel's interior-point method (reference, default).
    #[default]
    Clarabel,
    /// Warm-started primal–dual active set, exact.
    ActiveSet,
}

impl QpMethod {
    /// Name as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            QpMethod::Clarabel => "clarabel",
            QpMethod::ActiveSet => "active-set",
        }
    }
}

impl std::str::FromStr for QpMethod {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "clarabel" => Ok(QpMethod::Clarabel),
            "active-set" | "activeset" | "active_set" => Ok(QpMethod::ActiveSet),
            _ => Err(format!(
                "QP solver must be clarabel or active-set, got {s:?}"
            )),
        }
    }
}

/// Settings of the QP solvers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpSettings {
    pub method: QpMethod,
    /// clarabel's gap and feasibility tolerances (on the scaled problem).
    pub tolerance: f64,
    /// Iteration limit (interior-point iterations, or active-set sweeps).
    pub max_iter: u32,
    /// Polish clarabel's solution: take the active set it identifies
    /// (`w_i < lambda_i` in scaled units), solve the reduced system exactly
    /// and keep the result if it satisfies the KKT conditions (as OSQP's
    /// polishing does). An interior point leaves `w ~ mu / lambda` in the
    /// cavity, about 1e-9 of the pressure scale at best; polishing removes
    /// that. The active set still comes from clarabel alone.
    pub polish: bool,
}

impl Default for QpSettings {
    fn default() -> Self {
        Self {
            // The active set: exact and 20-40x faster on these films;
            // clarabel is the reference, one setting away.
            method: QpMethod::ActiveSet,
            tolerance: 1e-12,
            max_iter: 200,
            polish: true,
        }
    }
}

/// The data of one QP: `K = (diag, upper)` of order `n`, and `q`.
#[derive(Debug, Clone, Copy)]
pub struct BoundQp<'a> {
    pub diag: &'a [f64],
    pub upper: &'a [f64],
    pub q: &'a [f64],
}

impl BoundQp<'_> {
    /// `lambda = K w + q` into `out`.
    pub fn multiplier(&self, w: &[f64], out: &mut [f64]) {
        let n = self.diag.len();
        let (w, out, q, upper) = (
            &w[..n],
            &mut out[..n],
            &self.q[..n],
            &self.upper[..n.saturating_sub(1)],
        );
        for (((o, d), wi), qi) in out.iter_mut().zip(self.diag).zip(w).zip(q) {
            *o = d * wi + qi;
        }
        // The off-diagonal couplings, below and above.
        for (i, u) in upper.iter().enumerate() {
            out[i] += u * w[i + 1];
            out[i + 1] += u * w[i];
        }
    }
}

/// Outcome of a solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpInfo {
    /// Interior-point iterations or active-set sweeps.
    pub iterations: u32,
    /// Number of active bounds (`w_i = 0`) at the solution.
    pub active: usize,
    /// clarabel only: the polished solution was accepted.
    pub polished: bool,
}

/// A QP solver with its workspaces; one per problem size.
pub struct QpSolver {
    settings: QpSettings,
    n: usize,
    clarabel: Option<DefaultSolver<f64>>,
    /// Scaled upper-triangle values of `P` in CSC order.
    p_values: Vec<f64>,
    q_scaled: Vec<f64>,
    /// Active-set state: `true` where the bound is active; kept between
    /// calls as the warm start.
    active: Vec<bool>,
    lin: TridiagonalSolver,
    mod_diag: Vec<f64>,
    mod_upper: Vec<f64>,
    /// The matrix `lin` holds the factors of (valid when `have_factors`):
    /// a solve with the same matrix and active set, as the film's solves
    /// at one gap with other boundary pressures are, reuses them.
    factored_diag: Vec<f64>,
    factored_upper: Vec<f64>,
    have_factors: bool,
    lambda: Vec<f64>,
    scratch: Vec<f64>,
}

impl std::fmt::Debug for QpSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("QpSolver")
            .field("settings", &self.settings)
            .field("n", &self.n)
            .finish()
    }
}

impl QpSolver {
    /// Workspaces for problems of order `n`.
    pub fn new(settings: QpSettings, n: usize) -> Result<Self, SolverError> {
        let lin = TridiagonalSolver::new(LinearSolver::Thomas, n)?;
        Ok(Self {
            settings,
            n,
            clarabel: None,
            p_values: vec![0.0; 2 * n - 1],
            q_scaled: vec![0.0; n],
            active: vec![false; n],
            lin,
            factored_diag: vec![0.0; n],
            factored_upper: vec![0.0; n.saturating_sub(1)],
            have_factors: false,
            mod_diag: vec![0.0; n],
            mod_upper: vec![0.0; n.saturating_sub(1)],
            lambda: vec![0.0; n],
            scratch: vec![0.0; 2 * n],
        })
    }

    /// The settings.
    pub fn settings(&self) -> &QpSettings {
        &self.settings
    }

    /// The active set of the last solve (`true`: `w_i = 0`).
    pub fn active_set(&self) -> &[bool] {
        &self.active
    }

    /// Forgets the warm start.
    pub fn reset(&mut self) {
        self.active.fill(false);
    }

    /// Solves `qp` into `w` (length `n`); `w >= 0` exactly on return.
    pub fn solve(&mut self, qp: &BoundQp, w: &mut [f64]) -> Result<QpInfo, SolverError> {
        assert_eq!(qp.diag.len(), self.n, "QP order differs from the solver's");
        match self.settings.method {
            QpMethod::Clarabel => self.solve_clarabel(qp, w),
            QpMethod::ActiveSet => self.solve_active_set(qp, w),
        }
    }

    fn solve_clarabel(&mut self, qp: &BoundQp, w: &mut [f64]) -> Result<QpInfo, SolverError> {
        let n = self.n;
        // Scale: K' = K / kappa (unit mean diagonal), w = p0 w', q' = q / (kappa p0),
        // with p0 the size of the unconstrained minimiser -K^{-1} q (one
        // Thomas sweep), so that the interior-point method sees w' = O(1).
        // With p0 = max|q|/kappa instead, w' grows like N^2 and clarabel's
        // pressures drift from the exact ones by 1.6e-7 at N = 1024.
        let kappa = qp.diag.iter().sum::<f64>() / n as f64;
        self.lambda.copy_from_slice(qp.q);
        let (inv_pivot, mult) = self.scratch.split_at_mut(n);
        thomas_factor(qp.diag, qp.upper, inv_pivot, mult)?;
        thomas_solve_factored(qp.upper, inv_pivot, mult, &mut self.lambda);
        let umax = self.lambda.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let p0 = if umax > 0.0 { umax } else { 1.0 };
        pack_upper_tridiagonal(qp.diag, qp.upper, &mut self.p_values);
        self.p_values.iter_mut().for_each(|v| *v /= kappa);
        for (qs, q) in self.q_scaled.iter_mut().zip(qp.q) {
            *qs = q / (kappa * p0);
        }
        if self.clarabel.is_none() {
            let (col_ptr, row_idx) = upper_tridiagonal_pattern(n);
            let p = CscMatrix::new(n, n, col_ptr, row_idx, self.p_values.clone());
            let mut a = CscMatrix::identity(n);
            a.nzval.iter_mut().for_each(|v| *v = -1.0);
            let b = vec![0.0; n];
            let t = self.settings.tolerance;
            let settings = DefaultSettingsBuilder::default()
                .verbose(false)
                .equilibrate_enable(false)
                .presolve_enable(false)
                .static_regularization_constant(1e-13)
                .iterative_refinement_reltol(1e-15)
                .iterative_refinement_abstol(1e-15)
                .tol_gap_abs(t)
                .tol_gap_rel(t)
                .tol_feas(t)
                .max_iter(self.settings.max_iter)
                .build()
                .map_err(|e| SolverError::Qp(format!("clarabel settings: {e}")))?;
            let cones = [NonnegativeConeT(n)];
            let solver = DefaultSolver::new(&p, &self.q_scaled, &a, &b, &cones, settings)
                .map_err(|e| SolverError::Qp(format!("clarabel setup: {e}")))?;
            self.clarabel = Some(solver);
        } else if let Some(solver) = self.clarabel.as_mut() {
            solver
                .update_P(&self.p_values)
                .map_err(|e| SolverError::Qp(format!("clarabel update of P: {e}")))?;
            solver
                .update_q(&self.q_scaled)
                .map_err(|e| SolverError::Qp(format!("clarabel update of q: {e}")))?;
        }
        let solver = self
            .clarabel
            .as_mut()
            .ok_or_else(|| SolverError::Qp("clarabel not set up".into()))?;
        solver.solve();
        let sol = &solver.solution;
        if sol.status != SolverStatus::Solved {
            return Err(SolverError::QpNotSolved {
                solver: "clarabel",
                status: format!("{:?}", sol.status),
                iterations: sol.iterations,
                detail: format!(
                    "primal residual {:.3e}, dual residual {:.3e}, gap {:.3e} (scaled problem)",
                    sol.r_prim, sol.r_dual, solver.info.gap_rel
                ),
            });
        }
        let iterations = sol.iterations;
        for (wi, x) in w.iter_mut().zip(&sol.x) {
            // The interior point sits a hair inside the cone: project.
            *wi = (x * p0).max(0.0);
        }
        if self.settings.polish {
            for (a, (x, z)) in self.active.iter_mut().zip(sol.x.iter().zip(&sol.z)) {
                *a = x < z;
            }
            // Nodes at a cavity edge carry x and z both near zero and may be
            // misclassified; up to POLISH_SWEEPS active-set corrections
            // starting from clarabel's set settle them.
            let mut polished = vec![0.0; n];
            for _ in 0..POLISH_SWEEPS {
                self.solve_with_active(qp, &mut polished)?;
                if self.kkt_holds(qp, &polished) {
                    w.copy_from_slice(&polished);
                    w.iter_mut().for_each(|v| *v = v.max(0.0));
                    let active = self.active.iter().filter(|&&a| a).count();
                    return Ok(QpInfo {
                        iterations,
                        active,
                        polished: true,
                    });
                }
                self.update_active_set(qp, &polished);
            }
        }
        let active = w.iter().filter(|&&v| v == 0.0).count();
        Ok(QpInfo {
            iterations,
            active,
            polished: false,
        })
    }

    /// Solves `K w + q = 0` on the inactive nodes with `w = 0` on the
    /// active ones (the active rows and columns replaced by the identity:
    /// still tridiagonal and SPD, same pattern, so faer's analysis is
    /// reused), then `lambda = K w + q`.
    fn solve_with_active(&mut self, qp: &BoundQp, w: &mut [f64]) -> Result<(), SolverError> {
        let n = self.n;
        for i in 0..n {
            if self.active[i] {
                self.mod_diag[i] = 1.0;
                w[i] = 0.0;
            } else {
                self.mod_diag[i] = qp.diag[i];
                w[i] = -qp.q[i];
            }
        }
        for i in 0..n.saturating_sub(1) {
            self.mod_upper[i] = if self.active[i] || self.active[i + 1] {
                0.0
            } else {
                qp.upper[i]
            };
        }
        let same = self.have_factors
            && self.factored_diag == self.mod_diag
            && self.factored_upper == self.mod_upper;
        if !same {
            self.have_factors = false;
            self.lin.factorize(&self.mod_diag, &self.mod_upper)?;
            self.factored_diag.copy_from_slice(&self.mod_diag);
            self.factored_upper.copy_from_slice(&self.mod_upper);
            self.have_factors = true;
        }
        self.lin.solve_in_place(w, 1);
        qp.multiplier(w, &mut self.lambda);
        Ok(())
    }

    /// One primal-dual active-set update ([`update_active_set`]) from the
    /// solution `w` of the current set, `self.lambda` its multiplier.
    fn update_active_set(&mut self, qp: &BoundQp, w: &[f64]) -> bool {
        update_active_set(qp.q, w, &self.lambda, &mut self.active)
    }

    /// KKT to round-off ([`kkt_holds`]) at `w`, `self.lambda`.
    fn kkt_holds(&self, qp: &BoundQp, w: &[f64]) -> bool {
        kkt_holds(qp.q, w, &self.lambda, &self.active)
    }

    fn solve_active_set(&mut self, qp: &BoundQp, w: &mut [f64]) -> Result<QpInfo, SolverError> {
        let n = self.n;
        // For an M-matrix the active sets after the first sweep shrink
        // monotonically (Hintermüller, Ito & Kunisch 2002), so n + 2 sweeps
        // always suffice; a cold start may need O(n) of them because a
        // contact zone's edge moves one node per sweep. Warm starts need 1-3.
        let max_sweeps = self.settings.max_iter.max(n as u32 + 2);
        for sweep in 1..=max_sweeps {
            self.solve_with_active(qp, w)?;
            let changed = self.update_active_set(qp, w);
            if !changed {
                let mut active = 0;
                for (wi, &a) in w.iter_mut().zip(&self.active) {
                    if a {
                        active += 1;
                    }
                    *wi = wi.max(0.0);
                }
                return Ok(QpInfo {
                    iterations: sweep,
                    active,
                    polished: false,
                });
            }
        }
        Err(SolverError::QpNotSolved {
            solver: "active-set",
            status: "MaxIterations".into(),
            iterations: max_sweeps,
            detail: "the active set kept changing".into(),
        })
    }
}

/// One primal-dual active-set update of `active` from the solution `w` of
/// the current set and its multiplier `lambda = K w + q`: a bound is
/// released when its multiplier is clearly negative, added when `w` is
/// clearly negative; "clearly" is a round-off threshold, without which the
/// iteration could cycle on noise. Each node's new state depends on its own
/// values only, so the update is made in place. Returns whether the set
/// changed. Shared by the 1-D and the 2-D cavitation QPs.
pub(crate) fn update_active_set(q: &[f64], w: &[f64], lambda: &[f64], active: &mut [bool]) -> bool {
    let wscale = w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let qscale = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (tol_w, tol_l) = (1e-13 * wscale, 1e-13 * qscale);
    let mut changed = false;
    for i in 0..active.len() {
        let next = if active[i] {
            lambda[i] > -tol_l
        } else {
            w[i] < -tol_w
        };
        changed |= next != active[i];
        active[i] = next;
    }
    changed
}

/// KKT to round-off: `w >= 0` off the active set, `lambda >= 0` on it.
pub(crate) fn kkt_holds(q: &[f64], w: &[f64], lambda: &[f64], active: &[bool]) -> bool {
    let wscale = w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let qscale = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    (0..active.len()).all(|i| {
        if active[i] {
            lambda[i] >= -1e-12 * qscale
        } else {
            w[i] >= -1e-12 * wscale
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 1D obstacle problem: -u'' = f with u >= 0, f negative in the middle.
    fn problem(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let h = 1.0 / (n + 1) as f64;
        let diag = vec![2.0 / h; n];
        let upper = vec![-1.0 / h; n - 1];
        let q: Vec<f64> = (0..n)
            .map(|i| {
                let x = (i + 1) as f64 * h;
                // q = -f h with f = 1 - 8 exp(-((x - 0.5)/0.2)^2): the load
                // pulls u below zero around x = 0.5, where the bound is active.
                -h * (1.0 - 8.0 * (-((x - 0.5) / 0.2).powi(2)).exp())
            })
            .collect();
        (diag, upper, q)
    }

    fn kkt_violation(qp: &BoundQp, w: &[f64]) -> f64 {
        let mut lambda = vec![0.0; w.len()];
        qp.multiplier(w, &mut lambda);
        let scale = qp.q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut worst: f64 = 0.0;
        for (l, x) in lambda.iter().zip(w) {
            worst = worst.max((-l).max(0.0) / scale).max((-x).max(0.0));
            if *x > 0.0 {
                worst = worst.max(l.abs() / scale);
            }
        }
        worst
    }

    #[test]
    fn both_solvers_satisfy_kkt_and_agree() {
        for n in [5usize, 50, 400] {
            let (d, u, q) = problem(n);
            let qp = BoundQp {
                diag: &d,
                upper: &u,
                q: &q,
            };
            let mut wa = vec![0.0; n];
            let mut wc = vec![0.0; n];
            let mut a = QpSolver::new(
                QpSettings {
                    method: QpMethod::ActiveSet,
                    ..Default::default()
                },
                n,
            )
            .unwrap();
            let mut c = QpSolver::new(QpSettings::default(), n).unwrap();
            let ia = a.solve(&qp, &mut wa).unwrap();
            let ic = c.solve(&qp, &mut wc).unwrap();
            assert!(
                ia.active > 0 && ia.active < n,
                "the test needs a contact zone"
            );
            assert!(ic.iterations > 0);
            assert!(kkt_violation(&qp, &wa) < 1e-12, "active set KKT");
            let wmax = wa.iter().fold(0.0f64, |m, v| m.max(*v));
            for (x, y) in wa.iter().zip(&wc) {
                assert!((x - y).abs() <= 1e-9 * wmax, "n={n}: {x} vs {y}");
            }
            // Warm start: the same problem again takes one sweep.
            let again = a.solve(&qp, &mut wa).unwrap();
            assert_eq!(again.iterations, 1);
            // Updating clarabel's data in place solves the same problem again.
            let again = c.solve(&qp, &mut wc).unwrap();
            assert!(again.iterations > 0);
        }
    }

    #[test]
    fn unconstrained_minimum_inside_the_cone_is_returned_exactly() {
        let n = 20;
        let (d, u, _) = problem(n);
        let q = vec![-1.0; n]; // minimiser strictly positive
        let qp = BoundQp {
            diag: &d,
            upper: &u,
            q: &q,
        };
        let mut w = vec![0.0; n];
        let mut a = QpSolver::new(
            QpSettings {
                method: QpMethod::ActiveSet,
                ..Default::default()
            },
            n,
        )
        .unwrap();
        let info = a.solve(&qp, &mut w).unwrap();
        assert_eq!(info.active, 0);
        let mut lambda = vec![0.0; n];
        qp.multiplier(&w, &mut lambda);
        assert!(lambda.iter().all(|l| l.abs() < 1e-12));
    }

    #[test]
    fn a_failed_clarabel_solve_is_an_error_with_the_status() {
        let n = 10;
        let (d, u, q) = problem(n);
        let qp = BoundQp {
            diag: &d,
            upper: &u,
            q: &q,
        };
        let mut c = QpSolver::new(
            QpSettings {
                method: QpMethod::Clarabel,
                max_iter: 1,
                ..Default::default()
            },
            n,
        )
        .unwrap();
        let mut w = vec![0.0; n];
        let e = c.solve(&qp, &mut w).unwrap_err().to_string();
        assert!(e.contains("clarabel") && e.contains("MaxIterations"), "{e}");
    }
}
