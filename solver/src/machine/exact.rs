//! The exact intervals of the machine: nothing moves (every valve resting
//! on its film or seated), the gas follows its closed-form law. The first
//! opening — a valve's net force turning positive, or the cylinder reaching
//! `P_d` for the ideal discharge — is bracketed on a [`REST_SCAN_DEG`] scan
//! and bisected to the event tolerance; the crossings of each valve's
//! plenum pressure are recorded on the way.

use crate::cylinder::gas::Gas;
use crate::machine::output::{Sink, Span, StateAt};
use crate::machine::{EventId, Machine};
use crate::valve::{Phase, ValveEvent};
use crate::SolverError;

/// Scan step of the exact intervals for an opening, degrees: the bracket
/// that bisection then narrows to the event tolerance. The opening force
/// changes sign once in a resting interval of the default case (the sealed
/// pressure is monotone between TDC and BDC); a window of opening shorter
/// than this would be missed.
pub const REST_SCAN_DEG: f64 = 0.25;

impl Machine<'_> {
    /// An exact interval: scans for the first opening (and for the ideal
    /// discharge's start), records the crossings, samples the interval.
    pub(crate) fn advance_exact(
        &mut self,
        sink: &mut Sink,
        t_stop: f64,
    ) -> Result<(), SolverError> {
        let scan = self.compressor.time_of_deg(REST_SCAN_DEG);
        let tol = self.settings.event_tolerance;
        let none: StateAt = &|_, _| {};
        let mut p0 = self.gas_at(self.t, &[])?.0;
        while self.t < t_stop {
            let t0 = self.t;
            let t1 = (t0 + scan).min(t_stop);
            let p1 = self.gas_at(t1, &[])?.0;
            let mut first: Option<(f64, EventId)> = None;
            for k in 0..self.valves.len() {
                if !self.opens_with(k, p1)? {
                    continue;
                }
                let (mut lo, mut hi) = (t0, t1);
                while hi - lo > tol {
                    let mid = 0.5 * (lo + hi);
                    if self.opens_with(k, self.gas_at(mid, &[])?.0)? {
                        hi = mid
                    } else {
                        lo = mid
                    }
                }
                if first.is_none_or(|(t, _)| hi < t) {
                    first = Some((hi, EventId::Valve(k, ValveEvent::Opens)));
                }
            }
            if let Some(hi) = self.delivery_starts_in(t0, t1, p0, p1)? {
                if first.is_none_or(|(t, _)| hi < t) {
                    first = Some((hi, EventId::DeliveryStarts));
                }
            }
            let (end, p_end) = match first {
                Some((t, _)) => (t, self.gas_at(t, &[])?.0),
                None => (t1, p1),
            };
            self.exact_crossings(t0, end, p0, p_end)?;
            self.exact_dew_line(t0, end)?;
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
    fn delivery_starts_in(
        &self,
        t0: f64,
        t1: f64,
        p0: f64,
        p1: f64,
    ) -> Result<Option<f64>, SolverError> {
        if self.ideal.is_none() || !matches!(self.gas, Gas::Sealed(_)) {
            return Ok(None);
        }
        let p_d = self.compressor.p_discharge;
        if !(p1 >= p_d && p0 < p_d) {
            return Ok(None);
        }
        let (mut lo, mut hi) = (t0, t1);
        while hi - lo > self.settings.event_tolerance {
            let mid = 0.5 * (lo + hi);
            if self.gas_at(mid, &[])?.0 >= p_d {
                hi = mid
            } else {
                lo = mid
            }
        }
        Ok(Some(hi))
    }

    /// A crossing of the dew line in `(t0, t1]` of an exact interval (a
    /// real gas), bisected to the event tolerance and logged; nothing
    /// stops there (the closed-form law holds on both sides).
    fn exact_dew_line(&mut self, t0: f64, t1: f64) -> Result<(), SolverError> {
        if self.real.is_none() || matches!(self.gas, Gas::Delivering(_)) {
            return Ok(());
        }
        let margin = |m: &Self, t: f64| -> Result<f64, SolverError> {
            let (p, mass) = m.gas_at(t, &[])?;
            m.dew_margin(t, p, mass)
        };
        let inside = self.tally.in_dome;
        let crossed = |g: f64| if inside { g > 0.0 } else { g <= 0.0 };
        if !crossed(margin(self, t1)?) {
            return Ok(());
        }
        let (mut lo, mut hi) = (t0, t1);
        while hi - lo > self.settings.event_tolerance {
            let mid = 0.5 * (lo + hi);
            if crossed(margin(self, mid)?) {
                hi = mid
            } else {
                lo = mid
            }
        }
        self.tally.dew_line(hi);
        Ok(())
    }

    /// The plenum-pressure crossings of the sealed valves in `(t0, t1]` of
    /// an exact interval with the pressures `p0`, `p1` there, bisected.
    fn exact_crossings(&mut self, t0: f64, t1: f64, p0: f64, p1: f64) -> Result<(), SolverError> {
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
                if g(self, self.gas_at(mid, &[])?.0) > 0.0 {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            self.valves[k].last_crossing = Some(hi);
        }
        Ok(())
    }
}
