//! What each interval of a run contributes, from the state as a function
//! of time on it (the dense output of a step, or the exact law): output
//! rows, film profiles, the peaks of each valve's opening, the valve losses
//! and the cylinder's integrals (indicated work, enthalpy flows) by
//! Gauss–Legendre quadrature.

use crate::cylinder::gas::{self, Gas};
use crate::cylinder::CylinderGas;
use crate::integrator::events;
use crate::machine::layout::MAX_DIM;
use crate::machine::output::{OutputMode, Row, Sink, Span, STEP_SAMPLES};
use crate::machine::Machine;
use crate::valve::Side;
use crate::SolverError;

/// Nodes and weights of the 4-point Gauss–Legendre rule on [-1, 1] (the
/// dense output is a polynomial of degree 3 or 4 on a step; the exact
/// laws are smooth over a scan step).
const GAUSS_X: [f64; 4] = [
    -0.861_136_311_594_052_6,
    -0.339_981_043_584_856_3,
    0.339_981_043_584_856_3,
    0.861_136_311_594_052_6,
];
const GAUSS_W: [f64; 4] = [
    0.347_854_845_137_453_8,
    0.652_145_154_862_546_1,
    0.652_145_154_862_546_1,
    0.347_854_845_137_453_8,
];

impl Machine<'_> {
    /// The row at `(t, y)`.
    pub(crate) fn row(&mut self, t: f64, y: &[f64]) -> Result<Row, SolverError> {
        let c = self.compressor;
        let (p, m) = self.gas_at(t, y)?;
        let v = c.volume(c.omega * t);
        let real = self.real_point(t, p, m)?;
        let mut r = Row {
            t,
            crank_deg: self.deg(t),
            volume: v,
            p_cyl: p,
            m_cyl: m,
            t_cyl: real.map_or(p * v / (m * c.gas_constant), |g| g.t),
            quality: real.map_or(1.0, |g| g.quality),
            ..Default::default()
        };
        let g = CylinderGas::new(p, m, v, c.exponent, real.as_ref());
        for k in 0..self.valves.len() {
            let q = self.coords_at(k, y);
            r.valves[k] = self.valves[k].row(t, &q, &g)?;
        }
        if let Gas::Delivering(d) = self.gas {
            r.valves[1].mdot = d.flow(&c, t);
        }
        Ok(r)
    }

    /// Emits the row of `(t, y)` unless rows are off.
    pub(crate) fn emit_row(
        &mut self,
        sink: &mut Sink,
        t: f64,
        y: &[f64],
    ) -> Result<(), SolverError> {
        if sink.mode == OutputMode::None {
            return Ok(());
        }
        let r = self.row(t, y)?;
        (sink.on_row)(&r)
    }

    /// The film profiles of the valves on their films at `(t, y)`.
    fn profiles(&mut self, sink: &mut Sink, t: f64, y: &[f64]) -> Result<(), SolverError> {
        let (p, _) = self.gas_at(t, y)?;
        let deg = self.deg(t);
        for k in 0..self.valves.len() {
            if let (Some(on_shape), Some(r)) = (sink.on_shape.as_mut(), self.valves[k].reed()) {
                let q = self.coords_at(k, y);
                on_shape(k, deg, &r.shape_points(&q))?;
            }
            if !self.valves[k].phase.film_intact() {
                continue;
            }
            let q = self.coords_at(k, y);
            let v = &mut self.valves[k];
            if let Some(pr) = v.film_profile(&q, p)? {
                (sink.on_profile)(k, deg, &pr)?;
            }
        }
        Ok(())
    }

    /// Everything the interval `(t0, t1]` contributes: grid (or step)
    /// rows, film profiles, the pressure at BDC, the valve losses, the
    /// cylinder's integrals and the peaks, all from `state_at`.
    pub(crate) fn sample_interval(
        &mut self,
        sink: &mut Sink,
        span: Span,
    ) -> Result<(), SolverError> {
        let Span {
            t0, t1, state_at, ..
        } = span;
        let mut buf = [0.0; MAX_DIM];
        let y = &mut buf[..self.layout.dim];
        let slack = 1e-12 * t1.abs().max(1e-9);
        if sink.mode == OutputMode::Grid {
            while sink.grid_time(sink.next_grid) <= t1 + slack {
                let t = sink.grid_time(sink.next_grid);
                sink.next_grid += 1;
                if t <= t0 - slack {
                    continue;
                }
                state_at(t, y);
                self.emit_row(sink, t, y)?;
                if t >= sink.t_end {
                    break;
                }
            }
        } else if sink.mode == OutputMode::Steps {
            state_at(t1, y);
            self.emit_row(sink, t1, y)?;
        }
        while sink.next_profile < sink.profiles.len()
            && sink.profiles[sink.next_profile] <= t1 + slack
        {
            let t = sink.profiles[sink.next_profile];
            sink.next_profile += 1;
            state_at(t, y);
            self.profiles(sink, t, y)?;
        }
        if sink.p_bdc.is_none() && sink.t_bdc <= t1 + slack {
            state_at(sink.t_bdc, y);
            sink.p_bdc = Some(self.gas_at(sink.t_bdc, y)?.0);
        }
        self.integrate(span)?;
        self.observe_interval(span)
    }

    /// The valve losses `integral (P_port - P_back) dV_open` (suction:
    /// `(P_s - P_c) dV`; discharge: `(P_c - P_d)(-dV)`) of the valves whose
    /// loss runs, by the 4-point Gauss rule over the span; with the cycle's
    /// tally also `-integral P_c dV` and the enthalpy flows. While the gas
    /// is sealed or delivering ideally, the cycle's integrals are in closed
    /// form ([`Self::closed_form_integrals`]); the stroke keeps the
    /// quadrature of its loss throughout.
    fn integrate(&mut self, span: Span) -> Result<(), SolverError> {
        let (mid, half) = (0.5 * (span.t0 + span.t1), 0.5 * (span.t1 - span.t0));
        if half <= 0.0 {
            return Ok(());
        }
        if self.tally.energy && !matches!(self.gas, Gas::Open) {
            return self.closed_form_integrals(span.t0, span.t1);
        }
        let losses = self.valves.iter().any(|v| v.log.loss_running());
        if !losses && !self.tally.energy {
            return Ok(());
        }
        let c = self.compressor;
        let dim = self.layout.dim;
        let mut ys = [[0.0; MAX_DIM]; 4];
        let mut ts = [0.0; 4];
        let mut pm = [(0.0, 0.0); 4];
        let mut vr = [0.0; 4];
        for i in 0..4 {
            ts[i] = mid + half * GAUSS_X[i];
            (span.state_at)(ts[i], &mut ys[i][..dim]);
            pm[i] = self.gas_at(ts[i], &ys[i][..dim])?;
            vr[i] = c.volume_rate(c.omega * ts[i]);
        }
        for v in self.valves.iter_mut() {
            if !v.log.loss_running() {
                continue;
            }
            let side = v.side;
            let loss = (0..4)
                .map(|i| {
                    let (port, back) = v.pressures(pm[i].0);
                    let dv = if side == Side::Suction { vr[i] } else { -vr[i] };
                    GAUSS_W[i] * (port - back) * dv
                })
                .sum::<f64>()
                * half;
            v.log.loss += loss;
        }
        if !self.tally.energy {
            return Ok(());
        }
        let work: f64 = (0..4).map(|i| -GAUSS_W[i] * pm[i].0 * vr[i]).sum();
        self.tally.work += work * half;
        // Per free valve: the mass through it over the span, exact from the
        // integrated flow (each flow keeps its sign within a step: the
        // plenum-pressure crossing and the seat are events), and its
        // upstream enthalpy: the plenum's for inflow, else the cylinder's
        // averaged with the flow's quadrature weights (the perfect gas:
        // `c_p` times the temperature so averaged).
        let (mut y0, mut y1) = ([0.0; MAX_DIM], [0.0; MAX_DIM]);
        (span.state_at)(span.t0, &mut y0[..dim]);
        (span.state_at)(span.t1, &mut y1[..dim]);
        for k in 0..self.valves.len() {
            let Some(q) = self.layout.flow[k] else {
                continue;
            };
            let dm = y1[q] - y0[q];
            let Some(h) = self.upstream_enthalpy(k, dm, &ts, &ys, &pm)? else {
                continue;
            };
            let h = h * dm.abs();
            if dm > 0.0 {
                self.tally.h_in += h;
            } else if dm < 0.0 {
                self.tally.h_out += h;
            }
        }
        Ok(())
    }

    /// The specific enthalpy of the mass `dm` through valve `k` over a
    /// span with the Gauss points `ts`, states `ys` and `(P_c, M)` there,
    /// J/kg: the plenum's for inflow, else the cylinder's weighted by the
    /// flow (None: no flow at the points).
    fn upstream_enthalpy(
        &self,
        k: usize,
        dm: f64,
        ts: &[f64; 4],
        ys: &[[f64; MAX_DIM]; 4],
        pm: &[(f64, f64); 4],
    ) -> Result<Option<f64>, SolverError> {
        let c = self.compressor;
        let v = &self.valves[k];
        if dm > 0.0 {
            return Ok(Some(match self.real {
                Some(_) => v.plenum.enthalpy,
                None => gas::heat_capacity(&c) * v.plenum.temperature,
            }));
        }
        let (o, d) = self.layout.valve[k];
        let (mut weighted, mut weight) = (0.0, 0.0);
        for i in 0..4 {
            let (p, m) = pm[i];
            let vol = c.volume(c.omega * ts[i]);
            let real = self.real_point(ts[i], p, m)?;
            let g = CylinderGas::new(p, m, vol, c.exponent, real.as_ref());
            let mdot = v.flow_at(v.throat_lift(&ys[i][o..o + d]), &g);
            let upstream = match real {
                Some(g) => g.h,
                None => gas::upstream_temperature(&c, &v.plenum, mdot, p, m, vol),
            };
            weighted += GAUSS_W[i] * mdot * upstream;
            weight += GAUSS_W[i] * mdot;
        }
        if weight == 0.0 {
            return Ok(None);
        }
        let mean = weighted / weight;
        Ok(Some(match self.real {
            Some(_) => mean,
            None => gas::heat_capacity(&c) * mean,
        }))
    }

    /// The cycle's integrals over `[t0, t1]` while the gas is sealed or
    /// delivering ideally, in closed form: sealed, `P V^n` constant,
    /// `-integral P dV = (P_1 V_1 - P_0 V_0)/(n - 1)` (a real gas on its
    /// isentrope: `M (u_1 - u_0)`); delivering at `P_d` and `T_c`, `-P_d
    /// (V_1 - V_0)` and the enthalpy out `h_c (M_0 - M_1)` (`h_c = c_p T_c`
    /// for the perfect gas). A valve's loss is then `-integral P dV +
    /// P_plenum (V_1 - V_0)` (suction: `integral (P_s - P) dV`; discharge:
    /// `integral (P - P_d)(-dV)`).
    fn closed_form_integrals(&mut self, t0: f64, t1: f64) -> Result<(), SolverError> {
        let c = self.compressor;
        let (v0, v1) = (c.volume(c.omega * t0), c.volume(c.omega * t1));
        let work = match self.gas {
            Gas::Sealed(s) => match (s.entropy, &self.real) {
                (Some(entropy), Some(real)) => {
                    let u0 = self.at_angle(t0, s.real_state(&c, real, entropy, t0))?.u;
                    let u1 = self.at_angle(t1, s.real_state(&c, real, entropy, t1))?.u;
                    s.mass * (u1 - u0)
                }
                _ => {
                    let (p0, p1) = (s.pressure(&c, t0), s.pressure(&c, t1));
                    (p1 * v1 - p0 * v0) / (c.exponent - 1.0)
                }
            },
            Gas::Delivering(d) => {
                let out = d.mass(&c, t0) - d.mass(&c, t1);
                self.tally.h_out += match d.real {
                    Some(g) => g.h * out,
                    None => gas::heat_capacity(&c) * d.temperature * out,
                };
                -c.p_discharge * (v1 - v0)
            }
            Gas::Open => return Ok(()),
        };
        self.tally.work += work;
        for v in self.valves.iter_mut() {
            if v.log.loss_running() {
                v.log.loss += work + v.plenum.pressure * (v1 - v0);
            }
        }
        Ok(())
    }

    /// Updates the extremes and the valves' peaks with one state.
    pub(crate) fn observe_point(&mut self, t: f64, y: &[f64]) -> Result<(), SolverError> {
        let (p, m) = self.gas_at(t, y)?;
        self.tally.p_min = self.tally.p_min.min(p);
        self.tally.p_max = self.tally.p_max.max(p);
        self.observe_quality(t, p, m)?;
        for k in 0..self.valves.len() {
            let q = self.coords_at(k, y);
            let v = &mut self.valves[k];
            let f_k = v.spring_force(&q);
            let (_, speed) = v.port(&q);
            v.log.observe(speed, f_k);
            if let Some(r) = v.reed() {
                v.log.observe_tip(r.tip(&q).0);
            }
            self.tally.speed[k] = self.tally.speed[k].max(speed.abs());
        }
        Ok(())
    }

    /// The cylinder's lowest quality over a step in the dome, from its
    /// samples `(ts, states)` and refined between them (in an open phase
    /// the quality may turn at a smooth minimum between samples, where the
    /// vapour let in begins to outweigh the expansion).
    fn quality_minimum(
        &mut self,
        t1: f64,
        ts: &[f64],
        states: &[&[f64; MAX_DIM]],
        state_at: crate::machine::output::StateAt,
    ) -> Result<(), SolverError> {
        let dim = self.layout.dim;
        let mut v = [0.0; STEP_SAMPLES + 2];
        for (i, (t, y)) in ts.iter().zip(states).enumerate() {
            let (p, m) = self.gas_at(*t, &y[..dim])?;
            v[i] = -self.observe_quality(*t, p, m)?;
        }
        if v[..ts.len()].iter().all(|x| *x <= -1.0) {
            return Ok(());
        }
        // The refinement's evaluations: an error there leaves the samples'
        // minimum (the error surfaces at the step's own states).
        let quality = |t: f64| -> f64 {
            let mut y = [0.0; MAX_DIM];
            state_at(t.min(t1), &mut y[..dim]);
            let x = self
                .gas_at(t, &y[..dim])
                .and_then(|(p, m)| self.real_point(t, p, m));
            x.ok().flatten().map_or(-1.0, |g| -g.quality)
        };
        let (_, best) = events::maximum(quality, ts, &v[..ts.len()]);
        self.tally.quality_min = self.tally.quality_min.min(-best);
        Ok(())
    }

    /// The cylinder's quality at `(t, P, M)` into its lowest (a real gas).
    /// Outside the dome (its entry is an event) the quality is 1 unasked.
    fn observe_quality(&mut self, t: f64, p: f64, m: f64) -> Result<f64, SolverError> {
        if !self.tally.in_dome {
            return Ok(1.0);
        }
        let x = self.real_point(t, p, m)?.map_or(1.0, |g| g.quality);
        self.tally.quality_min = self.tally.quality_min.min(x);
        Ok(x)
    }

    /// Peaks of velocity (before an opening's first impact) and lift of
    /// each moving valve, and the cylinder's extremes, over `[t0, t1]` on
    /// the dense output, from the step's interior samples.
    fn observe_interval(&mut self, span: Span) -> Result<(), SolverError> {
        let Span {
            t0,
            t1,
            state_at,
            samples,
        } = span;
        let dim = self.layout.dim;
        let mut y1 = [0.0; MAX_DIM];
        state_at(t1, &mut y1[..dim]);
        self.observe_point(t1, &y1[..dim])?;
        if dim == 0 || t1 <= t0 {
            return Ok(()); // exact: the valves at rest and a monotone pressure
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
        // The peak of a function of the state over the step.
        let peak_of = |f: &dyn Fn(&[f64]) -> f64, sign: f64| {
            let mut v = [0.0; STEP_SAMPLES + 2];
            for (vi, y) in v.iter_mut().zip(states) {
                *vi = sign * f(&y[..dim]);
            }
            let v = &v[..ts.len()];
            let g = |t: f64| {
                let mut y = [0.0; MAX_DIM];
                state_at(t, &mut y[..dim]);
                sign * f(&y[..dim])
            };
            sign * events::maximum(g, ts, v).1
        };
        let peak = |k: usize, sign: f64| peak_of(&|y: &[f64]| y[k], sign);
        let lay = self.layout;
        for k in 0..self.valves.len() {
            let (o, d) = lay.valve[k];
            if d == 0 {
                continue;
            }
            let first = {
                let v = &mut self.valves[k];
                v.log.current().is_some_and(|o| o.first_impact.is_none())
            };
            let v = &self.valves[k];
            let (f_k, vel, tip) = match v.reed() {
                None => {
                    let z = peak(o, 1.0);
                    let vel = if first { peak(o + 1, 1.0) } else { 0.0 };
                    (v.data.spring_force(z), vel, None)
                }
                Some(r) => {
                    let f_k = peak_of(&|y: &[f64]| r.port_spring_force(&y[o..o + d]), 1.0);
                    let vel = match first {
                        true => peak_of(&|y: &[f64]| r.port(&y[o..o + d]).1, 1.0),
                        false => 0.0,
                    };
                    (
                        f_k,
                        vel,
                        Some(peak_of(&|y: &[f64]| r.tip(&y[o..o + d]).0, 1.0)),
                    )
                }
            };
            let v = &mut self.valves[k];
            v.log.observe(vel, f_k);
            if let Some(tip) = tip {
                v.log.observe_tip(tip);
            }
            let s = &mut self.tally.speed[k];
            for y in states {
                let speed = match v.body.reed() {
                    None => y[o + 1],
                    Some(r) => r.port(&y[o..o + d]).1,
                };
                *s = s.max(speed.abs());
            }
        }
        if let Some(g) = lay.gas {
            let p = peak(g, -1.0);
            self.tally.p_min = self.tally.p_min.min(p);
            for y in states {
                self.tally.p_max = self.tally.p_max.max(y[g]);
            }
        }
        if self.tally.in_dome {
            self.quality_minimum(t1, ts, states, state_at)?;
        }
        Ok(())
    }
}
