//! The compressor cycle at periodic steady state (docs/model.md, the
//! compressor cycle): compression, discharge through a second valve that
//! can stick too, re-expansion and suction, from TDC to TDC, repeated until
//! the state at TDC repeats.
//!
//! * this module: the cycle's setup ([`Cycle`]) and the driver, the
//!   machine of [`crate::machine`] with both valves, whose films
//!   re-form when they come to rest ([`FilmReform`]);
//! * [`periodic`]: the state at TDC and the residual between two of them;
//! * [`metrics`]: what a cycle costs: capacity, indicated work and power,
//!   isentropic efficiency, the energy balance, each valve's angles and losses.
//!
//! Cycle 0 starts at TDC with `P_c = P_d`, the clearance mass, both valves
//! at rest on their films; each next cycle starts where the last one ended,
//! valves in flight included. A valve's opening belongs to the cycle its
//! lift-off falls in, so the last cycle is integrated on until its openings
//! have closed.

pub mod metrics;
pub mod periodic;

use crate::cylinder::real::GasModel;
use std::cell::RefCell;

use crate::case::{Case, DischargeKind};
use crate::cylinder::{Compressor, Plenum};
use crate::integrator::IntegratorStats;
use crate::machine::output::{OutputMode, Row, Sink, Span};
use crate::machine::{Machine, Settings};
use crate::valve::coupling::{FilmForceModel, Profile};
use crate::valve::{Body, FilmReform, RuptureCriterion, Side, Tilt, Valve, ValveData};
use crate::SolverError;

pub use metrics::{CycleMetrics, ValveMetrics};
pub use periodic::TdcState;

/// One valve of the cycle: its hardware, film thickness, rupture criterion,
/// tilt and film (None: no film, ruptured from TDC).
pub struct ValveSetup<'a> {
    pub data: ValveData,
    pub initial_gap: f64,
    pub rupture: RuptureCriterion,
    pub tilt: Tilt,
    pub film: Option<&'a mut dyn FilmForceModel>,
    /// A plate or a reed.
    pub body: Body,
}

impl ValveSetup<'_> {
    /// The valve at rest on its film at TDC, on `side` of the cylinder.
    fn valve(
        &mut self,
        side: Side,
        reform: FilmReform,
        plenum: Plenum,
    ) -> Result<Valve<'_>, SolverError> {
        let film = self
            .film
            .as_deref_mut()
            .map(|f| -> &mut dyn FilmForceModel { f });
        Valve::new(
            side,
            self.data,
            self.initial_gap,
            self.rupture,
            self.tilt,
            film,
            reform,
            plenum,
        )
        .with_body(self.body.clone())
    }
}

/// What to simulate.
pub struct Cycle<'a> {
    pub compressor: Compressor,
    pub suction: ValveSetup<'a>,
    /// None: the ideal discharge.
    pub discharge: Option<ValveSetup<'a>>,
    pub reform: FilmReform,
    /// Periodic when every change of the TDC state is below this.
    pub tolerance: f64,
    pub max_cycles: usize,
    pub settings: Settings,
    /// Rows of the last cycle.
    pub output: OutputMode,
    pub output_step_deg: f64,
    /// Crank angles of film profiles in the last cycle, degrees from its TDC.
    pub profile_angles_deg: Vec<f64>,
    /// The working gas.
    pub gas: GasModel,
}

/// A film profile of the last cycle: the valve (0 suction, 1 discharge),
/// the crank angle from the cycle's TDC (degrees) and the profile.
pub type CycleProfile = (usize, f64, Profile);

/// What a cycle run produced.
#[derive(Debug, Clone, Default)]
pub struct CycleRun {
    /// Every cycle run, in order (the last is the reported one).
    pub cycles: Vec<CycleMetrics>,
    /// Whether the last cycle repeated its start to `cycle.tolerance`.
    pub periodic: bool,
    /// The period of the steady state found, in cycles: 1 (periodic), 2
    /// (the machine alternates between two cycles: the TDC state repeats
    /// every second cycle to `cycle.tolerance` while consecutive ones
    /// differ), None while neither holds.
    pub period: Option<usize>,
    /// The last cycle's residual.
    pub residual: f64,
    /// The last cycle's rows (times and angles from the run's start) and
    /// profiles; `origin` is its TDC, s.
    pub rows: Vec<Row>,
    pub profiles: Vec<CycleProfile>,
    pub origin: f64,
    pub stats: IntegratorStats,
    pub events: usize,
    /// `M_cl = P_d V_c/(R_g T_d)`, the mass that fills the swept volume at
    /// suction, `rho_s A_c S` (kg), and the ideal limits of the cycle
    /// (docs/model.md, metrics): `eta_v` and the polytropic cycle's work (J).
    pub clearance_mass: f64,
    pub swept_mass: f64,
    pub ideal_volumetric_efficiency: f64,
    pub ideal_work: f64,
}

impl<'a> Cycle<'a> {
    /// The cycle a case describes, with the films of the two valves (each
    /// None for no film; the discharge one is not used by an ideal
    /// discharge). The case is checked for the cycle.
    pub fn from_case(
        case: &Case,
        suction_film: Option<&'a mut dyn FilmForceModel>,
        discharge_film: Option<&'a mut dyn FilmForceModel>,
    ) -> Result<Self, SolverError> {
        case.validate_cycle()?;
        let suction = ValveSetup {
            data: case.valve()?,
            initial_gap: case.film.initial_thickness_m,
            rupture: case.rupture()?,
            tilt: case.tilt()?,
            film: suction_film,
            body: case.suction_body()?,
        };
        let discharge = match case.discharge_kind()? {
            DischargeKind::Ideal => None,
            DischargeKind::Dynamic => {
                let view = case.discharge_view()?;
                Some(ValveSetup {
                    data: case.discharge_valve()?,
                    initial_gap: view.film.initial_thickness_m,
                    rupture: view.rupture()?,
                    tilt: view.tilt()?,
                    film: discharge_film,
                    body: case.discharge_body()?,
                })
            }
        };
        Ok(Self {
            compressor: case.compressor()?,
            suction,
            discharge,
            reform: case.film_reform()?,
            tolerance: case.cycle.tolerance,
            max_cycles: case.cycle.max_cycles,
            settings: case.settings()?,
            output: case.output()?,
            output_step_deg: case.run.output_step_deg,
            profile_angles_deg: case.run.profile_angles_deg.clone(),
            gas: case.gas_model()?,
        })
    }

    /// Runs cycles until the TDC state repeats or `max_cycles`; `progress`
    /// hears of each cycle as it ends (its index and residual).
    pub fn run(&mut self, progress: impl FnMut(usize, f64)) -> Result<CycleRun, SolverError> {
        let (run, result) = self.run_partial(progress);
        result.map(|()| run)
    }

    /// As [`run`](Self::run), and when a cycle fails part way the cycles
    /// before it beside the error.
    pub fn run_partial(
        &mut self,
        mut progress: impl FnMut(usize, f64),
    ) -> (CycleRun, Result<(), SolverError>) {
        let mut out = CycleRun::default();
        let rows = RefCell::new(Vec::new());
        let profiles = RefCell::new(Vec::new());
        let result = self.cycles(&mut out, &rows, &profiles, &mut progress);
        out.rows = rows.into_inner();
        out.profiles = profiles.into_inner();
        (out, result)
    }

    fn machine(&mut self) -> Result<Machine<'_>, SolverError> {
        let c = self.compressor;
        let reform = self.reform;
        let ideal = self.discharge.is_none();
        let mut valves = vec![self
            .suction
            .valve(Side::Suction, reform, c.suction_plenum())?];
        if let Some(d) = self.discharge.as_mut() {
            valves.push(d.valve(Side::Discharge, reform, c.discharge_plenum())?);
        }
        let mut m = Machine::new(c, valves, ideal, self.settings)?;
        if let Some(real) = self.gas.cylinder(&c)? {
            m = m.with_real_gas(real);
        }
        m.tally.energy = true;
        Ok(m)
    }

    fn cycles(
        &mut self,
        out: &mut CycleRun,
        rows: &RefCell<Vec<Row>>,
        profiles: &RefCell<Vec<CycleProfile>>,
        progress: &mut dyn FnMut(usize, f64),
    ) -> Result<(), SolverError> {
        let c = self.compressor;
        let (tolerance, max_cycles) = (self.tolerance, self.max_cycles);
        let (mode, grid) = (self.output, c.time_of_deg(self.output_step_deg));
        let angles: Vec<f64> = self
            .profile_angles_deg
            .iter()
            .map(|d| c.time_of_deg(*d))
            .collect();
        let mut m = self.machine()?;
        let cap = m.capacity();
        out.clearance_mass = cap.clearance_mass;
        out.swept_mass = cap.swept_mass;
        out.ideal_volumetric_efficiency = cap.ideal_volumetric_efficiency;
        out.ideal_work = cap.ideal_work;
        let period = c.period();
        let mut on_row = |r: &Row| {
            rows.borrow_mut().push(*r);
            Ok(())
        };
        let mut on_profile = |k: usize, deg: f64, p: &Profile| {
            profiles.borrow_mut().push((k, deg, p.clone()));
            Ok(())
        };
        let mut sink = Sink::new(&mut on_row, &mut on_profile, mode);
        sink.grid_dt = grid;
        let mut start = TdcState::of(&m)?;
        // The start of the cycle before, against which an alternation
        // (period 2) shows.
        let mut before: Option<TdcState> = None;
        let mut tallies = Vec::new();
        // Rows are wanted of the last cycle only, and which one that is shows
        // at its end: with films without a history each cycle runs without
        // rows from a snapshot of its start, and the last runs again from it
        // with them (the same steps, bit for bit); a film with a history
        // (jfo) cannot be returned to, so then every cycle keeps its rows.
        let replay = mode != OutputMode::None && !m.films_have_history();
        let result = (|| -> Result<(), SolverError> {
            for k in 0..max_cycles {
                let t0 = k as f64 * period;
                let snapshot = replay.then(|| m.snapshot());
                let quiet = if replay { OutputMode::None } else { mode };
                let mut once = |m: &mut Machine, mode: OutputMode| {
                    rows.borrow_mut().clear();
                    profiles.borrow_mut().clear();
                    let wanted: &[f64] = if mode == OutputMode::None {
                        &[]
                    } else {
                        &angles
                    };
                    sink.mode = mode;
                    one_cycle(m, &mut sink, k, period, wanted, &start)
                };
                let (mut ledger, mut residual, mut end) = once(&mut m, quiet)?;
                // A period-2 state: every second TDC state repeats while
                // consecutive ones differ a hundred times more (an
                // alternating approach to a periodic state, `x_k ~ c^k`
                // with `-1 < c < 0`, has `r_2 / r = (1 - |c|) / |c|`:
                // above 1e-2 unless `c < -0.99`).
                let alternates = residual > tolerance
                    && before.as_ref().is_some_and(|b| {
                        let r_2 = b.residual(&end, &m.tally.speed, &m);
                        r_2 <= tolerance && r_2 <= 1e-2 * residual
                    });
                let last = residual <= tolerance || alternates || k + 1 == max_cycles;
                if let (true, Some(s)) = (last, snapshot) {
                    m.restore(s);
                    (ledger, residual, end) = once(&mut m, mode)?;
                }
                tallies.push((ledger, residual));
                out.residual = residual;
                out.origin = t0;
                progress(k, residual);
                before = Some(std::mem::replace(&mut start, end));
                if residual <= tolerance {
                    out.periodic = true;
                    out.period = Some(1);
                    break;
                }
                if alternates {
                    out.period = Some(2);
                    break;
                }
            }
            // The last cycle's openings close after its TDC: on to their
            // closing (at most one more cycle), without rows.
            let last = tallies.len().saturating_sub(1);
            let pending = |m: &Machine| m.valves.iter().any(|v| v.log.pending(last));
            if pending(&m) {
                sink.mode = OutputMode::None;
                m.cycle = last + 1;
                let t_stop = m.t + period;
                m.advance_until(&mut sink, t_stop, &|m| !pending(m))?;
            }
            Ok(())
        })();
        out.stats = m.stats;
        out.events = m.events;
        out.cycles = tallies
            .iter()
            .enumerate()
            .map(|(k, (ledger, residual))| {
                metrics::CycleMetrics::of(k, ledger, *residual, &m, &cap)
            })
            .collect();
        result
    }
}

/// Cycle `k` from the machine's state at its TDC (`start`): its ledger, its
/// residual and the state at its end.
fn one_cycle(
    m: &mut Machine,
    sink: &mut Sink,
    k: usize,
    period: f64,
    profile_times: &[f64],
    start: &TdcState,
) -> Result<(metrics::Ledger, f64, TdcState), SolverError> {
    let (t0, t1) = (k as f64 * period, (k + 1) as f64 * period);
    m.cycle = k;
    sink.restart(t0, t1, profile_times, 0.5 * period);
    m.tally.reset();
    let open = metrics::Ledger::open(m)?;
    if k == 0 {
        let first = Span {
            t0: 0.0,
            t1: 0.0,
            state_at: &|_, _| {},
            samples: &[],
        };
        m.sample_interval(sink, first)?;
    }
    m.advance(sink, t1)?;
    m.end_delivery(t1);
    let end = TdcState::of(m)?;
    let residual = start.residual(&end, &m.tally.speed, m);
    Ok((open.close(m)?, residual, end))
}
