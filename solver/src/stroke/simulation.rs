//! One suction stroke from TDC (SPEC sections 5–7): the valve on its film,
//! film rupture, the filling cylinder, seat impacts; implicit in time with
//! event location.
//!
//! Phases:
//! 1. *Resting on the film* (`z = 0`, sealed cylinder, Eq. 18) while the net
//!    force `F_g + F_s(h_0) - F_0` is closing; the opening instant is found
//!    by bisection on that force.
//! 2. *Moving on the intact film*, state `(z, v)`:
//!    `m v' = F_film(h_0 + z, v) - F_k(z) - F_0`. Events: rupture (damping
//!    ratio or gap), return to the seat (the film absorbs the impact: the
//!    valve stops and rests again), the spring stop.
//! 3. *Ruptured*, state `(z, v, P_c, M, Q)` with `Q = integral mdot dt`:
//!    `F = C_F A_p (P_s - P_c)`, the filling model of SPEC section 6. Events:
//!    seat impacts (`v -> -e v`, re-seating below 1 mm/s while the force is
//!    closing), the stop, `P_c = P_s` (the orifice flux has an infinite slope
//!    there), and re-opening from the seat.
//!
//! Each event is located by re-stepping from the last accepted state to the
//! trial time (Illinois regula falsi on the event function) until the
//! bracket is below the event tolerance; the integrator restarts there.

use crate::stroke::cylinder::{self, Compressor};
use crate::stroke::film_model::{FilmForceModel, Profile};
use crate::stroke::integrator::{IntegratorSettings, IntegratorStats, OdeSystem, Sdirk2};
use crate::stroke::valve::{RuptureCriterion, Valve};
use crate::SolverError;

/// Re-seating threshold of SPEC section 5: rebounds slower than this stop.
pub const RESEAT_SPEED: f64 = 1e-3;

/// What to simulate.
pub struct Simulation<'a> {
    pub compressor: Compressor,
    pub valve: Valve,
    /// Initial film thickness h_0, m.
    pub initial_gap: f64,
    pub rupture: RuptureCriterion,
    /// The film (None: no film at all, e.g. zero viscosity: ruptured from TDC).
    pub film: Option<&'a mut dyn FilmForceModel>,
    /// End of the run, crank angle, degrees.
    pub end_deg: f64,
    /// Crank angles of film pressure profiles, degrees.
    pub profile_angles_deg: Vec<f64>,
    /// Relative tolerance of the local error.
    pub rtol: f64,
    /// Event location tolerance, s.
    pub event_tolerance: f64,
    /// Largest step, degrees of crank.
    pub max_step_deg: f64,
    /// A fixed step (s), for order studies; events are still located.
    pub fixed_step: Option<f64>,
}

/// One output row.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Record {
    pub t: f64,
    pub crank_deg: f64,
    pub lift: f64,
    pub velocity: f64,
    pub film_gap: f64,
    pub p_cyl: f64,
    pub m_cyl: f64,
    pub f_gas: f64,
    pub f_surface: f64,
    pub f_viscous: f64,
    pub f_spring: f64,
    pub mdot: f64,
    pub film_intact: bool,
    pub cavity_fraction: f64,
}

/// Results of a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Summary {
    pub rupture_deg: Option<f64>,
    pub ideal_opening_deg: f64,
    /// Crank angle where the valve first leaves its seat, degrees.
    pub lift_off_deg: Option<f64>,
    /// Opening delay: `max(lift-off, rupture) - ideal_opening_deg`, the
    /// paper's delay (the valve is open once off its seat and free of the film).
    pub delay_deg: Option<f64>,
    pub first_impact_deg: Option<f64>,
    pub max_velocity_first_opening: f64,
    pub max_spring_force_first_opening: f64,
    pub max_spring_force: f64,
    pub min_cylinder_pressure: f64,
    pub cylinder_pressure_at_bdc: Option<f64>,
    /// Last crank angle where the valve came to rest on its seat after rupture.
    pub closing_deg: Option<f64>,
    pub impacts: usize,
    pub steps: usize,
    pub rejected_steps: usize,
    pub events: usize,
    pub newton_iterations: usize,
    /// `|M - M_rupture - integral mdot dt| / M` at the end.
    pub mass_balance_error: f64,
    pub end_deg: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Resting,
    Film,
    Free { seated: bool },
}

struct FilmSystem<'s, 'a> {
    sim: &'s mut Simulation<'a>,
}

impl OdeSystem for FilmSystem<'_, '_> {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SolverError> {
        let s = &mut *self.sim;
        let p_c = s.compressor.sealed_pressure(s.compressor.omega * t);
        let gap = s.initial_gap + y[0];
        if gap.is_nan() || gap <= 0.0 {
            return Err(SolverError::Parameter {
                name: "film gap during the step (m)",
                requirement: "> 0",
                value: gap,
            });
        }
        let f = s.film.as_mut().map_or(Ok(0.0), |m| {
            m.force_at(t, gap, y[1], s.compressor.p_suction, p_c)
                .map(|f| f.f_film)
        })?;
        out[0] = y[1];
        out[1] = (f - s.valve.spring_force(y[0]) - s.valve.preload) / s.valve.mass;
        Ok(())
    }
}

struct FreeSystem<'s, 'a> {
    sim: &'s Simulation<'a>,
    seated: bool,
}

impl OdeSystem for FreeSystem<'_, '_> {
    fn dim(&self) -> usize {
        5
    }
    fn rhs(&mut self, t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SolverError> {
        let (c, v) = (&self.sim.compressor, &self.sim.valve);
        let th = c.omega * t;
        let (vol, vrate) = (c.volume(th), c.volume_rate(th));
        let (p, m) = (y[2], y[3]);
        let lift = if self.seated { 0.0 } else { y[0] };
        let mdot =
            cylinder::valve_mass_flow(c, v.discharge_coefficient, v.port_radius, lift, p, m, vol);
        let (dm, dp) = cylinder::filling_rates(c, mdot, p, m, vol, vrate);
        if self.seated {
            out[0] = 0.0;
            out[1] = 0.0;
        } else {
            out[0] = y[1];
            out[1] =
                (v.ruptured_gas_force(c.p_suction, p) - v.spring_force(y[0]) - v.preload) / v.mass;
        }
        out[2] = dp;
        out[3] = dm;
        out[4] = mdot;
        Ok(())
    }
}

/// An event found inside a step.
struct Hit {
    which: usize,
    t: f64,
    y: Vec<f64>,
}

impl<'a> Simulation<'a> {
    /// The simulation a case file describes, with the film model `film`
    /// (None: no film, ruptured from TDC).
    pub fn from_case(
        case: &crate::case::Case,
        film: Option<&'a mut dyn FilmForceModel>,
    ) -> Result<Self, SolverError> {
        Ok(Self {
            compressor: case.compressor()?,
            valve: case.valve()?,
            initial_gap: case.film.initial_thickness_m,
            rupture: case.rupture()?,
            film,
            end_deg: case.run.end_deg,
            profile_angles_deg: case.run.profile_angles_deg.clone(),
            rtol: case.run.rtol,
            event_tolerance: case.run.event_tolerance_s,
            max_step_deg: case.run.max_step_deg,
            fixed_step: None,
        })
    }

    fn deg(&self, t: f64) -> f64 {
        (self.compressor.omega * t).to_degrees()
    }

    fn time_of_deg(&self, deg: f64) -> f64 {
        deg.to_radians() / self.compressor.omega
    }

    /// Commits a film with history (jfo) at an accepted state of the film phase.
    fn commit_film(&mut self, t: f64, y: &[f64]) -> Result<(), SolverError> {
        let c = self.compressor;
        let gap = self.initial_gap + y[0];
        if let Some(f) = self.film.as_mut() {
            f.commit(t, gap, c.p_suction, c.sealed_pressure(c.omega * t))?;
        }
        Ok(())
    }

    fn integration_error(&self, t: f64, detail: &str) -> SolverError {
        SolverError::Integration {
            t,
            crank_deg: self.deg(t),
            detail: detail.into(),
        }
    }

    fn zeta_margin(&mut self, lift: f64) -> Result<f64, SolverError> {
        let gap = self.initial_gap + lift;
        match self.rupture {
            RuptureCriterion::DampingRatio(zr) => {
                let c = match self.film.as_mut() {
                    Some(f) => f.damping(gap)?,
                    None => 0.0,
                };
                Ok(self.valve.damping_ratio(c) - zr)
            }
            RuptureCriterion::Gap(g) => Ok(g - gap),
            RuptureCriterion::Never => Ok(1.0),
        }
    }

    /// Which sign changes of each event function count: `true` for either
    /// way (the spring stop, `P_c = P_s`), `false` for positive to
    /// non-positive only.
    fn either_way(phase: Phase) -> &'static [bool] {
        match phase {
            Phase::Resting => &[],
            Phase::Film => &[false, false, true],
            Phase::Free { seated: false } => &[false, true, true],
            Phase::Free { seated: true } => &[false],
        }
    }

    /// Event functions of a phase at `(t, y)`.
    fn events(&mut self, phase: Phase, _t: f64, y: &[f64]) -> Result<Vec<f64>, SolverError> {
        let v = self.valve;
        let c = self.compressor;
        Ok(match phase {
            Phase::Resting => Vec::new(),
            // rupture margin, lift (seat), distance to the stop (both ways, as a product sign)
            Phase::Film => vec![self.zeta_margin(y[0])?, y[0], v.stop_height - y[0]],
            Phase::Free { seated: false } => vec![y[0], v.stop_height - y[0], c.p_suction - y[2]],
            Phase::Free { seated: true } => {
                vec![v.preload - v.ruptured_gas_force(c.p_suction, y[2])]
            }
        })
    }

    #[allow(clippy::too_many_arguments)] // one step of the phase's system: all of it is needed
    fn system_step(
        &mut self,
        phase: Phase,
        stepper: &mut Sdirk2,
        t: f64,
        y: &[f64],
        h: f64,
        y_new: &mut [f64],
        err: &mut [f64],
    ) -> Result<bool, SolverError> {
        match phase {
            Phase::Film => stepper.step(&mut FilmSystem { sim: self }, t, y, h, y_new, err),
            Phase::Free { seated } => {
                stepper.step(&mut FreeSystem { sim: self, seated }, t, y, h, y_new, err)
            }
            Phase::Resting => unreachable!("no ODE while resting"),
        }
    }

    /// Advances from `(t, y)` by `tau` for event location: one step, or 2, 4,
    /// ... 64 equal sub-steps when Newton does not converge on the whole.
    #[allow(clippy::too_many_arguments)]
    fn advance(
        &mut self,
        phase: Phase,
        stepper: &mut Sdirk2,
        t: f64,
        y: &[f64],
        tau: f64,
        y_new: &mut [f64],
        err: &mut [f64],
    ) -> Result<bool, SolverError> {
        let mut parts = 1;
        while parts <= 64 {
            let dt = tau / parts as f64;
            let mut yc = y.to_vec();
            let mut ok = true;
            for k in 0..parts {
                if !self.system_step(phase, stepper, t + k as f64 * dt, &yc, dt, y_new, err)? {
                    ok = false;
                    break;
                }
                yc.copy_from_slice(y_new);
            }
            if ok {
                return Ok(true);
            }
            parts *= 2;
        }
        Ok(false)
    }

    /// Locates the earliest event in `(t, t + h]` given the event values at
    /// both ends.
    #[allow(clippy::too_many_arguments)]
    fn locate(
        &mut self,
        phase: Phase,
        stepper: &mut Sdirk2,
        t: f64,
        y: &[f64],
        h: f64,
        g0: &[f64],
        g1: &[f64],
    ) -> Result<Option<Hit>, SolverError> {
        let mut best: Option<Hit> = None;
        let mut yn = vec![0.0; y.len()];
        let mut err = vec![0.0; y.len()];
        let either = Self::either_way(phase);
        for k in 0..g0.len() {
            let down = g0[k] > 0.0 && g1[k] <= 0.0;
            let up = either[k] && g0[k] < 0.0 && g1[k] >= 0.0;
            if !(down || up) {
                continue;
            }
            // Work with sign * g: positive at the start, non-positive after.
            let sign = if down { 1.0 } else { -1.0 };
            let (mut lo, mut hi) = (0.0, h);
            let (mut glo, mut ghi) = (sign * g0[k], sign * g1[k]);
            let mut side = 0;
            let mut y_hi = None;
            for _ in 0..200 {
                if hi - lo <= self.event_tolerance {
                    break;
                }
                let mut tau = (lo * ghi - hi * glo) / (ghi - glo);
                if !(tau > lo && tau < hi) {
                    tau = 0.5 * (lo + hi);
                }
                if !self.advance(phase, stepper, t, y, tau, &mut yn, &mut err)? {
                    return Err(self.integration_error(
                        t + tau,
                        "Newton did not converge while locating an event; tighten run.rtol or lower run.max_step_deg",
                    ));
                }
                let g = sign * self.events(phase, t + tau, &yn)?[k];
                if g > 0.0 {
                    lo = tau;
                    glo = g;
                    if side == -1 {
                        ghi *= 0.5;
                    }
                    side = -1;
                } else {
                    hi = tau;
                    ghi = g;
                    y_hi = Some(yn.clone());
                    if side == 1 {
                        glo *= 0.5;
                    }
                    side = 1;
                }
            }
            let y_at = match y_hi {
                Some(v) => v,
                None => {
                    if !self.advance(phase, stepper, t, y, hi, &mut yn, &mut err)? {
                        return Err(self.integration_error(
                            t + hi,
                            "Newton did not converge while locating an event; tighten run.rtol or lower run.max_step_deg",
                        ));
                    }
                    yn.clone()
                }
            };
            if best.as_ref().is_none_or(|b| t + hi < b.t) {
                best = Some(Hit {
                    which: k,
                    t: t + hi,
                    y: y_at,
                });
            }
        }
        Ok(best)
    }

    fn record(&mut self, phase: Phase, t: f64, y: &[f64]) -> Result<Record, SolverError> {
        let c = self.compressor;
        let v = self.valve;
        let th = c.omega * t;
        let mut r = Record {
            t,
            crank_deg: th.to_degrees(),
            ..Default::default()
        };
        match phase {
            Phase::Resting | Phase::Film => {
                let (z, vel) = if phase == Phase::Film {
                    (y[0], y[1])
                } else {
                    (0.0, 0.0)
                };
                let p_c = c.sealed_pressure(th);
                r.lift = z;
                r.velocity = vel;
                r.film_gap = self.initial_gap + z;
                r.p_cyl = p_c;
                r.m_cyl = c.mass_at_handover(c.p_discharge, 0.0);
                r.film_intact = true;
                if let Some(f) = self.film.as_mut() {
                    let ff = f.force_at(t, r.film_gap, vel, c.p_suction, p_c)?;
                    r.f_gas = ff.f_gas;
                    r.f_surface = ff.f_surface;
                    r.f_viscous = ff.f_viscous;
                    r.cavity_fraction = ff.cavity_fraction;
                }
                r.f_spring = v.spring_force(z);
            }
            Phase::Free { seated } => {
                let z = if seated { 0.0 } else { y[0] };
                r.lift = z;
                r.velocity = if seated { 0.0 } else { y[1] };
                r.film_gap = self.initial_gap + z;
                r.p_cyl = y[2];
                r.m_cyl = y[3];
                r.f_gas = v.ruptured_gas_force(c.p_suction, y[2]);
                r.f_spring = v.spring_force(z);
                r.mdot = cylinder::valve_mass_flow(
                    &c,
                    v.discharge_coefficient,
                    v.port_radius,
                    z,
                    y[2],
                    y[3],
                    c.volume(th),
                );
            }
        }
        Ok(r)
    }

    /// Runs the stroke; `on_record` gets every accepted step and event,
    /// `on_profile` the film profiles at the requested angles.
    pub fn run(
        &mut self,
        mut on_record: impl FnMut(&Record) -> Result<(), SolverError>,
        mut on_profile: impl FnMut(f64, &Profile) -> Result<(), SolverError>,
    ) -> Result<Summary, SolverError> {
        self.compressor.validate()?;
        self.valve.validate()?;
        crate::error::check(
            "film.initial_thickness_m",
            self.initial_gap,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        crate::error::check("run.end_deg", self.end_deg, "in (0, 360]", |v| {
            v > 0.0 && v <= 360.0
        })?;
        let c = self.compressor;
        let t_end = self.time_of_deg(self.end_deg);
        let mut summary = Summary {
            ideal_opening_deg: c.ideal_opening_angle().to_degrees(),
            min_cylinder_pressure: f64::INFINITY,
            end_deg: self.end_deg,
            ..Default::default()
        };
        let h_max = self.time_of_deg(self.max_step_deg);
        let settings = IntegratorSettings {
            rtol: self.rtol,
            atol: vec![1e-11, 1e-8, 1e-3, 1e-16, 1e-16],
            h_init: h_max * 1e-4,
            h_max,
            h_min: 1e-15,
            fixed_step: self.fixed_step,
            max_newton: 10,
        };
        let mut profiles: Vec<f64> = self
            .profile_angles_deg
            .iter()
            .map(|d| self.time_of_deg(*d))
            .filter(|t| *t <= t_end)
            .collect();
        profiles.sort_by(f64::total_cmp);
        let mut next_profile = 0;

        // Ruptured from the start?
        let ruptured_at_tdc = self.film.is_none() || self.zeta_margin(0.0)? <= 0.0;
        let m0 = c.mass_at_handover(c.p_discharge, 0.0);
        let (mut phase, mut y) = if ruptured_at_tdc {
            summary.rupture_deg = Some(0.0);
            (
                Phase::Free { seated: true },
                vec![0.0, 0.0, c.p_discharge, m0, 0.0],
            )
        } else {
            (Phase::Resting, vec![0.0, 0.0])
        };
        let mut m_handover = m0;
        // Time and pressure when the valve last came to rest after rupture:
        // with no flow the seated cylinder follows P V^n = const exactly.
        let mut seat_ref = (0.0, c.p_discharge);
        let mut t = 0.0;
        let mut h = settings.h_init;
        let mut first_opening_done = false;
        let mut stats = IntegratorStats::default();
        let mut stepper = Sdirk2::new(IntegratorSettings {
            atol: settings.atol[..y.len()].to_vec(),
            ..settings.clone()
        });
        let mut rec = self.record(phase, t, &y)?;
        self.observe(&rec, &mut summary, first_opening_done);
        on_record(&rec)?;

        while t < t_end * (1.0 - 1e-15) {
            // Profiles at their angles (film intact only).
            while next_profile < profiles.len() && profiles[next_profile] <= t + 1e-15 {
                next_profile += 1;
            }
            let t_stop = profiles
                .get(next_profile)
                .copied()
                .unwrap_or(t_end)
                .min(t_end);
            if phase == (Phase::Free { seated: true }) {
                let dt = self.time_of_deg(0.05);
                let (ts, ps) = seat_ref;
                let p_at =
                    |t: f64| ps * (c.volume(c.omega * ts) / c.volume(c.omega * t)).powf(c.exponent);
                let reopen = |s: &Self, t: f64| {
                    s.valve.ruptured_gas_force(c.p_suction, p_at(t)) - s.valve.preload
                };
                let mut t1 = (t + dt).min(t_stop);
                if reopen(self, t1) > 0.0 {
                    let (mut lo, mut hi) = (t, t1);
                    while hi - lo > self.event_tolerance {
                        let mid = 0.5 * (lo + hi);
                        if reopen(self, mid) > 0.0 {
                            hi = mid
                        } else {
                            lo = mid
                        }
                    }
                    t1 = hi;
                    phase = Phase::Free { seated: false };
                    summary.events += 1;
                    summary.closing_deg = None;
                    if summary.lift_off_deg.is_none() {
                        summary.lift_off_deg = Some(self.deg(t1));
                    }
                    stats.newton_iterations += stepper.stats.newton_iterations;
                    stepper = Sdirk2::new(IntegratorSettings {
                        atol: settings.atol[..5].to_vec(),
                        ..settings.clone()
                    });
                    h = settings.h_init;
                }
                t = t1;
                y[2] = p_at(t);
                rec = self.record(phase, t, &y)?;
                self.observe(&rec, &mut summary, first_opening_done);
                on_record(&rec)?;
                continue;
            }
            if phase == Phase::Resting {
                // Scan for the opening instant in steps of 0.05 degree.
                let dt = self.time_of_deg(0.05);
                let open_force = |s: &mut Self, t: f64| -> Result<f64, SolverError> {
                    let p_c = c.sealed_pressure(c.omega * t);
                    let f = match s.film.as_mut() {
                        Some(m) => m.force(s.initial_gap, 0.0, c.p_suction, p_c)?.f_film,
                        None => s.valve.ruptured_gas_force(c.p_suction, p_c),
                    };
                    Ok(f - s.valve.preload)
                };
                let mut t1 = (t + dt).min(t_stop);
                if open_force(self, t1)? > 0.0 {
                    // Bisect for the lift-off instant.
                    let (mut lo, mut hi) = (t, t1);
                    while hi - lo > self.event_tolerance {
                        let mid = 0.5 * (lo + hi);
                        if open_force(self, mid)? > 0.0 {
                            hi = mid
                        } else {
                            lo = mid
                        }
                    }
                    t1 = hi;
                    phase = Phase::Film;
                    summary.events += 1;
                    if let Some(f) = self.film.as_mut() {
                        f.reset(
                            t1,
                            self.initial_gap,
                            c.p_suction,
                            c.sealed_pressure(c.omega * t1),
                        )?;
                    }
                    if summary.lift_off_deg.is_none() {
                        summary.lift_off_deg = Some(self.deg(t1));
                    }
                }
                t = t1;
                // At rest on the film, and at lift-off, z = v = 0.
                y = vec![0.0, 0.0];
                rec = self.record(phase, t, &y)?;
                self.observe(&rec, &mut summary, first_opening_done);
                on_record(&rec)?;
                self.maybe_profile(&profiles, &mut next_profile, t, &rec, &mut on_profile)?;
                if phase == Phase::Film {
                    stats.newton_iterations += stepper.stats.newton_iterations;
                    stepper = Sdirk2::new(IntegratorSettings {
                        atol: settings.atol[..2].to_vec(),
                        ..settings.clone()
                    });
                    h = settings.h_init;
                }
                continue;
            }

            let mut h_try = match self.fixed_step {
                Some(fs) => fs,
                None => h,
            }
            .min(t_stop - t)
            .min(settings.h_max);
            if h_try <= 0.0 {
                break;
            }
            let mut y_new = vec![0.0; y.len()];
            let mut err = vec![0.0; y.len()];
            let ok = self.system_step(phase, &mut stepper, t, &y, h_try, &mut y_new, &mut err)?;
            let accepted = if !ok {
                false
            } else if self.fixed_step.is_some() {
                true
            } else {
                let e = stepper.error_norm(&err, &y, &y_new);
                if e <= 1.0 {
                    h = stepper.next_step(h_try, e);
                    true
                } else {
                    h = stepper.next_step(h_try, e);
                    false
                }
            };
            if !accepted {
                stats.rejected += 1;
                if !ok {
                    h = h_try * 0.25;
                }
                if h < settings.h_min {
                    return Err(self.integration_error(
                        t,
                        &format!("the step fell to {h:e} s without an accepted step"),
                    ));
                }
                continue;
            }
            // Events inside the step?
            let g0 = self.events(phase, t, &y)?;
            let g1 = self.events(phase, t + h_try, &y_new)?;
            let hit = self.locate(phase, &mut stepper, t, &y, h_try, &g0, &g1)?;
            stats.steps += 1;
            match hit {
                None => {
                    t += h_try;
                    y = y_new;
                    if phase == Phase::Film {
                        self.commit_film(t, &y)?;
                    }
                    rec = self.record(phase, t, &y)?;
                    self.observe(&rec, &mut summary, first_opening_done);
                    on_record(&rec)?;
                    self.maybe_profile(&profiles, &mut next_profile, t, &rec, &mut on_profile)?;
                }
                Some(hit) => {
                    summary.events += 1;
                    t = hit.t;
                    y = hit.y;
                    if phase == Phase::Film {
                        self.commit_film(t, &y)?;
                    }
                    h_try = settings.h_init;
                    h = h_try;
                    match (phase, hit.which) {
                        (Phase::Film, 0) => {
                            // Rupture: the force jumps, the cylinder starts filling.
                            rec = self.record(phase, t, &y)?;
                            self.observe(&rec, &mut summary, first_opening_done);
                            on_record(&rec)?;
                            summary.rupture_deg = Some(self.deg(t));
                            let p = c.sealed_pressure(c.omega * t);
                            m_handover = c.mass_at_handover(p, c.omega * t);
                            y = vec![y[0].max(0.0), y[1], p, m_handover, 0.0];
                            phase = Phase::Free { seated: false };
                        }
                        (Phase::Film, 1) => {
                            // Back on the seat with the film intact: it stops there.
                            phase = Phase::Resting;
                            y = vec![0.0, 0.0];
                        }
                        (Phase::Free { seated: false }, 0) => {
                            summary.impacts += 1;
                            if summary.first_impact_deg.is_none() {
                                summary.first_impact_deg = Some(self.deg(t));
                                first_opening_done = true;
                            }
                            let rebound = -self.valve.restitution * y[1];
                            y[0] = 0.0;
                            let closing = self.valve.ruptured_gas_force(c.p_suction, y[2])
                                - self.valve.preload
                                <= 0.0;
                            if rebound < RESEAT_SPEED && closing {
                                y[1] = 0.0;
                                phase = Phase::Free { seated: true };
                                seat_ref = (t, y[2]);
                                summary.closing_deg = Some(self.deg(t));
                            } else {
                                y[1] = rebound.max(RESEAT_SPEED);
                            }
                        }
                        (Phase::Free { seated: true }, 0) => {
                            phase = Phase::Free { seated: false };
                            summary.closing_deg = None;
                            if summary.lift_off_deg.is_none() {
                                summary.lift_off_deg = Some(self.deg(t));
                            }
                        }
                        _ => {} // the stop or P_c = P_s: restart only
                    }
                    if matches!(phase, Phase::Film | Phase::Free { .. }) {
                        stats.newton_iterations += stepper.stats.newton_iterations;
                        stepper = Sdirk2::new(IntegratorSettings {
                            atol: settings.atol[..y.len()].to_vec(),
                            ..settings.clone()
                        });
                    }
                    rec = self.record(phase, t, &y)?;
                    self.observe(&rec, &mut summary, first_opening_done);
                    on_record(&rec)?;
                }
            }
        }
        summary.steps = stats.steps;
        summary.rejected_steps = stats.rejected;
        // The valve is open once it is off its seat and free of the film.
        summary.delay_deg = match (summary.lift_off_deg, summary.rupture_deg) {
            (Some(l), Some(r)) => Some(l.max(r) - summary.ideal_opening_deg),
            _ => None,
        };
        summary.newton_iterations = stats.newton_iterations + stepper.stats.newton_iterations;
        if let Phase::Free { .. } = phase {
            summary.mass_balance_error = ((y[3] - m_handover) - y[4]).abs() / y[3];
        }
        Ok(summary)
    }

    fn observe(&self, r: &Record, s: &mut Summary, first_opening_done: bool) {
        s.min_cylinder_pressure = s.min_cylinder_pressure.min(r.p_cyl);
        s.max_spring_force = s.max_spring_force.max(r.f_spring);
        if !first_opening_done {
            s.max_velocity_first_opening = s.max_velocity_first_opening.max(r.velocity);
            s.max_spring_force_first_opening = s.max_spring_force_first_opening.max(r.f_spring);
        }
        if s.cylinder_pressure_at_bdc.is_none() && r.crank_deg >= 180.0 {
            s.cylinder_pressure_at_bdc = Some(r.p_cyl);
        }
    }

    fn maybe_profile(
        &mut self,
        profiles: &[f64],
        next: &mut usize,
        t: f64,
        rec: &Record,
        on_profile: &mut impl FnMut(f64, &Profile) -> Result<(), SolverError>,
    ) -> Result<(), SolverError> {
        while *next < profiles.len() && (profiles[*next] - t).abs() <= 1e-12 * t.max(1e-9) {
            if rec.film_intact {
                if let Some(f) = self.film.as_mut() {
                    if let Some(p) = f.profile(
                        rec.film_gap,
                        rec.velocity,
                        self.compressor.p_suction,
                        rec.p_cyl,
                    )? {
                        on_profile(rec.crank_deg, &p)?;
                    }
                }
            }
            *next += 1;
        }
        Ok(())
    }
}
