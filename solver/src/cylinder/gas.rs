//! The gas in the cylinder over the cycle (docs/model.md, the cylinder over
//! the whole cycle): one perfect gas, its state `(P_c, M)` and how it
//! evolves while every valve is sealed, while a valve is open, and while
//! an ideal discharge delivers at the plenum pressure.
//!
//! * Sealed (every valve on its film or seated): `P_c V^n` is constant and
//!   so is `M`; exact, no integration.
//! * Open: `dM/dt = sum_k mdot_k`, `dP_c/dt = (n R_g / V) sum_k T_k mdot_k
//!   - n P_c V'/V`, `T_k` the upstream temperature (the plenum's for inflow,
//!   the cylinder's `P_c V/(M R_g)` for outflow); integrated with the valves.
//! * Delivering (the ideal discharge): `P_c = P_d` with the temperature
//!   held, so `M = P_d V/(R_g T_c)` and the outflow is `P_d V'/(R_g T_c)`;
//!   exact.

use crate::cylinder::real::RealCylinder;
use crate::cylinder::{polytropic_pressure, Compressor, Plenum};
use crate::gas::real::GasPoint;
use crate::SolverError;

/// The gas while every valve is sealed: `P = P_ref (V_ref / V)^n` from
/// `(t_ref, p_ref)`, constant mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sealed {
    /// Time, pressure and volume of the reference state, s, Pa and m^3.
    pub t_ref: f64,
    pub p_ref: f64,
    pub v_ref: f64,
    /// The mass, kg.
    pub mass: f64,
    /// The temperature at the reference state when the mass handed to the
    /// open model is recomputed from it (docs/model.md, cylinder: the
    /// stroke sealed since TDC hands over `M = P V/(R_g T_c)` with `T_c =
    /// T_d (P/P_d)^((n-1)/n)`, equal to `mass` to round-off); None: the
    /// mass itself.
    pub handover_temperature: Option<f64>,
    /// A real gas: the specific entropy it keeps, J/(kg K) (the pressure
    /// is then that of the isentrope at `M/V`, [`RealCylinder`]).
    pub entropy: Option<f64>,
}

impl Sealed {
    /// Sealed at `(t_ref, p_ref)` with `mass`, the mass handed on as it is.
    pub fn at(c: &Compressor, t_ref: f64, p_ref: f64, mass: f64) -> Self {
        Self {
            t_ref,
            p_ref,
            v_ref: c.volume(c.omega * t_ref),
            mass,
            handover_temperature: None,
            entropy: None,
        }
    }

    /// The real gas's state at time `t`: the isentrope at `M/V(t)`.
    pub fn real_state(
        &self,
        c: &Compressor,
        real: &RealCylinder,
        entropy: f64,
        t: f64,
    ) -> Result<GasPoint, SolverError> {
        real.on_isentrope(self.mass / c.volume(c.omega * t), entropy)
    }

    /// The pressure at time `t`, Pa.
    pub fn pressure(&self, c: &Compressor, t: f64) -> f64 {
        polytropic_pressure(self.p_ref, self.v_ref, c.volume(c.omega * t), c.exponent)
    }

    /// The mass handed to the open model at time `t` and pressure `p`, kg.
    pub fn handover_mass(&self, c: &Compressor, t: f64, p: f64) -> f64 {
        match self.handover_temperature {
            Some(t_ref) => {
                let n = c.exponent;
                let t_c = t_ref * (p / self.p_ref).powf((n - 1.0) / n);
                p * c.volume(c.omega * t) / (c.gas_constant * t_c)
            }
            None => self.mass,
        }
    }
}

/// The ideal discharge delivering at the plenum pressure with the
/// cylinder's temperature held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Delivery {
    /// When delivery started, s, and the mass then, kg.
    pub t_start: f64,
    pub m_start: f64,
    /// The held temperature, K.
    pub temperature: f64,
    /// A real gas: the held state (`(P_d, T_c)` held, so `M = rho V`).
    pub real: Option<GasPoint>,
}

impl Delivery {
    /// `M = P_d V / (R_g T_c)` (a real gas: `rho V`) at time `t`, kg.
    pub fn mass(&self, c: &Compressor, t: f64) -> f64 {
        match self.real {
            Some(g) => g.rho * c.volume(c.omega * t),
            None => c.p_discharge * c.volume(c.omega * t) / (c.gas_constant * self.temperature),
        }
    }

    /// The flow into the cylinder, `P_d V'/(R_g T_c)` (a real gas: `rho
    /// V'`; negative while delivering), kg/s.
    pub fn flow(&self, c: &Compressor, t: f64) -> f64 {
        match self.real {
            Some(g) => g.rho * c.volume_rate(c.omega * t),
            None => {
                c.p_discharge * c.volume_rate(c.omega * t) / (c.gas_constant * self.temperature)
            }
        }
    }

    /// The enthalpy the delivered gas carries, J/kg.
    pub fn enthalpy(&self, c: &Compressor) -> f64 {
        match self.real {
            Some(g) => g.h,
            None => heat_capacity(c) * self.temperature,
        }
    }
}

/// How the gas in the cylinder evolves now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gas {
    Sealed(Sealed),
    /// `(P_c, M)` are components of the integrated state.
    Open,
    Delivering(Delivery),
}

impl Gas {
    /// The real gas at TDC of the first cycle: sealed at the discharge
    /// plenum's state `(P_d, s_s)`, the clearance mass `rho_d V_c`.
    pub fn at_tdc_real(c: &Compressor, real: &RealCylinder) -> Self {
        let d = real.plenums.discharge;
        Gas::Sealed(Sealed {
            entropy: Some(d.s),
            ..Sealed::at(c, 0.0, d.p, d.rho * c.clearance_volume())
        })
    }

    /// The gas at TDC of the first cycle: sealed at `P_d` with the
    /// clearance mass `M_cl = P_d V_c/(R_g T_d)`, handing over by the
    /// polytropic temperature from `T_d`.
    pub fn at_tdc(c: &Compressor) -> Self {
        Gas::Sealed(Sealed {
            handover_temperature: Some(c.t_discharge()),
            ..Sealed::at(
                c,
                0.0,
                c.p_discharge,
                c.mass_at_handover(c.p_discharge, 0.0),
            )
        })
    }
}

/// The upstream temperature of a flow `mdot` through a valve to `plenum`:
/// the plenum's for inflow (`mdot > 0`), the cylinder's `P V/(M R_g)` for
/// outflow, K.
pub fn upstream_temperature(
    c: &Compressor,
    plenum: &Plenum,
    mdot: f64,
    p: f64,
    m: f64,
    v: f64,
) -> f64 {
    if mdot > 0.0 {
        plenum.temperature
    } else {
        p * v / (m * c.gas_constant)
    }
}

/// `(dM/dt, dP_c/dt)` of the open cylinder with the flows `(mdot_k, T_k)`:
/// `dM/dt = sum mdot_k`, `dP/dt = (n R_g / V) sum T_k mdot_k - n P V'/V`.
pub fn open_rates(c: &Compressor, flows: &[(f64, f64)], p: f64, v: f64, v_rate: f64) -> (f64, f64) {
    let n = c.exponent;
    // The first term alone, not 0 + term, so that one flow gives the
    // single-valve expression bit for bit.
    let mut dm = None::<f64>;
    let mut heat = None::<f64>;
    for &(mdot, t_k) in flows {
        let q = n / v * c.gas_constant * t_k * mdot;
        dm = Some(dm.map_or(mdot, |s| s + mdot));
        heat = Some(heat.map_or(q, |s| s + q));
    }
    (dm.unwrap_or(0.0), heat.unwrap_or(0.0) - n * p * v_rate / v)
}

/// The internal energy `P V / (n - 1)` of the gas, J.
pub fn internal_energy(c: &Compressor, p: f64, v: f64) -> f64 {
    p * v / (c.exponent - 1.0)
}

/// `c_p = n R_g / (n - 1)`, J/(kg K).
pub fn heat_capacity(c: &Compressor) -> f64 {
    c.exponent * c.gas_constant / (c.exponent - 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cylinder::compressor::tests::spec7;

    #[test]
    fn the_sealed_law_from_tdc_is_eq_18_bit_for_bit() {
        let c = spec7();
        let Gas::Sealed(s) = Gas::at_tdc(&c) else {
            panic!("sealed at TDC")
        };
        for th in [0.1, 0.5, 1.3] {
            let t = th / c.omega;
            assert_eq!(s.pressure(&c, t), c.sealed_pressure(c.omega * t));
            let p = s.pressure(&c, t);
            assert_eq!(
                s.handover_mass(&c, t, p),
                c.mass_at_handover(p, c.omega * t)
            );
        }
    }

    #[test]
    fn the_open_rates_sum_the_flows() {
        let c = spec7();
        let (p, v, vr) = (2e5, 3e-6, 1e-3);
        let (dm1, dp1) = open_rates(&c, &[(1e-3, 253.0)], p, v, vr);
        let (dm2, dp2) = open_rates(&c, &[(1e-3, 253.0), (-4e-4, 300.0)], p, v, vr);
        assert_eq!(dm1, 1e-3);
        assert!((dm2 - 6e-4).abs() < 1e-18);
        let n = c.exponent;
        let q = n / v * c.gas_constant * (-4e-4 * 300.0);
        assert!((dp2 - dp1 - q).abs() < 1e-9 * dp1.abs());
        // Delivery at P_d: the outflow holds P V = M R_g T.
        let d = Delivery {
            t_start: 0.0,
            m_start: 0.0,
            temperature: 320.0,
            real: None,
        };
        let t = 2.0;
        let h = 1e-7;
        let fd = (d.mass(&c, t + h) - d.mass(&c, t - h)) / (2.0 * h);
        assert!((d.flow(&c, t) / fd - 1.0).abs() < 1e-7);
    }
}
