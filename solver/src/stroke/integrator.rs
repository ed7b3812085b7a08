//! An L-stable, stiffly accurate two-stage SDIRK method of order 2
//! (Alexander 1977; Hairer & Wanner, Solving ODEs II, IV.6), with an
//! embedded first-order estimate, adaptive steps and Newton iterations on
//! a finite-difference Jacobian: the film phase is extremely stiff
//! (`c(h)/m ~ 1e6 1/s` at `h_0`, growing like `h^-3`), and the state is
//! small (two to four components), so dense Jacobians are cheap.
//!
//! Stages, `gamma = 1 - 1/sqrt(2)`:
//! `Y1 = y_n + h gamma f(t_n + gamma h, Y1)`,
//! `Y2 = y_n + h [(1 - gamma) f(Y1) + gamma f(t_n + h, Y2)]`, `y_{n+1} = Y2`.
//! The embedded solution is backward Euler at the end point,
//! `y_n + h f(t_{n+1}, Y2)`, so the error estimate costs nothing:
//! `e = h (1 - gamma) (f(Y1) - f(Y2))`.

use nalgebra::{DMatrix, DVector};

use crate::SolverError;

/// A first-order system `y' = f(t, y)`.
pub trait OdeSystem {
    /// Number of components.
    fn dim(&self) -> usize;
    /// `f(t, y)` into `out`.
    fn rhs(&mut self, t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SolverError>;
}

/// Step-size control and Newton settings.
#[derive(Debug, Clone, PartialEq)]
pub struct IntegratorSettings {
    /// Relative tolerance of the local error.
    pub rtol: f64,
    /// Absolute tolerance per component.
    pub atol: Vec<f64>,
    /// First and largest step, s.
    pub h_init: f64,
    pub h_max: f64,
    /// Smallest step before the run fails, s.
    pub h_min: f64,
    /// A fixed step (no error control) for order studies.
    pub fixed_step: Option<f64>,
    /// Newton iterations per stage.
    pub max_newton: usize,
}

/// Counters of a run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IntegratorStats {
    pub steps: usize,
    pub rejected: usize,
    pub newton_iterations: usize,
    pub rhs_evaluations: usize,
    pub newton_failures: usize,
}

const GAMMA: f64 = 1.0 - std::f64::consts::FRAC_1_SQRT_2;

/// The SDIRK2 stepper with its workspaces.
#[derive(Debug, Clone)]
pub struct Sdirk2 {
    pub settings: IntegratorSettings,
    pub stats: IntegratorStats,
    f1: Vec<f64>,
    f2: Vec<f64>,
    tmp: Vec<f64>,
    base: Vec<f64>,
}

impl Sdirk2 {
    pub fn new(settings: IntegratorSettings) -> Self {
        let n = settings.atol.len();
        Self {
            settings,
            stats: IntegratorStats::default(),
            f1: vec![0.0; n],
            f2: vec![0.0; n],
            tmp: vec![0.0; n],
            base: vec![0.0; n],
        }
    }

    /// Weighted RMS norm of `e` against the tolerances at `y`.
    pub fn error_norm(&self, e: &[f64], y: &[f64], y_new: &[f64]) -> f64 {
        let n = e.len() as f64;
        let s: f64 = e
            .iter()
            .zip(y.iter().zip(y_new))
            .zip(&self.settings.atol)
            .map(|((ei, (a, b)), atol)| {
                let sc = atol + self.settings.rtol * a.abs().max(b.abs());
                (ei / sc).powi(2)
            })
            .sum();
        (s / n).sqrt()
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
        let mut jac = DMatrix::<f64>::zeros(n, n);
        let mut fy = vec![0.0; n];
        let mut fp = vec![0.0; n];
        let mut yp = vec![0.0; n];
        sys.rhs(t, y, &mut fy)?;
        self.stats.rhs_evaluations += 1;
        for it in 0..self.settings.max_newton {
            // Finite-difference Jacobian of f, refreshed every iteration: the
            // film's damping changes by h^-3 within a step.
            for j in 0..n {
                yp.copy_from_slice(y);
                let d = 1e-7 * y[j].abs().max(self.settings.atol[j] * 1e3);
                yp[j] += d;
                sys.rhs(t, &yp, &mut fp)?;
                self.stats.rhs_evaluations += 1;
                for i in 0..n {
                    jac[(i, j)] = -hg * (fp[i] - fy[i]) / d;
                }
                jac[(j, j)] += 1.0;
            }
            let r = DVector::from_iterator(n, (0..n).map(|i| -(y[i] - self.base[i] - hg * fy[i])));
            let Some(dx) = jac.clone().lu().solve(&r) else {
                return Ok(false);
            };
            for i in 0..n {
                y[i] += dx[i];
            }
            sys.rhs(t, y, &mut fy)?;
            self.stats.rhs_evaluations += 1;
            self.stats.newton_iterations += 1;
            let norm = self.error_norm(dx.as_slice(), y, y);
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
    pub fn step(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
        h: f64,
        y_new: &mut [f64],
        err: &mut [f64],
    ) -> Result<bool, SolverError> {
        let n = y.len();
        // Stage 1.
        self.base.copy_from_slice(y);
        let mut y1 = y.to_vec();
        let mut f1 = std::mem::take(&mut self.f1);
        let ok = self.stage(sys, t + GAMMA * h, h, &mut y1, &mut f1)?;
        self.f1 = f1;
        if !ok {
            self.stats.newton_failures += 1;
            return Ok(false);
        }
        // Stage 2.
        for i in 0..n {
            self.base[i] = y[i] + h * (1.0 - GAMMA) * self.f1[i];
            // Predictor: extrapolate stage 1.
            self.tmp[i] = y[i] + (y1[i] - y[i]) / GAMMA;
        }
        y_new.copy_from_slice(&self.tmp);
        let mut f2 = std::mem::take(&mut self.f2);
        let ok = self.stage(sys, t + h, h, y_new, &mut f2)?;
        self.f2 = f2;
        if !ok {
            self.stats.newton_failures += 1;
            return Ok(false);
        }
        for i in 0..n {
            err[i] = h * (1.0 - GAMMA) * (self.f1[i] - self.f2[i]);
        }
        Ok(true)
    }

    /// The step after one with error norm `e` (order-1 estimate).
    pub fn next_step(&self, h: f64, e: f64) -> f64 {
        let fac = if e > 0.0 { 0.9 * e.powf(-0.5) } else { 5.0 };
        (h * fac.clamp(0.2, 5.0)).min(self.settings.h_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = -k (y - cos t) - sin t: exact y = cos t for y(0) = 1, stiff for large k.
    struct Prothero {
        k: f64,
    }

    impl OdeSystem for Prothero {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SolverError> {
            out[0] = -self.k * (y[0] - t.cos()) - t.sin();
            Ok(())
        }
    }

    fn run_fixed(k: f64, h: f64) -> f64 {
        let settings = IntegratorSettings {
            rtol: 1e-8,
            atol: vec![1e-12],
            h_init: h,
            h_max: h,
            h_min: 1e-14,
            fixed_step: Some(h),
            max_newton: 12,
        };
        let mut s = Sdirk2::new(settings);
        let mut sys = Prothero { k };
        let (mut t, mut y) = (0.0, vec![1.0]);
        let mut yn = vec![0.0];
        let mut e = vec![0.0];
        let steps = (1.0 / h).round() as usize;
        for _ in 0..steps {
            assert!(s.step(&mut sys, t, &y, h, &mut yn, &mut e).unwrap());
            y.copy_from_slice(&yn);
            t += h;
        }
        (y[0] - t.cos()).abs()
    }

    #[test]
    fn second_order_on_a_non_stiff_problem() {
        let e: Vec<f64> = [0.1, 0.05, 0.025, 0.0125]
            .iter()
            .map(|&h| run_fixed(1.0, h))
            .collect();
        for w in e.windows(2) {
            let o = (w[0] / w[1]).log2();
            assert!((o - 2.0).abs() < 0.1, "order {o}");
        }
    }

    #[test]
    fn stable_and_accurate_on_a_very_stiff_problem() {
        // k h = 1e6: L-stability damps the transient; the error stays small.
        let e = run_fixed(1e7, 0.1);
        assert!(e < 1e-6, "{e}");
    }
}
