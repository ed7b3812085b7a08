//! The ODE of the moving parts: every valve that moves (on its film or
//! free) and, while a valve is free, the open cylinder with the flow
//! through each free valve, packed by [`crate::machine::layout::Layout`]. While the
//! cylinder is sealed its pressure is the exact polytropic law
//! ([`crate::cylinder::gas`]).
//!
//! The spring stop and the throat's full opening are kinks of the right-hand
//! side; each step keeps the branch it started on
//! ([`crate::valve::branches::Branches`]) and the kinks are events, so no step
//! integrates across one.

use crate::cylinder::gas;
use crate::cylinder::real;
use crate::cylinder::{plenum_flow, throat_area_branch, CylinderGas};
use crate::integrator::{OdeSystem, SystemError};
use crate::machine::layout::MAX_VALVES;
use crate::machine::Machine;
use crate::valve::branches::Branches;
use crate::SolverError;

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
        let (p, mass) = m.gas_at(t, y)?;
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
        let real = match &m.real {
            Some(r) => Some(m.at_angle(t, r.at_rho_p(mass / vol, p))?),
            None => None,
        };
        let g_c = CylinderGas::new(p, mass, vol, c.exponent, real.as_ref());
        let mut flows = [(0.0, 0.0); MAX_VALVES];
        let mut n = 0;
        for (k, v) in m.valves.iter().enumerate() {
            let Some(q) = lay.flow[k] else { continue };
            let d = v.data;
            let (o, len) = lay.valve[k];
            let z = v.throat_lift(&y[o..o + len]);
            let a = throat_area_branch(d.port_radius, z, self.branches[k].full_throat);
            let mdot = plenum_flow(
                &v.plenum,
                d.discharge_coefficient,
                d.orifice_smoothing,
                a,
                &g_c,
            );
            out[q] = mdot;
            // The upstream state: the perfect gas's temperature, the real
            // gas's enthalpy.
            flows[n] = match real {
                Some(gp) => (mdot, if mdot > 0.0 { v.plenum.enthalpy } else { gp.h }),
                None => (
                    mdot,
                    gas::upstream_temperature(&c, &v.plenum, mdot, p, mass, vol),
                ),
            };
            n += 1;
        }
        let (dm, dp) = match real {
            Some(gp) if gp.two_phase() => real::mixture_rates(&gp, mass, vol, vrate, &flows[..n]),
            // dP/dt = (dP/drho)_T rho' + (dP/dT)_rho T', rho' = (M' - rho V')/V.
            Some(gp) => {
                let (dm, dt) = real::temperature_rates(&gp, mass, vrate, &flows[..n]);
                let drho = (dm - gp.rho * vrate) / vol;
                (dm, gp.dp_drho * drho + gp.dp_dt * dt)
            }
            None => gas::open_rates(&c, &flows[..n], p, vol, vrate),
        };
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
        let (p, _) = m.gas_at(t, y)?;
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

    fn max_step_growth(&self) -> Option<f64> {
        // The jfo film's BDF2 is zero-stable below a step ratio of
        // 1 + sqrt 2; a longer step falls back to Euler.
        self.m
            .valves
            .iter()
            .any(|v| v.film_history())
            .then_some(crate::film::jfo::MAX_RATIO * 0.99)
    }

    fn step_error(&mut self, t: f64, y: &[f64]) -> Result<SystemError, SolverError> {
        self.m.film_step_error(t, y)
    }
}
