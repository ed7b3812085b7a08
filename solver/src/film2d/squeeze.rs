//! The 2-D squeeze (docs/model.md, the 2-D mass-conserving film): the lift
//! motion of [`crate::film::squeeze`] with a tilt
//! `a_x(t) = A sin(2 pi F t + phase)` and fixed boundary pressures, on the
//! whole annulus. `none` (Q1) and `reynolds` (Q1, the QP) are quasi-static
//! at each output time; `jfo` ([`Jfo2dFilm`]) steps the film contents from
//! a full film at `t = 0`, where row 0 is the full film (`theta_f = 1`,
//! cavitated area 0) with the quasi-static pressure.

use std::f64::consts::PI;

use super::{Film2dParams, Film2dSettings, Film2dSolver, Jfo2dFilm, Pose};
use crate::error::check;
use crate::film::cavitation::CavitationModel;
use crate::film::squeeze::{checked_steps, SqueezeRun, SqueezeSummary};
use crate::SolverError;

/// The tilt of the 2-D squeeze: `a_x = A sin(2 pi F t + phase)`, `a_y = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TiltMotion {
    /// A, rad.
    pub amplitude: f64,
    /// F, Hz.
    pub frequency: f64,
    /// The phase, degrees.
    pub phase_deg: f64,
}

impl TiltMotion {
    /// `(a_x, adot_x)` at `t`.
    pub fn at(&self, t: f64) -> (f64, f64) {
        let w = 2.0 * PI * self.frequency;
        let arg = w * t + self.phase_deg.to_radians();
        (self.amplitude * arg.sin(), self.amplitude * w * arg.cos())
    }

    fn validate(&self) -> Result<(), SolverError> {
        check("--tilt-amplitude A (rad)", self.amplitude, "finite", |_| {
            true
        })?;
        check(
            "--tilt-frequency F (Hz)",
            self.frequency,
            "finite and >= 0",
            |v| v >= 0.0,
        )?;
        check("--tilt-phase (deg)", self.phase_deg, "finite", |_| true)?;
        Ok(())
    }
}

/// One output row of the 2-D squeeze.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Squeeze2dRecord {
    pub t: f64,
    pub gap: f64,
    pub tilt_x: f64,
    /// `F`, N, and `M_x`, N m.
    pub force: f64,
    pub moment_x: f64,
    pub p_min: f64,
    /// The lumped area of the cavitated nodes over the land's (`jfo`:
    /// `theta_f < 1`; `reynolds`: at `p_cav`).
    pub cavitated_area_fraction: f64,
    /// `sum theta_i V_i` (`jfo`), or the land's volume `integral h dA`, m^3.
    pub oil_volume: f64,
    /// `jfo`: the step's balance under its weights, m^3 (None otherwise).
    pub balance_error: Option<f64>,
    pub qp_iterations: u32,
}

enum Film {
    Q1(Box<Film2dSolver>, Vec<bool>),
    Jfo(Box<Jfo2dFilm>),
}

/// Runs the motion, calling `on_record` at `t = 0` and after every step;
/// stops with the first error (rows written so far stay). The pose must
/// keep the gap open on the whole land: `min h - R_o |A| > 0` is checked
/// before the first row.
pub fn run(
    params: Film2dParams,
    settings: Film2dSettings,
    run: &SqueezeRun,
    tilt: TiltMotion,
    mut on_record: impl FnMut(&Squeeze2dRecord) -> Result<(), SolverError>,
) -> Result<SqueezeSummary, SolverError> {
    let steps = checked_steps(run)?;
    tilt.validate()?;
    let lowest = run.motion.lowest_gap(run.t_end);
    let drop = params.r_outer * tilt.amplitude.abs();
    if lowest <= drop {
        return Err(SolverError::Case(format!(
            "the tilt closes the gap: the lowest gap of the motion, {} m, must exceed \
             R_o |A| = {} m (--tilt-amplitude {} rad)",
            crate::significant(lowest, 6),
            crate::significant(drop, 6),
            tilt.amplitude
        )));
    }
    let mut film = match run.model {
        CavitationModel::Jfo => Film::Jfo(Box::new(Jfo2dFilm::new(
            params,
            settings,
            run.p_cav,
            run.qp.method,
            run.scheme,
        )?)),
        _ => {
            let s = Film2dSolver::new(params, settings)?;
            let n = s.unknowns();
            Film::Q1(Box::new(s), vec![false; n])
        }
    };
    let land = PI * (params.r_outer.powi(2) - params.r_inner.powi(2));
    let pose = |t: f64| {
        let (a, adot) = tilt.at(t);
        Pose {
            gap: run.motion.gap(t),
            gap_rate: run.motion.rate(t),
            tilt_x: a,
            tilt_rate_x: adot,
            p_suction: run.p_suction,
            p_cylinder: run.p_cylinder,
            ..Default::default()
        }
    };
    let mut summary = SqueezeSummary {
        steps,
        ..Default::default()
    };
    for k in 0..=steps {
        let t = if k == steps {
            run.t_end
        } else {
            k as f64 * run.dt
        };
        let dt = t - (k.max(1) - 1) as f64 * run.dt;
        let p = pose(t);
        let mut rec = Squeeze2dRecord {
            t,
            gap: p.gap,
            tilt_x: p.tilt_x,
            // The land's volume: the tilt integrates to zero over it.
            oil_volume: p.gap * land,
            ..Default::default()
        };
        match &mut film {
            Film::Q1(s, active) if run.model == CavitationModel::Reynolds => {
                let sol = s.solve_reynolds(&p, run.p_cav, run.qp.method, active)?;
                rec.force = sol.force;
                rec.moment_x = sol.moment_x;
                rec.p_min = sol.p_min;
                rec.cavitated_area_fraction = sol.cavitated_area_fraction;
                rec.qp_iterations = sol.qp_iterations;
            }
            Film::Q1(s, _) => {
                let sol = s.solve(&p)?;
                rec.force = sol.force;
                rec.moment_x = sol.moment_x;
                rec.p_min = sol.p_min;
            }
            Film::Jfo(f) => {
                let sol = match k {
                    0 => {
                        f.reset_full_film(&p)?;
                        f.solve_quasi_static(&p)?
                    }
                    _ => {
                        let s = f.step(&p, dt)?.clone();
                        f.commit();
                        rec.balance_error = Some(s.balance_error);
                        let rel = (s.balance_error / s.oil_volume).abs();
                        summary.max_relative_balance_error =
                            summary.max_relative_balance_error.max(rel);
                        s
                    }
                };
                rec.force = sol.force;
                rec.moment_x = sol.moment_x;
                rec.p_min = sol.p_min;
                rec.cavitated_area_fraction = sol.cavitated_area_fraction;
                rec.oil_volume = sol.oil_volume;
                rec.qp_iterations = sol.qp_iterations;
            }
        }
        summary.qp_iterations += u64::from(rec.qp_iterations);
        on_record(&rec)?;
    }
    Ok(summary)
}
