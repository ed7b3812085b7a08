//! Exact `r`-weighted integrals on one linear element `[a, b]` with shape
//! functions `phi_a = (b - r)/(b - a)`, `phi_b = (r - a)/(b - a)`.
//!
//! The axisymmetric weak form carries the Jacobian `r` of polar coordinates
//! in every integral (docs/model.md, the film); for P1 these integrals are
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

/// Element stiffness of `integral r k(r) phi_i' phi_j' dr` for P1: the
/// derivatives are constant, so the matrix is
/// `I / (b - a)^2 * [[1, -1], [-1, 1]]` with `I = integral_a^b r k(r) dr`.
/// Returns the diagonal entry `I / (b - a)^2`.
#[inline]
pub fn stiffness_entry(a: f64, b: f64, weighted_coefficient_integral: f64) -> f64 {
    let l = b - a;
    weighted_coefficient_integral / (l * l)
}

/// Polynomial order of the elements.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ElementOrder {
    /// Continuous piecewise-linear (P1): nodes at the vertices.
    #[default]
    Linear,
    /// Continuous piecewise-quadratic (P2): vertices and element midpoints.
    Quadratic,
}

impl ElementOrder {
    /// Short name, `p1` or `p2`.
    pub fn name(self) -> &'static str {
        match self {
            ElementOrder::Linear => "p1",
            ElementOrder::Quadratic => "p2",
        }
    }
}

impl std::fmt::Display for ElementOrder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ElementOrder {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "p1" | "linear" | "1" => Ok(ElementOrder::Linear),
            "p2" | "quadratic" | "2" => Ok(ElementOrder::Quadratic),
            _ => Err(format!("element order must be p1 or p2, got {s:?}")),
        }
    }
}

/// P2 shape functions on the reference coordinate `t in [0, 1]`
/// (`r = a + t (b - a)`), local order `[vertex a, vertex b, midpoint]`:
/// `N_a = (1 - t)(1 - 2t)`, `N_b = t (2t - 1)`, `N_m = 4 t (1 - t)`.
#[inline]
pub fn p2_shape(t: f64) -> [f64; 3] {
    [
        (1.0 - t) * (1.0 - 2.0 * t),
        t * (2.0 * t - 1.0),
        4.0 * t * (1.0 - t),
    ]
}

/// `dN/dt` of [`p2_shape`]: `[4t - 3, 4t - 1, 4 - 8t]`.
#[inline]
pub fn p2_shape_derivative(t: f64) -> [f64; 3] {
    [4.0 * t - 3.0, 4.0 * t - 1.0, 4.0 - 8.0 * t]
}

/// `integral_a^b r N_i dr` for the P2 shape functions, exact:
/// `L [a/6, b/6, (a + b)/3]` with `L = b - a`.
#[inline]
pub fn p2_weighted_shape_integrals(a: f64, b: f64) -> [f64; 3] {
    let l = b - a;
    [l * a / 6.0, l * b / 6.0, l * (a + b) / 3.0]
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
    fn p2_integrals_match_quadrature_and_shapes_partition_unity() {
        let (a, b) = (7e-3, 7.3e-3);
        let g = GaussLegendre::new(4);
        let e = p2_weighted_shape_integrals(a, b);
        for (i, ei) in e.iter().enumerate() {
            let q = g.integrate(a, b, |r| r * p2_shape((r - a) / (b - a))[i]);
            // The shape functions change sign: the Gauss sum cancels ~1 digit.
            assert!((q - ei).abs() <= 1e-14 * ei, "{i}: {q} vs {ei}");
        }
        for t in [0.0, 0.3, 0.5, 1.0] {
            let n = p2_shape(t);
            let d = p2_shape_derivative(t);
            assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-15);
            assert!(d.iter().sum::<f64>().abs() < 1e-15);
        }
    }
}
