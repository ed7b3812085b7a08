//! An L-stable, stiffly accurate two-stage SDIRK method of order 2
//! (Alexander 1977; Hairer & Wanner, Solving ODEs II, IV.6), with an
//! embedded first-order estimate, adaptive steps and Newton iterations on
//! a finite-difference Jacobian refreshed at every iteration. It was the
//! stroke's first integrator; it stays for comparison (the work-precision
//! figure) behind the same [`Stepper`] interface, with the cubic Hermite
//! interpolant of `(y_n, f_n, y_{n+1}, f_{n+1})` as dense output.
//!
//! Stages, `gamma = 1 - 1/sqrt(2)`:
//! `Y1 = y_n + h gamma f(t_n + gamma h, Y1)`,
//! `Y2 = y_n + h [(1 - gamma) f(Y1) + gamma f(t_n + h, Y2)]`, `y_{n+1} = Y2`.
//! The embedded solution is backward Euler at the end point,
//! `y_n + h f(t_{n+1}, Y2)`, so the error estimate costs nothing:
//! `e = h (1 - gamma) (f(Y1) - f(Y2))`; the step follows `err^(-1/2)`.

use nalgebra::{DMatrix, DVector};

use super::{initial_step, step_error, IntegratorStats, Method, OdeSystem, StepSettings, Stepper};
use crate::SolverError;

const GAMMA: f64 = 1.0 - std::f64::consts::FRAC_1_SQRT_2;
const MAX_NEWTON: usize = 10;

/// The SDIRK2 stepper with its workspaces.
pub struct Sdirk2 {
    settings: StepSettings,
    stats: IntegratorStats,
    n: usize,
    t: f64,
    y: Vec<f64>,
    f: Vec<f64>,
    t_prev: f64,
    y_prev: Vec<f64>,
    f_prev: Vec<f64>,
    h: f64,
    f1: Vec<f64>,
    f2: Vec<f64>,
    base: Vec<f64>,
}

impl Sdirk2 {
    pub fn new(n: usize, settings: StepSettings) -> Self {
        let v = || vec![0.0; n];
        Self {
            settings,
            stats: IntegratorStats::default(),
            n,
            t: 0.0,
            y: v(),
            f: v(),
            t_prev: 0.0,
            y_prev: v(),
            f_prev: v(),
            h: 0.0,
            f1: v(),
            f2: v(),
            base: v(),
        }
    }

    /// Solves `Y = base + h gamma f(t, Y)` by Newton from the guess in `y`.
    fn stage(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        h: f64,
        y: &mut [f64],
        f_out: &mut [f64],
    ) -> Result<bool, SolverError> {
        let n = y.len();
        let hg = h * GAMMA;
        let tol = self.settings.tolerances.clone();
        let mut jac = DMatrix::<f64>::zeros(n, n);
        let mut fy = vec![0.0; n];
        let mut fp = vec![0.0; n];
        let mut yp = vec![0.0; n];
        sys.rhs(t, y, &mut fy)?;
        self.stats.rhs_evaluations += 1;
        for it in 0..MAX_NEWTON {
            // Finite-difference Jacobian of f, refreshed every iteration: the
            // film's damping changes by h^-3 within a step.
            for j in 0..n {
                yp.copy_from_slice(y);
                let d = 1e-7 * y[j].abs().max(tol.atol[j] * 1e3);
                yp[j] += d;
                sys.rhs(t, &yp, &mut fp)?;
                self.stats.rhs_evaluations += 1;
                for i in 0..n {
                    jac[(i, j)] = -hg * (fp[i] - fy[i]) / d;
                }
                jac[(j, j)] += 1.0;
            }
            self.stats.jacobians += 1;
            let r = DVector::from_iterator(n, (0..n).map(|i| -(y[i] - self.base[i] - hg * fy[i])));
            self.stats.factorizations += 1;
            let Some(dx) = jac.clone().lu().solve(&r) else {
                return Ok(false);
            };
            for i in 0..n {
                y[i] += dx[i];
            }
            sys.rhs(t, y, &mut fy)?;
            self.stats.rhs_evaluations += 1;
            self.stats.newton_iterations += 1;
            let norm = tol.norm(dx.as_slice(), y, y);
            if !y.iter().all(|v| v.is_finite()) {
                return Ok(false);
            }
            if norm <= 1e-6 || (it > 0 && norm <= 1e-10) {
                f_out.copy_from_slice(&fy);
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// One step of size `h` from `(t, y)` into `y_new`, with the error
    /// estimate in `err`. Returns false when Newton did not converge.
    fn try_step(
        &mut self,
        sys: &mut dyn OdeSystem,
        h: f64,
        y_new: &mut [f64],
        err: &mut [f64],
    ) -> Result<bool, SolverError> {
        let (t, n) = (self.t, self.n);
        let y = self.y.clone();
        self.base.copy_from_slice(&y);
        let mut y1 = y.clone();
        let mut f1 = std::mem::take(&mut self.f1);
        let ok = self.stage(sys, t + GAMMA * h, h, &mut y1, &mut f1)?;
        self.f1 = f1;
        if !ok {
            return Ok(false);
        }
        for i in 0..n {
            self.base[i] = y[i] + h * (1.0 - GAMMA) * self.f1[i];
            // Predictor: extrapolate stage 1.
            y_new[i] = y[i] + (y1[i] - y[i]) / GAMMA;
        }
        let mut f2 = std::mem::take(&mut self.f2);
        let ok = self.stage(sys, t + h, h, y_new, &mut f2)?;
        self.f2 = f2;
        if !ok {
            return Ok(false);
        }
        for i in 0..n {
            err[i] = h * (1.0 - GAMMA) * (self.f1[i] - self.f2[i]);
        }
        Ok(true)
    }
}

impl Stepper for Sdirk2 {
    fn reset(&mut self, sys: &mut dyn OdeSystem, t: f64, y: &[f64]) -> Result<(), SolverError> {
        self.t = t;
        self.t_prev = t;
        self.y.copy_from_slice(y);
        self.y_prev.copy_from_slice(y);
        sys.rhs(t, y, &mut self.f)?;
        self.stats.rhs_evaluations += 1;
        self.f_prev.copy_from_slice(&self.f);
        let f = self.f.clone();
        self.h = initial_step(sys, t, y, &f, 2.0, &self.settings, &mut self.stats)?;
        Ok(())
    }

    fn step(&mut self, sys: &mut dyn OdeSystem, t_stop: f64) -> Result<(), SolverError> {
        let n = self.n;
        let mut y_new = vec![0.0; n];
        let mut err = vec![0.0; n];
        let mut last_error = None;
        loop {
            let (h, last) = self
                .settings
                .next_step(self.t, self.h, t_stop, &mut last_error)?;
            let ok = match self.try_step(sys, h, &mut y_new, &mut err) {
                Ok(ok) => ok,
                Err(e) => {
                    last_error = Some(e);
                    false
                }
            };
            if !ok {
                self.stats.newton_failures += 1;
                self.stats.rejected += 1;
                if self.settings.fixed_step.is_some() {
                    return Err(last_error.unwrap_or_else(|| {
                        step_error(
                            self.t,
                            format!("Newton did not converge at the fixed step {h:e} s"),
                        )
                    }));
                }
                self.h = 0.25 * h;
                continue;
            }
            let e = if self.settings.fixed_step.is_some() {
                0.0
            } else {
                let t_end = if last { t_stop } else { self.t + h };
                let own = self.settings.tolerances.norm(&err, &self.y, &y_new);
                // The estimate scales as h^2 (the controller: e^(-1/2)).
                own.max(sys.step_error(t_end, &y_new)?.as_order(2.0))
            };
            let fac = if e > 0.0 { 0.9 * e.powf(-0.5) } else { 5.0 };
            self.h = (h * fac.clamp(0.2, 5.0)).min(self.settings.h_max);
            if e <= 1.0 {
                self.t_prev = self.t;
                self.y_prev.copy_from_slice(&self.y);
                self.f_prev.copy_from_slice(&self.f);
                self.y.copy_from_slice(&y_new);
                self.f.copy_from_slice(&self.f2);
                self.t = if last { t_stop } else { self.t + h };
                self.stats.steps += 1;
                return Ok(());
            }
            self.stats.rejected += 1;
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

    /// Cubic Hermite: `y(s) = h00 y_n + h10 h f_n + h01 y_{n+1} + h11 h f_{n+1}`.
    fn dense(&self, t: f64, out: &mut [f64]) {
        let h = self.t - self.t_prev;
        if h <= 0.0 {
            out.copy_from_slice(&self.y);
            return;
        }
        let s = (t - self.t_prev) / h;
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        for i in 0..self.n {
            out[i] = h00 * self.y_prev[i]
                + h10 * h * self.f_prev[i]
                + h01 * self.y[i]
                + h11 * h * self.f[i];
        }
    }

    fn stats(&self) -> IntegratorStats {
        self.stats
    }

    fn method(&self) -> Method {
        Method::Sdirk2
    }
}
