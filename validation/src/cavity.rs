//! Semi-analytic free-boundary solution of the `reynolds` (Swift–Stieber)
//! cavitation model, flat seat, dilating film (docs/model.md, cavitation).
//!
//! Full film near both rims, a cavity `a <= r <= b` with `p = p_cav` and
//! `dp/dr = 0` at both edges. In each full-film zone `(r p')' = s r`,
//! `s = 12 mu hdot / h^3`, so `p = s r^2/4 + A ln r + B`; the edge conditions
//! fix `A` and `B`:
//!
//! `p(r) = p_cav + (s/4)(r^2 - c^2) + (s c^2/2) ln(c/r)`, `c = a` or `b`,
//!
//! and the rim values give the edges:
//!
//! `P_in = p_cav + (s/4)(R_i^2 - a^2) + (s a^2/2) ln(a/R_i)`,
//! `P_o  = p_cav + (s/4)(R_o^2 - b^2) - (s b^2/2) ln(R_o/b)`.
//!
//! (A first statement of this model printed `+ (s b^2/2) ln(R_o/b)` in the
//! second; the
//! derivation above, which makes `p - p_cav = s b^2 eta^2/2 + O(eta^3)` with
//! `R_o = b(1 + eta)` a tangent touch, gives the minus sign, and the finite
//! element solution converges to it.) The first residual is increasing in
//! `a` (derivative `s a ln(a/R_i)`), the second decreasing in `b`
//! (`-s b ln(R_o/b)`): each has one root, found by bisection to the last bit.

use std::f64::consts::PI;

use stiction_mesh::quadrature::GaussLegendre;

/// A flat-seat `reynolds` configuration (SI units, absolute pressures).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReynoldsCavity {
    pub r_inner: f64,
    pub r_outer: f64,
    pub viscosity: f64,
    pub gap: f64,
    /// `dh/dt > 0`.
    pub gap_rate: f64,
    /// Film pressure at the port edge `P_in`, Pa.
    pub p_inner: f64,
    /// Film pressure at the rim `P_o`, Pa.
    pub p_outer: f64,
    /// Port (suction) pressure acting on the port area, Pa.
    pub p_suction: f64,
    /// Cylinder pressure on the back face, Pa.
    pub p_cylinder: f64,
    pub p_cav: f64,
}

/// The cavity edges, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cavity {
    pub inner: f64,
    pub outer: f64,
}

/// A root of `f` in `[lo, hi]` (a bracket: `f` changes sign over it) by
/// bisection to the last bit.
pub(crate) fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let flo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if (f(mid) > 0.0) == (flo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

impl ReynoldsCavity {
    /// The opening case of the validation suite: the representative land
    /// (docs/model.md, the representative case) opening at 5 mm/s with P_s = 0.2 MPa, P_c = 0.15 MPa
    /// and p_cav = 30 kPa; the full film would fall to about -3 bar.
    pub fn opening_case() -> Self {
        Self {
            r_inner: 7e-3,
            r_outer: 8.4e-3,
            viscosity: 0.38,
            gap: 25.4e-6,
            gap_rate: 5e-3,
            p_inner: 2e5,
            p_outer: 1.5e5,
            p_suction: 2e5,
            p_cylinder: 1.5e5,
            p_cav: 3e4,
        }
    }

    /// The film's parameters and state of this case (flat seat).
    pub fn film(&self) -> (stiction_solver::FilmParams, stiction_solver::FilmState) {
        (
            stiction_solver::FilmParams::new(self.r_inner, self.r_outer, self.viscosity),
            stiction_solver::FilmState {
                gap: self.gap,
                gap_rate: self.gap_rate,
                p_suction: self.p_suction,
                p_cylinder: self.p_cylinder,
            },
        )
    }

    fn s(&self) -> f64 {
        12.0 * self.viscosity * self.gap_rate / self.gap.powi(3)
    }

    fn inner_residual(&self, a: f64) -> f64 {
        let s = self.s();
        self.p_cav
            + s / 4.0 * (self.r_inner.powi(2) - a * a)
            + s * a * a / 2.0 * (a / self.r_inner).ln()
            - self.p_inner
    }

    fn outer_residual(&self, b: f64) -> f64 {
        let s = self.s();
        self.p_cav + s / 4.0 * (self.r_outer.powi(2) - b * b)
            - s * b * b / 2.0 * (self.r_outer / b).ln()
            - self.p_outer
    }

    /// The cavity, or None when the film stays full.
    pub fn cavity(&self) -> Option<Cavity> {
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must give None too
        if !(self.gap_rate > 0.0) || self.p_inner <= self.p_cav || self.p_outer <= self.p_cav {
            return None;
        }
        let (ri, ro) = (self.r_inner, self.r_outer);
        if self.inner_residual(ro) <= 0.0 || self.outer_residual(ri) <= 0.0 {
            return None;
        }
        let a = bisect(ri, ro, |a| self.inner_residual(a));
        let b = bisect(ri, ro, |b| self.outer_residual(b));
        (a < b).then_some(Cavity { inner: a, outer: b })
    }

    /// Film pressure at `r` (requires a cavity).
    pub fn pressure(&self, cavity: &Cavity, r: f64) -> f64 {
        let s = self.s();
        let zone = |c: f64| self.p_cav + s / 4.0 * (r * r - c * c) + s * c * c / 2.0 * (c / r).ln();
        if r < cavity.inner {
            zone(cavity.inner)
        } else if r > cavity.outer {
            zone(cavity.outer)
        } else {
            self.p_cav
        }
    }

    /// `F_film = A_p (P_s - P_c) + integral 2 pi r (p - P_c) dr`, N.
    pub fn film_force(&self, cavity: &Cavity) -> f64 {
        let g = GaussLegendre::new(20);
        let zone = |lo: f64, hi: f64| -> f64 {
            (0..8)
                .map(|k| {
                    let a = lo + (hi - lo) * k as f64 / 8.0;
                    let b = lo + (hi - lo) * (k + 1) as f64 / 8.0;
                    g.integrate(a, b, |r| r * (self.pressure(cavity, r) - self.p_cylinder))
                })
                .sum()
        };
        let (a, b) = (cavity.inner, cavity.outer);
        let middle = (self.p_cav - self.p_cylinder) * (b * b - a * a) / 2.0;
        PI * self.r_inner.powi(2) * (self.p_suction - self.p_cylinder)
            + 2.0 * PI * (zone(self.r_inner, a) + middle + zone(b, self.r_outer))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case() -> ReynoldsCavity {
        ReynoldsCavity::opening_case()
    }

    #[test]
    fn edges_are_tangent_touches_and_match_the_rims() {
        let c = case();
        let cav = c.cavity().expect("this case cavitates");
        assert!(c.r_inner < cav.inner && cav.inner < cav.outer && cav.outer < c.r_outer);
        assert!((c.pressure(&cav, c.r_inner) - c.p_inner).abs() < 1e-6);
        assert!((c.pressure(&cav, c.r_outer) - c.p_outer).abs() < 1e-6);
        // Zero slope at the edges: on the full-film side p - p_cav grows
        // quadratically, (s/2)(r - c)^2 to leading order (s = 12 mu hdot/h^3).
        let s = 12.0 * c.viscosity * c.gap_rate / c.gap.powi(3);
        let d = 1e-3 * (c.r_outer - c.r_inner);
        let lhs = c.pressure(&cav, cav.inner - d) - c.p_cav;
        assert!(
            (lhs / (0.5 * s * d * d) - 1.0).abs() < 1e-2,
            "{lhs} vs {}",
            0.5 * s * d * d
        );
        let rhs = c.pressure(&cav, cav.outer + d) - c.p_cav;
        assert!(
            (rhs / (0.5 * s * d * d) - 1.0).abs() < 1e-2,
            "{rhs} vs {}",
            0.5 * s * d * d
        );
    }

    #[test]
    fn no_cavity_when_p_cav_is_below_the_full_film_minimum() {
        let mut c = case();
        c.p_cav = -1e7;
        assert!(c.cavity().is_none());
        c = case();
        c.gap_rate = -1e-3; // squeezing: pressure rises
        assert!(c.cavity().is_none());
    }
}
