//! One suction stroke from TDC (docs/model.md, valve dynamics to the representative case): the valve on its film,
//! film rupture, the filling cylinder, seat impacts.
//!
//! Phases, each a function below:
//! 1. *Resting on the film* (`z = 0`, sealed cylinder, Eq. 18) while the net
//!    force `F_g + F_s(h_0) - F_0` is closing ([`Simulation::rest_on_film`]):
//!    exact; the opening instant is bracketed on a 0.05 degree scan and
//!    bisected to the event tolerance.
//! 2. *Moving on the intact film*, `y = (z, v)`: Radau IIA(5) (stiff:
//!    `c(h)/m ~ 1e6 1/s`). Events: rupture (damping ratio or gap), return to
//!    the seat (the film absorbs the impact: the valve stops and rests
//!    again), the spring stop.
//! 3. *Ruptured and free*, `y = (z, v, P_c, M, Q)` with `Q = integral mdot dt`:
//!    Dopri5 by default. Events: seat impacts (`v -> -e v`, re-seating below
//!    1 mm/s while the force is closing), the stop, `P_c = P_s` (the orifice
//!    flux has an infinite slope there), the throat's full opening.
//!
//! The spring stop and the throat's full opening are kinks: a step keeps
//! the law of the side it started on and the kink is an event, so that no
//! step (and no interpolant) straddles one.
//! 4. *Ruptured and seated* ([`Simulation::rest_on_seat`]): exact, `P V^n`
//!    constant, until the gas force opens the valve again.
//!
//! Phases 2 and 3 share [`Simulation::fly`]: adaptive steps, events located
//! on the dense output of each accepted step ([`super::events`]), output
//! rows and peaks taken from the same interpolant, a restart after every
//! event ([`Simulation::handle_event`]).

use std::str::FromStr;

use super::cylinder::{self, Compressor};
use super::events::{self, Samples, Watch};
use super::film_model::{FilmForceModel, Profile};
use super::integrator::{self, IntegratorStats, Method, StepSettings, Stepper, Tolerances};
use super::systems::{Branches, FilmSystem, FreeSystem};
use super::valve::{RuptureCriterion, Tilt, Valve};
use crate::film2d::Pose;
use crate::SolverError;

/// Re-seating threshold of docs/model.md, valve dynamics: rebounds slower than this stop.
pub const RESEAT_SPEED: f64 = 1e-3;

/// Scan step of the resting phases for the opening force, degrees: the
/// bracket that bisection then narrows to the event tolerance. The force
/// changes sign once in a resting phase of the default case (the sealed
/// pressure falls monotonically before BDC); a window of opening shorter
/// than this would be missed.
const REST_SCAN_DEG: f64 = 0.25;

/// Interior points of every step where events and peaks are sampled on the
/// dense output.
const STEP_SAMPLES: usize = 4;

/// Event functions of a phase, at most.
const MAX_EVENTS: usize = 4;

/// Components of a phase's state, at most: `(z, v, a_x, adot_x, a_y,
/// adot_y)` on a tilting film.
const MAX_DIM: usize = 6;

/// Which rows a run reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputMode {
    /// A row every `output_step_deg` of crank from the dense output, plus
    /// rows at every event.
    Grid,
    /// A row per accepted step and event.
    Steps,
    /// No rows (the summary only; studies).
    None,
}

impl FromStr for OutputMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "grid" => Ok(Self::Grid),
            "steps" => Ok(Self::Steps),
            "none" => Ok(Self::None),
            other => Err(format!(
                "output must be \"grid\", \"steps\" or \"none\", got {other:?}"
            )),
        }
    }
}

/// The integrators of the two moving phases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StrokeMethod {
    /// Radau IIA(5) on the film, Dopri5 after rupture (the default).
    RadauDopri,
    /// Radau IIA(5) in both phases.
    Radau,
    /// The order-2 SDIRK in both phases (for comparison).
    Sdirk2,
}

impl StrokeMethod {
    pub fn name(self) -> &'static str {
        match self {
            Self::RadauDopri => "radau5-dopri5",
            Self::Radau => "radau5",
            Self::Sdirk2 => "sdirk2",
        }
    }

    fn film_phase(self) -> Method {
        match self {
            Self::RadauDopri | Self::Radau => Method::Radau5,
            Self::Sdirk2 => Method::Sdirk2,
        }
    }

    fn free_phase(self) -> Method {
        match self {
            Self::RadauDopri => Method::Dopri5,
            Self::Radau => Method::Radau5,
            Self::Sdirk2 => Method::Sdirk2,
        }
    }
}

impl FromStr for StrokeMethod {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "radau5-dopri5" => Ok(Self::RadauDopri),
            "radau5" => Ok(Self::Radau),
            "sdirk2" => Ok(Self::Sdirk2),
            other => Err(format!(
                "method must be \"radau5-dopri5\", \"radau5\" or \"sdirk2\", got {other:?}"
            )),
        }
    }
}

/// What to simulate.
pub struct Simulation<'a> {
    pub compressor: Compressor,
    pub valve: Valve,
    /// Initial film thickness h_0, m.
    pub initial_gap: f64,
    pub rupture: RuptureCriterion,
    /// Inertia, stiffness and initial slope of the tilts (used when the
    /// film tilts, `film.model = "fem2d"`).
    pub tilt: Tilt,
    /// The film (None: no film at all, e.g. zero viscosity: ruptured from TDC).
    pub film: Option<&'a mut dyn FilmForceModel>,
    /// End of the run, crank angle, degrees.
    pub end_deg: f64,
    /// Crank angles of film pressure profiles, degrees.
    pub profile_angles_deg: Vec<f64>,
    /// Relative tolerance of the local error.
    pub rtol: f64,
    /// Relative tolerance of the film phase with a history film (jfo).
    pub jfo_rtol: f64,
    /// Event location tolerance, s.
    pub event_tolerance: f64,
    /// Largest step, degrees of crank.
    pub max_step_deg: f64,
    pub method: StrokeMethod,
    pub output: OutputMode,
    /// Crank-angle spacing of the grid output, degrees.
    pub output_step_deg: f64,
    /// Step attempts (accepted and rejected) before the run fails.
    pub max_steps: usize,
    /// `M_cl = P_d V_c / (R_g T_d)`, the sealed cylinder's mass (set by `run`).
    clearance_mass: f64,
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
    /// Tilt slopes a_x, a_y, rad (0 unless the film tilts), and their rates, rad/s.
    pub tilt_x: f64,
    pub tilt_y: f64,
    pub tilt_rate_x: f64,
    pub tilt_rate_y: f64,
}

/// Results of a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Summary {
    pub rupture_deg: Option<f64>,
    /// `sqrt(a_x^2 + a_y^2)` at rupture, rad (0 on a film that does not tilt).
    pub tilt_at_rupture: Option<f64>,
    pub ideal_opening_deg: f64,
    /// Crank angle where the valve first leaves its seat, degrees.
    pub lift_off_deg: Option<f64>,
    /// Opening delay: `max(lift-off, rupture) - ideal_opening_deg`, the
    /// paper's delay (the valve is open once off its seat and free of the film).
    pub delay_deg: Option<f64>,
    pub first_impact_deg: Option<f64>,
    /// Peaks up to the first impact, found on the dense output.
    pub max_velocity_first_opening: f64,
    pub max_spring_force_first_opening: f64,
    pub max_spring_force: f64,
    pub min_cylinder_pressure: f64,
    /// `P_c` at 180 degrees (dense output).
    pub cylinder_pressure_at_bdc: Option<f64>,
    /// Last crank angle where the valve came to rest on its seat after rupture.
    pub closing_deg: Option<f64>,
    pub impacts: usize,
    pub steps: usize,
    pub rejected_steps: usize,
    pub events: usize,
    pub newton_iterations: usize,
    pub rhs_evaluations: usize,
    pub jacobian_evaluations: usize,
    /// `|M - M_rupture - integral mdot dt| / M` at the end.
    pub mass_balance_error: f64,
    pub end_deg: f64,
    /// Capacity (docs/model.md, capacity metrics): the clearance gas
    /// `M_cl = P_d V_c/(R_g T_d)`, the trapped mass at the last closing (or
    /// at the end of the run), the inducted mass `M_close - M_cl`, kg.
    pub clearance_mass: f64,
    pub trapped_mass: f64,
    pub inducted_mass: f64,
    /// `M_ind / (rho_s A_c S)` and its ideal `1 - alpha ((P_d/P_s)^(1/n) - 1)`.
    pub volumetric_efficiency: f64,
    pub ideal_volumetric_efficiency: f64,
    /// `integral (P_s - P_c) dV` from the first opening to the last closing
    /// (or the end), J: the work lost to throttling and to the late opening.
    pub suction_loss: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    /// Film intact, valve at rest on it.
    Resting,
    /// Film intact, valve moving.
    Film,
    /// Ruptured, valve off its seat.
    Free,
    /// Ruptured, valve on its seat.
    Seated,
}

impl Phase {
    fn name(self) -> &'static str {
        match self {
            Phase::Resting => "film intact, resting",
            Phase::Film => "film intact",
            Phase::Free => "ruptured",
            Phase::Seated => "ruptured, seated",
        }
    }

    fn film_intact(self) -> bool {
        matches!(self, Phase::Resting | Phase::Film)
    }

    /// How each event function is watched: the spring stop and `P_c = P_s`
    /// count either way; every cheap function is also sampled inside the
    /// step (the rupture margin, a film solve on a non-flat seat, is
    /// monotone in the lift and needs no samples).
    fn watch(self) -> &'static [Watch] {
        const fn w(either_way: bool, sampled: bool) -> Watch {
            Watch {
                either_way,
                sampled,
            }
        }
        const FILM: [Watch; 3] = [w(false, false), w(false, true), w(true, true)];
        const FREE: [Watch; 4] = [w(false, true), w(true, true), w(true, true), w(true, true)];
        match self {
            Phase::Film => &FILM,
            Phase::Free => &FREE,
            Phase::Resting | Phase::Seated => &[],
        }
    }
}

/// The evolving state of a run.
struct Stroke {
    phase: Phase,
    t: f64,
    /// `(z, v)` with the film intact (`(z, v, a_x, adot_x, a_y, adot_y)` on a
    /// tilting film), `(z, v, P_c, M, Q)` after rupture.
    y: Vec<f64>,
    summary: Summary,
    /// Counters of the steppers that have finished.
    stats: IntegratorStats,
    first_opening_done: bool,
    /// Cylinder mass at rupture.
    m_handover: f64,
    /// Time and pressure when the valve last came to rest after rupture:
    /// with no flow the seated cylinder follows `P V^n = const` exactly.
    seat_ref: (f64, f64),
    /// Index of the next grid row and of the next profile angle.
    next_grid: u64,
    next_profile: usize,
    /// `integral (P_s - P_c) dV` since the first opening, and its value at
    /// the last closing, J.
    suction_work: f64,
    suction_work_at_close: Option<f64>,
}

/// Where rows and profiles go, and when.
struct Sink<'o> {
    on_record: &'o mut dyn FnMut(&Record) -> Result<(), SolverError>,
    on_profile: &'o mut dyn FnMut(f64, &Profile) -> Result<(), SolverError>,
    mode: OutputMode,
    grid_dt: f64,
    profiles: Vec<f64>,
    t_bdc: f64,
    t_end: f64,
}

impl Sink<'_> {
    fn grid_time(&self, k: u64) -> f64 {
        (k as f64 * self.grid_dt).min(self.t_end)
    }
}

/// The state at a time inside the current interval.
type StateAt<'f> = &'f dyn Fn(f64, &mut [f64]);

/// An interval `(t0, t1]` of a phase: its state as a function of time and
/// the interior samples of the step it belongs to (none for exact phases).
#[derive(Clone, Copy)]
struct Span<'f> {
    t0: f64,
    t1: f64,
    state_at: StateAt<'f>,
    samples: &'f [(f64, [f64; MAX_DIM])],
}

impl<'a> Simulation<'a> {
    /// The simulation a case file describes, with the film model `film`
    /// (None: no film, ruptured from TDC).
    pub fn from_case(
        case: &crate::case::Case,
        film: Option<&'a mut dyn FilmForceModel>,
    ) -> Result<Self, SolverError> {
        let r = &case.run;
        Ok(Self {
            compressor: case.compressor()?,
            valve: case.valve()?,
            initial_gap: case.film.initial_thickness_m,
            rupture: case.rupture()?,
            tilt: case.tilt()?,
            film,
            end_deg: r.end_deg,
            profile_angles_deg: r.profile_angles_deg.clone(),
            rtol: r.rtol,
            jfo_rtol: r.jfo_rtol,
            event_tolerance: r.event_tolerance_s,
            max_step_deg: r.max_step_deg,
            method: case.method()?,
            output: case.output()?,
            output_step_deg: r.output_step_deg,
            max_steps: case.max_steps()?,
            clearance_mass: 0.0,
        })
    }

    pub(crate) fn deg(&self, t: f64) -> f64 {
        (self.compressor.omega * t).to_degrees()
    }

    fn time_of_deg(&self, deg: f64) -> f64 {
        deg.to_radians() / self.compressor.omega
    }

    /// Tolerances and step limits of a phase: `run.rtol`, or `run.jfo_rtol`
    /// on a film with a history (its first-order film bounds the accuracy).
    fn step_settings(&self, phase: Phase) -> StepSettings {
        let history = phase == Phase::Film && self.film.as_ref().is_some_and(|f| f.has_history());
        // Lift (m), velocity (m/s), then pressure (Pa), mass and flow (kg)
        // after rupture or the tilts (rad) and their rates (rad/s) on a
        // tilting film: 1e-9 rad moves the rim by about the lift's 1e-11 m.
        let atol = match self.dim(phase) {
            5 => vec![1e-11, 1e-8, 1e-3, 1e-16, 1e-16],
            6 => vec![1e-11, 1e-8, 1e-9, 1e-6, 1e-9, 1e-6],
            _ => vec![1e-11, 1e-8],
        };
        StepSettings {
            tolerances: Tolerances {
                rtol: if history { self.jfo_rtol } else { self.rtol },
                atol,
            },
            h_max: self.time_of_deg(self.max_step_deg),
            h_min: 1e-15,
            fixed_step: None,
        }
    }

    /// A stepper failure with the crank angle and the phase.
    fn phase_error(&self, e: SolverError, phase: Phase) -> SolverError {
        match e {
            SolverError::Step { t, detail } => SolverError::Integration {
                t,
                crank_deg: self.deg(t),
                detail: format!(
                    "{detail} (phase: {}); tighten run.rtol or lower run.max_step_deg",
                    phase.name()
                ),
            },
            other => other,
        }
    }

    /// Whether the valve tilts on its film (the film phase then has six
    /// components).
    pub(crate) fn tilting(&self) -> bool {
        self.film.as_ref().is_some_and(|f| f.tilts())
    }

    /// Components of a phase's state.
    fn dim(&self, phase: Phase) -> usize {
        match (phase.film_intact(), self.tilting()) {
            (true, true) => 6,
            (true, false) => 2,
            (false, _) => 5,
        }
    }

    /// The valve at rest on its film with slopes `(a_x, a_y)`.
    fn rest_state(&self, tilt_x: f64, tilt_y: f64) -> Vec<f64> {
        if self.tilting() {
            vec![0.0, 0.0, tilt_x, 0.0, tilt_y, 0.0]
        } else {
            vec![0.0, 0.0]
        }
    }

    /// The film's pose at time `t` and film-phase state `y` (two or six
    /// components), with the sealed cylinder pressure.
    pub(crate) fn pose(&self, t: f64, y: &[f64]) -> Pose {
        let c = &self.compressor;
        let tilt = |k: usize| y.get(k).copied().unwrap_or(0.0);
        Pose {
            gap: self.initial_gap + y[0],
            gap_rate: y[1],
            tilt_x: tilt(2),
            tilt_rate_x: tilt(3),
            tilt_y: tilt(4),
            tilt_rate_y: tilt(5),
            p_suction: c.p_suction,
            p_cylinder: c.sealed_pressure(c.omega * t),
        }
    }

    /// The rupture criterion's margin at `(t, y)` of the film phase:
    /// positive while the film holds.
    fn zeta_margin(&mut self, t: f64, y: &[f64]) -> Result<f64, SolverError> {
        let pose = self.pose(t, y);
        let gap = pose.gap;
        match self.rupture {
            RuptureCriterion::DampingRatio(zr) => {
                let c = match self.film.as_mut() {
                    Some(f) => f.lift_damping(&pose)?,
                    None => 0.0,
                };
                Ok(self.valve.damping_ratio(c) - zr)
            }
            RuptureCriterion::Gap(g) => Ok(g - gap),
            RuptureCriterion::Never => Ok(1.0),
        }
    }

    /// Event function `k` of a moving phase at state `y`.
    fn event(&mut self, phase: Phase, k: usize, t: f64, y: &[f64]) -> Result<f64, SolverError> {
        let h_s = self.valve.stop_height;
        Ok(match (phase, k) {
            // rupture margin, lift (seat), distance to the stop, P_s - P_c,
            // distance to the full throat
            (Phase::Film, 0) => self.zeta_margin(t, y)?,
            (Phase::Film, 1) | (Phase::Free, 0) => y[0],
            (Phase::Film, 2) | (Phase::Free, 1) => h_s - y[0],
            (Phase::Free, 2) => self.compressor.p_suction - y[2],
            (Phase::Free, 3) => cylinder::full_throat_lift(self.valve.port_radius) - y[0],
            _ => f64::NAN,
        })
    }

    /// The phase's event functions at `y` (the first `watch().len()` entries).
    fn events(
        &mut self,
        phase: Phase,
        t: f64,
        y: &[f64],
    ) -> Result<[f64; MAX_EVENTS], SolverError> {
        let mut g = [f64::NAN; MAX_EVENTS];
        for (k, gk) in g.iter_mut().enumerate().take(phase.watch().len()) {
            *gk = self.event(phase, k, t, y)?;
        }
        Ok(g)
    }

    /// Lift, velocity and cylinder pressure of a phase's state.
    fn kinematics(&self, phase: Phase, t: f64, y: &[f64]) -> (f64, f64, f64) {
        match phase {
            Phase::Resting => (0.0, 0.0, self.sealed_pressure(t)),
            Phase::Film => (y[0], y[1], self.sealed_pressure(t)),
            Phase::Free => (y[0], y[1], y[2]),
            Phase::Seated => (0.0, 0.0, y[2]),
        }
    }

    fn sealed_pressure(&self, t: f64) -> f64 {
        self.compressor.sealed_pressure(self.compressor.omega * t)
    }

    fn record(&mut self, phase: Phase, t: f64, y: &[f64]) -> Result<Record, SolverError> {
        let c = self.compressor;
        let v = self.valve;
        let (z, vel, p_c) = self.kinematics(phase, t, y);
        let mut r = Record {
            t,
            crank_deg: self.deg(t),
            lift: z,
            velocity: vel,
            film_gap: self.initial_gap + z,
            p_cyl: p_c,
            f_spring: v.spring_force(z),
            film_intact: phase.film_intact(),
            ..Default::default()
        };
        if phase.film_intact() {
            r.m_cyl = self.clearance_mass;
            let pose = self.pose(t, y);
            (r.tilt_x, r.tilt_y) = (pose.tilt_x, pose.tilt_y);
            (r.tilt_rate_x, r.tilt_rate_y) = (pose.tilt_rate_x, pose.tilt_rate_y);
            if let Some(f) = self.film.as_mut() {
                let ff = f.loads_at(t, &pose)?.force;
                r.f_gas = ff.f_gas;
                r.f_surface = ff.f_surface;
                r.f_viscous = ff.f_viscous;
                r.cavity_fraction = ff.cavity_fraction;
            }
        } else {
            let th = c.omega * t;
            r.m_cyl = y[3];
            r.f_gas = v.ruptured_gas_force(c.p_suction, p_c);
            r.mdot = cylinder::valve_mass_flow(
                &c,
                v.discharge_coefficient,
                v.port_radius,
                z,
                p_c,
                y[3],
                c.volume(th),
            );
        }
        Ok(r)
    }

    /// Emits the row of `(t, y)` unless rows are off.
    fn row(&mut self, sink: &mut Sink, phase: Phase, t: f64, y: &[f64]) -> Result<(), SolverError> {
        if sink.mode == OutputMode::None {
            return Ok(());
        }
        let r = self.record(phase, t, y)?;
        (sink.on_record)(&r)
    }

    /// Updates the summary's extremes with one state.
    fn observe_point(&self, st: &mut Stroke, phase: Phase, t: f64, y: &[f64]) {
        let (z, vel, p) = self.kinematics(phase, t, y);
        let s = &mut st.summary;
        s.min_cylinder_pressure = s.min_cylinder_pressure.min(p);
        let f_k = self.valve.spring_force(z);
        s.max_spring_force = s.max_spring_force.max(f_k);
        if !st.first_opening_done {
            s.max_velocity_first_opening = s.max_velocity_first_opening.max(vel);
            s.max_spring_force_first_opening = s.max_spring_force_first_opening.max(f_k);
        }
    }

    /// Everything the interval `(t0, t1]` of a phase contributes: grid (or
    /// step) rows, film profiles, the pressure at BDC and the extremes of
    /// the summary, all from `state_at`.
    fn sample_interval(
        &mut self,
        st: &mut Stroke,
        sink: &mut Sink,
        phase: Phase,
        span: Span,
    ) -> Result<(), SolverError> {
        let Span {
            t0, t1, state_at, ..
        } = span;
        let mut y = vec![0.0; st.y.len()];
        let slack = 1e-12 * t1.abs().max(1e-9);
        if sink.mode == OutputMode::Grid {
            while sink.grid_time(st.next_grid) <= t1 + slack {
                let t = sink.grid_time(st.next_grid);
                st.next_grid += 1;
                if t <= t0 - slack {
                    continue;
                }
                state_at(t, &mut y);
                self.row(sink, phase, t, &y)?;
                if t >= sink.t_end {
                    break;
                }
            }
        } else if sink.mode == OutputMode::Steps {
            state_at(t1, &mut y);
            self.row(sink, phase, t1, &y)?;
        }
        while st.next_profile < sink.profiles.len() && sink.profiles[st.next_profile] <= t1 + slack
        {
            let t = sink.profiles[st.next_profile];
            st.next_profile += 1;
            if phase.film_intact() {
                state_at(t, &mut y);
                self.profile(sink, t, &y)?;
            }
        }
        if st.summary.cylinder_pressure_at_bdc.is_none() && sink.t_bdc <= t1 + slack {
            state_at(sink.t_bdc, &mut y);
            st.summary.cylinder_pressure_at_bdc = Some(self.kinematics(phase, sink.t_bdc, &y).2);
        }
        if st.summary.lift_off_deg.is_some() {
            st.suction_work += self.suction_work(phase, span);
        }
        self.observe_interval(st, phase, span);
        Ok(())
    }

    /// `integral_{t0}^{t1} (P_s - P_c) V' dt` on the interval's state, by the
    /// 4-point Gauss-Legendre rule (the dense output is a polynomial of
    /// degree 3 or 4 on a step; exact phases are smooth over a scan step).
    fn suction_work(&self, phase: Phase, span: Span) -> f64 {
        const X: [f64; 4] = [
            -0.861_136_311_594_052_6,
            -0.339_981_043_584_856_3,
            0.339_981_043_584_856_3,
            0.861_136_311_594_052_6,
        ];
        const W: [f64; 4] = [
            0.347_854_845_137_453_8,
            0.652_145_154_862_546_1,
            0.652_145_154_862_546_1,
            0.347_854_845_137_453_8,
        ];
        let (mid, half) = (0.5 * (span.t0 + span.t1), 0.5 * (span.t1 - span.t0));
        if half <= 0.0 {
            return 0.0;
        }
        let c = &self.compressor;
        let mut y = [0.0; MAX_DIM];
        let dim = self.dim(phase);
        X.iter()
            .zip(W)
            .map(|(x, w)| {
                let t = mid + half * x;
                (span.state_at)(t, &mut y[..dim]);
                let p = self.kinematics(phase, t, &y[..dim]).2;
                w * (c.p_suction - p) * c.volume_rate(c.omega * t)
            })
            .sum::<f64>()
            * half
    }

    /// Peaks of velocity (before the first impact) and lift, and the
    /// minimum pressure, over `[t0, t1]` on the dense output, from the
    /// step's interior samples.
    fn observe_interval(&self, st: &mut Stroke, phase: Phase, span: Span) {
        let Span {
            t0,
            t1,
            state_at,
            samples,
        } = span;
        let dim = st.y.len();
        let mut y1 = [0.0; MAX_DIM];
        state_at(t1, &mut y1[..dim]);
        self.observe_point(st, phase, t1, &y1[..dim]);
        if matches!(phase, Phase::Resting | Phase::Seated) || t1 <= t0 {
            return; // exact phases: z = v = 0 and a monotone pressure
        }
        let mut y0 = [0.0; MAX_DIM];
        state_at(t0, &mut y0[..dim]);
        // t0, the samples before t1, t1 (an event can end the step early).
        let mut ts = [0.0; STEP_SAMPLES + 2];
        let mut states = [&y0; STEP_SAMPLES + 2];
        let mut n = 1;
        ts[0] = t0;
        for (t, y) in samples.iter().filter(|s| s.0 < t1) {
            ts[n] = *t;
            states[n] = y;
            n += 1;
        }
        ts[n] = t1;
        states[n] = &y1;
        let (ts, states) = (&ts[..=n], &states[..=n]);
        let peak = |k: usize, sign: f64| {
            let mut v = [0.0; STEP_SAMPLES + 2];
            for (vi, y) in v.iter_mut().zip(states) {
                *vi = sign * y[k];
            }
            let v = &v[..ts.len()];
            let f = |t: f64| {
                let mut y = [0.0; MAX_DIM];
                state_at(t, &mut y[..dim]);
                sign * y[k]
            };
            sign * events::maximum(f, ts, v).1
        };
        let z = peak(0, 1.0);
        let f_k = self.valve.spring_force(z);
        let first = !st.first_opening_done;
        let v = if first { peak(1, 1.0) } else { 0.0 };
        let p = if phase == Phase::Free {
            peak(2, -1.0)
        } else {
            f64::INFINITY
        };
        let s = &mut st.summary;
        s.max_spring_force = s.max_spring_force.max(f_k);
        s.min_cylinder_pressure = s.min_cylinder_pressure.min(p);
        if first {
            s.max_velocity_first_opening = s.max_velocity_first_opening.max(v);
            s.max_spring_force_first_opening = s.max_spring_force_first_opening.max(f_k);
        }
    }

    /// The film's pressure at `(t, y)` of a film phase (resting: `y` is the
    /// rest state, `z = v = 0` and the tilts at rest).
    fn profile(&mut self, sink: &mut Sink, t: f64, y: &[f64]) -> Result<(), SolverError> {
        let pose = self.pose(t, y);
        let deg = self.deg(t);
        if let Some(f) = self.film.as_mut() {
            if let Some(p) = f.profile_at(&pose)? {
                (sink.on_profile)(deg, &p)?;
            }
        }
        Ok(())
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

    /// Phase 1: at rest on the film until the opening force turns positive.
    fn rest_on_film(&mut self, st: &mut Stroke, sink: &mut Sink) -> Result<(), SolverError> {
        let c = self.compressor;
        // At rest: z = 0 and all rates zero, the tilts where they were left.
        let y_rest = st.y.clone();
        let open_force = |s: &mut Self, t: f64| -> Result<f64, SolverError> {
            let pose = s.pose(t, &y_rest);
            let f = match s.film.as_mut() {
                Some(m) => m.loads(&pose)?.force.f_film,
                None => s.valve.ruptured_gas_force(c.p_suction, pose.p_cylinder),
            };
            Ok(f - s.valve.preload)
        };
        let scan = self.time_of_deg(REST_SCAN_DEG);
        let rest: StateAt = &|_, y: &mut [f64]| y.copy_from_slice(&y_rest);
        while st.t < sink.t_end {
            let t1 = (st.t + scan).min(sink.t_end);
            if open_force(self, t1)? > 0.0 {
                let (mut lo, mut hi) = (st.t, t1);
                while hi - lo > self.event_tolerance {
                    let mid = 0.5 * (lo + hi);
                    if open_force(self, mid)? > 0.0 {
                        hi = mid
                    } else {
                        lo = mid
                    }
                }
                self.sample_interval(
                    st,
                    sink,
                    Phase::Resting,
                    Span {
                        t0: st.t,
                        t1: hi,
                        state_at: rest,
                        samples: &[],
                    },
                )?;
                st.t = hi;
                st.phase = Phase::Film;
                st.summary.events += 1;
                if let Some(f) = self.film.as_mut() {
                    f.reset(
                        hi,
                        self.initial_gap,
                        c.p_suction,
                        c.sealed_pressure(c.omega * hi),
                    )?;
                }
                st.summary.lift_off_deg.get_or_insert(self.deg(hi));
                return self.row(sink, Phase::Film, hi, &y_rest);
            }
            self.sample_interval(
                st,
                sink,
                Phase::Resting,
                Span {
                    t0: st.t,
                    t1,
                    state_at: rest,
                    samples: &[],
                },
            )?;
            st.t = t1;
        }
        Ok(())
    }

    /// Phase 4: seated after rupture until the gas force opens the valve.
    fn rest_on_seat(&mut self, st: &mut Stroke, sink: &mut Sink) -> Result<(), SolverError> {
        let c = self.compressor;
        let (ts, ps) = st.seat_ref;
        let p_at =
            move |t: f64| ps * (c.volume(c.omega * ts) / c.volume(c.omega * t)).powf(c.exponent);
        let reopen =
            |s: &Self, t: f64| s.valve.ruptured_gas_force(c.p_suction, p_at(t)) - s.valve.preload;
        let (m, q) = (st.y[3], st.y[4]);
        let seated = move |t: f64, y: &mut [f64]| {
            y.copy_from_slice(&[0.0, 0.0, p_at(t), m, q]);
        };
        let scan = self.time_of_deg(REST_SCAN_DEG);
        while st.t < sink.t_end {
            let t1 = (st.t + scan).min(sink.t_end);
            if reopen(self, t1) > 0.0 {
                let (mut lo, mut hi) = (st.t, t1);
                while hi - lo > self.event_tolerance {
                    let mid = 0.5 * (lo + hi);
                    if reopen(self, mid) > 0.0 {
                        hi = mid
                    } else {
                        lo = mid
                    }
                }
                self.sample_interval(
                    st,
                    sink,
                    Phase::Seated,
                    Span {
                        t0: st.t,
                        t1: hi,
                        state_at: &seated,
                        samples: &[],
                    },
                )?;
                st.t = hi;
                seated(hi, &mut st.y);
                st.phase = Phase::Free;
                st.summary.events += 1;
                st.summary.closing_deg = None;
                st.suction_work_at_close = None;
                st.summary.lift_off_deg.get_or_insert(self.deg(hi));
                return Ok(());
            }
            self.sample_interval(
                st,
                sink,
                Phase::Seated,
                Span {
                    t0: st.t,
                    t1,
                    state_at: &seated,
                    samples: &[],
                },
            )?;
            st.t = t1;
            seated(t1, &mut st.y);
        }
        Ok(())
    }

    /// One accepted step of the phase's system.
    fn step(
        &mut self,
        phase: Phase,
        branches: Branches,
        stepper: &mut dyn Stepper,
        t_stop: f64,
    ) -> Result<(), SolverError> {
        let r = match phase {
            Phase::Film => stepper.step(
                &mut FilmSystem {
                    sim: self,
                    branches,
                },
                t_stop,
            ),
            _ => stepper.step(
                &mut FreeSystem {
                    sim: self,
                    branches,
                },
                t_stop,
            ),
        };
        r.map_err(|e| self.phase_error(e, phase))
    }

    fn reset(
        &mut self,
        phase: Phase,
        branches: Branches,
        stepper: &mut dyn Stepper,
        t: f64,
        y: &[f64],
    ) -> Result<(), SolverError> {
        let r = match phase {
            Phase::Film => stepper.reset(
                &mut FilmSystem {
                    sim: self,
                    branches,
                },
                t,
                y,
            ),
            _ => stepper.reset(
                &mut FreeSystem {
                    sim: self,
                    branches,
                },
                t,
                y,
            ),
        };
        r.map_err(|e| self.phase_error(e, phase))
    }

    /// Phases 2 and 3: a new stepper, adaptive steps until an event or the
    /// end of the run, then the event's reset.
    fn fly(&mut self, st: &mut Stroke, sink: &mut Sink) -> Result<(), SolverError> {
        let phase = st.phase;
        let method = match phase {
            Phase::Film => self.method.film_phase(),
            _ => self.method.free_phase(),
        };
        let dim = st.y.len();
        let mut stepper = integrator::stepper(method, dim, self.step_settings(phase));
        let hit = self.fly_until_event(st, sink, stepper.as_mut());
        st.stats += stepper.stats();
        match hit? {
            Some(which) => {
                st.summary.events += 1;
                self.handle_event(st, sink, phase, which)
            }
            None => Ok(()),
        }
    }

    /// Steps of the current phase from `st` until an event (its index) or
    /// the end of the run (None); `st` holds the state reached.
    fn fly_until_event(
        &mut self,
        st: &mut Stroke,
        sink: &mut Sink,
        stepper: &mut dyn Stepper,
    ) -> Result<Option<usize>, SolverError> {
        let phase = st.phase;
        let dim = st.y.len();
        let branches = Branches::at(&self.valve, st.y[0], st.y[1]);
        self.reset(phase, branches, stepper, st.t, &st.y)?;
        let mut g0 = self.events(phase, st.t, &st.y)?;
        let watch = phase.watch();
        let mut buf = vec![0.0; dim];
        let mut samples = Samples::default();
        loop {
            let used = st.stats.steps
                + st.stats.rejected
                + stepper.stats().steps
                + stepper.stats().rejected;
            if used >= self.max_steps {
                return Err(SolverError::Integration {
                    t: st.t,
                    crank_deg: self.deg(st.t),
                    detail: format!(
                        "the run took more than run.max_steps = {} step attempts (phase: {}); \
                         raise run.max_steps, or check the case (a very light valve or a very stiff spring needs tiny steps)",
                        self.max_steps,
                        phase.name()
                    ),
                });
            }
            self.step(phase, branches, stepper, sink.t_end)?;
            let (t0, t1) = (stepper.t_prev(), stepper.t());
            let g1 = self.events(phase, t1, stepper.y())?;
            let dense = &*stepper;
            // Interior samples of the step, shared by events and peaks.
            let mut states = [(0.0, [0.0; MAX_DIM]); STEP_SAMPLES];
            samples.clear();
            for (j, (t, y)) in states.iter_mut().enumerate() {
                *t = t0 + (t1 - t0) * (j + 1) as f64 / (STEP_SAMPLES + 1) as f64;
                dense.dense(*t, &mut y[..dim]);
                samples.t.push(*t);
                for (k, w) in watch.iter().enumerate() {
                    let g = if w.sampled {
                        self.event(phase, k, *t, &y[..dim])?
                    } else {
                        f64::NAN
                    };
                    samples.g.push(g);
                }
            }
            let tol = self.event_tolerance;
            let hit = events::earliest(
                |k, t| {
                    dense.dense(t, &mut buf);
                    self.event(phase, k, t, &buf)
                },
                watch,
                t0,
                t1,
                &g0[..watch.len()],
                &g1[..watch.len()],
                &samples,
                tol,
            )?;
            let t_acc = hit.as_ref().map_or(t1, |h| h.t);
            // The state where the step is accepted: the interpolant at an
            // event, else the step's own end.
            let mut y_acc = dense.y().to_vec();
            if hit.is_some() {
                dense.dense(t_acc, &mut y_acc);
            }
            let state_at: StateAt = &|t, y| dense.dense(t, y);
            self.sample_interval(
                st,
                sink,
                phase,
                Span {
                    t0,
                    t1: t_acc,
                    state_at,
                    samples: &states,
                },
            )?;
            if phase == Phase::Film {
                self.commit_film(t_acc, &y_acc)?;
            }
            st.t = t_acc;
            st.y = y_acc;
            if let Some(hit) = hit {
                return Ok(Some(hit.which));
            }
            if t1 >= sink.t_end {
                return Ok(None);
            }
            g0 = g1;
        }
    }

    /// The state reset of an event and the row after it.
    fn handle_event(
        &mut self,
        st: &mut Stroke,
        sink: &mut Sink,
        phase: Phase,
        which: usize,
    ) -> Result<(), SolverError> {
        let c = self.compressor;
        let t = st.t;
        // The row just before the event.
        if sink.mode == OutputMode::Grid {
            let y = st.y.clone();
            self.row(sink, phase, t, &y)?;
        }
        match (phase, which) {
            (Phase::Film, 0) => {
                // Rupture: the force jumps, the cylinder starts filling.
                st.summary.rupture_deg = Some(self.deg(t));
                let pose = self.pose(t, &st.y);
                st.summary.tilt_at_rupture = Some(pose.tilt_x.hypot(pose.tilt_y));
                // The plate levels: its tilts are dropped with the film.
                let p = c.sealed_pressure(c.omega * t);
                st.m_handover = c.mass_at_handover(p, c.omega * t);
                st.y = vec![st.y[0].max(0.0), st.y[1], p, st.m_handover, 0.0];
                st.phase = Phase::Free;
            }
            (Phase::Film, 1) => {
                // Back on the seat with the film intact: it stops there,
                // tilted as it came down.
                st.phase = Phase::Resting;
                let pose = self.pose(t, &st.y);
                st.y = self.rest_state(pose.tilt_x, pose.tilt_y);
            }
            (Phase::Free, 0) => {
                st.summary.impacts += 1;
                if st.summary.first_impact_deg.is_none() {
                    st.summary.first_impact_deg = Some(self.deg(t));
                    st.first_opening_done = true;
                }
                let rebound = -self.valve.restitution * st.y[1];
                st.y[0] = 0.0;
                let closing =
                    self.valve.ruptured_gas_force(c.p_suction, st.y[2]) - self.valve.preload <= 0.0;
                if rebound < RESEAT_SPEED && closing {
                    st.y[1] = 0.0;
                    st.phase = Phase::Seated;
                    st.seat_ref = (t, st.y[2]);
                    st.summary.closing_deg = Some(self.deg(t));
                    st.suction_work_at_close = Some(st.suction_work);
                } else {
                    st.y[1] = rebound.max(RESEAT_SPEED);
                }
            }
            _ => {} // the stop or P_c = P_s: restart only
        }
        let y = st.y.clone();
        self.observe_point(st, st.phase, t, &y);
        self.row(sink, st.phase, t, &y)
    }

    /// Runs the stroke; `on_record` gets the output rows (see
    /// [`OutputMode`]), `on_profile` the film profiles at the requested angles.
    pub fn run(
        &mut self,
        on_record: impl FnMut(&Record) -> Result<(), SolverError>,
        on_profile: impl FnMut(f64, &Profile) -> Result<(), SolverError>,
    ) -> Result<Summary, SolverError> {
        let (summary, result) = self.run_partial(on_record, on_profile);
        result.map(|()| summary)
    }

    /// As [`run`](Self::run), and when the run fails part way the summary
    /// of what it did up to the failure (events, peaks, counters) beside
    /// the error.
    pub fn run_partial(
        &mut self,
        mut on_record: impl FnMut(&Record) -> Result<(), SolverError>,
        mut on_profile: impl FnMut(f64, &Profile) -> Result<(), SolverError>,
    ) -> (Summary, Result<(), SolverError>) {
        if let Err(e) = self.validate() {
            return (Summary::default(), Err(e));
        }
        let c = self.compressor;
        let t_end = self.time_of_deg(self.end_deg);
        let mut profiles: Vec<f64> = self
            .profile_angles_deg
            .iter()
            .map(|d| self.time_of_deg(*d))
            .filter(|t| *t <= t_end)
            .collect();
        profiles.sort_by(f64::total_cmp);
        let mut sink = Sink {
            on_record: &mut on_record,
            on_profile: &mut on_profile,
            mode: self.output,
            grid_dt: self.time_of_deg(self.output_step_deg),
            profiles,
            t_bdc: self.time_of_deg(180.0),
            t_end,
        };
        let m0 = c.mass_at_handover(c.p_discharge, 0.0);
        self.clearance_mass = m0;
        let mut st = Stroke {
            phase: Phase::Resting,
            t: 0.0,
            y: self.rest_state(self.tilt.initial, 0.0),
            summary: Summary {
                ideal_opening_deg: c.ideal_opening_angle().to_degrees(),
                min_cylinder_pressure: f64::INFINITY,
                end_deg: self.end_deg,
                ..Default::default()
            },
            stats: IntegratorStats::default(),
            first_opening_done: false,
            m_handover: m0,
            seat_ref: (0.0, c.p_discharge),
            next_grid: 0,
            next_profile: 0,
            suction_work: 0.0,
            suction_work_at_close: None,
        };
        // Ruptured from the start?
        let y_start = st.y.clone();
        let margin = match self.zeta_margin(0.0, &y_start) {
            Ok(m) => m,
            Err(e) => return (st.summary, Err(e)),
        };
        if self.film.is_none() || margin <= 0.0 {
            st.summary.rupture_deg = Some(0.0);
            st.phase = Phase::Seated;
            st.y = vec![0.0, 0.0, c.p_discharge, m0, 0.0];
        }
        let y0 = st.y.clone();
        let phase0 = st.phase;
        let start: StateAt = &|_, y| y.copy_from_slice(&y0);
        let span = Span {
            t0: 0.0,
            t1: 0.0,
            state_at: start,
            samples: &[],
        };
        let result = self
            .sample_interval(&mut st, &mut sink, phase0, span)
            .and_then(|()| self.run_phases(&mut st, &mut sink));
        // Summary counters also when the run failed part way.
        let s = &mut st.summary;
        s.steps = st.stats.steps;
        s.rejected_steps = st.stats.rejected;
        s.newton_iterations = st.stats.newton_iterations;
        s.rhs_evaluations = st.stats.rhs_evaluations;
        s.jacobian_evaluations = st.stats.jacobians;
        s.delay_deg = match (s.lift_off_deg, s.rupture_deg) {
            (Some(l), Some(r)) => Some(l.max(r) - s.ideal_opening_deg),
            _ => None,
        };
        if !st.phase.film_intact() {
            s.mass_balance_error = ((st.y[3] - st.m_handover) - st.y[4]).abs() / st.y[3];
        }
        if !s.min_cylinder_pressure.is_finite() {
            s.min_cylinder_pressure = 0.0;
        }
        // Capacity: seated after the last closing there is no flow, so the
        // mass at the end is the mass at the closing.
        s.clearance_mass = m0;
        s.trapped_mass = if st.phase.film_intact() { m0 } else { st.y[3] };
        s.inducted_mass = s.trapped_mass - s.clearance_mass;
        s.volumetric_efficiency = s.inducted_mass / c.swept_mass();
        s.ideal_volumetric_efficiency = c.ideal_volumetric_efficiency();
        s.suction_loss = st.suction_work_at_close.unwrap_or(st.suction_work);
        (st.summary, result)
    }

    fn run_phases(&mut self, st: &mut Stroke, sink: &mut Sink) -> Result<(), SolverError> {
        while st.t < sink.t_end * (1.0 - 1e-15) {
            match st.phase {
                Phase::Resting => self.rest_on_film(st, sink)?,
                Phase::Seated => self.rest_on_seat(st, sink)?,
                Phase::Film | Phase::Free => self.fly(st, sink)?,
            }
        }
        Ok(())
    }

    fn validate(&self) -> Result<(), SolverError> {
        use crate::error::check;
        self.compressor.validate()?;
        self.valve.validate()?;
        check(
            "film.initial_thickness_m",
            self.initial_gap,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        if self.tilting() {
            self.tilt
                .validate(self.initial_gap, self.valve.outer_radius())?;
        } else if self.tilt.initial != 0.0 {
            return Err(SolverError::Case(format!(
                "film.initial_tilt_rad = {:e} needs a film the valve can tilt on (film.model = \"fem2d\")",
                self.tilt.initial
            )));
        }
        check_run_settings(&RunSettings {
            end_deg: self.end_deg,
            rtol: self.rtol,
            jfo_rtol: self.jfo_rtol,
            output_step_deg: self.output_step_deg,
            event_tolerance_s: self.event_tolerance,
            max_step_deg: self.max_step_deg,
        })?;
        Ok(())
    }
}

/// The numeric `[run]` settings of a simulation, for [`check_run_settings`].
pub(crate) struct RunSettings {
    pub end_deg: f64,
    pub rtol: f64,
    pub jfo_rtol: f64,
    pub output_step_deg: f64,
    pub event_tolerance_s: f64,
    pub max_step_deg: f64,
}

/// The admissible ranges of the `[run]` settings, checked alike by the case
/// file and by the simulation; messages name the case key.
pub(crate) fn check_run_settings(r: &RunSettings) -> Result<(), SolverError> {
    use crate::error::check;
    check("run.end_deg", r.end_deg, "in (0, 360]", |v| {
        v > 0.0 && v <= 360.0
    })?;
    check("run.rtol", r.rtol, "in [1e-12, 1e-3]", |v| {
        (1e-12..=1e-3).contains(&v)
    })?;
    check("run.jfo_rtol", r.jfo_rtol, "in [1e-10, 1e-2]", |v| {
        (1e-10..=1e-2).contains(&v)
    })?;
    check(
        "run.output_step_deg",
        r.output_step_deg,
        "finite and > 0",
        |v| v > 0.0,
    )?;
    check(
        "run.event_tolerance_s",
        r.event_tolerance_s,
        "finite and > 0",
        |v| v > 0.0,
    )?;
    check("run.max_step_deg", r.max_step_deg, "in (0, 30]", |v| {
        v > 0.0 && v <= 30.0
    })?;
    Ok(())
}
