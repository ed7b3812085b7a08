//! The references a run's capacity is measured against (docs/model.md,
//! capacity metrics): the clearance and swept masses, the ideal
//! volumetric efficiency and opening angle, and the isentropic work, for
//! the perfect gas (closed forms in `n`) or a real one (its plenums).

use crate::cylinder::gas;
use crate::cylinder::real::RealPlenums;
use crate::cylinder::Compressor;

/// The capacity references of a compressor and its gas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capacity {
    /// `M_cl`: the clearance volume's mass at the discharge plenum's
    /// state, kg.
    pub clearance_mass: f64,
    /// `rho_s A_c S`, kg.
    pub swept_mass: f64,
    /// `1 - alpha (rho_d/rho_s - 1)` (the perfect gas: `rho_d/rho_s =
    /// (P_d/P_s)^(1/n)`).
    pub ideal_volumetric_efficiency: f64,
    /// Where the sealed re-expansion from TDC reaches `P_s`, rad.
    pub ideal_opening: f64,
    /// `h(P_d, s_s) - h_s`, J/kg, as three factors (the perfect gas:
    /// `c_p`, `T_s` and `(P_d/P_s)^((n-1)/n) - 1`; a real gas: the
    /// difference, 1, 1), multiplied in that order by
    /// [`isentropic_work`](Self::isentropic_work).
    isentropic_factors: [f64; 3],
    /// The ideal cycle's work, `eta_v,ideal rho_s A_c S` times the
    /// isentropic work per kg, J (the perfect gas: `(n/(n-1)) P_s V_ind
    /// ((P_d/P_s)^((n-1)/n) - 1)`).
    pub ideal_work: f64,
}

impl Capacity {
    /// The perfect gas of `c`.
    pub fn perfect(c: &Compressor) -> Self {
        let n = c.exponent;
        let rise = (c.p_discharge / c.p_suction).powf((n - 1.0) / n) - 1.0;
        let v_ind = c.ideal_volumetric_efficiency() * c.swept_volume();
        Self {
            clearance_mass: c.mass_at_handover(c.p_discharge, 0.0),
            swept_mass: c.swept_mass(),
            ideal_volumetric_efficiency: c.ideal_volumetric_efficiency(),
            ideal_opening: c.ideal_opening_angle(),
            isentropic_factors: [gas::heat_capacity(c), c.t_suction, rise],
            ideal_work: n / (n - 1.0) * c.p_suction * v_ind * rise,
        }
    }

    /// A real gas between its plenums.
    pub fn real(c: &Compressor, pl: &RealPlenums) -> Self {
        let (s, d) = (pl.suction, pl.discharge);
        let eta = pl.ideal_volumetric_efficiency(c.clearance_ratio);
        let swept_mass = s.rho * c.swept_volume();
        // Sealed from TDC on the isentrope s_s, the gas reaches P_s at the
        // suction state itself: where the volume is V_c rho_d / rho_s.
        let target = c.clearance_volume() * d.rho / s.rho;
        Self {
            clearance_mass: d.rho * c.clearance_volume(),
            swept_mass,
            ideal_volumetric_efficiency: eta,
            ideal_opening: c.angle_of_volume(target),
            isentropic_factors: [pl.isentropic_work_per_kg(), 1.0, 1.0],
            ideal_work: eta * swept_mass * pl.isentropic_work_per_kg(),
        }
    }
}

impl Capacity {
    /// The isentropic work of delivering `mass` from the suction state to
    /// `P_d`, J.
    pub fn isentropic_work(&self, mass: f64) -> f64 {
        let [a, b, c] = self.isentropic_factors;
        mass * a * b * c
    }
}
