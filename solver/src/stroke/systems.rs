//! The ODE of the moving parts: every valve that moves (on its film or
//! free) and, while a valve is free, the open cylinder with the flow
//! through each free valve.
//!
//! The state is packed by [`Layout`]: each moving valve's coordinates in
//! valve order (`(z, v)`, or `(z, v, a_x, w_x, a_y, w_y)` on a tilting
//! film), then `(P_c, M)` of the open cylinder, then `Q_k = integral mdot_k
//! dt` of each free valve. One suction valve on its film is `(z, v)`; free,
//! `(z, v, P_c, M, Q)`. While the cylinder is sealed its pressure is the
//! exact polytropic law ([`super::gas`]).
//!
//! The spring stop and the throat's full opening are kinks of the right-hand
//! side; each step keeps the branch it started on ([`Branches`]) and the
//! kinks are events, so no step integrates across one.

use super::cylinder::{self, plenum_flow, throat_area_branch};
use super::gas::{self, Gas};
use super::machine::Machine;
use super::valve::{Phase, ValveData};
use crate::stroke::integrator::OdeSystem;
use crate::SolverError;

/// Valves a machine has, at most.
pub const MAX_VALVES: usize = 2;

/// Where each part sits in the integrated state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Layout {
    /// `(offset, dim)` of each valve; `dim` 0 while it is not integrated.
    pub valve: [(usize, usize); MAX_VALVES],
    /// Offset of `(P_c, M)` while the cylinder is open.
    pub gas: Option<usize>,
    /// Offset of each free valve's flow integral.
    pub flow: [Option<usize>; MAX_VALVES],
    pub dim: usize,
}

impl Layout {
    /// The slice of valve `k` in `y` (empty while it is not integrated).
    pub fn slice<'y>(&self, k: usize, y: &'y [f64]) -> &'y [f64] {
        let (o, d) = self.valve[k];
        &y[o..o + d]
    }
}

/// Which branch of each kinked law a step uses (fixed from the step's
/// start; the kinks are events).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Branches {
    /// Above the spring stop `h_s`.
    pub above_stop: bool,
    /// Throat at the full port area (lift above `R_i/2`).
    pub full_throat: bool,
}

impl Branches {
    /// The branches at a state `(z, v, ...)` on or beside the kinks: at a
    /// kink itself the direction of motion decides.
    pub fn at(valve: &ValveData, lift: f64, velocity: f64) -> Self {
        let side = |kink: f64| lift > kink || (lift == kink && velocity > 0.0);
        Self {
            above_stop: side(valve.stop_height),
            full_throat: side(cylinder::full_throat_lift(valve.port_radius)),
        }
    }
}

/// The moving parts of a machine as one ODE.
pub(crate) struct Moving<'m, 'f> {
    pub m: &'m mut Machine<'f>,
    pub branches: [Branches; MAX_VALVES],
}

impl OdeSystem for Moving<'_, '_> {
    fn dim(&self) -> usize {
        self.m.layout.dim
    }

    fn rhs(&mut self, t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SolverError> {
        let m = &mut *self.m;
        let lay = m.layout;
        let c = m.compressor;
        let (p, mass) = m.gas_at(t, y);
        let deg = c.crank_deg(t);
        for (k, v) in m.valves.iter_mut().enumerate() {
            let (o, d) = lay.valve[k];
            if d > 0 {
                let b = self.branches[k].above_stop;
                v.rates(t, deg, &y[o..o + d], p, b, &mut out[o..o + d])?;
            }
        }
        let Some(g) = lay.gas else {
            return Ok(());
        };
        let (vol, vrate) = c.volume_and_rate(c.omega * t);
        let mut flows = [(0.0, 0.0); MAX_VALVES];
        let mut n = 0;
        for (k, v) in m.valves.iter().enumerate() {
            let Some(q) = lay.flow[k] else { continue };
            let d = v.data;
            let z = y[lay.valve[k].0];
            let a = throat_area_branch(d.port_radius, z, self.branches[k].full_throat);
            let mdot = plenum_flow(
                &v.plenum,
                c.exponent,
                d.discharge_coefficient,
                a,
                p,
                mass,
                vol,
            );
            out[q] = mdot;
            flows[n] = (
                mdot,
                gas::upstream_temperature(&c, &v.plenum, mdot, p, mass, vol),
            );
            n += 1;
        }
        let (dm, dp) = gas::open_rates(&c, &flows[..n], p, vol, vrate);
        out[g] = dp;
        out[g + 1] = dm;
        Ok(())
    }

    fn jacobian_columns(
        &mut self,
        t: f64,
        y: &[f64],
        _fy: &[f64],
        jac: &mut [f64],
        known: &mut [bool],
    ) -> Result<(), SolverError> {
        known.fill(false);
        let m = &mut *self.m;
        let lay = m.layout;
        let (p, _) = m.gas_at(t, y);
        for (k, v) in m.valves.iter_mut().enumerate() {
            let (o, d) = lay.valve[k];
            if d > 0 {
                v.rate_columns(&y[o..o + d], p, o, lay.dim, jac, known)?;
            }
        }
        Ok(())
    }

    fn jacobian_depends_on_stage_time(&self) -> bool {
        self.m.valves.iter().any(|v| v.film_history())
    }
}

impl Machine<'_> {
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
