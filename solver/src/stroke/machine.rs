//! The compressor as a hybrid system: the valves (one for a suction
//! stroke, two for the cycle), each in its phase, and the gas in the
//! cylinder, advanced in time between events (docs/model.md, valve
//! dynamics to the cycle).
//!
//! Two kinds of interval alternate:
//! * *exact*, when nothing moves (every valve resting on its film or seated,
//!   the gas sealed or delivering ideally): the state is known in closed
//!   form; the opening of a valve (its net force turning positive) is
//!   bracketed on a [`REST_SCAN_DEG`] scan and bisected to the event
//!   tolerance ([`Machine::advance_exact`]);
//! * *moving*, integrated ([`Machine::fly`]): adaptive steps of the moving
//!   parts ([`super::systems`]), events located on the dense output of each
//!   accepted step ([`super::events`]), output rows and peaks taken from
//!   the same interpolant ([`super::sampling`]), a restart after every
//!   event with the state reset of [`super::transitions`].

use std::str::FromStr;

use super::cylinder::Compressor;
use super::events::{self, Samples, Watch};
use super::gas::Gas;
use super::integrator::{self, IntegratorStats, Method, StepSettings, Stepper, Tolerances};
use super::sampling::{Sink, Span, StateAt, Tally, STEP_SAMPLES};
use super::systems::{Branches, Layout, Moving, MAX_VALVES};
use super::valve::{Coords, Phase, Valve, ValveEvent};
use crate::SolverError;

/// Scan step of the exact intervals for an opening, degrees: the bracket
/// that bisection then narrows to the event tolerance. The opening force
/// changes sign once in a resting interval of the default case (the sealed
/// pressure is monotone between TDC and BDC); a window of opening shorter
/// than this would be missed.
pub const REST_SCAN_DEG: f64 = 0.25;

/// Components of the integrated state, at most: two tilting valves and the
/// open cylinder with two flows.
pub(crate) const MAX_DIM: usize = 16;

/// Event functions watched at once, at most.
const MAX_EVENTS: usize = 12;

/// The integrators of the two kinds of moving interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StrokeMethod {
    /// Radau IIA(5) while a valve moves on its film, Dopri5 otherwise (the default).
    RadauDopri,
    /// Radau IIA(5) throughout.
    Radau,
    /// The order-2 SDIRK throughout (for comparison).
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

/// The integration settings of `[run]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Relative tolerance of the local error.
    pub rtol: f64,
    /// Relative tolerance while a film with a history (jfo) moves.
    pub jfo_rtol: f64,
    /// Event location tolerance, s.
    pub event_tolerance: f64,
    /// Largest step, degrees of crank.
    pub max_step_deg: f64,
    pub method: StrokeMethod,
    /// Step attempts (accepted and rejected) before the run fails.
    pub max_steps: usize,
}

/// What an event is: a valve's, or the ideal discharge's start.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum EventId {
    Valve(usize, ValveEvent),
    /// The cylinder reaches the discharge pressure (ideal discharge).
    DeliveryStarts,
}

/// The ideal discharge (no valve; `P_c` never exceeds `P_d`): when each
/// delivery started and ended, and the mass it delivered before the
/// current one, kg (negative: out of the cylinder).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IdealDischarge {
    /// `(cycle, start, end)`, s.
    pub deliveries: Vec<(usize, f64, Option<f64>)>,
    pub flow: f64,
}

/// The valves, the gas, the integrated state and its counters.
pub struct Machine<'f> {
    pub compressor: Compressor,
    /// The suction valve, then the discharge valve if it is dynamic.
    pub valves: Vec<Valve<'f>>,
    /// Some: the discharge is ideal.
    pub ideal: Option<IdealDischarge>,
    pub gas: Gas,
    pub settings: Settings,
    pub t: f64,
    /// The integrated state, packed by `layout`.
    pub(crate) y: Vec<f64>,
    pub(crate) layout: Layout,
    /// `(P_c, M)` at the last restart while the cylinder is open.
    pub(crate) pm: (f64, f64),
    pub stats: IntegratorStats,
    pub events: usize,
    /// The cycle under way (0 for a stroke).
    pub cycle: usize,
    /// Integrals and extremes of the cylinder since the last reset.
    pub tally: Tally,
    /// The mass handed to the open model at the first rupture, kg.
    pub handover_mass: Option<f64>,
}

impl<'f> Machine<'f> {
    /// The machine at TDC of the first cycle: every valve at rest on its
    /// film (or seated, ruptured from the start, when the film cannot hold:
    /// no film, or `zeta(h_0) < zeta_r`), the gas sealed at `P_d`.
    pub fn new(
        compressor: Compressor,
        valves: Vec<Valve<'f>>,
        ideal: bool,
        settings: Settings,
    ) -> Result<Self, SolverError> {
        let mut m = Self {
            compressor,
            valves,
            ideal: ideal.then(IdealDischarge::default),
            gas: Gas::at_tdc(&compressor),
            settings,
            t: 0.0,
            y: Vec::new(),
            layout: Layout::default(),
            pm: (0.0, 0.0),
            stats: IntegratorStats::default(),
            events: 0,
            cycle: 0,
            tally: Tally::default(),
            handover_mass: None,
        };
        let p = compressor.p_discharge;
        for v in &mut m.valves {
            let q = v.q;
            let pose = v.pose(&q, p);
            if v.film.is_none() || v.zeta_margin(&pose)? <= 0.0 {
                v.phase = Phase::Seated;
                v.q = [0.0; 6];
                v.log.ruptured_at_start = true;
            }
        }
        Ok(m)
    }

    pub(crate) fn deg(&self, t: f64) -> f64 {
        self.compressor.crank_deg(t)
    }

    /// `(P_c, M)` at time `t` with the integrated state `y`.
    pub(crate) fn gas_at(&self, t: f64, y: &[f64]) -> (f64, f64) {
        let c = &self.compressor;
        match self.gas {
            Gas::Open => {
                let g = self.layout.gas.unwrap_or(0);
                (y[g], y[g + 1])
            }
            Gas::Sealed(s) => (s.pressure(c, t), s.mass),
            Gas::Delivering(d) => (c.p_discharge, d.mass(c, t)),
        }
    }

    /// Valve `k`'s coordinates with the integrated state `y`.
    pub(crate) fn coords_at(&self, k: usize, y: &[f64]) -> Coords {
        let mut q = self.valves[k].q;
        let s = self.layout.slice(k, y);
        q[..s.len()].copy_from_slice(s);
        q
    }

    /// The integral of the flow through valve `k` so far, kg.
    pub fn flow_through(&self, k: usize) -> f64 {
        match self.layout.flow[k] {
            Some(o) if o < self.y.len() => self.y[o],
            _ => self.valves[k].flow,
        }
    }

    /// `(P_c, M)` now.
    pub fn gas_now(&self) -> (f64, f64) {
        self.gas_at(self.t, &self.y)
    }

    /// Takes the integrated state into the parts (before a phase change).
    pub(crate) fn unpack(&mut self) {
        let lay = self.layout;
        for k in 0..self.valves.len() {
            let (o, d) = lay.valve[k];
            let y = &self.y[o..o + d];
            self.valves[k].q[..d].copy_from_slice(y);
            if let Some(f) = lay.flow[k] {
                self.valves[k].flow = self.y[f];
            }
        }
        if let Some(g) = lay.gas {
            self.pm = (self.y[g], self.y[g + 1]);
        }
    }

    /// Packs the parts into the state of the current phases' layout.
    pub(crate) fn pack(&mut self) {
        let lay = self.layout_of_phases();
        let mut y = vec![0.0; lay.dim];
        for (k, v) in self.valves.iter().enumerate() {
            let (o, d) = lay.valve[k];
            y[o..o + d].copy_from_slice(&v.q[..d]);
            if let Some(f) = lay.flow[k] {
                y[f] = v.flow;
            }
        }
        if let Some(g) = lay.gas {
            y[g] = self.pm.0;
            y[g + 1] = self.pm.1;
        }
        self.layout = lay;
        self.y = y;
    }

    /// Tolerances and step limits of the moving interval: `run.rtol`, or
    /// `run.jfo_rtol` while a film with a history moves.
    fn step_settings(&self) -> StepSettings {
        let history = self.valves.iter().any(|v| v.film_history());
        let s = &self.settings;
        StepSettings {
            tolerances: Tolerances {
                rtol: if history { s.jfo_rtol } else { s.rtol },
                atol: self.atol(),
            },
            h_max: self.compressor.time_of_deg(s.max_step_deg),
            h_min: 1e-15,
            fixed_step: None,
        }
    }

    /// A stepper failure with the crank angle and the phases.
    fn phase_error(&self, e: SolverError) -> SolverError {
        match e {
            SolverError::Step { t, detail } => SolverError::Integration {
                t,
                crank_deg: self.deg(t),
                detail: format!(
                    "{detail} (phase: {}); tighten run.rtol or lower run.max_step_deg",
                    self.phase_names()
                ),
            },
            other => other,
        }
    }

    /// The phases of the valves, for messages.
    pub(crate) fn phase_names(&self) -> String {
        match self.valves.as_slice() {
            [v] => v.phase.name().to_string(),
            vs => vs
                .iter()
                .map(|v| format!("{} {}", v.side.name(), v.phase.name()))
                .collect::<Vec<_>>()
                .join(", "),
        }
    }

    /// The events of the current phases: those that end a step, and the
    /// markers (recorded where they fall, no restart).
    fn event_lists(&self) -> (EventList, EventList) {
        const fn w(either_way: bool, sampled: bool) -> Watch {
            Watch {
                either_way,
                sampled,
            }
        }
        let mut act = EventList::default();
        let mut mark = EventList::default();
        for (k, v) in self.valves.iter().enumerate() {
            for &e in v.events() {
                use ValveEvent::*;
                let watch = match (v.phase, e) {
                    (_, Crossing) => {
                        mark.push(EventId::Valve(k, e), w(false, true));
                        continue;
                    }
                    // The rupture margin (a film solve on a non-flat seat)
                    // is monotone in the lift; the opening force of a
                    // sealed valve is a film solve (a QP with cavitation).
                    (_, Rupture | Opens) => w(false, false),
                    (Phase::Film, Floor) | (Phase::Free, Seat) | (_, LiftOff) => w(false, true),
                    _ => w(true, true),
                };
                act.push(EventId::Valve(k, e), watch);
            }
        }
        if self.ideal.is_some() && !matches!(self.gas, Gas::Delivering(_)) {
            act.push(EventId::DeliveryStarts, w(false, false));
        }
        (act, mark)
    }

    /// Event function `id` at `(t, y)`.
    fn event(&mut self, id: EventId, t: f64, y: &[f64]) -> Result<f64, SolverError> {
        let (p, _) = self.gas_at(t, y);
        self.event_with(id, y, p)
    }

    /// Event function `id` at the state `y` with the cylinder at `p`.
    fn event_with(&mut self, id: EventId, y: &[f64], p: f64) -> Result<f64, SolverError> {
        match id {
            EventId::Valve(k, e) => {
                let q = self.coords_at(k, y);
                self.valves[k].event(e, &q, p)
            }
            EventId::DeliveryStarts => Ok(self.compressor.p_discharge - p),
        }
    }

    /// The functions of `list` at `(t, y)`, sampled ones only when `sampled`.
    fn event_values(
        &mut self,
        list: &EventList,
        t: f64,
        y: &[f64],
    ) -> Result<[f64; MAX_EVENTS], SolverError> {
        let (p, _) = self.gas_at(t, y);
        let mut g = [f64::NAN; MAX_EVENTS];
        for (gk, id) in g.iter_mut().zip(&list.ids[..list.n]) {
            *gk = self.event_with(*id, y, p)?;
        }
        Ok(g)
    }

    /// Advances to `t_stop` (a run's end, a cycle's TDC), interval by interval.
    pub(crate) fn advance(&mut self, sink: &mut Sink, t_stop: f64) -> Result<(), SolverError> {
        self.advance_until(sink, t_stop, &|_| false)
    }

    /// As [`advance`](Self::advance), stopping early at the first event
    /// (or opening) after which `done` holds.
    pub(crate) fn advance_until(
        &mut self,
        sink: &mut Sink,
        t_stop: f64,
        done: &dyn Fn(&Self) -> bool,
    ) -> Result<(), SolverError> {
        while self.t < t_stop * (1.0 - 1e-15) {
            if self.layout.dim == 0 {
                self.advance_exact(sink, t_stop)?;
            } else {
                self.fly(sink, t_stop)?;
            }
            if done(self) {
                break;
            }
        }
        Ok(())
    }

    /// An exact interval: scans for the first opening (and for the ideal
    /// discharge's start), records the crossings, samples the interval.
    fn advance_exact(&mut self, sink: &mut Sink, t_stop: f64) -> Result<(), SolverError> {
        let scan = self.compressor.time_of_deg(REST_SCAN_DEG);
        let tol = self.settings.event_tolerance;
        let none: StateAt = &|_, _| {};
        let mut p0 = self.gas_at(self.t, &[]).0;
        while self.t < t_stop {
            let t0 = self.t;
            let t1 = (t0 + scan).min(t_stop);
            let p1 = self.gas_at(t1, &[]).0;
            let mut first: Option<(f64, EventId)> = None;
            for k in 0..self.valves.len() {
                if !self.opens_with(k, p1)? {
                    continue;
                }
                let (mut lo, mut hi) = (t0, t1);
                while hi - lo > tol {
                    let mid = 0.5 * (lo + hi);
                    if self.opens_with(k, self.gas_at(mid, &[]).0)? {
                        hi = mid
                    } else {
                        lo = mid
                    }
                }
                if first.is_none_or(|(t, _)| hi < t) {
                    first = Some((hi, EventId::Valve(k, ValveEvent::Opens)));
                }
            }
            if let Some(hi) = self.delivery_starts_in(t0, t1, p0, p1) {
                if first.is_none_or(|(t, _)| hi < t) {
                    first = Some((hi, EventId::DeliveryStarts));
                }
            }
            let (end, p_end) = match first {
                Some((t, _)) => (t, self.gas_at(t, &[]).0),
                None => (t1, p1),
            };
            self.exact_crossings(t0, end, p0, p_end);
            let span = Span {
                t0,
                t1: end,
                state_at: none,
                samples: &[],
            };
            self.sample_interval(sink, span)?;
            self.t = end;
            p0 = p1;
            if let Some((_, id)) = first {
                self.events += 1;
                return self.open_from_rest(sink, id);
            }
        }
        Ok(())
    }

    /// Whether sealed valve `k` opens with the cylinder at `p` (exact intervals).
    fn opens_with(&mut self, k: usize, p: f64) -> Result<bool, SolverError> {
        if !matches!(self.valves[k].phase, Phase::Resting | Phase::Seated) {
            return Ok(false);
        }
        Ok(self.valves[k].opening_force(p)? > 0.0)
    }

    /// The start of the ideal discharge's delivery in `(t0, t1]` of an
    /// exact interval, with the pressures `p0`, `p1` there: `P_c` reaching
    /// `P_d`, bisected.
    fn delivery_starts_in(&self, t0: f64, t1: f64, p0: f64, p1: f64) -> Option<f64> {
        if self.ideal.is_none() || !matches!(self.gas, Gas::Sealed(_)) {
            return None;
        }
        let p_d = self.compressor.p_discharge;
        if !(p1 >= p_d && p0 < p_d) {
            return None;
        }
        let (mut lo, mut hi) = (t0, t1);
        while hi - lo > self.settings.event_tolerance {
            let mid = 0.5 * (lo + hi);
            if self.gas_at(mid, &[]).0 >= p_d {
                hi = mid
            } else {
                lo = mid
            }
        }
        Some(hi)
    }

    /// The plenum-pressure crossings of the sealed valves in `(t0, t1]` of
    /// an exact interval with the pressures `p0`, `p1` there, bisected.
    fn exact_crossings(&mut self, t0: f64, t1: f64, p0: f64, p1: f64) {
        let tol = self.settings.event_tolerance;
        for k in 0..self.valves.len() {
            let g = |m: &Self, p: f64| {
                let (port, back) = m.valves[k].pressures(p);
                back - port
            };
            if !(g(self, p0) > 0.0 && g(self, p1) <= 0.0) {
                continue;
            }
            let (mut lo, mut hi) = (t0, t1);
            while hi - lo > tol {
                let mid = 0.5 * (lo + hi);
                if g(self, self.gas_at(mid, &[]).0) > 0.0 {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            self.valves[k].last_crossing = Some(hi);
        }
    }

    /// A moving interval: a new stepper, adaptive steps until an event or
    /// `t_stop`, then the event's reset.
    fn fly(&mut self, sink: &mut Sink, t_stop: f64) -> Result<(), SolverError> {
        let any_film = self.valves.iter().any(|v| v.phase == Phase::Film);
        let method = match any_film {
            true => self.settings.method.film_phase(),
            false => self.settings.method.free_phase(),
        };
        let mut stepper = integrator::stepper(method, self.layout.dim, self.step_settings());
        let hit = self.fly_until_event(sink, stepper.as_mut(), t_stop);
        self.stats += stepper.stats();
        match hit? {
            Some(id) => {
                self.events += 1;
                self.handle_event(sink, id)
            }
            None => Ok(()),
        }
    }

    /// The branches of every moving valve at the current state.
    fn branches(&self) -> [Branches; MAX_VALVES] {
        let mut b = [Branches::default(); MAX_VALVES];
        for (k, v) in self.valves.iter().enumerate() {
            if v.dim() > 0 {
                let q = self.coords_at(k, &self.y);
                b[k] = Branches::at(&v.data, q[0], q[1]);
            }
        }
        b
    }

    /// Steps from the current state until an event (its id) or `t_stop`
    /// (None); the machine holds the state reached.
    fn fly_until_event(
        &mut self,
        sink: &mut Sink,
        stepper: &mut dyn Stepper,
        t_stop: f64,
    ) -> Result<Option<EventId>, SolverError> {
        let dim = self.layout.dim;
        let branches = self.branches();
        let (t_start, y_start) = (self.t, self.y.clone());
        let r = stepper.reset(&mut Moving { m: self, branches }, t_start, &y_start);
        r.map_err(|e| self.phase_error(e))?;
        let (act, mark) = self.event_lists();
        let mut g0 = self.event_values(&act, self.t, &y_start)?;
        let mut m0 = self.event_values(&mark, self.t, &y_start)?;
        let mut buf = vec![0.0; dim];
        let mut samples = Samples::default();
        let mut msamples = Samples::default();
        let mut column = Samples::default();
        loop {
            let used = self.stats.steps
                + self.stats.rejected
                + stepper.stats().steps
                + stepper.stats().rejected;
            if used >= self.settings.max_steps {
                return Err(SolverError::Integration {
                    t: self.t,
                    crank_deg: self.deg(self.t),
                    detail: format!(
                        "the run took more than run.max_steps = {} step attempts (phase: {}); \
                         raise run.max_steps, or check the case (a very light valve or a very stiff spring needs tiny steps)",
                        self.settings.max_steps,
                        self.phase_names()
                    ),
                });
            }
            let r = stepper.step(&mut Moving { m: self, branches }, t_stop);
            r.map_err(|e| self.phase_error(e))?;
            let (t0, t1) = (stepper.t_prev(), stepper.t());
            let mut y1 = [0.0; MAX_DIM];
            y1[..dim].copy_from_slice(stepper.y());
            let y1 = &mut y1[..dim];
            let g1 = self.event_values(&act, t1, y1)?;
            let m1 = self.event_values(&mark, t1, y1)?;
            let dense = &*stepper;
            // Interior samples of the step, shared by events and peaks.
            let mut states = [(0.0, [0.0; MAX_DIM]); STEP_SAMPLES];
            samples.clear();
            msamples.clear();
            for (j, (t, y)) in states.iter_mut().enumerate() {
                *t = t0 + (t1 - t0) * (j + 1) as f64 / (STEP_SAMPLES + 1) as f64;
                dense.dense(*t, &mut y[..dim]);
                samples.t.push(*t);
                msamples.t.push(*t);
                let (p, _) = self.gas_at(*t, &y[..dim]);
                for (list, s) in [(&act, &mut samples), (&mark, &mut msamples)] {
                    for (id, w) in list.ids[..list.n].iter().zip(&list.watch) {
                        s.g.push(match w.sampled {
                            true => self.event_with(*id, &y[..dim], p)?,
                            false => f64::NAN,
                        });
                    }
                }
            }
            let tol = self.settings.event_tolerance;
            let hit = events::earliest(
                |k, t| {
                    dense.dense(t, &mut buf);
                    self.event(act.ids[k], t, &buf)
                },
                &act.watch[..act.n],
                t0,
                t1,
                &g0[..act.n],
                &g1[..act.n],
                &samples,
                tol,
            )?;
            let t_acc = hit.as_ref().map_or(t1, |h| h.t);
            for j in 0..mark.n {
                let found = events::earliest(
                    |_, t| {
                        dense.dense(t, &mut buf);
                        self.event(mark.ids[j], t, &buf)
                    },
                    &mark.watch[j..=j],
                    t0,
                    t1,
                    &m0[j..=j],
                    &m1[j..=j],
                    msamples.column_into(j, mark.n, &mut column),
                    tol,
                )?;
                if let (Some(h), EventId::Valve(k, _)) = (found, mark.ids[j]) {
                    if h.t <= t_acc {
                        self.valves[k].last_crossing = Some(h.t);
                    }
                }
            }
            // The state where the step is accepted: the interpolant at an
            // event, else the step's own end.
            let y_acc = y1;
            if hit.is_some() {
                dense.dense(t_acc, y_acc);
            }
            let state_at: StateAt = &|t, y| dense.dense(t, y);
            self.sample_interval(
                sink,
                Span {
                    t0,
                    t1: t_acc,
                    state_at,
                    samples: &states,
                },
            )?;
            self.commit_films(t_acc, y_acc)?;
            self.t = t_acc;
            self.y.copy_from_slice(y_acc);
            if let Some(hit) = hit {
                return Ok(Some(act.ids[hit.which]));
            }
            if t1 >= t_stop {
                return Ok(None);
            }
            g0 = g1;
            m0 = m1;
        }
    }

    /// Commits the films with a history (jfo) of the valves on their films
    /// at an accepted state.
    fn commit_films(&mut self, t: f64, y: &[f64]) -> Result<(), SolverError> {
        let (p, _) = self.gas_at(t, y);
        for k in 0..self.valves.len() {
            if self.valves[k].phase != Phase::Film {
                continue;
            }
            let q = self.coords_at(k, y);
            let v = &mut self.valves[k];
            let gap = v.initial_gap + q[0];
            let (port, back) = v.pressures(p);
            if let Some(f) = v.film.as_mut() {
                f.commit(t, gap, port, back)?;
            }
        }
        Ok(())
    }
}

/// The event functions of an interval and how each is watched.
#[derive(Debug, Clone, Copy)]
struct EventList {
    ids: [EventId; MAX_EVENTS],
    watch: [Watch; MAX_EVENTS],
    n: usize,
}

impl Default for EventList {
    fn default() -> Self {
        Self {
            ids: [EventId::DeliveryStarts; MAX_EVENTS],
            watch: [Watch {
                either_way: false,
                sampled: false,
            }; MAX_EVENTS],
            n: 0,
        }
    }
}

impl EventList {
    fn push(&mut self, id: EventId, w: Watch) {
        self.ids[self.n] = id;
        self.watch[self.n] = w;
        self.n += 1;
    }
}

impl Samples {
    /// The samples of function `j` of `n` alone, into `out` (kept across
    /// steps, so that no step allocates).
    fn column_into<'s>(&self, j: usize, n: usize, out: &'s mut Samples) -> &'s Samples {
        out.clear();
        out.t.extend_from_slice(&self.t);
        out.g.extend(self.g.iter().skip(j).step_by(n.max(1)));
        out
    }
}
