//! The fluid's saturation densities against temperature, interpolated, to
//! tell a state inside the two-phase dome (docs/model.md, real
//! refrigerants): CoolProp's phase of a `(rho, T)` state can call a state
//! single-phase that lies inside the dome of its own `(T, Q)` saturation
//! (1.7 K inside for the pseudo-pure R404A), so a state is also checked
//! against the saturated vapour's and liquid's densities at its
//! temperature.
//!
//! `ln rho_v(T)` and `ln rho_l(T)` are interpolated on segments of
//! [`WIDTH`] K at [`NODES`] Chebyshev points from CoolProp's `(T, Q)`
//! flashes, built when first asked for and shared by every run of the
//! process (a segment is a property of the fluid and backend: a study
//! builds each once); the segment that holds the critical point, where
//! the densities meet with an infinite slope, is not interpolated: there
//! the flashes answer directly.

use std::collections::HashMap;
use std::sync::{OnceLock, RwLock};

use stiction_fluid::{FluidError, Input, Output, State};

/// Width of a segment, K.
pub const WIDTH: f64 = 5.0;
/// Chebyshev points per segment.
pub const NODES: usize = 12;

/// A process's interpolation segments of one kind, by fluid, backend and
/// index: a segment is a property of the fluid and backend, built once and
/// shared by every run of the process (a study builds each once).
pub(crate) struct SegmentCache<S: 'static>(OnceLock<RwLock<HashMap<SegmentKey, S>>>);

/// A segment's fluid, backend and index.
type SegmentKey = (String, String, i64);

impl<S: Copy> SegmentCache<S> {
    pub(crate) const fn new() -> Self {
        Self(OnceLock::new())
    }

    /// Segment `k` of the fluid and backend `of` (a state's), built by
    /// `build` if this process has none yet.
    pub(crate) fn get_or_build<E>(
        &self,
        of: (String, String),
        k: i64,
        build: impl FnOnce() -> Result<S, E>,
    ) -> Result<S, E> {
        let map = self.0.get_or_init(Default::default);
        let key = (of.0, of.1, k);
        let known = map
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .get(&key)
            .copied();
        if let Some(s) = known {
            return Ok(s);
        }
        let s = build()?;
        map.write()
            .unwrap_or_else(|e| e.into_inner())
            .insert(key, s);
        Ok(s)
    }
}

/// The saturation densities' segments built in this process.
static SEGMENTS: SegmentCache<Segment> = SegmentCache::new();

/// One segment `[k W, (k + 1) W]` K: the coefficients of `ln rho_v` and
/// `ln rho_l`.
#[derive(Debug, Clone, Copy)]
struct Segment {
    k: i64,
    vapour: [f64; NODES],
    liquid: [f64; NODES],
}

/// The saturation densities of one fluid.
#[derive(Debug)]
pub struct DewLine {
    state: State,
    t_triple: f64,
    t_critical: f64,
    rho_critical: f64,
    segments: Vec<Segment>,
}

impl DewLine {
    /// The saturation curve of `state`'s fluid (a state of its own).
    pub fn new(state: &State) -> Result<Self, FluidError> {
        let state = state.try_clone()?;
        Ok(Self {
            t_triple: state.get(Output::TTriple)?,
            t_critical: state.get(Output::TCritical)?,
            rho_critical: state.get(Output::RhoCritical)?,
            state,
            segments: Vec::new(),
        })
    }

    /// Whether `t` is below the fluid's triple point (no gas state to
    /// speak of: the model refuses it as it refuses the dome).
    pub fn below_triple(&self, t: f64) -> bool {
        t < self.t_triple
    }

    /// `(rho_v, rho_l)` at `t` from CoolProp's flashes.
    fn flash(&mut self, t: f64) -> Result<(f64, f64), FluidError> {
        self.state.update(Input::QT, 1.0, t)?;
        let v = self.state.get(Output::Dmass)?;
        self.state.update(Input::QT, 0.0, t)?;
        Ok((v, self.state.get(Output::Dmass)?))
    }

    /// Whether `(rho, t)` lies strictly inside the dome: `t` below the
    /// critical temperature and `rho` between the saturated vapour's and
    /// liquid's densities. Below the triple point there is no dome to be
    /// in (CoolProp refuses those states itself).
    pub fn inside(&mut self, rho: f64, t: f64) -> Result<bool, FluidError> {
        if !(t >= self.t_triple && t < self.t_critical) {
            return Ok(false);
        }
        let (rho_v, rho_l) = self.densities(t)?;
        Ok(rho > rho_v && rho < rho_l)
    }

    /// The saturated vapour's density at `t`, kg/m^3: the dew line's
    /// density (the critical density at and above the critical
    /// temperature, the triple point's below it).
    pub fn vapour_density(&mut self, t: f64) -> Result<f64, FluidError> {
        if t >= self.t_critical {
            return Ok(self.rho_critical);
        }
        Ok(self.densities(t.max(self.t_triple))?.0)
    }

    /// `(rho_v, rho_l)` at `t`, triple point to critical point: the
    /// segment's interpolants, or the flashes on the critical point's.
    fn densities(&mut self, t: f64) -> Result<(f64, f64), FluidError> {
        let k = (t / WIDTH).floor() as i64;
        if ((k + 1) as f64) * WIDTH >= self.t_critical {
            return self.flash(t);
        }
        let seg = match self.segments.iter().find(|s| s.k == k) {
            Some(s) => *s,
            None => {
                let s = self.shared_segment(k)?;
                self.segments.push(s);
                s
            }
        };
        let x = (t - (k as f64 + 0.5) * WIDTH) / (0.5 * WIDTH);
        Ok((
            clenshaw(&seg.vapour, x).exp(),
            clenshaw(&seg.liquid, x).exp(),
        ))
    }

    /// Segment `k` from the process's segments, built there if new.
    fn shared_segment(&mut self, k: i64) -> Result<Segment, FluidError> {
        let of = (self.state.fluid().into(), self.state.backend().into());
        SEGMENTS.get_or_build(of, k, || self.build(k))
    }

    fn build(&mut self, k: i64) -> Result<Segment, FluidError> {
        let (mid, half) = ((k as f64 + 0.5) * WIDTH, 0.5 * WIDTH);
        let n = NODES as f64;
        let (mut fv, mut fl) = ([0.0; NODES], [0.0; NODES]);
        for j in 0..NODES {
            let x = (std::f64::consts::PI * (j as f64 + 0.5) / n).cos();
            // The triple point's segment: nodes below it are clamped to it.
            let t = (mid + half * x).max(self.t_triple);
            let (v, l) = self.flash(t)?;
            fv[j] = v.ln();
            fl[j] = l.ln();
        }
        Ok(Segment {
            k,
            vapour: chebyshev(&fv),
            liquid: chebyshev(&fl),
        })
    }
}

/// The Chebyshev coefficients of values at the points `cos(pi (j +
/// 1/2)/n)`: `c_m = (2/n) sum_j f_j cos(pi m (j + 1/2)/n)`, `c_0` halved.
pub(crate) fn chebyshev<const N: usize>(f: &[f64; N]) -> [f64; N] {
    let n = N as f64;
    let mut c = [0.0; N];
    for (m, cm) in c.iter_mut().enumerate() {
        let sum: f64 = f
            .iter()
            .enumerate()
            .map(|(j, fj)| fj * (std::f64::consts::PI * m as f64 * (j as f64 + 0.5) / n).cos())
            .sum();
        *cm = 2.0 / n * sum;
    }
    c[0] *= 0.5;
    c
}

/// `sum_m c_m T_m(x)` by Clenshaw's recurrence.
pub(crate) fn clenshaw(c: &[f64], x: f64) -> f64 {
    let (mut b1, mut b2) = (0.0, 0.0);
    for &cm in c.iter().skip(1).rev() {
        let b0 = 2.0 * x * b1 - b2 + cm;
        b2 = b1;
        b1 = b0;
    }
    c[0] + x * b1 - b2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interpolated_dew_line_is_coolprops() {
        let s = State::new("R404A", "HEOS").expect("R404A");
        let mut d = DewLine::new(&s).expect("saturation");
        let mut worst: f64 = 0.0;
        for i in 0..60 {
            let t = 210.0 + 1.37 * i as f64;
            let (v, l) = d.flash(t).expect("flash");
            // Just outside and just inside each side of the dome.
            assert!(!d.inside(v * (1.0 - 1e-6), t).unwrap(), "{t}");
            assert!(d.inside(v * (1.0 + 1e-6), t).unwrap(), "{t}");
            assert!(d.inside(l * (1.0 - 1e-6), t).unwrap(), "{t}");
            assert!(!d.inside(l * (1.0 + 1e-6), t).unwrap(), "{t}");
            let k = (t / WIDTH).floor() as i64;
            if let Some(seg) = d.segments.iter().find(|g| g.k == k) {
                let x = (t - (k as f64 + 0.5) * WIDTH) / (0.5 * WIDTH);
                worst = worst.max((clenshaw(&seg.vapour, x).exp() / v - 1.0).abs());
            }
        }
        // Measured 6e-15.
        assert!(worst < 1e-12, "{worst:e}");
        assert!(!d.inside(10.0, 400.0).unwrap(), "above the critical point");
    }
}
