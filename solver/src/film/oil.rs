//! The oil's viscosity from its data sheet, its temperature and the
//! refrigerant dissolved in it (docs/model.md, the oil's viscosity).
//!
//! * ASTM D341 (the Walther line): `log10 log10 Z = A - B log10 T` (T in K)
//!   with `Z = nu + 0.7 + exp(-1.47 - 1.84 nu - 0.51 nu^2)` (nu in cSt),
//!   fixed by two data-sheet viscosities (40 and 100 C) and inverted by
//!   `nu = (Z - 0.7) - exp(-0.7487 - 3.295 (Z - 0.7) + 0.6119 (Z - 0.7)^2
//!   - 0.3193 (Z - 0.7)^3)`.
//! * Yokozeki's mixing rule for the oil diluted by the refrigerant:
//!   `ln mu_m = xi_o ln mu_o + xi_r ln mu_r`, `xi_i = x_i M_i^0.58 / (x_o
//!   M_o^0.58 + x_r M_r^0.58)` with the mole fractions `x_i` of the mass
//!   fraction `w` of refrigerant.

use crate::SolverError;

/// `T = t + 273.15`, K.
pub const CELSIUS_ZERO_K: f64 = 273.15;

/// `Z(nu)` of ASTM D341, nu in cSt.
pub fn walther_z(nu: f64) -> f64 {
    nu + 0.7 + (-1.47 - 1.84 * nu - 0.51 * nu * nu).exp()
}

/// The inverse of [`walther_z`]: nu (cSt) of `Z`.
pub fn walther_nu(z: f64) -> f64 {
    let y = z - 0.7;
    y - (-0.7487 - 3.295 * y + 0.6119 * y * y - 0.3193 * y * y * y).exp()
}

/// The Walther line of an oil: `log10 log10 Z = a - b log10 T`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walther {
    pub a: f64,
    pub b: f64,
}

impl Walther {
    /// The line through the data-sheet viscosities at 40 and 100 C, cSt;
    /// the 100 C one must be the lower, both positive.
    pub fn from_data_sheet(nu_40c: f64, nu_100c: f64) -> Result<Self, SolverError> {
        if !(nu_100c > 0.0 && nu_40c.is_finite() && nu_100c < nu_40c) {
            return Err(SolverError::Case(format!(
                "film.viscosity_100c_cst = {nu_100c} must be > 0 and below \
                 film.viscosity_40c_cst = {nu_40c}: an oil thins as it warms"
            )));
        }
        let ll = |nu: f64| walther_z(nu).log10().log10();
        let (t1, t2) = (
            (40.0 + CELSIUS_ZERO_K).log10(),
            (100.0 + CELSIUS_ZERO_K).log10(),
        );
        let b = (ll(nu_40c) - ll(nu_100c)) / (t2 - t1);
        Ok(Self {
            a: ll(nu_40c) + b * t1,
            b,
        })
    }

    /// The kinematic viscosity at `t` (K), cSt.
    pub fn nu(&self, t: f64) -> f64 {
        let z = 10f64.powf(10f64.powf(self.a - self.b * t.log10()));
        walther_nu(z)
    }
}

/// Yokozeki's mixing rule: the dynamic viscosity (Pa s) of oil (`mu_o`,
/// molar mass `m_o`) with the mass fraction `w` of refrigerant (`mu_r`,
/// `m_r`) dissolved in it.
pub fn yokozeki(mu_o: f64, mu_r: f64, w: f64, m_o: f64, m_r: f64) -> f64 {
    let (n_o, n_r) = ((1.0 - w) / m_o, w / m_r);
    let (x_o, x_r) = (n_o / (n_o + n_r), n_r / (n_o + n_r));
    let (g_o, g_r) = (x_o * m_o.powf(0.58), x_r * m_r.powf(0.58));
    let (xi_o, xi_r) = (g_o / (g_o + g_r), g_r / (g_o + g_r));
    (xi_o * mu_o.ln() + xi_r * mu_r.ln()).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_walther_line_of_a_poe_32() {
        let w = Walther::from_data_sheet(32.0, 5.4).unwrap();
        assert!((w.a - 9.53082).abs() < 5e-6, "{}", w.a);
        assert!((w.b - 3.74658).abs() < 5e-6, "{}", w.b);
        assert!((w.nu(80.0 + CELSIUS_ZERO_K) - 8.533).abs() < 5e-4);
        assert!((w.nu(-20.0 + CELSIUS_ZERO_K) / 2291.0 - 1.0).abs() < 5e-4);
        // The line passes through its data.
        assert!((w.nu(40.0 + CELSIUS_ZERO_K) / 32.0 - 1.0).abs() < 1e-4);
        assert!((w.nu(100.0 + CELSIUS_ZERO_K) / 5.4 - 1.0).abs() < 1e-4);
        assert!(Walther::from_data_sheet(5.4, 32.0).is_err());
    }

    #[test]
    fn the_mixing_rule_at_its_ends() {
        let (mu_o, mu_r) = (2.2, 2.313e-4);
        assert_eq!(yokozeki(mu_o, mu_r, 0.0, 0.57, 0.0976), mu_o);
        assert!((yokozeki(mu_o, mu_r, 1.0, 0.57, 0.0976) / mu_r - 1.0).abs() < 1e-14);
        let a = yokozeki(mu_o, mu_r, 0.1, 0.57, 0.0976);
        assert!(a < mu_o && a > mu_r);
    }

    #[test]
    fn a_poe_32_diluted_by_r404a_at_253_k() {
        // docs/model.md: 2331, 412.0, 99.47, 30.38 cSt at w = 0 to 0.3, with
        // CoolProp's molar mass of R404A and its saturated liquid's 2.313e-4 Pa s.
        let nu = Walther::from_data_sheet(32.0, 5.4).unwrap().nu(253.0);
        let mu_o = nu * 1e-6 * 950.0;
        let got: Vec<f64> = [0.0, 0.1, 0.2, 0.3]
            .iter()
            .map(|&w| yokozeki(mu_o, 2.313e-4, w, 0.570, 0.097_603_44) / 950.0 * 1e6)
            .collect();
        for (g, e) in got.iter().zip([2331.0, 412.0, 99.47, 30.38]) {
            assert!((g / e - 1.0).abs() < 2e-4, "{got:?}");
        }
    }
}
