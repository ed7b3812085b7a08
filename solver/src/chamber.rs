//! The helical blade compressor chamber (Fujiwara et al.; docs/model.md, the helical blade chamber):
//! the chamber volume between two blade turns, the groove volume connected
//! to it, and the polytropic pressure along the rotation.
//!
//! Conventions: the rotation angle `theta` (rad) is measured from the
//! suction closure, like the crank angle of the reciprocating cylinder from
//! TDC; the pressure follows the same polytropic law
//! ([`crate::cylinder::polytropic_pressure`]).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};
use stiction_mesh::quadrature::GaussLegendre;

use crate::cylinder::polytropic_pressure;
use crate::error::check;
use crate::SolverError;

/// `[hbc]`: the chamber geometry and gas (SI).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HbcTable {
    /// Cylinder radius R_c, m.
    pub cylinder_radius_m: f64,
    /// Rotor radius R_r < R_c, m.
    pub rotor_radius_m: f64,
    /// Number of blade turns N_t (>= 3).
    pub turns: f64,
    /// Groove pitch at the suction end p_s, m.
    pub suction_pitch_m: f64,
    /// Groove pitch at the discharge end p_d, m (linear pitch law between).
    pub discharge_pitch_m: f64,
    /// Clearance cross-section of the groove beside and under the blade A_g, m^2.
    pub groove_clearance_area_m2: f64,
    /// P_s, P_d, Pa.
    pub suction_pressure_pa: f64,
    pub discharge_pressure_pa: f64,
    /// n.
    pub polytropic_exponent: f64,
    /// Output points along the rotation (>= 2).
    pub points: usize,
    /// Gauss-Legendre points of the volume quadrature over one turn.
    pub quadrature_points: usize,
}

impl Default for HbcTable {
    /// A small refrigeration-size chamber with a design (line A, without the
    /// groove volume) built-in pressure ratio of 2.50: R_c = 30 mm,
    /// R_r = 25 mm, 5 turns, pitch 30 mm falling to 6.9 mm, a groove
    /// clearance of 10 mm^2, P_s = 0.2 MPa, P_d = 0.5 MPa, n = 1.16. With the
    /// groove volume (line B) the ratio is lower and the chamber
    /// under-compresses, as the paper's first prototype did.
    fn default() -> Self {
        Self {
            cylinder_radius_m: 0.030,
            rotor_radius_m: 0.025,
            turns: 5.0,
            suction_pitch_m: 0.030,
            discharge_pitch_m: 0.0069,
            groove_clearance_area_m2: 10e-6,
            suction_pressure_pa: 0.2e6,
            discharge_pressure_pa: 0.5e6,
            polytropic_exponent: 1.16,
            points: 361,
            quadrature_points: 64,
        }
    }
}

/// A case file holding the `[hbc]` table.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HbcCase {
    pub hbc: HbcTable,
}

impl HbcCase {
    /// Parses TOML; unknown keys and wrong types are errors naming the key.
    pub fn from_toml(text: &str) -> Result<Self, SolverError> {
        toml::from_str(text).map_err(|e| SolverError::Case(e.to_string()))
    }

    /// `--set hbc.key=value`.
    pub fn set(&mut self, assignment: &str) -> Result<(), SolverError> {
        crate::case::overrides::set(self, assignment)
    }
}

/// The chamber model.
#[derive(Debug, Clone)]
pub struct Chamber {
    pub table: HbcTable,
    rule: GaussLegendre,
}

/// One point along the rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChamberState {
    pub theta: f64,
    pub v1: f64,
    pub v2: f64,
    pub p_without_v2: f64,
    pub p_with_v2: f64,
}

impl Chamber {
    /// Checks the geometry; errors name the key and the value.
    pub fn new(table: HbcTable) -> Result<Self, SolverError> {
        let t = &table;
        check(
            "hbc.rotor_radius_m",
            t.rotor_radius_m,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        check(
            "hbc.cylinder_radius_m",
            t.cylinder_radius_m,
            "finite and > hbc.rotor_radius_m",
            |v| v > t.rotor_radius_m,
        )?;
        check(
            "hbc.turns",
            t.turns,
            "finite and >= 3 (the chamber needs two turns to close and one to move)",
            |v| v >= 3.0,
        )?;
        check(
            "hbc.suction_pitch_m",
            t.suction_pitch_m,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        check(
            "hbc.discharge_pitch_m",
            t.discharge_pitch_m,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        check(
            "hbc.groove_clearance_area_m2",
            t.groove_clearance_area_m2,
            "finite and >= 0",
            |v| v >= 0.0,
        )?;
        check(
            "hbc.suction_pressure_pa",
            t.suction_pressure_pa,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        check(
            "hbc.discharge_pressure_pa",
            t.discharge_pressure_pa,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        check(
            "hbc.polytropic_exponent",
            t.polytropic_exponent,
            "finite and >= 1",
            |v| v >= 1.0,
        )?;
        if t.points < 2 {
            return Err(SolverError::Parameter {
                name: "hbc.points",
                requirement: "at least 2",
                value: t.points as f64,
            });
        }
        if t.quadrature_points < 1 {
            return Err(SolverError::Parameter {
                name: "hbc.quadrature_points",
                requirement: "at least 1",
                value: 0.0,
            });
        }
        let rule = GaussLegendre::new(t.quadrature_points);
        Ok(Self { table, rule })
    }

    /// Eccentricity e_c = R_c - R_r, m.
    pub fn eccentricity(&self) -> f64 {
        self.table.cylinder_radius_m - self.table.rotor_radius_m
    }

    /// Distance from the rotor centre to the cylinder wall at angle psi from
    /// the contact line: `t = -e_c cos psi + sqrt(R_c^2 - e_c^2 sin^2 psi)`, m.
    pub fn wall(&self, psi: f64) -> f64 {
        let (rc, e) = (self.table.cylinder_radius_m, self.eccentricity());
        -e * psi.cos() + (rc * rc - e * e * psi.sin().powi(2)).sqrt()
    }

    /// Gap cross-section per radian `A'(psi) = (t^2 - R_r^2)/2`, m^2/rad.
    pub fn crescent(&self, psi: f64) -> f64 {
        let rr = self.table.rotor_radius_m;
        0.5 * (self.wall(psi).powi(2) - rr * rr)
    }

    /// Groove pitch at material angle phi, falling linearly from p_s to p_d
    /// over `[0, 2 pi N_t]`, m.
    pub fn pitch(&self, phi: f64) -> f64 {
        let t = &self.table;
        t.suction_pitch_m + (t.discharge_pitch_m - t.suction_pitch_m) * phi / (2.0 * PI * t.turns)
    }

    /// Axial position of the groove, `Z(phi) = integral_0^phi p / (2 pi)`, m.
    pub fn axial(&self, phi: f64) -> f64 {
        let t = &self.table;
        let slope = (t.discharge_pitch_m - t.suction_pitch_m) / (2.0 * PI * t.turns);
        (t.suction_pitch_m * phi + 0.5 * slope * phi * phi) / (2.0 * PI)
    }

    /// Discharge opening angle `theta_d = 2 pi (N_t - 2)`, rad.
    pub fn discharge_angle(&self) -> f64 {
        2.0 * PI * (self.table.turns - 2.0)
    }

    /// Chamber volume between two turns,
    /// `V_1 = integral_0^{2 pi} A'(psi) [Z(psi + theta + 2 pi) - Z(psi + theta)] dpsi`
    /// by Gauss–Legendre quadrature, m^3.
    pub fn v1(&self, theta: f64) -> f64 {
        self.rule.integrate(0.0, 2.0 * PI, |psi| {
            self.crescent(psi) * (self.axial(psi + theta + 2.0 * PI) - self.axial(psi + theta))
        })
    }

    /// Helical length of one turn of groove at the chamber's position,
    /// `integral_theta^{theta + 2 pi} sqrt(R_r^2 + (p/(2 pi))^2) dphi`, m.
    pub fn turn_length(&self, theta: f64) -> f64 {
        let rr = self.table.rotor_radius_m;
        self.rule.integrate(theta, theta + 2.0 * PI, |phi| {
            (rr * rr + (self.pitch(phi) / (2.0 * PI)).powi(2)).sqrt()
        })
    }

    /// Groove volume connected to the chamber `V_2 = A_g l_turn`, m^3.
    pub fn v2(&self, theta: f64) -> f64 {
        self.table.groove_clearance_area_m2 * self.turn_length(theta)
    }

    /// The state at rotation `theta` (lines A and B of the paper).
    pub fn state(&self, theta: f64) -> ChamberState {
        let t = &self.table;
        let (v1, v2) = (self.v1(theta), self.v2(theta));
        let (v10, v20) = (self.v1(0.0), self.v2(0.0));
        let n = t.polytropic_exponent;
        ChamberState {
            theta,
            v1,
            v2,
            p_without_v2: polytropic_pressure(t.suction_pressure_pa, v10, v1, n),
            p_with_v2: polytropic_pressure(t.suction_pressure_pa, v10 + v20, v1 + v2, n),
        }
    }

    /// States from closure to the discharge opening.
    pub fn sweep(&self) -> Vec<ChamberState> {
        let k = self.table.points;
        (0..k)
            .map(|i| self.state(self.discharge_angle() * i as f64 / (k - 1) as f64))
            .collect()
    }

    /// Built-in pressure ratios `P(theta_d)/P_s` without and with V_2.
    pub fn built_in_ratios(&self) -> (f64, f64) {
        let s = self.state(self.discharge_angle());
        let ps = self.table.suction_pressure_pa;
        (s.p_without_v2 / ps, s.p_with_v2 / ps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chamber(f: impl FnOnce(&mut HbcTable)) -> Chamber {
        let mut t = HbcTable::default();
        f(&mut t);
        Chamber::new(t).unwrap()
    }

    #[test]
    fn crescent_area_and_constant_pitch_volume_are_exact() {
        let c = chamber(|t| t.discharge_pitch_m = t.suction_pitch_m);
        let (rc, rr) = (0.030f64, 0.025f64);
        let area = c.rule.integrate(0.0, 2.0 * PI, |psi| c.crescent(psi));
        assert!((area / (PI * (rc * rc - rr * rr)) - 1.0).abs() < 1e-13);
        for theta in [0.0, 1.0, 10.0, c.discharge_angle()] {
            let exact = PI * (rc * rc - rr * rr) * 0.030;
            assert!((c.v1(theta) / exact - 1.0).abs() < 1e-13, "theta {theta}");
        }
    }

    #[test]
    fn quadrature_converges_with_the_number_of_points() {
        let reference = chamber(|t| t.quadrature_points = 200).v1(3.0);
        let errs: Vec<f64> = [2usize, 4, 8, 16]
            .iter()
            .map(|&n| (chamber(|t| t.quadrature_points = n).v1(3.0) / reference - 1.0).abs())
            .collect();
        for w in errs.windows(2) {
            assert!(w[1] < w[0] || w[1] < 1e-14, "{errs:?}");
        }
        assert!(errs[3] < 1e-10, "{errs:?}");
    }

    #[test]
    fn falling_pitch_compresses_and_the_groove_volume_lowers_the_ratio() {
        let c = chamber(|_| {});
        let s = c.sweep();
        for w in s.windows(2) {
            assert!(
                w[1].v1 < w[0].v1
                    && w[1].p_without_v2 > w[0].p_without_v2
                    && w[1].p_with_v2 > w[0].p_with_v2
            );
        }
        let (a, b) = c.built_in_ratios();
        // Default geometry chosen for a design ratio of 2.50 (2.49991 with
        // the 6.9 mm pitch rounded from 6.8995 mm); with V_2: 2.2868.
        assert!((a - 2.5).abs() < 0.001, "design ratio {a}");
        assert!(b < a, "line B {b} must lie under line A {a}");
        for st in &s[1..] {
            assert!(st.p_with_v2 < st.p_without_v2);
        }
    }

    #[test]
    fn bad_geometry_is_an_error() {
        let e = |f: fn(&mut HbcTable)| {
            let mut t = HbcTable::default();
            f(&mut t);
            Chamber::new(t).unwrap_err().to_string()
        };
        assert!(e(|t| t.rotor_radius_m = 0.03)
            .contains("hbc.cylinder_radius_m must be finite and > hbc.rotor_radius_m, got 0.03"));
        assert!(e(|t| t.suction_pitch_m = 0.0).contains("hbc.suction_pitch_m"));
        assert!(e(|t| t.discharge_pitch_m = -1e-3)
            .contains("hbc.discharge_pitch_m must be finite and > 0, got -0.001"));
        assert!(e(|t| t.turns = 2.5).contains("hbc.turns must be finite and >= 3"));
        assert!(e(|t| t.groove_clearance_area_m2 = -1e-6).contains("hbc.groove_clearance_area_m2"));
    }
}
