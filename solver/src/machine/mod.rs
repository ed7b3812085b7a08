//! The compressor as a hybrid system: the valves (one for a suction
//! stroke, two for the cycle), each in its phase, and the gas in the
//! cylinder, advanced in time between events (docs/model.md, valve
//! dynamics to the cycle).
//!
//! Two kinds of interval alternate:
//! * *exact*, when nothing moves (every valve resting on its film or seated,
//!   the gas sealed or delivering ideally): the state is known in closed
//!   form; the opening of a valve (its net force turning positive) is
//!   bracketed on a scan and bisected to the event tolerance
//!   (`exact`);
//! * *moving*, integrated (`Machine::fly`): adaptive steps of the moving
//!   parts (`systems`, the ODE; `moving`, the interval), events located on
//!   the dense output of each accepted step ([`crate::integrator::events`]),
//!   output rows and peaks taken from the same interpolant ([`sampling`]),
//!   a restart after every event with the state reset of `transitions`.
//!
//! `layout`: where each part sits in the integrated state; `settings`: the
//! integration settings of `[run]`; [`output`]: the rows, profiles and
//! tally a run puts out. The two drivers are [`crate::stroke`] and
//! [`crate::cycle`].

mod exact;
pub(crate) mod layout;
mod moving;
pub mod output;
pub mod sampling;
mod settings;
mod systems;
mod transitions;

use crate::cylinder::gas::Gas;
use crate::cylinder::real::RealCylinder;
use crate::cylinder::Compressor;
use crate::gas::real::GasPoint;
use crate::integrator::IntegratorStats;
use crate::machine::layout::Layout;
use crate::machine::output::{Sink, Tally};
use crate::valve::{Coords, Phase, Valve, ValveEvent};

use crate::SolverError;
pub(crate) use settings::{check_run_settings, RunSettings};
pub use settings::{Settings, StrokeMethod};

/// What an event is: a valve's, or the ideal discharge's start.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum EventId {
    Valve(usize, ValveEvent),
    /// The cylinder reaches the discharge pressure (ideal discharge).
    DeliveryStarts,
    /// A real gas's cylinder crosses the dew line, either way.
    DewLine,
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
    /// Some: the gas is a real fluid (docs/model.md, real refrigerants);
    /// None: the perfect gas of `compressor`.
    pub real: Option<RealCylinder>,
}

/// A valve's state (its hardware and film stay).
#[derive(Debug, Clone)]
struct ValveState {
    phase: Phase,
    q: Coords,
    floor: f64,
    lifted: bool,
    flow: f64,
    last_crossing: Option<f64>,
    log: crate::valve::ValveLog,
}

/// Everything of a machine but its settings and films: a state to return
/// to (the films must carry no history for the return to be exact).
#[derive(Debug, Clone)]
pub(crate) struct Snapshot {
    valves: Vec<ValveState>,
    ideal: Option<IdealDischarge>,
    gas: Gas,
    t: f64,
    y: Vec<f64>,
    layout: Layout,
    pm: (f64, f64),
    stats: IntegratorStats,
    events: usize,
    cycle: usize,
    tally: Tally,
    handover_mass: Option<f64>,
}

impl<'f> Machine<'f> {
    /// The state now, to return to with [`restore`](Self::restore).
    pub(crate) fn snapshot(&self) -> Snapshot {
        Snapshot {
            valves: self
                .valves
                .iter()
                .map(|v| ValveState {
                    phase: v.phase,
                    q: v.q,
                    floor: v.floor,
                    lifted: v.lifted,
                    flow: v.flow,
                    last_crossing: v.last_crossing,
                    log: v.log.clone(),
                })
                .collect(),
            ideal: self.ideal.clone(),
            gas: self.gas,
            t: self.t,
            y: self.y.clone(),
            layout: self.layout,
            pm: self.pm,
            stats: self.stats,
            events: self.events,
            cycle: self.cycle,
            tally: self.tally,
            handover_mass: self.handover_mass,
        }
    }

    /// Returns to a state taken by [`snapshot`](Self::snapshot).
    pub(crate) fn restore(&mut self, s: Snapshot) {
        for (v, st) in self.valves.iter_mut().zip(s.valves) {
            v.phase = st.phase;
            v.q = st.q;
            v.floor = st.floor;
            v.lifted = st.lifted;
            v.flow = st.flow;
            v.last_crossing = st.last_crossing;
            v.log = st.log;
        }
        self.ideal = s.ideal;
        self.gas = s.gas;
        self.t = s.t;
        self.y = s.y;
        self.layout = s.layout;
        self.pm = s.pm;
        self.stats = s.stats;
        self.events = s.events;
        self.cycle = s.cycle;
        self.tally = s.tally;
        self.handover_mass = s.handover_mass;
    }

    /// Whether a film carries a history (jfo): a snapshot cannot hold it.
    pub(crate) fn films_have_history(&self) -> bool {
        self.valves
            .iter()
            .any(|v| v.film.as_ref().is_some_and(|f| f.has_history()))
    }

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
            real: None,
        };
        let p = compressor.p_discharge;
        for v in &mut m.valves {
            let q = v.q;
            if v.film.is_none() || v.zeta_margin_at(&q, p)? <= 0.0 {
                v.phase = Phase::Seated;
                v.q = [0.0; crate::valve::MAX_COORDS];
                v.log.ruptured_at_start = true;
            }
        }
        Ok(m)
    }

    pub(crate) fn deg(&self, t: f64) -> f64 {
        self.compressor.crank_deg(t)
    }

    /// The machine with a real gas: its plenums for the valves, the gas at
    /// TDC at the discharge plenum's state.
    pub fn with_real_gas(mut self, real: RealCylinder) -> Self {
        let pl = real.plenums;
        for v in &mut self.valves {
            let g = match v.side {
                crate::valve::Side::Suction => pl.suction,
                crate::valve::Side::Discharge => pl.discharge,
            };
            v.plenum = RealCylinder::plenum(&g);
        }
        self.gas = Gas::at_tdc_real(&self.compressor, &real);
        self.real = Some(real);
        self
    }

    /// `(P_c, M)` at time `t` with the integrated state `y`; an error only
    /// where a real gas's state cannot be found.
    pub(crate) fn gas_at(&self, t: f64, y: &[f64]) -> Result<(f64, f64), SolverError> {
        let c = &self.compressor;
        Ok(match self.gas {
            Gas::Open => {
                let g = self.layout.gas.unwrap_or(0);
                (y[g], y[g + 1])
            }
            Gas::Sealed(s) => match (s.entropy, &self.real) {
                (Some(entropy), Some(real)) => (
                    self.at_angle(
                        t,
                        real.isentrope_pressure(s.mass / c.volume(c.omega * t), entropy),
                    )?,
                    s.mass,
                ),
                _ => (s.pressure(c, t), s.mass),
            },
            Gas::Delivering(d) => (c.p_discharge, d.mass(c, t)),
        })
    }

    /// The capacity references of the compressor and its gas.
    pub fn capacity(&self) -> crate::cylinder::capacity::Capacity {
        use crate::cylinder::capacity::Capacity;
        match &self.real {
            Some(r) => Capacity::real(&self.compressor, &r.plenums),
            None => Capacity::perfect(&self.compressor),
        }
    }

    /// A real gas's state error with the crank angle of `t` added.
    pub(crate) fn at_angle<T>(&self, t: f64, r: Result<T, SolverError>) -> Result<T, SolverError> {
        r.map_err(|e| match e {
            SolverError::TwoPhase {
                fluid, p, t: temp, ..
            } => SolverError::TwoPhase {
                fluid,
                p,
                t: temp,
                crank_deg: Some(self.deg(t)),
            },
            SolverError::FluidRange {
                fluid,
                limit,
                p,
                t: temp,
                quality,
                ..
            } => SolverError::FluidRange {
                fluid,
                limit,
                p,
                t: temp,
                quality,
                crank_deg: Some(self.deg(t)),
            },
            other => other,
        })
    }

    /// The real gas's full state at `(P, M)` in the volume of time `t`.
    pub(crate) fn real_point(
        &self,
        t: f64,
        p: f64,
        m: f64,
    ) -> Result<Option<GasPoint>, SolverError> {
        let Some(real) = &self.real else {
            return Ok(None);
        };
        let c = &self.compressor;
        let v = c.volume(c.omega * t);
        self.at_angle(t, real.at_rho_p(m / v, p)).map(Some)
    }

    /// How far the cylinder's state `(P, M)` at `t` is from the dew line,
    /// positive outside the dome (the dome's event function; 1 for the
    /// perfect gas).
    ///
    /// At or above the suction pressure the margin is not evaluated (1):
    /// the plenums are single-phase, the dome lies below `P_s`, and only
    /// the function's sign matters to the event (its jump there between
    /// positive values is no crossing).
    pub(crate) fn dew_margin(&self, t: f64, p: f64, m: f64) -> Result<f64, SolverError> {
        let Some(real) = &self.real else {
            return Ok(1.0);
        };
        if p >= self.compressor.p_suction && !self.tally.in_dome {
            return Ok(1.0);
        }
        match self.real_point(t, p, m)? {
            Some(g) => self.at_angle(t, real.dew_margin(&g)),
            None => Ok(1.0),
        }
    }

    /// The gas sealed at `(t, P, M)` (a real gas keeps its entropy there).
    pub(crate) fn seal(&mut self, t: f64, p: f64, m: f64) -> Result<(), SolverError> {
        let mut s = crate::cylinder::gas::Sealed::at(&self.compressor, t, p, m);
        if let Some(g) = self.real_point(t, p, m)? {
            s.entropy = Some(g.s);
        }
        self.gas = Gas::Sealed(s);
        Ok(())
    }

    /// Valve `k`'s coordinates with the integrated state `y`.
    pub(crate) fn coords_at(&self, k: usize, y: &[f64]) -> Coords {
        let mut q = self.valves[k].q;
        let s = self.layout.slice(k, y);
        q[..s.len()].copy_from_slice(s);
        self.valves[k].settle(&mut q);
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
    pub fn gas_now(&self) -> Result<(f64, f64), SolverError> {
        self.gas_at(self.t, &self.y)
    }

    /// Takes the integrated state into the parts (before a phase change).
    pub(crate) fn unpack(&mut self) {
        let lay = self.layout;
        for k in 0..self.valves.len() {
            let (o, d) = lay.valve[k];
            let y = &self.y[o..o + d];
            let v = &mut self.valves[k];
            v.q[..d].copy_from_slice(y);
            let mut q = v.q;
            v.settle(&mut q);
            v.q = q;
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

    /// The layout of the current phases.
    pub(crate) fn layout_of_phases(&self) -> Layout {
        let mut lay = Layout::default();
        let mut off = 0;
        for (k, v) in self.valves.iter().enumerate() {
            let d = v.dim();
            lay.valve[k] = (off, d);
            off += d;
        }
        if matches!(self.gas, Gas::Open) {
            lay.gas = Some(off);
            off += 2;
            for (k, v) in self.valves.iter().enumerate() {
                if v.phase == Phase::Free {
                    lay.flow[k] = Some(off);
                    off += 1;
                }
            }
        }
        lay.dim = off;
        lay
    }

    /// Absolute tolerances of the layout's components: the valves', then
    /// pressure (Pa), mass and flows (kg).
    pub(crate) fn atol(&self) -> Vec<f64> {
        let mut a: Vec<f64> = self.valves.iter().flat_map(|v| v.atol()).copied().collect();
        if let Some(g) = self.layout.gas {
            a.truncate(g);
            a.extend([1e-3, 1e-16]);
            a.resize(self.layout.dim, 1e-16);
        }
        a
    }
}
