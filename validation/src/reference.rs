//! Semi-analytic full-film solution for any seat profile (no closed form).
//!
//! With `k(r) = h(r)^3/(12 mu)` and a uniform `dh/dt = hdot`, Eq. R integrates
//! once to `r k p' = hdot r^2/2 + C`, so
//! `p(r) = P_in + (hdot/2) J_1(r) + C J_{-1}(r)`, `J_m(r) = integral_{R_i}^r rho^m / k drho`,
//! with `C` fixed by `p(R_o) = P_o`. Integrating by parts, the land integral
//! needs only the moments `Q_m = J_m(R_o)`:
//! `integral r p dr = (R_o^2 P_o - R_i^2 P_in)/2 - (hdot Q_3/2 + C Q_1)/2`.
//! The `Q_m` are smooth integrals on each piece between the seat's
//! breakpoints and are computed by composite Gauss–Legendre quadrature to
//! near round-off, independently of the finite-element code path.

use std::f64::consts::PI;

use stiction_mesh::quadrature::GaussLegendre;
use stiction_solver::{FilmParams, FilmState};

/// Subintervals per smooth piece and points per subinterval.
const PANELS: usize = 32;
const POINTS: usize = 20;

/// The semi-analytic solution for one film configuration and state.
#[derive(Debug, Clone)]
pub struct QuadratureReference {
    params: FilmParams,
    state: FilmState,
    rule: GaussLegendre,
    p_in: f64,
    p_out: f64,
    c: f64,
}

impl QuadratureReference {
    /// Sets up the reference (computes `C`).
    pub fn new(params: FilmParams, state: FilmState) -> Self {
        let rule = GaussLegendre::new(POINTS);
        let p_in = state.p_suction
            + if params.inner_meniscus {
                params.meniscus_jump(params.gap_at(state.gap, params.r_inner))
            } else {
                0.0
            };
        let p_out =
            state.p_cylinder + params.meniscus_jump(params.gap_at(state.gap, params.r_outer));
        let mut me = Self {
            params,
            state,
            rule,
            p_in,
            p_out,
            c: 0.0,
        };
        let q1 = me.moment(1, params.r_outer);
        let qm1 = me.moment(-1, params.r_outer);
        me.c = (p_out - p_in - state.gap_rate * q1 / 2.0) / qm1;
        me
    }

    /// `J_m(r) = integral_{R_i}^r rho^m 12 mu / h(rho)^3 drho`.
    pub fn moment(&self, m: i32, r: f64) -> f64 {
        let p = &self.params;
        let mut edges = vec![p.r_inner];
        edges.extend(p.seat.breakpoints().into_iter().filter(|&b| b < r));
        edges.push(r);
        let mut sum = 0.0;
        for w in edges.windows(2) {
            let (a, b) = (w[0], w[1]);
            for k in 0..PANELS {
                let lo = a + (b - a) * k as f64 / PANELS as f64;
                let hi = a + (b - a) * (k + 1) as f64 / PANELS as f64;
                sum += self.rule.integrate(lo, hi, |rho| {
                    let h = p.gap_at(self.state.gap, rho);
                    rho.powi(m) * 12.0 * p.viscosity / (h * h * h)
                });
            }
        }
        sum
    }

    /// Film pressure at `r`, Pa.
    pub fn pressure(&self, r: f64) -> f64 {
        self.p_in + self.state.gap_rate / 2.0 * self.moment(1, r) + self.c * self.moment(-1, r)
    }

    /// `F_film = A_p (P_s - P_c) + 2 pi integral r (p - P_c) dr`, N.
    pub fn film_force(&self) -> f64 {
        let p = &self.params;
        let (ri, ro) = (p.r_inner, p.r_outer);
        let q1 = self.moment(1, ro);
        let q3 = self.moment(3, ro);
        let int_rp = (ro * ro * self.p_out - ri * ri * self.p_in) / 2.0
            - (self.state.gap_rate * q3 / 2.0 + self.c * q1) / 2.0;
        p.port_area() * (self.state.p_suction - self.state.p_cylinder)
            + 2.0 * PI * (int_rp - self.state.p_cylinder * (ro * ro - ri * ri) / 2.0)
    }

    /// Damping `c = (pi/2)(Q_3 - Q_1^2/Q_{-1})`, N s/m (the `hdot` slope).
    pub fn damping(&self) -> f64 {
        let ro = self.params.r_outer;
        let q1 = self.moment(1, ro);
        (PI / 2.0) * (self.moment(3, ro) - q1 * q1 / self.moment(-1, ro))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_form::FlatFilm;

    #[test]
    fn flat_seat_reference_reproduces_the_closed_forms() {
        let params = FilmParams::new(7e-3, 8.4e-3, 0.38).meniscus(0.03, 30.0);
        let state = FilmState {
            gap: 25.4e-6,
            gap_rate: 1e-3,
            p_suction: 2e5,
            p_cylinder: 1.7e5,
        };
        let q = QuadratureReference::new(params, state);
        let cf = FlatFilm {
            r_inner: 7e-3,
            land_ratio: 1.2,
            viscosity: 0.38,
            gap: 25.4e-6,
            gap_rate: 1e-3,
            p_suction: 2e5,
            p_cylinder: 1.7e5,
            delta_outer: params.meniscus_jump(25.4e-6),
            delta_inner: 0.0,
        };
        // Q_3 - Q_1^2/Q_{-1} cancels ~2 digits at X = 1.2.
        assert!((q.damping() / cf.damping() - 1.0).abs() < 1e-12);
        assert!((q.film_force() / cf.film_force() - 1.0).abs() < 1e-12);
        for r in [7.1e-3, 7.7e-3, 8.3e-3] {
            assert!((q.pressure(r) - cf.pressure(r)).abs() < 1e-9 * 2e5);
        }
    }
}
