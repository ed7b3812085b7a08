//! The state at TDC and how far two of them are apart (docs/model.md,
//! periodic steady state): `P_c / P_d`, `M / M_cl`, and for each valve its
//! lift over its stop height, its velocity over its peak speed in the
//! cycle, its film gap over `h_0` while it is on its film, and its phase;
//! a reed's port lift and rate, and each mode's `phi_n(x_p) q_n` and rate
//! on the same scales.

use crate::machine::layout::MAX_VALVES;
use crate::machine::Machine;
use crate::valve::Phase;
use crate::SolverError;

/// One valve at TDC.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValveAtTdc {
    pub phase: Phase,
    /// Lift (m) and velocity (m/s).
    pub lift: f64,
    pub velocity: f64,
    /// The film gap `h_v` while the film is intact, m.
    pub gap: Option<f64>,
    /// A reed's modal coordinates `(q_1, q_1', ...)` (empty for a plate).
    pub modes: [f64; crate::valve::MAX_COORDS],
}

/// The machine at a TDC.
#[derive(Debug, Clone, PartialEq)]
pub struct TdcState {
    /// `P_c` (Pa) and `M` (kg).
    pub pressure: f64,
    pub mass: f64,
    pub valves: Vec<ValveAtTdc>,
}

impl TdcState {
    /// The machine's state now.
    pub fn of(m: &Machine) -> Result<Self, SolverError> {
        let (pressure, mass) = m.gas_now()?;
        let valves = (0..m.valves.len())
            .map(|k| {
                let q = m.coords_at(k, &m.y);
                let v = &m.valves[k];
                let (lift, velocity) = v.port(&q);
                ValveAtTdc {
                    phase: v.phase(),
                    lift,
                    velocity,
                    gap: v.phase().film_intact().then_some(v.initial_gap + lift),
                    modes: match v.reed() {
                        Some(_) => q,
                        None => [0.0; crate::valve::MAX_COORDS],
                    },
                }
            })
            .collect();
        Ok(Self {
            pressure,
            mass,
            valves,
        })
    }

    /// The largest change from `self` to `next`, each scaled: `P_d`,
    /// `M_cl`, the stop height, the valve's peak speed over the cycle
    /// (`speed`), `h_0`. 1 when a valve's phase (or whether its film is
    /// intact) differs.
    pub fn residual(&self, next: &Self, speed: &[f64; MAX_VALVES], m: &Machine) -> f64 {
        let c = &m.compressor;
        let m_cl = m.capacity().clearance_mass;
        let mut r = ((next.pressure - self.pressure) / c.p_discharge)
            .abs()
            .max(((next.mass - self.mass) / m_cl).abs());
        for (k, (a, b)) in self.valves.iter().zip(&next.valves).enumerate() {
            let v = &m.valves[k];
            if a.phase != b.phase {
                return r.max(1.0);
            }
            r = r.max(((b.lift - a.lift) / v.data.stop_height).abs());
            if speed[k] > 0.0 {
                r = r.max(((b.velocity - a.velocity) / speed[k]).abs());
            }
            if let Some(reed) = v.reed() {
                // Each mode's share of the port's lift and rate.
                for n in 0..reed.modes() {
                    let mut unit = [0.0; crate::valve::MAX_COORDS];
                    unit[2 * n] = b.modes[2 * n] - a.modes[2 * n];
                    unit[2 * n + 1] = b.modes[2 * n + 1] - a.modes[2 * n + 1];
                    let (dz, dv) = reed.port(&unit);
                    r = r.max((dz / v.data.stop_height).abs());
                    if speed[k] > 0.0 {
                        r = r.max((dv / speed[k]).abs());
                    }
                }
            }
            match (a.gap, b.gap) {
                (Some(ga), Some(gb)) => r = r.max(((gb - ga) / v.initial_gap).abs()),
                (None, None) => {}
                _ => return r.max(1.0),
            }
        }
        r
    }
}
