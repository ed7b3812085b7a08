//! The integrated intervals of the machine: a new stepper for the moving
//! parts, adaptive steps until an event or the interval's end, events
//! located on the dense output of each accepted step ([`crate::integrator::events`]),
//! markers (the plenum-pressure crossings) recorded where they fall, the
//! interval sampled on the same interpolant, the films with a history
//! committed, and the event's reset ([`crate::machine::transitions`]).

use crate::cylinder::gas::Gas;
use crate::integrator::events::{self, Samples, Watch};
use crate::integrator::{self, StepSettings, Stepper, SystemError, Tolerances};
use crate::machine::layout::{MAX_DIM, MAX_VALVES};
use crate::machine::output::{Sink, Span, StateAt, STEP_SAMPLES};
use crate::machine::systems::Moving;
use crate::machine::{EventId, Machine};
use crate::valve::branches::Branches;
use crate::valve::coupling::History;
use crate::valve::{Phase, ValveEvent};
use crate::SolverError;

/// Event functions watched at once, at most.
const MAX_EVENTS: usize = 12;

impl Machine<'_> {
    /// Tolerances and step limits of the moving interval, `run.rtol` (a
    /// film with a history adds its own error to the step's,
    /// [`Self::film_step_error`]).
    fn step_settings(&self) -> StepSettings {
        let s = &self.settings;
        StepSettings {
            tolerances: Tolerances {
                rtol: s.rtol,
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
                    // sealed valve and the contact force are film solves
                    // (a QP with cavitation).
                    (_, Rupture | Opens | Release) => w(false, false),
                    (Phase::Film, Floor) | (Phase::Free, Seat) | (_, LiftOff) => w(false, true),
                    _ => w(true, true),
                };
                act.push(EventId::Valve(k, e), watch);
            }
        }
        if self.ideal.is_some() && !matches!(self.gas, Gas::Delivering(_)) {
            act.push(EventId::DeliveryStarts, w(false, false));
        }
        // The dew line is a kink of the gas's laws: no step spans it. Its
        // function is watched at the steps' ends only (a state's margin is
        // a Newton solve; the dome is entered and left once a stroke).
        if self.real.is_some() && !matches!(self.gas, Gas::Delivering(_)) {
            act.push(EventId::DewLine, w(true, false));
        }
        (act, mark)
    }

    /// Event function `id` at `(t, y)`.
    fn event(&mut self, id: EventId, t: f64, y: &[f64]) -> Result<f64, SolverError> {
        let pm = self.gas_at(t, y)?;
        self.event_with(id, t, y, pm)
    }

    /// Event function `id` at `(t, y)` with the cylinder at `(P, M)`.
    fn event_with(
        &mut self,
        id: EventId,
        t: f64,
        y: &[f64],
        (p, m): (f64, f64),
    ) -> Result<f64, SolverError> {
        match id {
            EventId::Valve(k, e) => {
                let q = self.coords_at(k, y);
                self.valves[k].event(e, t, &q, p)
            }
            EventId::DeliveryStarts => Ok(self.compressor.p_discharge - p),
            EventId::DewLine => self.dew_margin(t, p, m),
        }
    }

    /// The functions of `list` at `(t, y)`, sampled ones only when `sampled`.
    fn event_values(
        &mut self,
        list: &EventList,
        t: f64,
        y: &[f64],
    ) -> Result<[f64; MAX_EVENTS], SolverError> {
        let pm = self.gas_at(t, y)?;
        let mut g = [f64::NAN; MAX_EVENTS];
        for (gk, id) in g.iter_mut().zip(&list.ids[..list.n]) {
            *gk = self.event_with(*id, t, y, pm)?;
        }
        Ok(g)
    }

    /// A moving interval: a new stepper, adaptive steps until an event or
    /// `t_stop`, then the event's reset.
    pub(crate) fn fly(&mut self, sink: &mut Sink, t_stop: f64) -> Result<(), SolverError> {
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
                b[k] = Branches::of(v, &q);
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
                let pm = self.gas_at(*t, &y[..dim])?;
                for (list, s) in [(&act, &mut samples), (&mark, &mut msamples)] {
                    for (id, w) in list.ids[..list.n].iter().zip(&list.watch) {
                        s.g.push(match w.sampled {
                            true => self.event_with(*id, *t, &y[..dim], pm)?,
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

    /// The largest local error of the films with a history (jfo) over a
    /// step ending at `(t, y)`, relative to the full film and over
    /// `run.rtol`: the film's time error under the integrator's control.
    pub(crate) fn film_step_error(
        &mut self,
        t: f64,
        y: &[f64],
    ) -> Result<SystemError, SolverError> {
        if !self.valves.iter().any(|v| v.film_history()) {
            return Ok(SystemError::NONE);
        }
        let (mut worst, mut power) = (0.0f64, f64::INFINITY);
        self.each_film(t, y, true, History::StepError, |e| {
            if let Some((e, order)) = e {
                worst = worst.max(e);
                power = power.min(f64::from(order) + 1.0);
            }
        })?;
        // A step of order q has a local error ~ h^(q + 1): BDF2's h^3,
        // Euler's h^2 (of several films, the lowest power: the most
        // cautious resizing).
        Ok(SystemError {
            norm: worst / self.settings.rtol,
            power: if power.is_finite() { power } else { 3.0 },
        })
    }

    /// Commits the films with a history (jfo) of the valves on their films
    /// at an accepted state.
    fn commit_films(&mut self, t: f64, y: &[f64]) -> Result<(), SolverError> {
        self.each_film(t, y, false, History::Commit, |_| {})
    }

    /// `op` on the film of every valve in its film phase (with
    /// `history_only`, of those whose film has a history) at the state
    /// `(t, y)`, its answer to `each`.
    fn each_film(
        &mut self,
        t: f64,
        y: &[f64],
        history_only: bool,
        op: History,
        mut each: impl FnMut(Option<(f64, u8)>),
    ) -> Result<(), SolverError> {
        let (p, _) = self.gas_at(t, y)?;
        for k in 0..self.valves.len() {
            let v = &self.valves[k];
            if v.phase != Phase::Film || (history_only && !v.film_history()) {
                continue;
            }
            let q = self.coords_at(k, y);
            each(self.valves[k].film_history_at(t, &q, p, op)?);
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
