//! Radau IIA of order 5 (Hairer & Wanner, Solving ODEs II, IV.8; their
//! code RADAU5), for the stiff film phase.
//!
//! Three collocation stages at `c = ((4 - sqrt 6)/10, (4 + sqrt 6)/10, 1)`;
//! with `Z_i = Y_i - y_n` the stage equations are
//! `Z = h (A ⊗ I) F(Z)`, `F_i = f(t_n + c_i h, y_n + Z_i)`, and
//! `y_{n+1} = y_n + Z_3` (stiffly accurate, L-stable, order 5).
//!
//! * Newton: simplified, on the full `3n x 3n` matrix `I - h (A ⊗ J)` (the
//!   stroke's systems have two to five components, so the direct LU is as
//!   cheap as RADAU5's complex transformation and simpler). The Jacobian is
//!   kept across steps and refreshed only when the contraction rate of the
//!   last Newton iteration exceeds `jacobian_refresh_rate`, after a rejected
//!   step or on request; the LU is kept while `h` changes by less than 20 %
//!   upward (then the step is held). Systems whose Jacobian depends on the
//!   stage time (the `jfo` film) get one Jacobian per stage.
//! * Convergence: the rate `theta = ||dZ_k|| / ||dZ_{k-1}||`; stop when
//!   `theta/(1 - theta) ||dZ_k|| <= kappa` with
//!   `kappa = min(0.03, sqrt(rtol))`, give up (halve `h`) when the
//!   predicted final increment exceeds `kappa` or `theta >= 0.99`.
//! * Error estimate (RADAU5's, of order 3 in the local error `h^4`):
//!   `err = (gamma/h I - J)^{-1} (f(t_n, y_n) + (d_1 Z_1 + d_2 Z_2 + d_3 Z_3)/h)`,
//!   refined once through `f(t_n, y_n + err)` after a rejection or on the
//!   first step, where stiff components would otherwise inflate it.
//! * Step size: `h_new = h fac err^(-1/4)` with the Newton-dependent safety
//!   factor of RADAU5 and Gustafsson's predictive controller.
//! * Dense output: the collocation polynomial through `(0, y_n)` and
//!   `(c_i, y_n + Z_i)`, of degree 3; it also gives the Newton start of the
//!   next step by extrapolation.

use nalgebra::{DMatrix, DVector, LU};

use super::{
    initial_step, jacobian, step_error, IntegratorStats, Method, OdeSystem, StepSettings, Stepper,
};
use crate::SolverError;

const SQ6: f64 = 2.449_489_742_783_178;
const C: [f64; 3] = [(4.0 - SQ6) / 10.0, (4.0 + SQ6) / 10.0, 1.0];
const A: [[f64; 3]; 3] = [
    [
        (88.0 - 7.0 * SQ6) / 360.0,
        (296.0 - 169.0 * SQ6) / 1800.0,
        (-2.0 + 3.0 * SQ6) / 225.0,
    ],
    [
        (296.0 + 169.0 * SQ6) / 1800.0,
        (88.0 + 7.0 * SQ6) / 360.0,
        (-2.0 - 3.0 * SQ6) / 225.0,
    ],
    [(16.0 - SQ6) / 36.0, (16.0 + SQ6) / 36.0, 1.0 / 9.0],
];
/// Weights of the embedded estimate.
const D: [f64; 3] = [
    -(13.0 + 7.0 * SQ6) / 3.0,
    (-13.0 + 7.0 * SQ6) / 3.0,
    -1.0 / 3.0,
];
/// Maximum Newton iterations per step.
const MAX_NEWTON: usize = 7;
const SAFETY: f64 = 0.9;
/// The largest reduction of a step after a second rejection in a row
/// (RADAU5's own after one: 8).
const MAX_REDUCTION: f64 = 20.0;

type DynLu = LU<f64, nalgebra::Dyn, nalgebra::Dyn>;

/// The real eigenvalue of `A^{-1}`, `gamma = 30 / (6 + 81^(1/3) - 9^(1/3))`.
fn gamma() -> f64 {
    30.0 / (6.0 + 81f64.cbrt() - 9f64.cbrt())
}

/// The Radau IIA(5) stepper and its workspaces.
pub struct Radau5 {
    settings: StepSettings,
    stats: IntegratorStats,
    /// Refresh the Jacobian after an accepted step whose Newton contraction
    /// rate exceeded this (RADAU5's THET).
    pub jacobian_refresh_rate: f64,
    n: usize,
    t: f64,
    y: Vec<f64>,
    f0: Vec<f64>,
    t_prev: f64,
    y_prev: Vec<f64>,
    /// The end of a trial step (for the system's own error check).
    y_trial: Vec<f64>,
    h_prev: f64,
    /// Stage increments of the last accepted step (dense output).
    z_acc: [Vec<f64>; 3],
    /// Next step size.
    h: f64,
    /// Jacobians (one, or one per stage), row-major.
    jac: [Vec<f64>; 3],
    jac_fresh: bool,
    need_jacobian: bool,
    /// LU of `I - h (A ⊗ J)` and of `gamma/h I - J`, with the `h` they hold.
    lu: Option<(f64, DynLu, DynLu)>,
    faccon: f64,
    theta: f64,
    first: bool,
    rejected_last: bool,
    have_history: bool,
    h_acc: f64,
    err_acc: f64,
    /// The step and error of the last rejection by the error test, while
    /// the step has not yet been taken.
    rejected_at: Option<(f64, f64)>,
}

impl Radau5 {
    pub fn new(n: usize, settings: StepSettings) -> Self {
        let v = || vec![0.0; n];
        Self {
            settings,
            stats: IntegratorStats::default(),
            jacobian_refresh_rate: 0.01,
            n,
            t: 0.0,
            y: v(),
            f0: v(),
            t_prev: 0.0,
            y_prev: v(),
            y_trial: v(),
            h_prev: 0.0,
            z_acc: [v(), v(), v()],
            h: 0.0,
            jac: [vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]],
            jac_fresh: false,
            need_jacobian: true,
            lu: None,
            faccon: 1.0,
            theta: 1.0,
            first: true,
            rejected_last: false,
            have_history: false,
            h_acc: 0.0,
            err_acc: 0.0,
            rejected_at: None,
        }
    }

    fn kappa(&self) -> f64 {
        0.03f64.min(self.settings.tolerances.rtol.sqrt())
    }

    /// The collocation polynomial of the last accepted step at `s = (t - t_prev)/h_prev`,
    /// as an increment over `y_prev`, component `i`.
    fn poly(&self, s: f64, i: usize) -> f64 {
        let mut u = 0.0;
        for k in 0..3 {
            // Lagrange basis on {0, c1, c2, 1} for node c_k, vanishing at 0.
            let mut l = s / C[k];
            for j in 0..3 {
                if j != k {
                    l *= (s - C[j]) / (C[k] - C[j]);
                }
            }
            u += self.z_acc[k][i] * l;
        }
        u
    }

    fn refresh_jacobian(&mut self, sys: &mut dyn OdeSystem, h: f64) -> Result<(), SolverError> {
        let tol = self.settings.tolerances.clone();
        if sys.jacobian_depends_on_stage_time() {
            let mut f = vec![0.0; self.n];
            for k in 0..3 {
                let tk = self.t + C[k] * h;
                sys.rhs(tk, &self.y, &mut f)?;
                self.stats.rhs_evaluations += 1;
                let mut jac = std::mem::take(&mut self.jac[k]);
                jacobian(sys, tk, &self.y, &f, &tol, &mut jac, &mut self.stats)?;
                self.jac[k] = jac;
            }
        } else {
            let mut jac = std::mem::take(&mut self.jac[0]);
            let f0 = self.f0.clone();
            jacobian(sys, self.t, &self.y, &f0, &tol, &mut jac, &mut self.stats)?;
            self.jac[1].copy_from_slice(&jac);
            self.jac[2].copy_from_slice(&jac);
            self.jac[0] = jac;
        }
        self.jac_fresh = true;
        self.need_jacobian = false;
        self.lu = None;
        Ok(())
    }

    /// LU of `I - h (A ⊗ J)` (block (i, j) = `delta_ij I - h a_ij J_j`) and
    /// of the estimate's `gamma/h I - J`.
    fn factor(&mut self, h: f64) -> Result<(), SolverError> {
        let n = self.n;
        let mut m = DMatrix::<f64>::zeros(3 * n, 3 * n);
        for bi in 0..3 {
            for bj in 0..3 {
                let jac = &self.jac[bj];
                for r in 0..n {
                    for c in 0..n {
                        let mut v = -h * A[bi][bj] * jac[r * n + c];
                        if bi == bj && r == c {
                            v += 1.0;
                        }
                        m[(bi * n + r, bj * n + c)] = v;
                    }
                }
            }
        }
        let g = gamma() / h;
        let mut e = DMatrix::<f64>::zeros(n, n);
        for r in 0..n {
            for c in 0..n {
                e[(r, c)] = -self.jac[2][r * n + c];
            }
            e[(r, r)] += g;
        }
        let (lu_m, lu_e) = (m.lu(), e.lu());
        if !lu_m.is_invertible() || !lu_e.is_invertible() {
            return Err(step_error(
                self.t,
                format!("the Radau IIA Newton matrix is singular at step {h:e} s"),
            ));
        }
        self.lu = Some((h, lu_m, lu_e));
        self.stats.factorizations += 1;
        Ok(())
    }

    /// Stage derivatives `F_k = f(t + c_k h, y + Z_k)` into `fz`.
    fn stage_rhs(
        &mut self,
        sys: &mut dyn OdeSystem,
        h: f64,
        z: &[Vec<f64>; 3],
        fz: &mut [Vec<f64>; 3],
    ) -> Result<(), SolverError> {
        let mut yk = vec![0.0; self.n];
        for k in 0..3 {
            for i in 0..self.n {
                yk[i] = self.y[i] + z[k][i];
            }
            sys.rhs(self.t + C[k] * h, &yk, &mut fz[k])?;
            self.stats.rhs_evaluations += 1;
        }
        Ok(())
    }

    /// The simplified Newton iteration for the stages. `Ok(None)`: no
    /// convergence (with a suggested step factor); `Ok(Some(iterations))`.
    fn newton(
        &mut self,
        sys: &mut dyn OdeSystem,
        h: f64,
        z: &mut [Vec<f64>; 3],
    ) -> Result<Result<usize, f64>, SolverError> {
        let n = self.n;
        let tol = &self.settings.tolerances;
        let scale: Vec<f64> = (0..n)
            .map(|i| tol.atol[i] + tol.rtol * self.y[i].abs())
            .collect();
        let kappa = self.kappa();
        let mut fz = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let mut rhs = DVector::<f64>::zeros(3 * n);
        self.faccon = self.faccon.max(f64::EPSILON).powf(0.8);
        self.theta = self.jacobian_refresh_rate.abs();
        let (mut dyno_old, mut thq_old) = (0.0, 0.0);
        for it in 1..=MAX_NEWTON {
            self.stage_rhs(sys, h, z, &mut fz)?;
            for bi in 0..3 {
                for r in 0..n {
                    let mut v = -z[bi][r];
                    for bj in 0..3 {
                        v += h * A[bi][bj] * fz[bj][r];
                    }
                    rhs[bi * n + r] = v;
                }
            }
            let Some((_, lu, _)) = self.lu.as_ref() else {
                return Err(step_error(self.t, "no Newton matrix".into()));
            };
            if !lu.solve_mut(&mut rhs) {
                return Ok(Err(0.5));
            }
            self.stats.newton_iterations += 1;
            let mut s = 0.0;
            for bi in 0..3 {
                for r in 0..n {
                    s += (rhs[bi * n + r] / scale[r]).powi(2);
                }
            }
            let dyno = (s / (3 * n) as f64).sqrt();
            if !dyno.is_finite() {
                return Ok(Err(0.5));
            }
            if it > 1 && it < MAX_NEWTON {
                let thq = dyno / dyno_old;
                self.theta = if it == 2 { thq } else { (thq * thq_old).sqrt() };
                thq_old = thq;
                if self.theta < 0.99 {
                    self.faccon = self.theta / (1.0 - self.theta);
                    let predicted =
                        self.faccon * dyno * self.theta.powi((MAX_NEWTON - 1 - it) as i32) / kappa;
                    if predicted >= 1.0 {
                        let q = predicted.clamp(1e-4, 20.0);
                        return Ok(Err(
                            0.8 * q.powf(-1.0 / (4.0 + (MAX_NEWTON - 1 - it) as f64))
                        ));
                    }
                } else {
                    return Ok(Err(0.5));
                }
            }
            dyno_old = dyno.max(f64::EPSILON);
            for bi in 0..3 {
                for r in 0..n {
                    z[bi][r] += rhs[bi * n + r];
                }
            }
            if self.faccon * dyno <= kappa {
                return Ok(Ok(it));
            }
        }
        Ok(Err(0.5))
    }

    /// RADAU5's error estimate of a converged step (weighted RMS norm).
    fn error_estimate(
        &mut self,
        sys: &mut dyn OdeSystem,
        h: f64,
        z: &[Vec<f64>; 3],
    ) -> Result<f64, SolverError> {
        let n = self.n;
        let mut f2 = DVector::<f64>::zeros(n);
        for i in 0..n {
            f2[i] = (D[0] * z[0][i] + D[1] * z[1][i] + D[2] * z[2][i]) / h;
        }
        let mut cont = DVector::from_iterator(n, (0..n).map(|i| f2[i] + self.f0[i]));
        let Some((_, _, lu_e)) = self.lu.as_ref() else {
            return Err(step_error(self.t, "no error matrix".into()));
        };
        lu_e.solve_mut(&mut cont);
        let y_new: Vec<f64> = (0..n).map(|i| self.y[i] + z[2][i]).collect();
        let tol = &self.settings.tolerances;
        let mut err = tol.norm(cont.as_slice(), &self.y, &y_new).max(1e-10);
        if err >= 1.0 && (self.first || self.rejected_last) {
            let yp: Vec<f64> = (0..n).map(|i| self.y[i] + cont[i]).collect();
            let mut fp = vec![0.0; n];
            sys.rhs(self.t, &yp, &mut fp)?;
            self.stats.rhs_evaluations += 1;
            let mut c2 = DVector::from_iterator(n, (0..n).map(|i| fp[i] + f2[i]));
            if let Some((_, _, lu_e)) = self.lu.as_ref() {
                lu_e.solve_mut(&mut c2);
            }
            err = tol.norm(c2.as_slice(), &self.y, &y_new).max(1e-10);
        }
        Ok(err)
    }
}

impl Stepper for Radau5 {
    fn reset(&mut self, sys: &mut dyn OdeSystem, t: f64, y: &[f64]) -> Result<(), SolverError> {
        self.t = t;
        self.t_prev = t;
        self.h_prev = 0.0;
        self.y.copy_from_slice(y);
        self.y_prev.copy_from_slice(y);
        sys.rhs(t, y, &mut self.f0)?;
        self.stats.rhs_evaluations += 1;
        let f0 = self.f0.clone();
        self.h = initial_step(sys, t, y, &f0, 5.0, &self.settings, &mut self.stats)?;
        for z in self.z_acc.iter_mut() {
            z.fill(0.0);
        }
        self.need_jacobian = true;
        self.jac_fresh = false;
        self.lu = None;
        self.faccon = 1.0;
        self.first = true;
        self.rejected_last = false;
        self.rejected_at = None;
        self.have_history = false;
        Ok(())
    }

    fn step(&mut self, sys: &mut dyn OdeSystem, t_stop: f64) -> Result<(), SolverError> {
        let n = self.n;
        let mut last_error: Option<SolverError> = None;
        loop {
            let (h, last) = self
                .settings
                .next_step(self.t, self.h, t_stop, &mut last_error)?;
            if self.need_jacobian {
                self.refresh_jacobian(sys, h)?;
            }
            if self.lu.as_ref().is_none_or(|(hl, _, _)| *hl != h) {
                self.factor(h)?;
            }
            // Newton start: the last step's collocation polynomial extrapolated.
            let mut z = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
            if self.have_history && self.h_prev > 0.0 {
                for k in 0..3 {
                    let s = 1.0 + C[k] * h / self.h_prev;
                    for i in 0..n {
                        z[k][i] = self.y_prev[i] + self.poly(s, i) - self.y[i];
                    }
                }
            }
            let newton = match self.newton(sys, h, &mut z) {
                Ok(r) => r,
                Err(e) => {
                    // A trial state the model rejects (a gap through the
                    // seat, a failed film solve): a smaller step.
                    last_error = Some(e);
                    Err(0.5)
                }
            };
            let iterations = match newton {
                Ok(it) => it,
                Err(factor) => {
                    self.stats.newton_failures += 1;
                    self.stats.rejected += 1;
                    self.rejected_last = true;
                    if self.settings.fixed_step.is_some() {
                        return Err(step_error(
                            self.t,
                            format!("Newton did not converge at the fixed step {h:e} s"),
                        ));
                    }
                    self.h = h * factor;
                    // Stage-time Jacobians belong to the step they were
                    // taken for: a fresh one is stale at the new h.
                    if !self.jac_fresh || sys.jacobian_depends_on_stage_time() {
                        self.need_jacobian = true;
                    }
                    if self.h < self.settings.h_min {
                        return Err(self.settings.underflow(self.t, self.h, last_error));
                    }
                    continue;
                }
            };
            let err = if self.settings.fixed_step.is_some() {
                0.0
            } else {
                let own = self.error_estimate(sys, h, &z)?;
                for i in 0..n {
                    self.y_trial[i] = self.y[i] + z[2][i];
                }
                let t_end = if last { t_stop } else { self.t + h };
                // RADAU5's estimate scales as h^4 (its controller: err^(-1/4)).
                own.max(sys.step_error(t_end, &self.y_trial)?.as_order(4.0))
            };
            let fac = SAFETY.min(
                SAFETY * (1.0 + 2.0 * MAX_NEWTON as f64)
                    / (iterations as f64 + 2.0 * MAX_NEWTON as f64),
            );
            let mut quot = (err.powf(0.25) / fac).clamp(1.0 / 8.0, 5.0);
            let mut h_new = h / quot;
            if err < 1.0 {
                if !self.first {
                    let gus = ((self.h_acc / h) * (err * err / self.err_acc).powf(0.25) / SAFETY)
                        .clamp(1.0 / 8.0, 5.0);
                    quot = quot.max(gus);
                    h_new = h / quot;
                }
                self.h_acc = h;
                self.err_acc = err.max(1e-2);
                self.rejected_at = None;
                // Accept.
                self.t_prev = self.t;
                self.h_prev = h;
                self.y_prev.copy_from_slice(&self.y);
                for i in 0..n {
                    self.y[i] += z[2][i];
                }
                self.z_acc = z;
                self.t = if last { t_stop } else { self.t + h };
                sys.rhs(self.t, &self.y, &mut self.f0)?;
                self.stats.rhs_evaluations += 1;
                self.stats.steps += 1;
                self.have_history = true;
                self.first = false;
                h_new = h_new.min(self.settings.h_max);
                if let Some(r) = sys.max_step_growth() {
                    h_new = h_new.min(r * h);
                }
                if self.rejected_last {
                    h_new = h_new.min(h);
                }
                self.rejected_last = false;
                self.jac_fresh = false;
                // Stage-time Jacobians cost a film solve per stage and
                // column: kept after an accepted step while Newton
                // contracts below 0.1 (RADAU5's advice for expensive
                // Jacobians), whatever the new step; a rejection renews
                // them. Measured on the 2-D jfo stroke at a rest tilt of
                // 2.5e-4 rad: 12.0 s -> 8.0 s against renewing them at
                // every change of h, the rupture angle 2e-8 deg apart.
                let refresh = if sys.jacobian_depends_on_stage_time() {
                    self.jacobian_refresh_rate.max(0.1)
                } else {
                    self.jacobian_refresh_rate
                };
                if self.theta > refresh {
                    self.need_jacobian = true;
                } else if (1.0..=1.2).contains(&(h_new / h)) {
                    h_new = h; // keep the LU (and the stage offsets)
                }
                self.h = h_new;
                return Ok(());
            }
            // Reject.
            self.stats.rejected += 1;
            self.rejected_last = true;
            self.h = match self.rejected_at {
                // A second rejection in a row of a system with stage-time
                // Jacobians (a film with a history, whose rejections renew
                // them): size the step by the order the two errors show,
                // not by RADAU5's h^4. A kink or jump of the right-hand
                // side inside the step (a film node that cavitates or
                // refills) gives err ~ h, and h^4 would take several
                // rejections to get below it. (Elsewhere h^4 stays: the
                // cycle's periodic residual at rtol 1e-11 stalled at 1.6e-9
                // with the rule.)
                Some((h1, e1)) if h < h1 && sys.jacobian_depends_on_stage_time() => {
                    let p = if err < e1 {
                        ((e1 / err).ln() / (h1 / h).ln()).clamp(1.0, 4.0)
                    } else {
                        1.0
                    };
                    h / (err.powf(1.0 / p) / fac).clamp(1.0, MAX_REDUCTION)
                }
                _ if self.first => 0.1 * h,
                _ => h_new,
            };
            self.rejected_at = Some((h, err));
            if !self.jac_fresh || sys.jacobian_depends_on_stage_time() {
                self.need_jacobian = true;
            }
            if self.h < self.settings.h_min {
                return Err(self.settings.underflow(self.t, self.h, last_error));
            }
        }
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn y(&self) -> &[f64] {
        &self.y
    }

    fn t_prev(&self) -> f64 {
        self.t_prev
    }

    fn dense(&self, t: f64, out: &mut [f64]) {
        if self.h_prev <= 0.0 {
            out.copy_from_slice(&self.y);
            return;
        }
        let s = (t - self.t_prev) / self.h_prev;
        for i in 0..self.n {
            out[i] = self.y_prev[i] + self.poly(s, i);
        }
    }

    fn stats(&self) -> IntegratorStats {
        self.stats
    }

    fn method(&self) -> Method {
        Method::Radau5
    }
}
