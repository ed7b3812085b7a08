//! Prescribed gap motion with fixed boundary pressures: the squeeze-film
//! research case where the cavitation models differ (docs/model.md, cavitation).
//!
//! `none` and `reynolds` are quasi-static: each output time solves the film
//! at `h(t)` with `dh/dt` from the motion. `jfo` steps the film state
//! `theta_f h` from a full film at `t = 0` by its scheme (BDF2 after an
//! Euler first step, or Euler throughout).
//!
//! The oil volume is `2 pi sum_i theta_i V_i` over the whole land, the
//! interior nodes and the rims' half cells (flooded: `theta = 1`; `theta =
//! 1` everywhere for `none`/`reynolds`, whose flux balance assumes a full
//! film); the balance error of a step is the change of its interior part
//! less `dt` times the boundary inflow at the end of the step (`jfo`: the
//! same under the step's BDF2 weights), the inflow being what crosses the
//! rims into the interior. It is round-off for `jfo`, `O(dt^2)` for
//! the full film, and the mass defect of Swift–Stieber for a cavitating
//! `reynolds` film.

use crate::error::check;
use crate::film::cavitation::{CavitatingFilm, CavitationModel};
use crate::film::jfo::JfoScheme;
use crate::film::qp::QpSettings;
use crate::{FilmParams, FilmSettings, FilmSolver, FilmState, SolverError};

/// The prescribed gap `h(t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GapMotion {
    /// `h = h0 + v t`.
    Ramp { h0: f64, velocity: f64 },
    /// `h = h0 (1 + a sin(2 pi f t))`, `0 <= a < 1`.
    Sine {
        h0: f64,
        amplitude: f64,
        frequency: f64,
    },
}

impl GapMotion {
    /// `h(t)`, m.
    pub fn gap(&self, t: f64) -> f64 {
        match *self {
            GapMotion::Ramp { h0, velocity } => h0 + velocity * t,
            GapMotion::Sine {
                h0,
                amplitude,
                frequency,
            } => h0 * (1.0 + amplitude * (2.0 * std::f64::consts::PI * frequency * t).sin()),
        }
    }

    /// `dh/dt`, m/s.
    pub fn rate(&self, t: f64) -> f64 {
        match *self {
            GapMotion::Ramp { velocity, .. } => velocity,
            GapMotion::Sine {
                h0,
                amplitude,
                frequency,
            } => {
                let w = 2.0 * std::f64::consts::PI * frequency;
                h0 * amplitude * w * (w * t).cos()
            }
        }
    }

    /// The lowest gap over `[0, t_end]` (the sine's trough `h0 (1 - a)`
    /// whether or not the run reaches it), m.
    pub fn lowest_gap(&self, t_end: f64) -> f64 {
        match *self {
            GapMotion::Ramp { h0, velocity } => h0.min(h0 + velocity * t_end),
            GapMotion::Sine { h0, amplitude, .. } => h0 * (1.0 - amplitude),
        }
    }

    pub(crate) fn validate(&self, t_end: f64) -> Result<(), SolverError> {
        match *self {
            GapMotion::Ramp { h0, velocity } => {
                check("initial gap h0 (m)", h0, "finite and > 0", |v| v > 0.0)?;
                check("ramp velocity v (m/s)", velocity, "finite", |_| true)?;
                let h_end = h0 + velocity * t_end;
                check(
                    "gap at the end of the ramp h0 + v t_end (m)",
                    h_end,
                    "> 0",
                    |v| v > 0.0,
                )?;
            }
            GapMotion::Sine {
                h0,
                amplitude,
                frequency,
            } => {
                check("initial gap h0 (m)", h0, "finite and > 0", |v| v > 0.0)?;
                check(
                    "sine amplitude a",
                    amplitude,
                    "in [0, 1) (the gap must stay open)",
                    |v| (0.0..1.0).contains(&v),
                )?;
                check("sine frequency f (Hz)", frequency, "finite and > 0", |v| {
                    v > 0.0
                })?;
            }
        }
        Ok(())
    }
}

/// A squeeze run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SqueezeRun {
    pub motion: GapMotion,
    /// Port and cylinder pressure, Pa (fixed).
    pub p_suction: f64,
    pub p_cylinder: f64,
    /// Time step and end time, s.
    pub dt: f64,
    pub t_end: f64,
    pub model: CavitationModel,
    pub p_cav: f64,
    pub qp: QpSettings,
    /// The `jfo` film's time scheme.
    pub scheme: JfoScheme,
}

/// Largest number of steps a run may take.
pub const MAX_STEPS: usize = 10_000_000;

/// Steps of length `dt` that cover `t_end`, the last one shorter if need
/// be: `ceil(t_end/dt)`, except that a quotient within round-off of a whole
/// number is that number (0.004 / 1e-6 is 4000.0000000000005, which must
/// not add a step of length 0).
pub fn step_count(t_end: f64, dt: f64) -> f64 {
    let q = t_end / dt;
    let n = q.round();
    if (q - n).abs() <= 1e-9 * n.max(1.0) {
        n.max(1.0)
    } else {
        q.ceil()
    }
}

/// The run's step, end time and motion checked, and its number of steps
/// ([`step_count`], at most [`MAX_STEPS`]).
pub fn checked_steps(run: &SqueezeRun) -> Result<usize, SolverError> {
    check("time step dt (s)", run.dt, "finite and > 0", |v| v > 0.0)?;
    check("end time t_end (s)", run.t_end, "finite and > 0", |v| {
        v > 0.0
    })?;
    run.motion.validate(run.t_end)?;
    let steps = step_count(run.t_end, run.dt);
    if steps > MAX_STEPS as f64 {
        return Err(SolverError::Parameter {
            name: "number of steps t_end/dt",
            requirement: "at most 1e7",
            value: steps,
        });
    }
    Ok(steps as usize)
}

/// One output row.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SqueezeRecord {
    pub t: f64,
    pub gap: f64,
    pub f_film: f64,
    pub p_min: f64,
    pub cavity_inner: Option<f64>,
    pub cavity_outer: Option<f64>,
    /// On the whole land, rims included, m^3.
    pub oil_volume: f64,
    /// `dVol - dt * inflow` of the step ending here (0 at t = 0), the
    /// interior's volume, m^3.
    pub balance_error: f64,
    pub qp_iterations: u32,
}

/// Totals of a run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SqueezeSummary {
    pub steps: usize,
    /// Largest `|balance error| / oil volume` over the steps.
    pub max_relative_balance_error: f64,
    pub qp_iterations: u64,
}

enum Film {
    Full(Box<FilmSolver>),
    Cavitating(Box<CavitatingFilm>),
}

/// Runs the prescribed motion, calling `on_record` at `t = 0` and after
/// every step; stops with the first error (rows written so far stay).
pub fn run(
    params: FilmParams,
    settings: FilmSettings,
    run: &SqueezeRun,
    mut on_record: impl FnMut(&SqueezeRecord) -> Result<(), SolverError>,
) -> Result<SqueezeSummary, SolverError> {
    let steps = checked_steps(run)?;
    let mut film = match run.model {
        CavitationModel::None => Film::Full(Box::new(FilmSolver::new(params, settings)?)),
        _ => Film::Cavitating(Box::new(
            CavitatingFilm::new(params, settings, run.p_cav, run.qp)?.with_scheme(run.scheme),
        )),
    };
    let state = |t: f64| FilmState {
        gap: run.motion.gap(t),
        gap_rate: run.motion.rate(t),
        p_suction: run.p_suction,
        p_cylinder: run.p_cylinder,
    };
    let mut volume = vec![0.0; settings.elements + 1];
    let mut summary = SqueezeSummary {
        steps,
        ..Default::default()
    };
    let mut previous_volume = 0.0;
    for k in 0..=steps {
        let t = if k == steps {
            run.t_end
        } else {
            k as f64 * run.dt
        };
        let dt = if k == 0 {
            0.0
        } else {
            t - ((k - 1) as f64 * run.dt)
        };
        let st = state(t);
        let mut rec = SqueezeRecord {
            t,
            gap: st.gap,
            ..Default::default()
        };
        // The interior's volume, which the boundary inflow balances.
        let interior: f64;
        let balance = match &mut film {
            Film::Full(f) => {
                let sol = f.solve(&st)?;
                rec.f_film = sol.f_film;
                rec.p_min = sol.p_min;
                f.operator().nodal_volume(st.gap, &mut volume);
                let n = volume.len() - 1;
                rec.oil_volume = 2.0 * std::f64::consts::PI * volume.iter().sum::<f64>();
                interior = 2.0 * std::f64::consts::PI * volume[1..n].iter().sum::<f64>();
                let k_all = &f.assembled().vertex;
                Balance::Inflow(
                    2.0 * std::f64::consts::PI
                        * (k_all.row_times(0, &sol.pressure) + k_all.row_times(n, &sol.pressure)),
                )
            }
            Film::Cavitating(c) => {
                let sol = if run.model == CavitationModel::Jfo {
                    if k == 0 {
                        // A full film at t = 0; its pressure is the
                        // complementarity solution at the initial rate, which
                        // is also what the first jfo step from a full film
                        // gives (docs/model.md, cavitation).
                        c.reset_full_film(st.gap)?;
                        let s0 = c.solve_reynolds(&st)?;
                        rec.f_film = s0.f_film;
                        rec.p_min = s0.p_min;
                        rec.cavity_inner = s0.cavity_inner;
                        rec.cavity_outer = s0.cavity_outer;
                        rec.qp_iterations = s0.qp_iterations;
                        rec.oil_volume = s0.oil_volume;
                        previous_volume = c.committed_oil_volume();
                        on_record(&rec)?;
                        continue;
                    }
                    let s = c.step_jfo(&st, dt)?.clone();
                    c.commit();
                    s
                } else {
                    c.solve_reynolds(&st)?
                };
                rec.f_film = sol.f_film;
                rec.p_min = sol.p_min;
                rec.cavity_inner = sol.cavity_inner;
                rec.cavity_outer = sol.cavity_outer;
                rec.oil_volume = sol.oil_volume;
                interior = sol.interior_oil_volume;
                rec.qp_iterations = sol.qp_iterations;
                summary.qp_iterations += sol.qp_iterations as u64;
                if run.model == CavitationModel::Jfo {
                    // The balance under the step's own weights (BDF2 or Euler).
                    Balance::Step(sol.balance_error)
                } else {
                    Balance::Inflow(sol.boundary_inflow)
                }
            }
        };
        if k > 0 {
            rec.balance_error = match balance {
                Balance::Step(e) => e,
                Balance::Inflow(inflow) => interior - previous_volume - dt * inflow,
            };
            let rel = (rec.balance_error / rec.oil_volume).abs();
            summary.max_relative_balance_error = summary.max_relative_balance_error.max(rel);
        }
        previous_volume = interior;
        on_record(&rec)?;
    }
    Ok(summary)
}

/// How a step's oil balance is judged: by the boundary inflow over the
/// step (`V^{n+1} - V^n - dt inflow`: the full film, `reynolds`), or by
/// the step's own residual under its weights (`jfo`).
enum Balance {
    Inflow(f64),
    Step(f64),
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{QpMethod, QpSettings};

    #[test]
    fn a_quotient_at_round_off_of_a_whole_number_adds_no_empty_step() {
        // The quotient lands above the whole number: 4000.0000000000005.
        let (t_end, dt) = std::hint::black_box((0.004, 1e-6));
        assert!(t_end / dt > 4000.0);
        assert_eq!(step_count(0.004, 1e-6), 4000.0);
        assert_eq!(step_count(1.0, 0.3), 4.0);
        assert_eq!(step_count(1e-3, 1e-3), 1.0);
        // The run that failed with "dt must be > 0, got 0" on its last step.
        let sine = SqueezeRun {
            motion: GapMotion::Sine {
                h0: 25.4e-6,
                amplitude: 0.6,
                frequency: 100.0,
            },
            p_suction: 2e5,
            p_cylinder: 1.8e5,
            dt: 1e-6,
            t_end: 0.004,
            model: CavitationModel::Jfo,
            p_cav: 3e4,
            qp: QpSettings {
                method: QpMethod::ActiveSet,
                ..Default::default()
            },
            scheme: JfoScheme::Bdf2,
        };
        let params = FilmParams::new(7e-3, 8.4e-3, 0.38);
        let mut rows = 0;
        let s = run(params, FilmSettings::default().elements(20), &sine, |_| {
            rows += 1;
            Ok(())
        })
        .unwrap();
        assert_eq!((s.steps, rows), (4000, 4001));
    }
}
