//! Test problems with exact solutions, shared by the integrator tests and
//! benchmarks, and a plain driver to a final time.

use super::{OdeSystem, Stepper};
use crate::SolverError;

/// A test problem: an ODE with its exact solution.
pub trait Exact: OdeSystem {
    fn exact(&self, t: f64) -> Vec<f64>;
}

/// The harmonic oscillator `y'' = -omega^2 y`, `y(0) = 1`, `y'(0) = 0`:
/// `y = (cos omega t, -omega sin omega t)`. Not stiff.
#[derive(Debug, Clone, Copy)]
pub struct Oscillator {
    pub omega: f64,
}

impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SolverError> {
        out[0] = y[1];
        out[1] = -self.omega * self.omega * y[0];
        Ok(())
    }
}

impl Exact for Oscillator {
    fn exact(&self, t: f64) -> Vec<f64> {
        let w = self.omega;
        vec![(w * t).cos(), -w * (w * t).sin()]
    }
}

/// Prothero–Robinson, `y' = -k (y - cos t) - sin t`, `y(0) = 1`: `y = cos t`
/// for every `k`; stiff for `k h >> 1`. Its Jacobian `-k` is given exactly.
#[derive(Debug, Clone, Copy)]
pub struct ProtheroRobinson {
    pub k: f64,
}

impl OdeSystem for ProtheroRobinson {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SolverError> {
        out[0] = -self.k * (y[0] - t.cos()) - t.sin();
        Ok(())
    }
    fn jacobian_columns(
        &mut self,
        _t: f64,
        _y: &[f64],
        _fy: &[f64],
        jac: &mut [f64],
        known: &mut [bool],
    ) -> Result<(), SolverError> {
        jac[0] = -self.k;
        known[0] = true;
        Ok(())
    }
}

impl Exact for ProtheroRobinson {
    fn exact(&self, t: f64) -> Vec<f64> {
        vec![t.cos()]
    }
}

/// A stiff linear pair with a slow and a fast mode, the fast one driven by
/// the slow: `y1' = -y1`, `y2' = -lambda (y2 - y1) - y1`; with
/// `y(0) = (1, 2)`: `y1 = e^-t`, `y2 = e^-t + e^(-lambda t)` (a transient
/// of rate `lambda`, then the slow manifold `y2 = y1`).
#[derive(Debug, Clone, Copy)]
pub struct StiffPair {
    pub lambda: f64,
}

impl OdeSystem for StiffPair {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SolverError> {
        out[0] = -y[0];
        out[1] = -self.lambda * (y[1] - y[0]) - y[0];
        Ok(())
    }
}

impl Exact for StiffPair {
    fn exact(&self, t: f64) -> Vec<f64> {
        let e = (-t).exp();
        vec![e, e + (-self.lambda * t).exp()]
    }
}

/// Jumps of the right-hand side: `y' = k` on `[k/n, (k+1)/n)`, `y(0) = 0`,
/// so `y` is piecewise linear with a kink at every `k/n`. A stepper
/// crossing a jump sees an error that falls as `h`, not as its order (what
/// film nodes that cavitate or refill one after another do to the valve's
/// force). Its Jacobian is declared stage-time dependent, as a film's with
/// a history is, so that the stepper treats it as it treats such a film.
#[derive(Debug, Clone, Copy)]
pub struct Staircase {
    pub n: usize,
}

impl Staircase {
    fn level(&self, t: f64) -> f64 {
        (t * self.n as f64).floor().max(0.0)
    }
}

impl OdeSystem for Staircase {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, _y: &[f64], out: &mut [f64]) -> Result<(), SolverError> {
        out[0] = 1.0 + self.level(t);
        Ok(())
    }
    /// As a film with a history's: the stepper's policy for such systems.
    fn jacobian_depends_on_stage_time(&self) -> bool {
        true
    }
}

impl Exact for Staircase {
    fn exact(&self, t: f64) -> Vec<f64> {
        // integral_0^t (1 + floor(n s)) ds, with k = floor(n t) steps done.
        let n = self.n as f64;
        let k = self.level(t);
        vec![t + (k * (k - 1.0) / 2.0) / n + k * (t - k / n)]
    }
}

/// Integrates from `(t0, y0)` to `t_end` with `stepper`, calling `each`
/// after every accepted step.
pub fn solve_to(
    stepper: &mut dyn Stepper,
    sys: &mut dyn OdeSystem,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    mut each: impl FnMut(&dyn Stepper),
) -> Result<Vec<f64>, SolverError> {
    stepper.reset(sys, t0, y0)?;
    while stepper.t() < t_end {
        stepper.step(sys, t_end)?;
        each(stepper);
    }
    Ok(stepper.y().to_vec())
}
