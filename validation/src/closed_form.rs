//! The closed forms of docs/model.md, closed forms (flat seat, full film), evaluated
//! without cancellation so that they are references to the last digit.
//!
//! Notation: `X = R_o/R_i`, `eps = X - 1`, `ell = ln(X)/eps` (computed with
//! `ln_1p`), `xi = r/R_i`, `L(xi) = ln(xi)/ln(X)`.
//!
//! The printed brackets of Eqs. 13–15 cancel catastrophically as `X -> 1`
//! (docs/model.md, closed forms: two digits lost at `X = 1.2`, six at `X = 1.01`). Each is
//! rewritten as `(power series in eps) / ell`, whose series has positive or
//! alternating, rapidly decaying terms, and is summed for `eps <= 1/2`; the
//! printed form is used above that, where it is well conditioned.

use std::f64::consts::PI;

use stiction_solver::{FilmParams, FilmSolution, FilmState};

/// Below this `eps = X - 1` the series forms are summed.
pub const SERIES_BELOW: f64 = 0.5;

fn ell(x: f64) -> f64 {
    let eps = x - 1.0;
    eps.ln_1p() / eps
}

/// Sums `sum_{k>=2} c(k) eps^k` until the terms stop mattering.
fn series(eps: f64, c: impl Fn(f64) -> f64) -> f64 {
    let mut sum = 0.0;
    let mut pow = eps * eps;
    for k in 2..400 {
        let term = c(k as f64) * pow;
        sum += term;
        if term.abs() <= 1e-18 * sum.abs() {
            break;
        }
        pow *= eps;
    }
    sum
}

/// `Phi_v(X) = -[1 - X^4 + (X^2 - 1)^2 / ln X] > 0` (Eq. 17, corrected sign).
///
/// Series form: `Phi_v = (X^2 - 1) N(eps) / ell` with
/// `N = sum_{k>=2} (-1)^k (k^2 - k + 2) / ((k-1) k (k+1)) eps^k`
/// (leading term `(2/3) eps^2`, so `Phi_v ~ (4/3) eps^3`).
pub fn phi_v(x: f64) -> f64 {
    let eps = x - 1.0;
    if eps <= SERIES_BELOW {
        let n = series(eps, |k| {
            sign(k) * (k * k - k + 2.0) / ((k - 1.0) * k * (k + 1.0))
        });
        eps * (2.0 + eps) * n / ell(x)
    } else {
        let x2m1 = eps * (2.0 + eps);
        -(1.0 - x.powi(4) + x2m1 * x2m1 / x.ln())
    }
}

/// `X^2 - (X^2 - 1)/(2 ln X)`, the outer-meniscus bracket of `F_s`
/// (docs/model.md, closed forms). Series numerator:
/// `2 eps + sum_{k>=2} 4 (-1)^k eps^k / ((k-1) k (k+1))`, over `2 ell`.
pub fn outer_meniscus_bracket(x: f64) -> f64 {
    let eps = x - 1.0;
    if eps <= SERIES_BELOW {
        let n = 2.0 * eps + series(eps, |k| 4.0 * sign(k) / ((k - 1.0) * k * (k + 1.0)));
        n / (2.0 * ell(x))
    } else {
        x * x - (x * x - 1.0) / (2.0 * x.ln())
    }
}

/// `(X^2 - 1)/(2 ln X) - 1`: the land force of a unit pressure at the port
/// edge decaying as `1 - L` (the gas bracket without the port area).
/// Series numerator: `2 eps - 2 sum_{k>=2} (-1)^k eps^k/(k+1)`, over `2 ell`.
pub fn inner_decay_bracket(x: f64) -> f64 {
    let eps = x - 1.0;
    if eps <= SERIES_BELOW {
        let n = 2.0 * eps - 2.0 * series(eps, |k| sign(k) / (k + 1.0));
        n / (2.0 * ell(x))
    } else {
        (x * x - 1.0) / (2.0 * x.ln()) - 1.0
    }
}

fn sign(k: f64) -> f64 {
    if (k as i64) % 2 == 0 {
        1.0
    } else {
        -1.0
    }
}

/// A flat-seat, full-film configuration (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatFilm {
    /// Port radius `R_i`, m.
    pub r_inner: f64,
    /// Land ratio `X`.
    pub land_ratio: f64,
    /// Viscosity `mu`, Pa s.
    pub viscosity: f64,
    /// Gap `h`, m.
    pub gap: f64,
    /// `dh/dt`, m/s.
    pub gap_rate: f64,
    /// `P_s`, Pa.
    pub p_suction: f64,
    /// `P_c`, Pa.
    pub p_cylinder: f64,
    /// Meniscus jump at the rim `delta`, Pa.
    pub delta_outer: f64,
    /// Meniscus jump at the port edge (0 unless `inner_meniscus`), Pa.
    pub delta_inner: f64,
}

impl FlatFilm {
    /// The closed-form counterpart of a finite-element solve: same land,
    /// oil and state, and the meniscus jumps the solve applied.
    pub fn matching(params: &FilmParams, state: &FilmState, sol: &FilmSolution) -> Self {
        Self {
            r_inner: params.r_inner,
            land_ratio: params.land_ratio(),
            viscosity: params.viscosity,
            gap: state.gap,
            gap_rate: state.gap_rate,
            p_suction: state.p_suction,
            p_cylinder: state.p_cylinder,
            delta_outer: sol.delta_outer,
            delta_inner: sol.delta_inner,
        }
    }

    /// `F_g = pi R_i^2 (P_s - P_c)(X^2 - 1)/(2 ln X)` (Eq. 13), N.
    pub fn gas_force(&self) -> f64 {
        let x = self.land_ratio;
        let eps = x - 1.0;
        PI * self.r_inner.powi(2) * (self.p_suction - self.p_cylinder) * eps * (2.0 + eps)
            / (2.0 * x.ln())
    }

    /// `F_s`, N: `pi R_i^2 delta [X^2 - (X^2 - 1)/(2 ln X)]` for the rim
    /// meniscus plus `pi R_i^2 delta_i [(X^2 - 1)/(2 ln X) - 1]` for the port
    /// one; with `delta_i = delta` the sum is Eq. 14, `pi R_i^2 delta (X^2 - 1)`.
    pub fn surface_force(&self) -> f64 {
        let a = PI * self.r_inner.powi(2);
        let x = self.land_ratio;
        a * (self.delta_outer * outer_meniscus_bracket(x)
            + self.delta_inner * inner_decay_bracket(x))
    }

    /// `c = Phi_v 3 pi mu R_i^4 / (2 h^3)` (Eq. 17, corrected), N s/m.
    pub fn damping(&self) -> f64 {
        phi_v(self.land_ratio) * 3.0 * PI * self.viscosity * self.r_inner.powi(4)
            / (2.0 * self.gap.powi(3))
    }

    /// `F_v = -c hdot` (Eq. 15), N.
    pub fn viscous_force(&self) -> f64 {
        -self.damping() * self.gap_rate
    }

    /// `F_film = F_g + F_s + F_v`, N.
    pub fn film_force(&self) -> f64 {
        self.gas_force() + self.surface_force() + self.viscous_force()
    }

    /// Film pressure at radius `r` (Eq. 10, corrected), Pa:
    /// `p = P_o + (P_in - P_o)(1 - L) + (3 mu hdot R_i^2/h^3)[xi^2 - 1 + L(1 - X^2)]`
    /// with `P_o = P_c + delta`, `P_in = P_s + delta_i`.
    pub fn pressure(&self, r: f64) -> f64 {
        let x = self.land_ratio;
        let xi = r / self.r_inner;
        let l = xi.ln() / x.ln();
        let p_o = self.p_cylinder + self.delta_outer;
        let p_in = self.p_suction + self.delta_inner;
        let visc = 3.0 * self.viscosity * self.gap_rate * self.r_inner.powi(2) / self.gap.powi(3);
        p_o + (p_in - p_o) * (1.0 - l)
            + visc * ((xi - 1.0) * (xi + 1.0) - l * (x - 1.0) * (x + 1.0))
    }
}

/// Stefan's squeeze force on a full disc of radius `R_o`:
/// `-3 pi mu hdot R_o^4 / (2 h^3)`, N.
pub fn stefan_force(r_outer: f64, viscosity: f64, gap: f64, gap_rate: f64) -> f64 {
    -3.0 * PI * viscosity * gap_rate * r_outer.powi(4) / (2.0 * gap.powi(3))
}

/// `F_v / F_Stefan = 1 - X^-4 - (1 - X^-2)^2 / ln X` at fixed `R_o`
/// (docs/model.md, closed forms): the approach to Stefan's disc is only logarithmic.
pub fn stefan_ratio(x: f64) -> f64 {
    let y = 1.0 / (x * x);
    1.0 - y * y - (1.0 - y).powi(2) / x.ln()
}

/// Leading narrow-land term `(4/3)(X - 1)^3` of `Phi_v`.
pub fn phi_v_narrow(x: f64) -> f64 {
    4.0 / 3.0 * (x - 1.0).powi(3)
}

/// Full-film damping ratio `zeta = c / (2 sqrt(k_1 m))` (docs/model.md, valve dynamics).
pub fn damping_ratio(damping: f64, k1: f64, mass: f64) -> f64 {
    damping / (2.0 * (k1 * mass).sqrt())
}

/// Rupture gap of the damping-ratio criterion, flat seat:
/// `h_r = [Phi_v 3 pi mu R_i^4 / (4 zeta_r sqrt(k_1 m))]^(1/3)`, m.
pub fn rupture_gap(r_inner: f64, x: f64, viscosity: f64, zeta_r: f64, k1: f64, mass: f64) -> f64 {
    (phi_v(x) * 3.0 * PI * viscosity * r_inner.powi(4) / (4.0 * zeta_r * (k1 * mass).sqrt())).cbrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Phi_v with the printed bracket, evaluated in double-double-free plain
    /// f64: good to ~1e-14 relative for X >= 1.5.
    fn phi_v_printed(x: f64) -> f64 {
        -(1.0 - x.powi(4) + (x * x - 1.0).powi(2) / x.ln())
    }

    #[test]
    fn series_and_printed_forms_agree_where_both_are_good() {
        // At eps = 0.5 the printed form loses about one digit.
        for x in [1.45, 1.5, 1.55] {
            let rel = (phi_v(x) / phi_v_printed(x) - 1.0).abs();
            assert!(rel < 1e-13, "X={x}: {rel}");
            let ob = x * x - (x * x - 1.0) / (2.0 * x.ln());
            assert!((outer_meniscus_bracket(x) / ob - 1.0).abs() < 1e-13);
            let ib = (x * x - 1.0) / (2.0 * x.ln()) - 1.0;
            assert!((inner_decay_bracket(x) / ib - 1.0).abs() < 1e-13);
        }
    }

    /// Reference values from the printed brackets in 50-digit arithmetic
    /// (mpmath, `mp.dps = 50`), rounded to 20 digits: an independent check of
    /// the cancellation-free forms, which plain f64 cannot give near X = 1.
    #[allow(clippy::excessive_precision)] // the digits as mpmath printed them
    const MPMATH: [(f64, f64, f64, f64); 6] = [
        (
            1.001,
            1.3340000222111195696e-9,
            0.0010008333333388833382,
            0.0010001666666611166618,
        ),
        (
            1.01,
            1.3400022111950590812e-6,
            0.010083333388338185549,
            0.010016666611661814451,
        ),
        (
            1.2,
            0.01173982611616586601,
            0.23334071149564302956,
            0.20665928850435697044,
        ),
        (
            1.5,
            0.20890084003682549061,
            0.70856033601473019625,
            0.54143966398526980375,
        ),
        (
            2.0,
            2.0157446319993293338,
            1.835957438666554889,
            1.164042561333445111,
        ),
        (
            4.0,
            92.696807899991616672,
            10.589893596666387222,
            4.4101064033336127776,
        ),
    ];

    #[test]
    fn brackets_match_50_digit_references() {
        for (x, phi, ob, ib) in MPMATH {
            // 1.001 and 1.01 are not exact binary numbers: the reference is
            // for the decimal X, the code sees X(1 + u), and Phi_v ~ eps^3
            // amplifies that by 3 X/eps; allow for it.
            let amp = 3.0 * x / (x - 1.0);
            let tol = 4.0 * f64::EPSILON * amp.max(8.0);
            assert!(
                (phi_v(x) / phi - 1.0).abs() < tol,
                "Phi_v({x}) = {} vs {phi}",
                phi_v(x)
            );
            assert!(
                (outer_meniscus_bracket(x) / ob - 1.0).abs() < tol,
                "outer({x})"
            );
            assert!(
                (inner_decay_bracket(x) / ib - 1.0).abs() < tol,
                "inner({x})"
            );
        }
        // The printed bracket in f64 at X = 1.01 is off in the 6th digit or so:
        // the reason the series exists.
        let printed = phi_v_printed(1.01);
        assert!((printed / MPMATH[1].1 - 1.0).abs() > 1e-12);
    }

    #[test]
    fn narrow_land_limit() {
        for eps in [1e-2, 1e-3, 1e-4, 1e-6] {
            let x = 1.0 + eps;
            let ratio = phi_v(x) / phi_v_narrow(x);
            // Phi_v = (4/3) eps^3 (1 + O(eps)): the correction is linear in eps.
            assert!((ratio - 1.0).abs() < 2.0 * eps, "eps={eps}: {ratio}");
        }
    }

    #[test]
    fn inner_meniscus_sum_is_eq_14() {
        let f = FlatFilm {
            r_inner: 7e-3,
            land_ratio: 1.2,
            viscosity: 0.38,
            gap: 25.4e-6,
            gap_rate: 0.0,
            p_suction: 2e5,
            p_cylinder: 2e5,
            delta_outer: -1000.0,
            delta_inner: -1000.0,
        };
        let eq14 = PI * 49e-6 * -1000.0 * (1.44 - 1.0);
        assert!((f.surface_force() / eq14 - 1.0).abs() < 1e-14);
    }

    #[test]
    fn stefan_ratio_is_the_closed_form_over_stefan() {
        for x in [1.5, 3.0, 10.0, 1e3, 1e6] {
            let r_o = 8.4e-3;
            let f = FlatFilm {
                r_inner: r_o / x,
                land_ratio: x,
                viscosity: 0.38,
                gap: 1e-5,
                gap_rate: 1e-3,
                p_suction: 1e5,
                p_cylinder: 1e5,
                delta_outer: 0.0,
                delta_inner: 0.0,
            };
            let ratio = f.viscous_force() / stefan_force(r_o, 0.38, 1e-5, 1e-3);
            assert!((ratio / stefan_ratio(x) - 1.0).abs() < 1e-12, "X={x}");
        }
        assert!((stefan_ratio(1e6) - 0.9276).abs() < 1e-3);
    }

    #[test]
    fn rupture_gap_has_the_criterion_damping_ratio() {
        let (ri, x, mu, zr, k1, m) = (7e-3, 1.2, 0.38, 5.0, 5000.0, 1.5e-3);
        let h = rupture_gap(ri, x, mu, zr, k1, m);
        let c = phi_v(x) * 3.0 * PI * mu * ri.powi(4) / (2.0 * h.powi(3));
        assert!((damping_ratio(c, k1, m) / zr - 1.0).abs() < 1e-14);
    }
}
