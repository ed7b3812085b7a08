//! The orifice flow of a valve between a plenum and the cylinder
//! (docs/model.md, cylinder): the polytropic flux of Eqs. 20 and 21 with
//! its choked limit, the throat area of Eq. 19, and the signed mass flow
//! between a plenum and the cylinder's gas.

use std::f64::consts::PI;

use super::compressor::Plenum;

/// Pressure ratio below which the orifice is choked, `(2/(n+1))^(n/(n-1))`.
pub fn critical_ratio(n: f64) -> f64 {
    (2.0 / (n + 1.0)).powf(n / (n - 1.0))
}

/// Mass flux per unit throat area from `(p_up, rho_up)` to `p_down`,
/// kg/(m^2 s) (Eqs. 20 and 21, polytropic, discharge coefficient `c_d`):
/// `G = C_d sqrt(2n/(n-1) P_up rho_up r^(2/n) (1 - r^((n-1)/n)))`, `r = P_down/P_up`,
/// and the choked value `C_d sqrt(n P_up rho_up) (2/(n+1))^((n+1)/(2(n-1)))`
/// for `r <= (2/(n+1))^(n/(n-1))`. Zero for `r >= 1`.
///
/// With `q = r^(1/n)` one power serves both: `r^(2/n) = q^2`,
/// `r^((n-1)/n) = r/q`, and the flow is choked where `r/q <= 2/(n+1)`
/// (the critical ratio raised to `(n-1)/n`).
pub fn orifice_flux(p_up: f64, rho_up: f64, p_down: f64, n: f64, c_d: f64) -> f64 {
    let r = p_down / p_up;
    if r >= 1.0 {
        return 0.0;
    }
    let q = r.powf(1.0 / n);
    let s = r / q;
    if s <= 2.0 / (n + 1.0) {
        c_d * (n * p_up * rho_up).sqrt() * (2.0 / (n + 1.0)).powf((n + 1.0) / (2.0 * (n - 1.0)))
    } else {
        c_d * (2.0 * n / (n - 1.0) * p_up * rho_up * q * q * (1.0 - s)).sqrt()
    }
}

/// Throat area `a = min(2 pi R_i z, A_p)` at lift `z >= 0` (Eq. 19 with the lift), m^2.
pub fn throat_area(r_inner: f64, lift: f64) -> f64 {
    (2.0 * PI * r_inner * lift.max(0.0)).min(PI * r_inner * r_inner)
}

/// The lift where the curtain area `2 pi R_i z` reaches the port area: `R_i/2`, m.
pub fn full_throat_lift(r_inner: f64) -> f64 {
    0.5 * r_inner
}

/// Throat area of one branch of Eq. 19, extended past the kink at
/// `z = R_i/2`: the curtain `2 pi R_i max(z, 0)` (`full = false`) or the port
/// `pi R_i^2`, m^2. Like the spring stop, the integrator keeps one branch
/// per step and switches at the located event.
pub fn throat_area_branch(r_inner: f64, lift: f64, full: bool) -> f64 {
    if full {
        PI * r_inner * r_inner
    } else {
        2.0 * PI * r_inner * lift.max(0.0)
    }
}

/// The cylinder's gas as a valve's flow sees it: pressure (Pa), mass (kg),
/// volume (m^3) and the exponent of the nozzle its outflow goes through
/// (`n`, or `c_p/c_v` of the cylinder's state for a real gas); a
/// two-phase cylinder's outflow goes through the homogeneous
/// incompressible orifice instead ([`incompressible_flux`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderGas {
    pub p: f64,
    pub m: f64,
    pub v: f64,
    pub kappa: f64,
    pub two_phase: bool,
}

impl CylinderGas {
    /// The perfect gas's cylinder (exponent `n`), or the real gas's of
    /// state `real`.
    pub fn new(p: f64, m: f64, v: f64, n: f64, real: Option<&crate::gas::real::GasPoint>) -> Self {
        Self {
            p,
            m,
            v,
            kappa: real.map_or(n, |g| g.kappa()),
            two_phase: real.is_some_and(|g| g.two_phase()),
        }
    }
}

/// The homogeneous incompressible orifice of a two-phase upstream state,
/// `G = C_d sqrt(2 rho_up dP)`, its root smoothed within `delta =
/// smoothing P_up` as [`smoothed_orifice_flux`]'s, kg/(m^2 s).
pub fn incompressible_flux(p_up: f64, rho_up: f64, p_down: f64, c_d: f64, smoothing: f64) -> f64 {
    let g = |dp: f64| c_d * (2.0 * rho_up * dp.max(0.0)).sqrt();
    let (dp, delta) = (p_up - p_down, smoothing * p_up);
    if dp >= delta {
        return g(dp);
    }
    let s = dp / delta;
    g(delta) * (5.0 * s - s * s * s) / 4.0
}

/// [`orifice_flux`] with its square root smoothed near `P_down = P_up`
/// (docs/model.md, cylinder): for `dP = P_up - P_down < delta = smoothing
/// P_up`, `G = G(delta) (5 s - s^3)/4` with `s = dP/delta`, equal to Eq. 20
/// in value at `dP = delta` and, to `O(delta/P)`, in slope, and of finite
/// slope `5 G(delta)/(4 delta)` at `dP = 0` (Eq. 20's is infinite).
/// `smoothing = 0` is Eq. 20 exactly. kg/(m^2 s).
pub fn smoothed_orifice_flux(
    p_up: f64,
    rho_up: f64,
    p_down: f64,
    n: f64,
    c_d: f64,
    smoothing: f64,
) -> f64 {
    let delta = smoothing * p_up;
    let dp = p_up - p_down;
    if dp >= delta {
        return orifice_flux(p_up, rho_up, p_down, n, c_d);
    }
    let s = dp / delta;
    orifice_flux(p_up, rho_up, p_up - delta, n, c_d) * (5.0 * s - s * s * s) / 4.0
}

/// Mass flow into the cylinder through a throat of area `a` between a
/// plenum and the cylinder's gas `g`, kg/s: from the plenum when `p_c` is
/// below its pressure (positive; the plenum's density and exponent), else
/// out of the cylinder with its density `m_c / v` and exponent (negative);
/// the flux's root smoothed within `smoothing` of the upstream pressure
/// ([`smoothed_orifice_flux`]). For the suction valve this is the inflow
/// with its backflow; for the discharge valve the delivery (negative) with
/// its backflow from the plenum.
pub fn plenum_flow(plenum: &Plenum, c_d: f64, smoothing: f64, a: f64, g: &CylinderGas) -> f64 {
    if a == 0.0 {
        return 0.0;
    }
    if g.p < plenum.pressure {
        a * smoothed_orifice_flux(
            plenum.pressure,
            plenum.density,
            g.p,
            plenum.kappa,
            c_d,
            smoothing,
        )
    } else if g.two_phase {
        -a * incompressible_flux(g.p, g.m / g.v, plenum.pressure, c_d, smoothing)
    } else {
        -a * smoothed_orifice_flux(g.p, g.m / g.v, plenum.pressure, g.kappa, c_d, smoothing)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orifice_flux_is_continuous_at_choking_and_zero_without_drop() {
        let n = 1.16;
        assert!((critical_ratio(n) - 0.5724).abs() < 1e-4);
        let rc = critical_ratio(n);
        let a = orifice_flux(2e5, 2.0, 2e5 * rc * (1.0 - 1e-12), n, 0.7);
        let b = orifice_flux(2e5, 2.0, 2e5 * rc * (1.0 + 1e-12), n, 0.7);
        assert!((a / b - 1.0).abs() < 1e-9, "{a} {b}");
        assert_eq!(orifice_flux(2e5, 2.0, 2e5, n, 0.7), 0.0);
        // The one-power form against Eqs. 20 and 21 as printed.
        for r in [0.1, 0.5, rc * 0.999, rc * 1.001, 0.8, 0.999999] {
            let literal = if r <= rc {
                0.7 * (n * 2e5 * 2.0f64).sqrt()
                    * (2.0 / (n + 1.0)).powf((n + 1.0) / (2.0 * (n - 1.0)))
            } else {
                0.7 * (2.0 * n / (n - 1.0)
                    * 2e5
                    * 2.0
                    * r.powf(2.0 / n)
                    * (1.0 - r.powf((n - 1.0) / n)))
                .sqrt()
            };
            let g = orifice_flux(2e5, 2.0, 2e5 * r, n, 0.7);
            assert!(
                (g / literal - 1.0).abs() < 1e-13,
                "r = {r}: {g} vs {literal}"
            );
        }
        assert!(orifice_flux(2e5, 2.0, 1.9e5, n, 0.7) > 0.0);
    }

    #[test]
    fn the_smoothed_root_is_eq_20_outside_delta_continuous_and_of_finite_slope_inside() {
        let (n, p, rho, c_d) = (1.16, 2e5, 2.0, 0.7);
        assert_eq!(
            smoothed_orifice_flux(p, rho, 1.9e5, n, c_d, 0.0),
            orifice_flux(p, rho, 1.9e5, n, c_d)
        );
        for eps in [1e-6, 1e-4, 1e-2] {
            let delta = eps * p;
            let g = |dp: f64| smoothed_orifice_flux(p, rho, p - dp, n, c_d, eps);
            // Eq. 20 from delta on; the value continuous at delta.
            assert_eq!(
                g(2.0 * delta),
                orifice_flux(p, rho, p - 2.0 * delta, n, c_d)
            );
            let below = g(delta * (1.0 - 1e-12));
            assert!((below / g(delta) - 1.0).abs() < 1e-9, "{eps}: {below}");
            // The slope at delta: the smoothed one is 1/2 G/delta, Eq. 20's
            // about 1/2 G/delta too (G ~ sqrt(dP)), to O(delta/P).
            // (One-sided differences 1e-4 delta wide: their offsets from
            // delta cost 1.5e-4 of the root's slope.)
            let h = 1e-4 * delta;
            let inner = (g(delta - h) - g(delta - 2.0 * h)) / h;
            let outer = (g(delta + 2.0 * h) - g(delta + h)) / h;
            assert!(
                (inner / outer - 1.0).abs() < 10.0 * eps + 1e-3,
                "{eps}: {inner} {outer}"
            );
            // Zero at zero, a finite slope there: 5 G(delta) / (4 delta).
            assert_eq!(g(0.0), 0.0);
            // (1e-3 delta: a smaller dP is lost in P_up - dP.)
            let slope = g(1e-3 * delta) / (1e-3 * delta);
            assert!((slope / (1.25 * g(delta) / delta) - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn a_two_phase_outflow_goes_through_the_incompressible_orifice() {
        let (p, rho, c_d) = (0.5e5, 3.0, 0.7);
        let g = |dp: f64, eps: f64| incompressible_flux(p, rho, p - dp, c_d, eps);
        assert_eq!(g(1e3, 0.0), c_d * (2.0 * rho * 1e3f64).sqrt());
        assert_eq!(g(0.0, 1e-4), 0.0);
        // Continuous at delta, of finite slope inside it.
        let delta = 1e-4 * p;
        assert!((g(delta * (1.0 - 1e-12), 1e-4) / g(delta, 1e-4) - 1.0).abs() < 1e-9);
        let cyl = CylinderGas {
            p,
            m: rho * 1e-5,
            v: 1e-5,
            kappa: 1.0,
            two_phase: true,
        };
        let plenum = Plenum {
            pressure: p - 1e3,
            density: 2.0,
            temperature: 250.0,
            enthalpy: 3e5,
            kappa: 1.15,
        };
        let a = 1e-5;
        assert_eq!(plenum_flow(&plenum, c_d, 0.0, a, &cyl), -a * g(1e3, 0.0));
    }
}
