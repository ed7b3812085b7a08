//! The saturated liquid and vapour against pressure, and the homogeneous
//! equilibrium mixture (HEM) between them (docs/model.md, the vapour
//! dome): what the cylinder holds when its state crosses the dew line.
//!
//! At a pressure `P` CoolProp's `(P, Q = 0)` and `(P, Q = 1)` flashes give
//! the saturated liquid and vapour (a pseudo-pure blend's two temperatures
//! differ: its glide). Their density, enthalpy, entropy and temperature are
//! interpolated against `ln P` on segments of [`WIDTH`] at [`NODES`]
//! Chebyshev points, built when first asked for and shared by every run of
//! the process, with their derivatives along the curve from the same
//! series (the mixture's first law needs `d/dP` of each). The mixture of
//! quality `x` is the lever rule,
//! `1/rho = (1 - x)/rho_l + x/rho_v`, `h = (1 - x) h_l + x h_v` (and `s`,
//! `T`, `u = h - P/rho`).
//!
//! The curve is interpolated from the equation of state's lower limit
//! (CoolProp's `Tmin`, the pressure where both flashes are above it) to
//! [`TOP`] of the critical pressure; above it, where the curve steepens
//! into the critical point, the flashes answer directly and the slopes are
//! central differences.

use stiction_fluid::{FluidError, Input, Output, State};

use crate::gas::dew_line::{chebyshev, clenshaw, SegmentCache};

/// Width of a segment in `ln P`.
pub const WIDTH: f64 = 0.05;
/// Chebyshev points per segment.
pub const NODES: usize = 12;
/// Share of the critical pressure up to which the curve is interpolated.
pub const TOP: f64 = 0.98;
/// The series of a segment: `ln rho`, `h`, `s`, `T` of the liquid, then
/// of the vapour.
const SERIES: usize = 8;

/// One side of the saturation curve at a pressure: density (kg/m^3),
/// enthalpy (J/kg), entropy (J/(kg K)), temperature (K); or their
/// derivatives along the curve with the pressure (per Pa).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Saturated {
    pub rho: f64,
    pub h: f64,
    pub s: f64,
    pub t: f64,
}

/// The saturated liquid and vapour at one pressure, with their slopes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saturation {
    /// Pa.
    pub p: f64,
    pub liquid: Saturated,
    pub vapour: Saturated,
    /// `d/dP` of each quantity along the curve (`rho`: kg/(m^3 Pa)).
    pub d_liquid: Saturated,
    pub d_vapour: Saturated,
}

/// The homogeneous equilibrium mixture at `(P, x)`: its state and the
/// partial derivatives its first law needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mixture {
    /// Pa, quality (vapour mass share), kg/m^3, K, J/kg, J/kg, J/(kg K).
    pub p: f64,
    pub x: f64,
    pub rho: f64,
    pub t: f64,
    pub u: f64,
    pub h: f64,
    pub s: f64,
    /// `(dP/drho)_u` (Pa m^3/kg) and `(dP/du)_rho` (Pa kg/J): the pressure
    /// rate of the first law in `(rho, u)`.
    pub dp_drho_u: f64,
    pub dp_du_rho: f64,
    /// `(dP/dT)_rho` (Pa/K), `(dP/drho)_T` (Pa m^3/kg; 0 for a pure fluid)
    /// and `c_v = (du/dT)_rho` (J/(kg K)) of the mixture.
    pub dp_dt: f64,
    pub dp_drho: f64,
    pub cv: f64,
}

impl Saturated {
    /// The specific volume and internal energy, and their derivatives with
    /// `P` from `d` (the same side's slopes): `v = 1/rho`, `u = h - P v`.
    fn v_u(&self, d: &Saturated, p: f64) -> (f64, f64, f64, f64) {
        let v = 1.0 / self.rho;
        let dv = -d.rho * v * v;
        (v, self.h - p * v, dv, d.h - v - p * dv)
    }
}

impl Saturation {
    /// The quality of density `rho` at this pressure, the lever rule on
    /// the specific volumes: `x = (1/rho - 1/rho_l)/(1/rho_v - 1/rho_l)`
    /// (above 1: a vapour lighter than the saturated one, superheated;
    /// below 0: a liquid).
    pub fn quality(&self, rho: f64) -> f64 {
        let (vl, vv) = (1.0 / self.liquid.rho, 1.0 / self.vapour.rho);
        (1.0 / rho - vl) / (vv - vl)
    }

    /// The mixture of density `rho` at this pressure.
    ///
    /// With `V' = (1 - x) v_l' + x v_v'`, `U'` likewise and `dx` eliminated
    /// from `dv = dv_lv dx + V' dP`, `du = du_lv dx + U' dP`:
    /// `dP = (dv - r du)/(V' - r U')`, `r = dv_lv/du_lv`, so
    /// `(dP/du)_v = -r/D` and `(dP/drho)_u = -v^2/D`, `D = V' - r U'`.
    /// At fixed `v`, `dx = -V'/dv_lv dP`, so `(dT/dP)_v = T' - dT_lv V'/dv_lv`
    /// and `(du/dP)_v = U' - du_lv V'/dv_lv`; at fixed `T` (a blend's glide
    /// `dT_lv != 0`), `(dP/dv)_T = dT_lv/(dT_lv V' - dv_lv T')`.
    pub fn mixture(&self, rho: f64) -> Mixture {
        let p = self.p;
        let x = self.quality(rho);
        let (l, v, dl, dv) = (&self.liquid, &self.vapour, &self.d_liquid, &self.d_vapour);
        let (vl, ul, dvl, dul) = l.v_u(dl, p);
        let (vv, uv, dvv, duv) = v.v_u(dv, p);
        let mix = |a: f64, b: f64| (1.0 - x) * a + x * b;
        let (dv_lv, du_lv, dt_lv) = (vv - vl, uv - ul, v.t - l.t);
        let (vp, up, tp) = (mix(dvl, dvv), mix(dul, duv), mix(dl.t, dv.t));
        let r = dv_lv / du_lv;
        let d = vp - r * up;
        let vol = 1.0 / rho;
        let dt_dp_v = tp - dt_lv * vp / dv_lv;
        let du_dp_v = up - du_lv * vp / dv_lv;
        let dp_dv_t = dt_lv / (dt_lv * vp - dv_lv * tp);
        let h = mix(l.h, v.h);
        Mixture {
            p,
            x,
            rho,
            t: mix(l.t, v.t),
            u: h - p * vol,
            h,
            s: mix(l.s, v.s),
            dp_drho_u: -vol * vol / d,
            dp_du_rho: -r / d,
            dp_dt: 1.0 / dt_dp_v,
            dp_drho: -vol * vol * dp_dv_t,
            cv: du_dp_v / dt_dp_v,
        }
    }

    /// The mixture's entropy at density `rho` and its slope with `P` at
    /// fixed density: `s = s_l + x (s_v - s_l)`,
    /// `(ds/dP)_v = (1 - x) s_l' + x s_v' - (s_v - s_l) V'/(v_v - v_l)`.
    pub fn entropy(&self, rho: f64) -> (f64, f64) {
        let x = self.quality(rho);
        let (l, v, dl, dv) = (&self.liquid, &self.vapour, &self.d_liquid, &self.d_vapour);
        let (vl, _, dvl, _) = l.v_u(dl, self.p);
        let (vv, _, dvv, _) = v.v_u(dv, self.p);
        let vp = (1.0 - x) * dvl + x * dvv;
        let s = l.s + x * (v.s - l.s);
        let ds = (1.0 - x) * dl.s + x * dv.s - (v.s - l.s) * vp / (vv - vl);
        (s, ds)
    }
}

/// The saturation curve's segments built in this process.
static SEGMENTS: SegmentCache<Segment> = SegmentCache::new();

/// Segment `k`: `ln P` in `[lo, hi]` (`[k W, (k + 1) W]` cut to the
/// interpolated range), the series' coefficients and their derivatives'
/// (in the segment's variable `(ln P - mid)/half`).
#[derive(Debug, Clone, Copy)]
struct Segment {
    k: i64,
    lo: f64,
    hi: f64,
    c: [[f64; NODES]; SERIES],
    d: [[f64; NODES]; SERIES],
}

/// The saturation curve of one fluid and backend.
#[derive(Debug)]
pub struct SaturationCurve {
    state: State,
    /// Pa: the lowest pressure with both flashes at or above `t_min`, and
    /// the top of the interpolated range.
    p_min: f64,
    p_top: f64,
    p_critical: f64,
    /// K: the equation of state's lower limit.
    pub t_min: f64,
    /// Whether the values are interpolated (else flashed; the slopes are
    /// the series' either way).
    interpolate: bool,
    segments: Vec<Segment>,
}

impl SaturationCurve {
    /// The curve of `state`'s fluid (a state of its own).
    pub fn new(state: &State, interpolate: bool) -> Result<Self, FluidError> {
        let mut state = state.try_clone()?;
        let t_min = state.get(Output::TMin)?;
        let p_critical = state.get(Output::PCritical)?;
        state.update(Input::QT, 0.0, t_min)?;
        let bubble = state.get(Output::P)?;
        state.update(Input::QT, 1.0, t_min)?;
        let dew = state.get(Output::P)?;
        Ok(Self {
            state,
            // A hair above: the flashes at the limit itself may refuse.
            p_min: bubble.max(dew) * (1.0 + 1e-9),
            p_top: TOP * p_critical,
            p_critical,
            t_min,
            interpolate,
            segments: Vec::new(),
        })
    }

    /// The lowest pressure of the curve, Pa (both sides at or above the
    /// equation of state's `Tmin`).
    pub fn p_min(&self) -> f64 {
        self.p_min
    }

    /// The critical pressure, Pa.
    pub fn p_critical(&self) -> f64 {
        self.p_critical
    }

    /// The two sides at `p` from CoolProp's flashes.
    fn flash(&mut self, p: f64) -> Result<[Saturated; 2], FluidError> {
        let mut side = |q: f64| -> Result<Saturated, FluidError> {
            self.state.update(Input::PQ, p, q)?;
            Ok(Saturated {
                rho: self.state.get(Output::Dmass)?,
                h: self.state.get(Output::Hmass)?,
                s: self.state.get(Output::Smass)?,
                t: self.state.get(Output::T)?,
            })
        };
        Ok([side(0.0)?, side(1.0)?])
    }

    /// The saturation at `p` (Pa), `p_min <= p < p_critical`; None outside.
    pub fn at(&mut self, p: f64) -> Result<Option<Saturation>, FluidError> {
        if !(p >= self.p_min && p < self.p_critical) {
            return Ok(None);
        }
        if p > self.p_top {
            return self.near_critical(p).map(Some);
        }
        let seg = self.segment_of(p.ln())?;
        let x = (2.0 * p.ln() - seg.lo - seg.hi) / (seg.hi - seg.lo);
        // d/dP = (dx/dlnP) (1/P) d/dx.
        let scale = 2.0 / (seg.hi - seg.lo) / p;
        let mut f = [0.0; SERIES];
        let mut df = [0.0; SERIES];
        for j in 0..SERIES {
            f[j] = clenshaw(&seg.c[j], x);
            df[j] = clenshaw(&seg.d[j], x) * scale;
        }
        let side = |o: usize| {
            let rho = f[o].exp();
            (
                Saturated {
                    rho,
                    h: f[o + 1],
                    s: f[o + 2],
                    t: f[o + 3],
                },
                Saturated {
                    rho: rho * df[o],
                    h: df[o + 1],
                    s: df[o + 2],
                    t: df[o + 3],
                },
            )
        };
        let ((mut liquid, d_liquid), (mut vapour, d_vapour)) = (side(0), side(4));
        if !self.interpolate {
            [liquid, vapour] = self.flash(p)?;
        }
        Ok(Some(Saturation {
            p,
            liquid,
            vapour,
            d_liquid,
            d_vapour,
        }))
    }

    /// Above the interpolated range: the flashes and central differences.
    fn near_critical(&mut self, p: f64) -> Result<Saturation, FluidError> {
        let h = 1e-5 * p;
        let [l, v] = self.flash(p)?;
        let [l1, v1] = self.flash(p + h)?;
        let [l0, v0] = self.flash(p - h)?;
        let slope = |a: &Saturated, b: &Saturated| Saturated {
            rho: (b.rho - a.rho) / (2.0 * h),
            h: (b.h - a.h) / (2.0 * h),
            s: (b.s - a.s) / (2.0 * h),
            t: (b.t - a.t) / (2.0 * h),
        };
        Ok(Saturation {
            p,
            liquid: l,
            vapour: v,
            d_liquid: slope(&l0, &l1),
            d_vapour: slope(&v0, &v1),
        })
    }

    /// The segment holding `ln p`, from this curve's, the process's, or
    /// built now.
    fn segment_of(&mut self, lnp: f64) -> Result<Segment, FluidError> {
        let k = (lnp / WIDTH).floor() as i64;
        if let Some(s) = self.segments.iter().find(|s| s.k == k) {
            return Ok(*s);
        }
        let of = (self.state.fluid().into(), self.state.backend().into());
        let s = SEGMENTS.get_or_build(of, k, || self.build(k))?;
        self.segments.push(s);
        Ok(s)
    }

    fn build(&mut self, k: i64) -> Result<Segment, FluidError> {
        let lo = (k as f64 * WIDTH).max(self.p_min.ln());
        let hi = ((k + 1) as f64 * WIDTH).min(self.p_top.ln());
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let n = NODES as f64;
        let mut f = [[0.0; NODES]; SERIES];
        for j in 0..NODES {
            let x = (std::f64::consts::PI * (j as f64 + 0.5) / n).cos();
            let [l, v] = self.flash((mid + half * x).exp())?;
            for (o, side) in [(0, l), (4, v)] {
                f[o][j] = side.rho.ln();
                f[o + 1][j] = side.h;
                f[o + 2][j] = side.s;
                f[o + 3][j] = side.t;
            }
        }
        let mut c = [[0.0; NODES]; SERIES];
        let mut d = [[0.0; NODES]; SERIES];
        for j in 0..SERIES {
            c[j] = chebyshev(&f[j]);
            d[j] = derivative(&c[j]);
        }
        Ok(Segment { k, lo, hi, c, d })
    }
}

/// The Chebyshev coefficients of the derivative of `sum c_m T_m(x)`:
/// `d_{m-1} = d_{m+1} + 2 m c_m` from the top, `d_0` halved.
fn derivative<const N: usize>(c: &[f64; N]) -> [f64; N] {
    let mut d = [0.0; N];
    for m in (1..N).rev() {
        let above = if m + 1 < N { d[m + 1] } else { 0.0 };
        d[m - 1] = above + 2.0 * m as f64 * c[m];
    }
    d[0] *= 0.5;
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_derivative_series_differentiates() {
        // x^3 = (3 T_1 + T_3)/4: 3 x^2 = 3 (T_0 + T_2)/2 ... at x = 0.3.
        let mut c = [0.0; NODES];
        c[1] = 0.75;
        c[3] = 0.25;
        let d = derivative(&c);
        assert!((clenshaw(&d, 0.3) - 3.0 * 0.09).abs() < 1e-15);
    }

    /// The interpolated curve against CoolProp's flashes, and its slopes
    /// against central differences of them.
    fn check(fluid: &str, p_lo: f64, p_hi: f64) -> (f64, f64) {
        let s = State::new(fluid, "HEOS").expect("fluid");
        let mut curve = SaturationCurve::new(&s, true).expect("curve");
        let (mut worst, mut worst_slope) = (0.0f64, 0.0f64);
        for i in 0..40 {
            let p = p_lo * (p_hi / p_lo).powf(i as f64 / 39.0);
            let sat = curve.at(p).expect("flash").expect("in range");
            let [l, v] = curve.flash(p).expect("flash");
            let h = 1e-4 * p;
            let [l1, v1] = curve.flash(p + h).expect("flash");
            let [l0, v0] = curve.flash(p - h).expect("flash");
            for (a, b, a1, a0, d) in [
                (sat.liquid, l, l1, l0, sat.d_liquid),
                (sat.vapour, v, v1, v0, sat.d_vapour),
            ] {
                let rel = |x: f64, y: f64, scale: f64| ((x - y) / scale).abs();
                worst = worst
                    .max(rel(a.rho, b.rho, b.rho))
                    .max(rel(a.h, b.h, b.h.abs().max(1e5)))
                    .max(rel(a.s, b.s, b.s.abs().max(1e3)))
                    .max(rel(a.t, b.t, b.t));
                let fd = (a1.t - a0.t) / (2.0 * h);
                worst_slope = worst_slope.max(rel(d.t, fd, fd.abs()));
                let fd = (a1.rho - a0.rho) / (2.0 * h);
                worst_slope = worst_slope.max(rel(d.rho, fd, fd.abs()));
            }
        }
        (worst, worst_slope)
    }

    #[test]
    fn the_interpolated_saturation_is_coolprops() {
        // R404A (a pseudo-pure blend) from near its 200 K limit to 10 bar,
        // R134a (pure) from 0.3 to 10 bar.
        let (v, d) = check("R404A", 0.3e5, 10e5);
        // Measured 3.7e-14 and 2.8e-9 (R134a: 7.7e-15, 2.5e-9; the
        // slopes' figure is the differences' own error, h^2).
        assert!(v < 1e-12 && d < 1e-6, "R404A: {v:e} {d:e}");
        let (v, d) = check("R134a", 0.3e5, 10e5);
        assert!(v < 1e-12 && d < 1e-6, "R134a: {v:e} {d:e}");
    }

    #[test]
    fn the_mixtures_derivatives_are_its_states() {
        // (dP/drho)_u and (dP/du)_rho against differences of the mixture's
        // P(rho, u), found by bisection on P at fixed rho.
        for fluid in ["R134a", "R404A"] {
            let s = State::new(fluid, "HEOS").expect("fluid");
            let mut curve = SaturationCurve::new(&s, true).expect("curve");
            let sat = curve.at(0.5e5).expect("flash").expect("range");
            let rho = 1.0 / (0.05 / sat.liquid.rho + 0.95 / sat.vapour.rho);
            let m = sat.mixture(rho);
            assert!((m.x - 0.95).abs() < 1e-12, "{}", m.x);
            let mut p_of = |rho: f64, u: f64| -> f64 {
                let (mut lo, mut hi) = (0.4e5, 0.6e5);
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    let g = curve.at(mid).unwrap().unwrap().mixture(rho);
                    if g.u < u {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                0.5 * (lo + hi)
            };
            let (dr, du) = (1e-5 * rho, 1e-5 * m.u.abs());
            let fd_rho = (p_of(rho + dr, m.u) - p_of(rho - dr, m.u)) / (2.0 * dr);
            let fd_u = (p_of(rho, m.u + du) - p_of(rho, m.u - du)) / (2.0 * du);
            assert!(
                (fd_rho / m.dp_drho_u - 1.0).abs() < 1e-5,
                "{fluid}: {fd_rho} {}",
                m.dp_drho_u
            );
            assert!(
                (fd_u / m.dp_du_rho - 1.0).abs() < 1e-5,
                "{fluid}: {fd_u} {}",
                m.dp_du_rho
            );
            // A pure fluid's mixture: (dP/drho)_T = 0, dP/dT the curve's.
            if fluid == "R134a" {
                assert!(m.dp_drho.abs() < 1e-9 * m.dp_dt, "{}", m.dp_drho);
                let clapeyron = 1.0 / sat.d_vapour.t;
                assert!((m.dp_dt / clapeyron - 1.0).abs() < 1e-9);
            }
        }
    }
}
