//! The Dormand–Prince 5(4) pair (Hairer, Nørsett & Wanner, Solving ODEs I,
//! II.5; their code DOPRI5), for the non-stiff phase after rupture.
//!
//! Seven stages with the first-same-as-last property (six evaluations of
//! `f` per step), the order-5 solution propagated, the embedded order-4
//! solution for the error estimate, the PI step controller of DOPRI5
//! (`h_new = h err^(-0.17) err_old^(0.04)`, safety 0.9, growth in
//! `[0.2, 10]`), and the order-4 continuous extension of Dormand & Prince
//! (Shampine's coefficients) as dense output.

use super::{initial_step, IntegratorStats, Method, OdeSystem, StepSettings, Stepper};
use crate::SolverError;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;

/// The Dopri5 stepper and its workspaces.
pub struct Dopri5 {
    settings: StepSettings,
    stats: IntegratorStats,
    n: usize,
    t: f64,
    y: Vec<f64>,
    t_prev: f64,
    h_prev: f64,
    /// `k[0]` is `f(t, y)` (first same as last).
    k: [Vec<f64>; 7],
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
    /// Coefficients of the continuous extension of the last step.
    cont: [Vec<f64>; 5],
    h: f64,
    fac_old: f64,
    rejected_last: bool,
}

impl Dopri5 {
    pub fn new(n: usize, settings: StepSettings) -> Self {
        let v = || vec![0.0; n];
        Self {
            settings,
            stats: IntegratorStats::default(),
            n,
            t: 0.0,
            y: v(),
            t_prev: 0.0,
            h_prev: 0.0,
            k: [v(), v(), v(), v(), v(), v(), v()],
            y_stage: v(),
            y_new: v(),
            cont: [v(), v(), v(), v(), v()],
            h: 0.0,
            fac_old: 1e-4,
            rejected_last: false,
        }
    }

    /// `y_stage = y + h sum_j a_j k_j`.
    fn stage(&mut self, h: f64, coef: &[(usize, f64)]) {
        for i in 0..self.n {
            let mut s = 0.0;
            for &(j, a) in coef {
                s += a * self.k[j][i];
            }
            self.y_stage[i] = self.y[i] + h * s;
        }
    }

    /// The six new stages of a step of size `h`; `y_new` and the error
    /// estimate (weighted RMS norm).
    fn attempt(&mut self, sys: &mut dyn OdeSystem, h: f64) -> Result<f64, SolverError> {
        let t = self.t;
        let plan: [(f64, &[(usize, f64)]); 5] = [
            (C2, &[(0, A21)]),
            (C3, &[(0, A31), (1, A32)]),
            (C4, &[(0, A41), (1, A42), (2, A43)]),
            (C5, &[(0, A51), (1, A52), (2, A53), (3, A54)]),
            (1.0, &[(0, A61), (1, A62), (2, A63), (3, A64), (4, A65)]),
        ];
        for (s, (c, coef)) in plan.iter().enumerate() {
            self.stage(h, coef);
            let mut k = std::mem::take(&mut self.k[s + 1]);
            let r = sys.rhs(t + c * h, &self.y_stage, &mut k);
            self.k[s + 1] = k;
            self.stats.rhs_evaluations += 1;
            r?;
        }
        self.stage(h, &[(0, A71), (2, A73), (3, A74), (4, A75), (5, A76)]);
        self.y_new.copy_from_slice(&self.y_stage);
        let mut k7 = std::mem::take(&mut self.k[6]);
        let r = sys.rhs(t + h, &self.y_new, &mut k7);
        self.k[6] = k7;
        self.stats.rhs_evaluations += 1;
        r?;
        let mut e = vec![0.0; self.n];
        for i in 0..self.n {
            let k = &self.k;
            e[i] = h
                * (E1 * k[0][i]
                    + E3 * k[2][i]
                    + E4 * k[3][i]
                    + E5 * k[4][i]
                    + E6 * k[5][i]
                    + E7 * k[6][i]);
        }
        let err = self.settings.tolerances.norm(&e, &self.y, &self.y_new);
        Ok(if err.is_finite() { err } else { f64::INFINITY })
    }
}

impl Stepper for Dopri5 {
    fn reset(&mut self, sys: &mut dyn OdeSystem, t: f64, y: &[f64]) -> Result<(), SolverError> {
        self.t = t;
        self.t_prev = t;
        self.h_prev = 0.0;
        self.y.copy_from_slice(y);
        let mut k0 = std::mem::take(&mut self.k[0]);
        sys.rhs(t, y, &mut k0)?;
        self.stats.rhs_evaluations += 1;
        self.h = initial_step(sys, t, y, &k0, 5.0, &self.settings, &mut self.stats)?;
        self.k[0] = k0;
        self.fac_old = 1e-4;
        self.rejected_last = false;
        Ok(())
    }

    fn step(&mut self, sys: &mut dyn OdeSystem, t_stop: f64) -> Result<(), SolverError> {
        let expo = 0.2 - BETA * 0.75;
        let mut last_error: Option<SolverError> = None;
        loop {
            let (h, last) = self
                .settings
                .next_step(self.t, self.h, t_stop, &mut last_error)?;
            let err = match self.attempt(sys, h) {
                Ok(e) => e,
                Err(e) if self.settings.fixed_step.is_none() => {
                    // A trial state the model rejects: a smaller step.
                    last_error = Some(e);
                    f64::INFINITY
                }
                Err(e) => return Err(e),
            };
            let err = if self.settings.fixed_step.is_some() {
                0.0
            } else {
                err
            };
            let fac11 = err.powf(expo);
            if err <= 1.0 {
                let fac = (fac11 / self.fac_old.powf(BETA) / SAFETY).clamp(0.1, 5.0);
                let mut h_new = h / fac;
                self.fac_old = err.max(1e-4);
                // Dense output coefficients (DOPRI5's CONTD5).
                for i in 0..self.n {
                    let k = &self.k;
                    let ydiff = self.y_new[i] - self.y[i];
                    let bspl = h * k[0][i] - ydiff;
                    self.cont[0][i] = self.y[i];
                    self.cont[1][i] = ydiff;
                    self.cont[2][i] = bspl;
                    self.cont[3][i] = ydiff - h * k[6][i] - bspl;
                    self.cont[4][i] = h
                        * (D1 * k[0][i]
                            + D3 * k[2][i]
                            + D4 * k[3][i]
                            + D5 * k[4][i]
                            + D6 * k[5][i]
                            + D7 * k[6][i]);
                }
                self.t_prev = self.t;
                self.h_prev = h;
                self.t = if last { t_stop } else { self.t + h };
                self.y.copy_from_slice(&self.y_new);
                self.k.swap(0, 6);
                self.stats.steps += 1;
                if self.rejected_last {
                    h_new = h_new.min(h);
                }
                self.rejected_last = false;
                self.h = h_new.min(self.settings.h_max);
                return Ok(());
            }
            self.stats.rejected += 1;
            self.rejected_last = true;
            let shrink = if err.is_finite() {
                (fac11 / SAFETY).min(5.0)
            } else {
                4.0
            };
            self.h = h / shrink;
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
        let s1 = 1.0 - s;
        let c = &self.cont;
        for i in 0..self.n {
            out[i] = c[0][i] + s * (c[1][i] + s1 * (c[2][i] + s * (c[3][i] + s1 * c[4][i])));
        }
    }

    fn stats(&self) -> IntegratorStats {
        self.stats
    }

    fn method(&self) -> Method {
        Method::Dopri5
    }
}
