//! What a cycle costs (docs/model.md, metrics of a cycle): inducted and
//! delivered mass, volumetric efficiency, indicated work and power, the
//! energy balance, isentropic efficiency, the valve losses and each
//! valve's angles, impacts and first-opening peaks.

use crate::cylinder::capacity::Capacity;
use crate::cylinder::gas;
use crate::machine::output::Tally;
use crate::machine::Machine;
use crate::valve::ValveLog;
use crate::SolverError;

/// The machine's books at a TDC: time, internal energy, mass and the flow
/// through each valve so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Books {
    pub t: f64,
    pub energy: f64,
    pub mass: f64,
    /// Suction, discharge (the ideal discharge's too), kg into the cylinder.
    pub flow: [f64; 2],
}

impl Books {
    fn of(m: &Machine) -> Result<Self, SolverError> {
        let c = &m.compressor;
        let (p, mass) = m.gas_now()?;
        let v = c.volume(c.omega * m.t);
        let discharge = match (&m.ideal, m.valves.len()) {
            (Some(ideal), _) => ideal.flow,
            (None, 2) => m.flow_through(1),
            _ => 0.0,
        };
        // The real gas: M u(rho, T), on CoolProp's reference state, as
        // the enthalpies of the flows are.
        let energy = match m.real_point(m.t, p, mass)? {
            Some(g) => mass * g.u,
            None => gas::internal_energy(c, p, v),
        };
        Ok(Self {
            t: m.t,
            energy,
            mass,
            flow: [m.flow_through(0), discharge],
        })
    }
}

/// The books at the start of a cycle, until it is closed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Open(Books);

/// A cycle's books at both TDCs and its tally.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ledger {
    pub start: Books,
    pub end: Books,
    pub tally: Tally,
}

impl Ledger {
    /// The books at the cycle's first TDC.
    pub fn open(m: &Machine) -> Result<Open, SolverError> {
        Ok(Open(Books::of(m)?))
    }
}

impl Open {
    /// The books at the cycle's closing TDC, with the tally since the opening.
    pub fn close(self, m: &Machine) -> Result<Ledger, SolverError> {
        Ok(Ledger {
            start: self.0,
            end: Books::of(m)?,
            tally: m.tally,
        })
    }
}

/// One valve in one cycle; crank angles from the cycle's TDC (above 360
/// for an opening that ends after the next TDC). None where the valve did
/// not do it (or, for the ideal discharge, everything but the delivery's
/// start and end).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ValveMetrics {
    pub lift_off_deg: Option<f64>,
    pub rupture_deg: Option<f64>,
    /// `max(lift-off, rupture)` minus the last crossing of the valve's
    /// plenum pressure by `P_c`, in the opening direction, while it was sealed.
    pub delay_deg: Option<f64>,
    pub closing_deg: Option<f64>,
    pub impacts: Option<usize>,
    pub max_velocity_first_opening_m_s: Option<f64>,
    pub max_spring_force_first_opening_n: Option<f64>,
    pub film_thickness_at_lift_off_m: Option<f64>,
    /// The valve loss (suction `integral (P_s - P_c) dV`, discharge
    /// `integral (P_c - P_d)(-dV)`) from lift-off to closing, J.
    pub loss_j: f64,
}

impl ValveMetrics {
    /// The openings of `cycle` in a valve's log; `deg` turns a time into
    /// the crank angle from the cycle's TDC.
    fn of(log: &ValveLog, cycle: usize, deg: impl Fn(f64) -> f64) -> Self {
        let mut it = log.of_cycle(cycle);
        let Some(first) = it.next() else {
            return Self::default();
        };
        let last = log.of_cycle(cycle).last().unwrap_or(first);
        let is_latest = log.openings.last() == Some(last);
        let loss = match (last.loss_at_close, is_latest) {
            (Some(l), _) => l,
            (None, true) => log.loss,
            (None, false) => 0.0,
        };
        Self {
            lift_off_deg: Some(deg(first.lift_off)),
            rupture_deg: log.of_cycle(cycle).find_map(|o| o.rupture).map(&deg),
            delay_deg: first.crossing.map(|x| deg(first.open_time()) - deg(x)),
            closing_deg: last.closing.map(&deg),
            impacts: Some(log.of_cycle(cycle).map(|o| o.impacts).sum()),
            max_velocity_first_opening_m_s: Some(first.peak_velocity),
            max_spring_force_first_opening_n: Some(first.peak_spring_force_first),
            film_thickness_at_lift_off_m: first.film_at_lift_off,
            loss_j: loss,
        }
    }
}

/// One cycle's metrics.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CycleMetrics {
    pub cycle: usize,
    /// The largest scaled change of the TDC state over the cycle.
    pub residual: f64,
    /// `integral mdot_s dt` and `-integral mdot_d dt` over the cycle
    /// (backflows counted), kg.
    pub inducted_mass: f64,
    pub delivered_mass: f64,
    /// `M_s / (rho_s A_c S)`.
    pub volumetric_efficiency: f64,
    /// `-integral P_c dV`, J, and its rate `W_i rpm / 60`, W.
    pub indicated_work: f64,
    pub indicated_power: f64,
    /// `M_d c_p T_s ((P_d/P_s)^((n-1)/n) - 1) / W_i`.
    pub isentropic_efficiency: f64,
    /// `|W_i - (H_out - H_in + U_end - U_start)| / (H_in + H_out)`.
    pub energy_balance_error: f64,
    /// `|M_end - M_start - (M_s - M_d)| / M_cl` (round-off: the flows are
    /// integrated with the mass).
    pub mass_balance_error: f64,
    /// `(M_s - M_d) / M_cl`: zero at periodic steady state.
    pub mass_imbalance: f64,
    /// `integral c_p T_k |mdot_k| dt` in and out, J.
    pub enthalpy_in: f64,
    pub enthalpy_out: f64,
    /// The cylinder pressure's extremes, Pa.
    pub min_cylinder_pressure: f64,
    pub max_cylinder_pressure: f64,
    /// The cylinder's passage through the vapour dome in this cycle.
    pub dome: crate::machine::output::Dome,
    pub suction: ValveMetrics,
    pub discharge: ValveMetrics,
}

impl CycleMetrics {
    /// Cycle `k` from its ledger and the valves' logs.
    pub fn of(k: usize, l: &Ledger, residual: f64, m: &Machine, cap: &Capacity) -> Self {
        let c = &m.compressor;
        let m_cl = cap.clearance_mass;
        let deg = |t: f64| c.crank_deg(t - l.start.t);
        let inducted = l.end.flow[0] - l.start.flow[0];
        let delivered = -(l.end.flow[1] - l.start.flow[1]);
        let t = &l.tally;
        let work = t.work;
        let balance = t.h_out - t.h_in + (l.end.energy - l.start.energy);
        let isentropic = cap.isentropic_work(delivered);
        let suction = ValveMetrics::of(&m.valves[0].log, k, deg);
        let discharge = match (&m.ideal, m.valves.get(1)) {
            (Some(ideal), _) => {
                let d = ideal.deliveries.iter().find(|d| d.0 == k);
                ValveMetrics {
                    lift_off_deg: d.map(|d| deg(d.1)),
                    closing_deg: d.and_then(|d| d.2).map(deg),
                    ..Default::default()
                }
            }
            (None, Some(v)) => ValveMetrics::of(&v.log, k, deg),
            _ => ValveMetrics::default(),
        };
        Self {
            cycle: k,
            residual,
            inducted_mass: inducted,
            delivered_mass: delivered,
            volumetric_efficiency: inducted / cap.swept_mass,
            indicated_work: work,
            indicated_power: work * c.omega / (2.0 * std::f64::consts::PI),
            isentropic_efficiency: isentropic / work,
            energy_balance_error: (work - balance).abs() / (t.h_in + t.h_out),
            mass_balance_error: ((l.end.mass - l.start.mass) - (inducted - delivered)).abs() / m_cl,
            mass_imbalance: (inducted - delivered) / m_cl,
            enthalpy_in: t.h_in,
            enthalpy_out: t.h_out,
            min_cylinder_pressure: t.p_min,
            max_cylinder_pressure: t.p_max,
            dome: t.dome(deg),
            suction,
            discharge,
        }
    }
}
