//! The valve's hardware (docs/model.md, valve dynamics): a rigid disc on a
//! two-stage spring, its port and coefficients, its tilt on a 2-D film, the
//! rupture criterion, and the side of the cylinder it sits on.

use std::f64::consts::PI;

use crate::error::check;
use crate::SolverError;

/// Valve data (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValveData {
    /// Port radius R_i, m.
    pub port_radius: f64,
    /// X = R_o/R_i.
    pub land_ratio: f64,
    /// m, kg.
    pub mass: f64,
    /// k_1, k_2, N/m.
    pub k1: f64,
    pub k2: f64,
    /// Stop height h_s (lift where the stiffer spring engages), m.
    pub stop_height: f64,
    /// Preload F_0, N.
    pub preload: f64,
    /// C_d (inside the orifice flux), C_F (gas force after rupture), restitution e.
    pub discharge_coefficient: f64,
    pub force_coefficient: f64,
    pub restitution: f64,
    /// The orifice law's smoothing near equal pressures, relative to the
    /// upstream pressure (`run.orifice_smoothing`; 0: Eq. 20 exactly).
    pub orifice_smoothing: f64,
}

/// The valve's tilt on a 2-D film (docs/model.md, the 2-D film, coupled):
/// `J a'' = M - k_t a` for each slope, from the rest slope `a_x = a_0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tilt {
    /// Moment of inertia J about a diameter, kg m^2.
    pub inertia: f64,
    /// Tilt stiffness k_t, N m/rad.
    pub stiffness: f64,
    /// Rest slope a_0 along x, rad.
    pub initial: f64,
    /// The thin edge's gap at contact with the seat, `film.roughness_m`, m.
    pub contact_gap: f64,
}

impl Tilt {
    /// The thin disc `J = m R_o^2 / 4` and springs spread evenly on a ring
    /// of radius `R_o`, `k_t = k_1 R_o^2 / 2`, level at rest, touching the
    /// seat at `contact_gap`.
    pub fn thin_disc(valve: &ValveData, contact_gap: f64) -> Self {
        let r2 = valve.outer_radius().powi(2);
        Self {
            inertia: valve.mass * r2 / 4.0,
            stiffness: valve.k1 * r2 / 2.0,
            initial: 0.0,
            contact_gap,
        }
    }

    /// Checks the tilt's fields, naming the case keys, and that the rest
    /// pose clears the seat's roughness: the thin edge's gap
    /// `h_0 - R_o |a_0| > h_r`.
    pub fn validate(&self, initial_gap: f64, r_outer: f64) -> Result<(), SolverError> {
        let roughness = self.contact_gap;
        check("film.roughness_m", roughness, "finite and >= 0", |v| {
            v >= 0.0
        })?;
        check("valve.inertia_kg_m2", self.inertia, "finite and > 0", |v| {
            v > 0.0
        })?;
        check(
            "valve.tilt_stiffness_n_m_rad",
            self.stiffness,
            "finite and >= 0",
            |v| v >= 0.0,
        )?;
        check("film.initial_tilt_rad", self.initial, "finite", |_| true)?;
        let thin_edge = initial_gap - r_outer * self.initial.abs();
        if thin_edge <= roughness {
            return Err(SolverError::Case(format!(
                "the valve's thin edge touches the seat at rest: film.initial_tilt_rad = {} \
                 leaves film.initial_thickness_m - R_o |a_0| = {} m at the thin edge, which \
                 must exceed film.roughness_m = {} m (|a_0| < {} rad)",
                crate::decimal(self.initial),
                crate::significant(thin_edge, 6),
                crate::decimal(roughness),
                crate::significant((initial_gap - roughness) / r_outer, 6)
            )));
        }
        Ok(())
    }
}

impl ValveData {
    /// Checks every field; messages name the case-file key of the valve's
    /// table (`[valve]` or `[discharge_valve]`).
    pub fn validate(&self, side: Side) -> Result<(), SolverError> {
        // The key of the valve's table, as a static string for the message.
        macro_rules! key {
            ($k:literal) => {
                match side {
                    Side::Suction => concat!("valve.", $k),
                    Side::Discharge => concat!("discharge_valve.", $k),
                }
            };
        }
        check(
            key!("port_radius_m"),
            self.port_radius,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        check(key!("land_ratio"), self.land_ratio, "finite and > 1", |v| {
            v > 1.0
        })?;
        check(key!("mass_kg"), self.mass, "finite and > 0", |v| v > 0.0)?;
        check(key!("k1_n_m"), self.k1, "finite and >= 0", |v| v >= 0.0)?;
        check(key!("k2_n_m"), self.k2, "finite and >= 0", |v| v >= 0.0)?;
        check(
            key!("stop_height_m"),
            self.stop_height,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        check(key!("preload_n"), self.preload, "finite and >= 0", |v| {
            v >= 0.0
        })?;
        check(
            key!("discharge_coefficient"),
            self.discharge_coefficient,
            "in (0, 1]",
            |v| v > 0.0 && v <= 1.0,
        )?;
        check(
            key!("force_coefficient"),
            self.force_coefficient,
            "finite and > 0",
            |v| v > 0.0,
        )?;
        check(key!("restitution"), self.restitution, "in [0, 1]", |v| {
            (0.0..=1.0).contains(&v)
        })?;
        Ok(())
    }

    /// Port area A_p, m^2.
    pub fn port_area(&self) -> f64 {
        PI * self.port_radius * self.port_radius
    }

    /// Outer land radius R_o, m.
    pub fn outer_radius(&self) -> f64 {
        self.land_ratio * self.port_radius
    }

    /// Continuous two-stage spring: `k_1 z` up to the stop, then
    /// `k_1 h_s + k_2 (z - h_s)` (docs/model.md, valve dynamics), N.
    pub fn spring_force(&self, lift: f64) -> f64 {
        if lift <= self.stop_height {
            self.k1 * lift
        } else {
            self.k1 * self.stop_height + self.k2 * (lift - self.stop_height)
        }
    }

    /// The spring law of one side of the stop, extended past it: `k_1 z`
    /// below (`above = false`), `k_1 h_s + k_2 (z - h_s)` above, N. The
    /// integrator keeps one branch for a whole step and switches at the
    /// located stop event, so that no step integrates across the kink.
    pub fn spring_force_branch(&self, lift: f64, above: bool) -> f64 {
        if above {
            self.k1 * self.stop_height + self.k2 * (lift - self.stop_height)
        } else {
            self.k1 * lift
        }
    }

    /// Gas force after rupture, `C_F A_p (P_port - P_back)`, N: for the
    /// suction valve `C_F A_p (P_s - P_c)`, for the discharge valve
    /// `C_F A_p (P_c - P_d)`.
    pub fn ruptured_gas_force(&self, p_port: f64, p_back: f64) -> f64 {
        self.force_coefficient * self.port_area() * (p_port - p_back)
    }

    /// Full-film damping ratio `zeta = c / (2 sqrt(k_1 m))` (Eq. 17).
    pub fn damping_ratio(&self, damping: f64) -> f64 {
        damping / (2.0 * (self.k1 * self.mass).sqrt())
    }
}

/// The side of the cylinder a valve sits on, which fixes the pressures on
/// its faces (docs/model.md, the discharge valve): the suction valve's port
/// sees the suction plenum and its back face the cylinder; the discharge
/// valve's port sees the cylinder and its back face the discharge plenum.
/// Forces are positive away from the seat in both.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Suction,
    Discharge,
}

impl Side {
    /// `(P_port, P_back)` with the plenum pressure `p_plenum` and the
    /// cylinder pressure `p_c`, Pa.
    pub fn pressures(self, p_plenum: f64, p_c: f64) -> (f64, f64) {
        match self {
            Side::Suction => (p_plenum, p_c),
            Side::Discharge => (p_c, p_plenum),
        }
    }

    /// The column and key prefix of this side's valve: `suction` or `discharge`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Suction => "suction",
            Side::Discharge => "discharge",
        }
    }
}

/// When the film ruptures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RuptureCriterion {
    /// When the full-film damping ratio falls below this (paper: 5).
    DampingRatio(f64),
    /// When the valve gap over a flat seat reaches this, m.
    Gap(f64),
    /// Never.
    Never,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spring_is_continuous_at_the_stop() {
        let v = ValveData {
            port_radius: 7e-3,
            land_ratio: 1.2,
            mass: 1.5e-3,
            k1: 5000.0,
            k2: 60000.0,
            stop_height: 1.5e-3,
            preload: 0.0,
            discharge_coefficient: 0.7,
            force_coefficient: 1.0,
            restitution: 0.3,
            orifice_smoothing: 0.0,
        };
        let e = 1e-12;
        assert!((v.spring_force(1.5e-3 - e) - v.spring_force(1.5e-3 + e)).abs() < 1e-7);
        assert!((v.spring_force(2e-3) - (7.5 + 60000.0 * 0.5e-3)).abs() < 1e-12);
        for z in [1e-4, 1.5e-3, 2e-3] {
            assert_eq!(v.spring_force_branch(z, z > 1.5e-3), v.spring_force(z));
        }
        assert_eq!(v.spring_force_branch(2e-3, false), 10.0);
    }
}
