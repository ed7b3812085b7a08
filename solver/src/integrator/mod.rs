//! Time integrators of the stroke, behind one [`Stepper`] interface: each
//! takes adaptive steps of `y' = f(t, y)` with a local error estimate of the
//! method's own order and a dense output on the last accepted step, so that
//! events and output rows are found on the interpolant without re-stepping.
//!
//! * [`radau5`]: Radau IIA of order 5 (three implicit stages, L-stable),
//!   the error estimate of Hairer & Wanner's RADAU5 and the collocation
//!   polynomial as dense output; for the stiff film phase.
//! * [`dopri5`]: the explicit Dormand–Prince 5(4) pair with its order-4
//!   continuous extension; for the non-stiff phase after rupture.
//! * [`sdirk2`]: the L-stable two-stage SDIRK of order 2 with a first-order
//!   estimate, kept for comparison (work-precision figure) with a Hermite
//!   cubic as dense output.
//! * [`problems`]: test problems with exact solutions shared by the tests
//!   and benchmarks.
//! * [`events`]: event location and peaks on the dense output of a step.
//!
//! All share the weighted RMS norm of [`Tolerances`] and report
//! [`IntegratorStats`].

pub mod dopri5;
pub mod events;
pub mod problems;
pub mod radau5;
pub mod sdirk2;

use crate::SolverError;

pub use dopri5::Dopri5;
pub use radau5::Radau5;
pub use sdirk2::Sdirk2;

/// A first-order system `y' = f(t, y)`.
pub trait OdeSystem {
    /// Number of components.
    fn dim(&self) -> usize;
    /// `f(t, y)` into `out`.
    fn rhs(&mut self, t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SolverError>;
    /// Known columns of the Jacobian `df/dy` at `(t, y)` (with `f(t, y)` in
    /// `fy`), written into `jac` (row-major, `dim x dim`); returns one flag
    /// per column, `true` where the column was written. The default knows
    /// none; the rest are finite differences.
    fn jacobian_columns(
        &mut self,
        t: f64,
        y: &[f64],
        fy: &[f64],
        jac: &mut [f64],
        known: &mut [bool],
    ) -> Result<(), SolverError> {
        let _ = (t, y, fy, jac);
        known.fill(false);
        Ok(())
    }
    /// Whether `f` carries a history that makes its Jacobian depend on the
    /// time since the last committed state (the `jfo` film: every trial is an
    /// implicit-Euler film step over that interval). Implicit methods then
    /// evaluate the Jacobian at each stage time instead of at the step start.
    fn jacobian_depends_on_stage_time(&self) -> bool {
        false
    }
    /// The largest ratio of a step to the last accepted one that a part of
    /// the model stepping itself allows (BDF2's zero stability, the `jfo`
    /// film); None: the stepper's own limit.
    fn max_step_growth(&self) -> Option<f64> {
        None
    }
    /// The local error of a part of the model that steps itself over the
    /// integrator's steps (the `jfo` film's time step), for a step ending
    /// at `(t, y)`: its size in the units of the stepper's norm (1 = at the
    /// tolerance) and how it scales with the step, `~ h^p`. The step is
    /// accepted only if this too is at most 1, and the next step is sized
    /// on the larger of the two ([`SystemError::as_order`]). Default: none.
    fn step_error(&mut self, t: f64, y: &[f64]) -> Result<SystemError, SolverError> {
        let _ = (t, y);
        Ok(SystemError::NONE)
    }
}

/// The error of [`OdeSystem::step_error`]: `norm ~ h^power`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SystemError {
    pub norm: f64,
    pub power: f64,
}

impl SystemError {
    pub const NONE: SystemError = SystemError {
        norm: 0.0,
        power: 1.0,
    };

    /// The norm as an error `~ h^power` would be (the stepper's own
    /// estimate's power), so that the stepper's controller, `h_new = h
    /// err^(-1/power)`, sizes the step for this error as for its own.
    pub fn as_order(self, power: f64) -> f64 {
        if self.norm > 0.0 {
            self.norm.powf(power / self.power)
        } else {
            0.0
        }
    }
}

/// Relative and per-component absolute tolerances of the local error, and
/// the weighted RMS norm `sqrt(mean (e_i / (atol_i + rtol max(|y_i|, |z_i|)))^2)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerances {
    pub rtol: f64,
    pub atol: Vec<f64>,
}

impl Tolerances {
    /// The weighted RMS norm of `e` with the scale taken from `y` and `z`.
    pub fn norm(&self, e: &[f64], y: &[f64], z: &[f64]) -> f64 {
        let mut s = 0.0;
        for i in 0..e.len() {
            let sc = self.atol[i] + self.rtol * y[i].abs().max(z[i].abs());
            s += (e[i] / sc).powi(2);
        }
        (s / e.len() as f64).sqrt()
    }
}

/// Step-size limits shared by the steppers.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSettings {
    pub tolerances: Tolerances,
    /// Largest step, s.
    pub h_max: f64,
    /// A step below this fails the integration, s.
    pub h_min: f64,
    /// A fixed step without error control (order studies), s.
    pub fixed_step: Option<f64>,
}

impl StepSettings {
    /// The next step from `t` toward `t_stop`: the fixed step, or `wanted`
    /// capped by `h_max`. A step that reaches within 1e-4 of `t_stop` lands
    /// on it exactly (the flag: this is the last step). A step that is not
    /// finite and positive, or below `h_min` other than that last sliver,
    /// fails with [`Self::underflow`].
    pub(crate) fn next_step(
        &self,
        t: f64,
        wanted: f64,
        t_stop: f64,
        last_error: &mut Option<SolverError>,
    ) -> Result<(f64, bool), SolverError> {
        let remaining = t_stop - t;
        let mut h = self.fixed_step.unwrap_or(wanted.min(self.h_max));
        let last = h * 1.0001 >= remaining;
        if last {
            h = remaining;
        }
        if h.is_nan() || h <= 0.0 || (h < self.h_min && !last) {
            return Err(self.underflow(t, h, last_error.take()));
        }
        Ok((h, last))
    }

    /// The failure of a step that fell to `h` without being accepted: the
    /// model's own error when a trial failed in it, else the step size.
    pub(crate) fn underflow(&self, t: f64, h: f64, last_error: Option<SolverError>) -> SolverError {
        last_error.unwrap_or_else(|| {
            step_error(
                t,
                format!(
                    "the step fell to {h:e} s (below {:e} s) without an accepted step",
                    self.h_min
                ),
            )
        })
    }
}

/// Counters of a stepper since its creation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IntegratorStats {
    /// Accepted steps.
    pub steps: usize,
    /// Steps rejected by the error test or by a failed Newton iteration.
    pub rejected: usize,
    /// Evaluations of `f`, Jacobian columns by finite differences included.
    pub rhs_evaluations: usize,
    /// Jacobian evaluations.
    pub jacobians: usize,
    /// LU factorisations of the Newton matrix.
    pub factorizations: usize,
    pub newton_iterations: usize,
    /// Steps whose Newton iteration failed to converge.
    pub newton_failures: usize,
}

impl std::ops::AddAssign for IntegratorStats {
    fn add_assign(&mut self, o: Self) {
        self.steps += o.steps;
        self.rejected += o.rejected;
        self.rhs_evaluations += o.rhs_evaluations;
        self.jacobians += o.jacobians;
        self.factorizations += o.factorizations;
        self.newton_iterations += o.newton_iterations;
        self.newton_failures += o.newton_failures;
    }
}

/// The methods a run can choose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    Radau5,
    Dopri5,
    Sdirk2,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::Radau5 => "radau5",
            Method::Dopri5 => "dopri5",
            Method::Sdirk2 => "sdirk2",
        }
    }
}

/// An adaptive one-step method with dense output.
///
/// The stepper owns the current state `(t, y)`; [`step`](Self::step)
/// advances it by one accepted step (retrying rejected ones inside) and
/// [`dense`](Self::dense) interpolates on that step. After a discontinuity
/// the caller restarts it with [`reset`](Self::reset).
pub trait Stepper {
    /// Restarts at `(t, y)`; the first step is chosen automatically.
    fn reset(&mut self, sys: &mut dyn OdeSystem, t: f64, y: &[f64]) -> Result<(), SolverError>;
    /// One accepted step, at most to `t_stop`. Errors when the step falls
    /// below `h_min` or `f` fails.
    fn step(&mut self, sys: &mut dyn OdeSystem, t_stop: f64) -> Result<(), SolverError>;
    /// Current time and state (the end of the last accepted step).
    fn t(&self) -> f64;
    fn y(&self) -> &[f64];
    /// Start of the last accepted step.
    fn t_prev(&self) -> f64;
    /// The dense output at `t` in `[t_prev, t]` (extrapolates outside).
    fn dense(&self, t: f64, out: &mut [f64]);
    fn stats(&self) -> IntegratorStats;
    fn method(&self) -> Method;
}

/// A new stepper of `method` for systems of dimension `dim`.
pub fn stepper(method: Method, dim: usize, settings: StepSettings) -> Box<dyn Stepper> {
    match method {
        Method::Radau5 => Box::new(Radau5::new(dim, settings)),
        Method::Dopri5 => Box::new(Dopri5::new(dim, settings)),
        Method::Sdirk2 => Box::new(Sdirk2::new(dim, settings)),
    }
}

/// An automatic first step (Hairer, Nørsett & Wanner, Solving ODEs I,
/// II.4): `h0 = 0.01 ||y0|| / ||f0||`, then `h = (0.01 / max(||f''||, ||f0||))^(1/order)`
/// from one explicit Euler trial, capped by `100 h0` and `h_max`. Costs one
/// evaluation of `f`.
pub(crate) fn initial_step(
    sys: &mut dyn OdeSystem,
    t: f64,
    y: &[f64],
    f0: &[f64],
    order: f64,
    settings: &StepSettings,
    stats: &mut IntegratorStats,
) -> Result<f64, SolverError> {
    if let Some(h) = settings.fixed_step {
        return Ok(h);
    }
    let n = y.len();
    let tol = &settings.tolerances;
    let dnf = tol.norm(f0, y, y);
    let dny = tol.norm(y, y, y);
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        0.01 * dny / dnf
    };
    h = h.min(settings.h_max);
    let y1: Vec<f64> = y.iter().zip(f0).map(|(a, b)| a + h * b).collect();
    let mut f1 = vec![0.0; n];
    sys.rhs(t + h, &y1, &mut f1)?;
    stats.rhs_evaluations += 1;
    let df: Vec<f64> = f1.iter().zip(f0).map(|(a, b)| a - b).collect();
    let der2 = tol.norm(&df, y, y) / h;
    let der12 = der2.abs().max(dnf);
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / order)
    };
    Ok((100.0 * h)
        .min(h1)
        .min(settings.h_max)
        .max(settings.h_min * 10.0))
}

/// Finite-difference Jacobian `df/dy` (row-major) at `(t, y)` with `f(t, y)`
/// in `fy`, for the columns the system does not know.
pub(crate) fn jacobian(
    sys: &mut dyn OdeSystem,
    t: f64,
    y: &[f64],
    fy: &[f64],
    tol: &Tolerances,
    jac: &mut [f64],
    stats: &mut IntegratorStats,
) -> Result<(), SolverError> {
    let n = y.len();
    let mut known = vec![false; n];
    sys.jacobian_columns(t, y, fy, jac, &mut known)?;
    let mut yp = y.to_vec();
    let mut fp = vec![0.0; n];
    for j in 0..n {
        if known[j] {
            continue;
        }
        // The increment sqrt(eps) relative to the component's scale.
        let d = 1.5e-8 * y[j].abs().max(tol.atol[j] / tol.rtol);
        yp[j] = y[j] + d;
        sys.rhs(t, &yp, &mut fp)?;
        stats.rhs_evaluations += 1;
        for i in 0..n {
            jac[i * n + j] = (fp[i] - fy[i]) / d;
        }
        yp[j] = y[j];
    }
    stats.jacobians += 1;
    Ok(())
}

pub(crate) fn step_error(t: f64, detail: String) -> SolverError {
    SolverError::Step { t, detail }
}
