//! Exact `r`-weighted integrals on one linear element `[a, b]` with shape
//! functions `phi_a = (b - r)/(b - a)`, `phi_b = (r - a)/(b - a)`.
//!
//! The axisymmetric weak form carries the Jacobian `r` of polar coordinates
//! in every integral (SPEC section 2); for P1 these integrals are
//! polynomials and are evaluated exactly here.

/// `(integral_a^b r phi_a dr, integral_a^b r phi_b dr)
///  = ((b - a)(2a + b)/6, (b - a)(a + 2b)/6)`, m^2.
///
/// This is the load of a uniform unit `dh/dt` and also the row sum of the
/// `r`-weighted mass matrix, i.e. the lumped mass used by the JFO model.
#[inline]
pub fn weighted_shape_integrals(a: f64, b: f64) -> (f64, f64) {
    let l = b - a;
    (l * (2.0 * a + b) / 6.0, l * (a + 2.0 * b) / 6.0)
}

/// `integral_a^b r^(k+1) dr` for the moments of a polynomial coefficient,
/// evaluated as a sum of Gauss points would be, but in closed form:
/// `(b^(k+2) - a^(k+2)) / (k + 2)`, written with the telescoped difference
/// so that short elements far from the axis lose no digits.
#[inline]
pub fn radial_moment(a: f64, b: f64, k: u32) -> f64 {
    // b^m - a^m = (b - a) sum_{j<m} b^j a^(m-1-j): no cancellation.
    let m = k + 2;
    let mut s = 0.0;
    for j in 0..m {
        s += b.powi(j as i32) * a.powi((m - 1 - j) as i32);
    }
    (b - a) * s / m as f64
}

/// Element stiffness of `integral r k(r) phi_i' phi_j' dr` for P1: the
/// derivatives are constant, so the matrix is
/// `I / (b - a)^2 * [[1, -1], [-1, 1]]` with `I = integral_a^b r k(r) dr`.
/// Returns the diagonal entry `I / (b - a)^2`.
#[inline]
pub fn stiffness_entry(a: f64, b: f64, weighted_coefficient_integral: f64) -> f64 {
    let l = b - a;
    weighted_coefficient_integral / (l * l)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::GaussLegendre;

    #[test]
    fn shape_integrals_match_quadrature() {
        let (a, b) = (7e-3, 7.3e-3);
        let g = GaussLegendre::new(3);
        let ia = g.integrate(a, b, |r| r * (b - r) / (b - a));
        let ib = g.integrate(a, b, |r| r * (r - a) / (b - a));
        let (ea, eb) = weighted_shape_integrals(a, b);
        assert!((ia - ea).abs() <= 1e-15 * ea);
        assert!((ib - eb).abs() <= 1e-15 * eb);
    }

    #[test]
    fn moments_match_closed_form() {
        for k in 0..4u32 {
            let (a, b) = (1.5f64, 2.25f64);
            let m = k as i32 + 2;
            let exact = (b.powi(m) - a.powi(m)) / m as f64;
            assert!((radial_moment(a, b, k) - exact).abs() <= 1e-14 * exact);
        }
    }
}
