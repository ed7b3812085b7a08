//! The compressor (docs/model.md, cylinder): slider-crank kinematics, the
//! sealed polytropic re-expansion (Eq. 18), the suction and discharge
//! states and the plenums a valve connects the cylinder with.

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
