//! The cylinder (docs/model.md, cylinder): slider-crank kinematics, the sealed
//! polytropic re-expansion (Eq. 18), the plenums and the orifice flow of a
//! valve between a plenum and the cylinder (Eqs. 19–21). The gas state and
//! its rates over the whole cycle are in [`super::gas`].

use std::f64::consts::PI;

use crate::error::check;
use crate::SolverError;

/// Compressor geometry and the gas states at suction and discharge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compressor {
    /// Bore D, m.
    pub bore: f64,
    /// Stroke S, m.
    pub stroke: f64,
    /// lambda = L/S.
    pub rod_ratio: f64,
    /// alpha: clearance volume over swept volume.
    pub clearance_ratio: f64,
    /// Crank speed Omega, rad/s.
    pub omega: f64,
    /// P_s, P_d, Pa.
    pub p_suction: f64,
    pub p_discharge: f64,
    /// n (polytropic exponent, used as the ratio of heats after rupture).
    pub exponent: f64,
    /// T_s, K.
    pub t_suction: f64,
    /// R_g, J/(kg K).
    pub gas_constant: f64,
}

impl Compressor {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), SolverError> {
        check("compressor.bore_m", self.bore, "finite and > 0", |v| {
            v > 0.0
        })?;
        check("compressor.stroke_m", self.stroke, "finite and > 0", |v| {
            v > 0.0
        })?;
        check(
            "compressor.rod_ratio",
            self.rod_ratio,
            "> 0.5 (the rod must reach the crank)",
            |v| v > 0.5,
        )?;
        check(
            "compressor.clearance_ratio",
            self.clearance_ratio,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        check(
            "compressor speed Omega (rad/s)",
            self.omega,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        check(
            "compressor.suction_pressure_pa",
            self.p_suction,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        check(
            "compressor.discharge_pressure_pa",
            self.p_discharge,
            "finite and > suction_pressure_pa",
            |v| v > self.p_suction,
        )?;
        check(
            "compressor.polytropic_exponent",
            self.exponent,
            "finite and > 1",
            |v| v > 1.0,
        )?;
        check(
            "compressor.suction_temperature_k",
            self.t_suction,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        check(
            "compressor.gas_constant_j_kg_k",
            self.gas_constant,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        Ok(())
    }

    /// Piston area A_c = pi D^2 / 4, m^2.
    pub fn piston_area(&self) -> f64 {
        PI * self.bore * self.bore / 4.0
    }

    /// Piston displacement from TDC over the stroke,
    /// `x/S = lambda + (1 - cos theta)/2 - sqrt(lambda^2 - sin^2(theta)/4)`.
    pub fn displacement_ratio(&self, theta: f64) -> f64 {
        let l = self.rod_ratio;
        let (s, c) = theta.sin_cos();
        l + 0.5 * (1.0 - c) - (l * l - 0.25 * s * s).sqrt()
    }

    /// `d(x/S)/dtheta = sin(theta)/2 + sin(2 theta) / (8 sqrt(lambda^2 - sin^2/4))`.
    fn displacement_ratio_derivative(&self, theta: f64) -> f64 {
        let l = self.rod_ratio;
        let s = theta.sin();
        0.5 * s + (2.0 * theta).sin() / (8.0 * (l * l - 0.25 * s * s).sqrt())
    }

    /// `(V, dV/dt)` at crank angle theta with one `sin_cos`, m^3 and m^3/s.
    pub fn volume_and_rate(&self, theta: f64) -> (f64, f64) {
        let (s, c) = theta.sin_cos();
        let l = self.rod_ratio;
        let root = (l * l - 0.25 * s * s).sqrt();
        let x = l + 0.5 * (1.0 - c) - root;
        // sin(2 theta) = 2 s c.
        let dx = 0.5 * s + 2.0 * s * c / (8.0 * root);
        let a = self.piston_area() * self.stroke;
        (a * (self.clearance_ratio + x), self.omega * a * dx)
    }

    /// Cylinder volume `V = A_c S (alpha + x/S)` at crank angle theta (rad), m^3.
    pub fn volume(&self, theta: f64) -> f64 {
        self.piston_area() * self.stroke * (self.clearance_ratio + self.displacement_ratio(theta))
    }

    /// `dV/dt = Omega dV/dtheta`, m^3/s.
    pub fn volume_rate(&self, theta: f64) -> f64 {
        self.omega * self.piston_area() * self.stroke * self.displacement_ratio_derivative(theta)
    }

    /// Clearance volume V_c = V(0), m^3.
    pub fn clearance_volume(&self) -> f64 {
        self.volume(0.0)
    }

    /// Sealed re-expansion from P_d at TDC, `P_c = P_d (V_c/V)^n` (Eq. 18), Pa.
    pub fn sealed_pressure(&self, theta: f64) -> f64 {
        polytropic_pressure(
            self.p_discharge,
            self.clearance_volume(),
            self.volume(theta),
            self.exponent,
        )
    }

    /// The ideal opening angle where Eq. 18 reaches P_s, rad:
    /// `V = V_c (P_d/P_s)^(1/n)`, solved for theta in (0, pi) by bisection.
    pub fn ideal_opening_angle(&self) -> f64 {
        let target =
            self.clearance_volume() * (self.p_discharge / self.p_suction).powf(1.0 / self.exponent);
        self.angle_of_volume(target)
    }

    /// The crank angle in `(0, pi)` where the volume is `target`, by
    /// bisection, rad.
    pub fn angle_of_volume(&self, target: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, PI);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.volume(mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Discharge temperature `T_d = T_s (P_d/P_s)^((n-1)/n)`, K.
    pub fn t_discharge(&self) -> f64 {
        self.t_suction
            * (self.p_discharge / self.p_suction).powf((self.exponent - 1.0) / self.exponent)
    }

    /// Cylinder gas mass when the sealed model hands over at pressure `p`
    /// and angle theta: `M = P V / (R_g T_c)`, `T_c = T_d (P/P_d)^((n-1)/n)`.
    pub fn mass_at_handover(&self, p: f64, theta: f64) -> f64 {
        let n = self.exponent;
        let t_c = self.t_discharge() * (p / self.p_discharge).powf((n - 1.0) / n);
        p * self.volume(theta) / (self.gas_constant * t_c)
    }

    /// The ideal volumetric efficiency (no film, no throttling):
    /// `1 - alpha ((P_d/P_s)^(1/n) - 1)`.
    pub fn ideal_volumetric_efficiency(&self) -> f64 {
        1.0 - self.clearance_ratio
            * ((self.p_discharge / self.p_suction).powf(1.0 / self.exponent) - 1.0)
    }

    /// The swept volume's mass at suction conditions, `rho_s A_c S`, kg.
    pub fn swept_mass(&self) -> f64 {
        self.suction_density() * self.piston_area() * self.stroke
    }

    /// Suction gas density rho_s = P_s/(R_g T_s), kg/m^3.
    pub fn suction_density(&self) -> f64 {
        self.p_suction / (self.gas_constant * self.t_suction)
    }

    /// The swept volume `A_c S`, m^3.
    pub fn swept_volume(&self) -> f64 {
        self.piston_area() * self.stroke
    }

    /// The suction plenum `(P_s, rho_s, T_s)`.
    pub fn suction_plenum(&self) -> Plenum {
        Plenum {
            pressure: self.p_suction,
            density: self.suction_density(),
            temperature: self.t_suction,
            enthalpy: self.perfect_enthalpy(self.t_suction),
            kappa: self.exponent,
        }
    }

    /// The discharge plenum `(P_d, P_d/(R_g T_d), T_d)`.
    pub fn discharge_plenum(&self) -> Plenum {
        let t_d = self.t_discharge();
        Plenum {
            pressure: self.p_discharge,
            density: self.p_discharge / (self.gas_constant * t_d),
            temperature: t_d,
            enthalpy: self.perfect_enthalpy(t_d),
            kappa: self.exponent,
        }
    }

    /// The perfect gas's enthalpy `c_p T`, J/kg (zero at 0 K).
    fn perfect_enthalpy(&self, t: f64) -> f64 {
        self.exponent * self.gas_constant / (self.exponent - 1.0) * t
    }

    /// Crank angle `Omega t` of a time, degrees.
    pub fn crank_deg(&self, t: f64) -> f64 {
        (self.omega * t).to_degrees()
    }

    /// The time of a crank angle, s.
    pub fn time_of_deg(&self, deg: f64) -> f64 {
        deg.to_radians() / self.omega
    }

    /// One revolution, s.
    pub fn period(&self) -> f64 {
        2.0 * PI / self.omega
    }
}

/// A plenum the cylinder exchanges gas with through a valve: its constant
/// pressure (Pa), density (kg/m^3), temperature (K), specific enthalpy
/// (J/kg) and the exponent of the nozzle its inflow goes through (`n` for
/// the perfect gas, `c_p/c_v` of the plenum state for a real one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plenum {
    pub pressure: f64,
    pub density: f64,
    pub temperature: f64,
    pub enthalpy: f64,
    pub kappa: f64,
}

/// The polytropic law of a closed gas volume: `P = P_ref (V_ref / V)^n`, Pa.
/// Shared by the reciprocating cylinder (Eq. 18) and the helical-blade
/// chamber (docs/model.md, the helical blade chamber).
pub fn polytropic_pressure(p_ref: f64, v_ref: f64, v: f64, n: f64) -> f64 {
    p_ref * (v_ref / v).powf(n)
}

/// Pressure ratio below which the orifice is choked, `(2/(n+1))^(n/(n-1))`.
pub fn critical_ratio(n: f64) -> f64 {
    (2.0 / (n + 1.0)).powf(n / (n - 1.0))
}

/// Mass flux per unit throat area from `(p_up, rho_up)` to `p_down`,
/// kg/(m^2 s) (Eqs. 20 and 21, polytropic, discharge coefficient `c_d`):
/// `G = C_d sqrt(2n/(n-1) P_up rho_up r^(2/n) (1 - r^((n-1)/n)))`, `r = P_down/P_up`,
/// and the choked value `C_d sqrt(n P_up rho_up) (2/(n+1))^((n+1)/(2(n-1)))`
/// for `r <= (2/(n+1))^(n/(n-1))`. Zero for `r >= 1`.
///
/// With `q = r^(1/n)` one power serves both: `r^(2/n) = q^2`,
/// `r^((n-1)/n) = r/q`, and the flow is choked where `r/q <= 2/(n+1)`
/// (the critical ratio raised to `(n-1)/n`).
pub fn orifice_flux(p_up: f64, rho_up: f64, p_down: f64, n: f64, c_d: f64) -> f64 {
    let r = p_down / p_up;
    if r >= 1.0 {
        return 0.0;
    }
    let q = r.powf(1.0 / n);
    let s = r / q;
    if s <= 2.0 / (n + 1.0) {
        c_d * (n * p_up * rho_up).sqrt() * (2.0 / (n + 1.0)).powf((n + 1.0) / (2.0 * (n - 1.0)))
    } else {
        c_d * (2.0 * n / (n - 1.0) * p_up * rho_up * q * q * (1.0 - s)).sqrt()
    }
}

/// Throat area `a = min(2 pi R_i z, A_p)` at lift `z >= 0` (Eq. 19 with the lift), m^2.
pub fn throat_area(r_inner: f64, lift: f64) -> f64 {
    (2.0 * PI * r_inner * lift.max(0.0)).min(PI * r_inner * r_inner)
}

/// The lift where the curtain area `2 pi R_i z` reaches the port area: `R_i/2`, m.
pub fn full_throat_lift(r_inner: f64) -> f64 {
    0.5 * r_inner
}

/// Throat area of one branch of Eq. 19, extended past the kink at
/// `z = R_i/2`: the curtain `2 pi R_i max(z, 0)` (`full = false`) or the port
/// `pi R_i^2`, m^2. Like the spring stop, the integrator keeps one branch
/// per step and switches at the located event.
pub fn throat_area_branch(r_inner: f64, lift: f64, full: bool) -> f64 {
    if full {
        PI * r_inner * r_inner
    } else {
        2.0 * PI * r_inner * lift.max(0.0)
    }
}

/// The cylinder's gas as a valve's flow sees it: pressure (Pa), mass (kg),
/// volume (m^3) and the exponent of the nozzle its outflow goes through
/// (`n`, or `c_p/c_v` of the cylinder's state for a real gas).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderGas {
    pub p: f64,
    pub m: f64,
    pub v: f64,
    pub kappa: f64,
}

/// Mass flow into the cylinder through a throat of area `a` between a
/// plenum and the cylinder's gas `g`, kg/s: from the plenum when `p_c` is
/// below its pressure (positive; the plenum's density and exponent), else
/// out of the cylinder with its density `m_c / v` and exponent (negative).
/// For the suction valve this is the inflow with its backflow; for the
/// discharge valve the delivery (negative) with its backflow from the
/// plenum.
pub fn plenum_flow(plenum: &Plenum, c_d: f64, a: f64, g: &CylinderGas) -> f64 {
    if a == 0.0 {
        return 0.0;
    }
    if g.p < plenum.pressure {
        a * orifice_flux(plenum.pressure, plenum.density, g.p, plenum.kappa, c_d)
    } else {
        -a * orifice_flux(g.p, g.m / g.v, plenum.pressure, g.kappa, c_d)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn spec7() -> Compressor {
        Compressor {
            bore: 0.04,
            stroke: 0.032,
            rod_ratio: 2.0,
            clearance_ratio: 0.05,
            omega: 2.0 * PI * 1750.0 / 60.0,
            p_suction: 2e5,
            p_discharge: 5e5,
            exponent: 1.16,
            t_suction: 253.0,
            gas_constant: 85.2,
        }
    }

    #[test]
    fn kinematics_end_points_and_derivative() {
        let c = spec7();
        assert!(c.displacement_ratio(0.0).abs() < 1e-15);
        assert!((c.displacement_ratio(PI) - 1.0).abs() < 1e-15);
        for th in [0.3, 1.0, 2.5] {
            let d = 1e-6;
            let fd = (c.volume(th + d) - c.volume(th - d)) / (2.0 * d) * c.omega;
            assert!((c.volume_rate(th) / fd - 1.0).abs() < 1e-8);
            let (v, r) = c.volume_and_rate(th);
            assert!((v / c.volume(th) - 1.0).abs() < 1e-15);
            assert!((r / c.volume_rate(th) - 1.0).abs() < 1e-14);
        }
        assert!((c.sealed_pressure(0.0) - 5e5).abs() < 1e-9);
        let th = c.ideal_opening_angle();
        assert!((c.sealed_pressure(th) / 2e5 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn orifice_flux_is_continuous_at_choking_and_zero_without_drop() {
        let n = 1.16;
        assert!((critical_ratio(n) - 0.5724).abs() < 1e-4);
        let rc = critical_ratio(n);
        let a = orifice_flux(2e5, 2.0, 2e5 * rc * (1.0 - 1e-12), n, 0.7);
        let b = orifice_flux(2e5, 2.0, 2e5 * rc * (1.0 + 1e-12), n, 0.7);
        assert!((a / b - 1.0).abs() < 1e-9, "{a} {b}");
        assert_eq!(orifice_flux(2e5, 2.0, 2e5, n, 0.7), 0.0);
        // The one-power form against Eqs. 20 and 21 as printed.
        for r in [0.1, 0.5, rc * 0.999, rc * 1.001, 0.8, 0.999999] {
            let literal = if r <= rc {
                0.7 * (n * 2e5 * 2.0f64).sqrt()
                    * (2.0 / (n + 1.0)).powf((n + 1.0) / (2.0 * (n - 1.0)))
            } else {
                0.7 * (2.0 * n / (n - 1.0)
                    * 2e5
                    * 2.0
                    * r.powf(2.0 / n)
                    * (1.0 - r.powf((n - 1.0) / n)))
                .sqrt()
            };
            let g = orifice_flux(2e5, 2.0, 2e5 * r, n, 0.7);
            assert!(
                (g / literal - 1.0).abs() < 1e-13,
                "r = {r}: {g} vs {literal}"
            );
        }
        assert!(orifice_flux(2e5, 2.0, 1.9e5, n, 0.7) > 0.0);
    }

    #[test]
    fn handover_mass_matches_the_polytropic_state() {
        let c = spec7();
        // At TDC: M = P_d V_c / (R_g T_d).
        let m = c.mass_at_handover(5e5, 0.0);
        assert!((m / (5e5 * c.clearance_volume() / (85.2 * c.t_discharge())) - 1.0).abs() < 1e-14);
        // Along Eq. 18 the mass is constant.
        let th = 1.0;
        let m1 = c.mass_at_handover(c.sealed_pressure(th), th);
        assert!((m1 / m - 1.0).abs() < 1e-12);
    }
}
