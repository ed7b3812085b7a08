//! Event location on the dense output of an accepted step.
//!
//! An event function `g` is watched for a sign change over the step
//! `[t0, t1]`: from positive to non-positive, or, for events that count
//! either way, also from negative to non-negative. The crossing is found by
//! the Illinois variant of regula falsi on `g(t, u(t))`, with `u` the
//! stepper's interpolant, until the bracket is below the event tolerance;
//! the event time is the bracket's far end (where the event has happened).
//! No step is recomputed. Of several events in one step the earliest wins.

use crate::SolverError;

/// An event found inside a step.
#[derive(Debug, Clone, PartialEq)]
pub struct Hit {
    /// Index of the event function.
    pub which: usize,
    pub t: f64,
}

/// Whether `g` went from `g0` to `g1` in the watched direction; the sign
/// that makes the start positive.
pub fn crossing(g0: f64, g1: f64, either_way: bool) -> Option<f64> {
    if g0 > 0.0 && g1 <= 0.0 {
        Some(1.0)
    } else if either_way && g0 < 0.0 && g1 >= 0.0 {
        Some(-1.0)
    } else {
        None
    }
}

/// The first point of `(t0, t1]` where `sign g <= 0` (to `tol`), given
/// `sign g(t0) > 0 >= sign g(t1)`: Illinois regula falsi.
pub fn illinois(
    mut g: impl FnMut(f64) -> Result<f64, SolverError>,
    t0: f64,
    t1: f64,
    g0: f64,
    g1: f64,
    sign: f64,
    tol: f64,
) -> Result<f64, SolverError> {
    let (mut lo, mut hi) = (t0, t1);
    let (mut glo, mut ghi) = (sign * g0, sign * g1);
    let mut side = 0;
    for _ in 0..200 {
        if hi - lo <= tol {
            break;
        }
        let mut t = (lo * ghi - hi * glo) / (ghi - glo);
        if !(t > lo && t < hi) {
            t = 0.5 * (lo + hi);
        }
        let v = sign * g(t)?;
        if v > 0.0 {
            lo = t;
            glo = v;
            if side == -1 {
                ghi *= 0.5;
            }
            side = -1;
        } else {
            hi = t;
            ghi = v;
            if side == 1 {
                glo *= 0.5;
            }
            side = 1;
        }
    }
    Ok(hi)
}

/// How an event function is watched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Watch {
    /// Count crossings both ways (else positive to non-positive only).
    pub either_way: bool,
    /// Also look at the step's interior samples. Sampling finds a function
    /// that crosses zero twice inside one step.
    pub sampled: bool,
}

/// The interior samples of a step: times and event values, row-major (all
/// functions of sample `j`, then of `j + 1`; `NaN` for functions that are
/// not sampled). Kept across steps, so that no step allocates.
#[derive(Debug, Clone, Default)]
pub struct Samples {
    pub t: Vec<f64>,
    pub g: Vec<f64>,
}

impl Samples {
    pub fn clear(&mut self) {
        self.t.clear();
        self.g.clear();
    }

    /// Event `k` at sample `j`.
    pub fn value(&self, j: usize, k: usize) -> f64 {
        self.g[j * (self.g.len() / self.t.len().max(1)) + k]
    }
}

/// The earliest event of the step `[t0, t1]`, with event values `g0`, `g1`
/// at its ends and at the interior `samples`; `value(k, t)` evaluates event
/// `k` on the dense output.
///
/// A function that starts on zero (a restart on the event surface, the
/// valve leaving its seat at `z = 0`) has a known root at `t0`: it is
/// watched as `g(t)/(t - t0)`, whose value at `t0` is the slope, so that a
/// hop much shorter than the step is still found.
#[allow(clippy::too_many_arguments)] // the step, its samples and the tolerance
pub fn earliest(
    mut value: impl FnMut(usize, f64) -> Result<f64, SolverError>,
    watch: &[Watch],
    t0: f64,
    t1: f64,
    g0: &[f64],
    g1: &[f64],
    samples: &Samples,
    tol: f64,
) -> Result<Option<Hit>, SolverError> {
    let mut best: Option<Hit> = None;
    for k in 0..g0.len() {
        let w = watch[k];
        let deflate = g0[k] == 0.0;
        let scale = |t: f64, g: f64| if deflate { g / (t - t0) } else { g };
        let mut h = |t: f64| -> Result<f64, SolverError> { Ok(scale(t, value(k, t)?)) };
        let h0 = if deflate {
            h(t0 + 1e-6 * (t1 - t0))?
        } else {
            g0[k]
        };
        let interior = if w.sampled { samples.t.len() } else { 0 };
        let (mut ta, mut ha) = (t0, h0);
        for j in 0..=interior {
            if best.as_ref().is_some_and(|b| b.t <= ta) {
                break;
            }
            let (tb, hb) = if j == interior {
                (t1, scale(t1, g1[k]))
            } else {
                (samples.t[j], scale(samples.t[j], samples.value(j, k)))
            };
            if let Some(sign) = crossing(ha, hb, w.either_way) {
                let t = illinois(&mut h, ta, tb, ha, hb, sign, tol)?;
                if best.as_ref().is_none_or(|b| t < b.t) {
                    best = Some(Hit { which: k, t });
                }
                break;
            }
            (ta, ha) = (tb, hb);
        }
    }
    Ok(best)
}

/// The maximum of `f` given its values `v` at the increasing times `t`:
/// the best sample, refined by golden-section search between its
/// neighbours when it is interior, or between it and its neighbour when it
/// is an end at which `f` still rises into the interval (a peak between the
/// end and the first sample). Returns `(t, f(t))`.
pub fn maximum(f: impl Fn(f64) -> f64, t: &[f64], v: &[f64]) -> (f64, f64) {
    let n = t.len() - 1;
    let mut j = 0;
    for i in 1..=n {
        if v[i] > v[j] {
            j = i;
        }
    }
    let rises_inward = |end: usize, inner: usize| {
        let e = 1e-7 * (t[inner] - t[end]);
        f(t[end] + e) > v[end]
    };
    let (lo, hi) = if j > 0 && j < n {
        (t[j - 1], t[j + 1])
    } else if n == 0 {
        return (t[0], v[0]);
    } else if j == 0 && rises_inward(0, 1) {
        (t[0], t[1])
    } else if j == n && rises_inward(n, n - 1) {
        (t[n - 1], t[n])
    } else {
        return (t[j], v[j]);
    };
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (lo, hi);
    let mut x1 = hi - r * (hi - lo);
    let mut x2 = lo + r * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..80 {
        if hi - lo <= 1e-14 * hi.abs().max(1e-300) {
            break;
        }
        if f1 > f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - r * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + r * (hi - lo);
            f2 = f(x2);
        }
    }
    let (tm, vm) = if f1 > f2 { (x1, f1) } else { (x2, f2) };
    if vm > v[j] {
        (tm, vm)
    } else {
        (t[j], v[j])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn illinois_finds_a_simple_root_to_the_tolerance() {
        let t = illinois(|t| Ok(t.cos()), 0.0, 3.0, 1.0, 3f64.cos(), 1.0, 1e-13).unwrap();
        assert!((t - std::f64::consts::FRAC_PI_2).abs() < 2e-13, "{t}");
        // Upward crossing with the sign flipped.
        let t = illinois(|t| Ok(t - 1.0), 0.0, 3.0, -1.0, 2.0, -1.0, 1e-13).unwrap();
        assert!((t - 1.0).abs() < 2e-13);
    }

    fn samples_of(g: impl Fn(f64) -> f64, t0: f64, t1: f64, n: usize) -> Samples {
        let t: Vec<f64> = (1..=n)
            .map(|j| t0 + (t1 - t0) * j as f64 / (n + 1) as f64)
            .collect();
        let g = t.iter().map(|&t| g(t)).collect();
        Samples { t, g }
    }

    #[test]
    fn earliest_event_wins_and_direction_matters() {
        let g = |k: usize, t: f64| Ok(if k == 0 { 2.0 - t } else { t - 1.0 });
        let w = |either_way| Watch {
            either_way,
            sampled: false,
        };
        let none = Samples::default();
        // Event 1 goes up: counted only when either way.
        let h = earliest(
            g,
            &[w(false), w(false)],
            0.0,
            3.0,
            &[2.0, -1.0],
            &[-1.0, 2.0],
            &none,
            1e-12,
        )
        .unwrap()
        .unwrap();
        assert_eq!(h.which, 0);
        let h = earliest(
            g,
            &[w(false), w(true)],
            0.0,
            3.0,
            &[2.0, -1.0],
            &[-1.0, 2.0],
            &none,
            1e-12,
        )
        .unwrap()
        .unwrap();
        assert_eq!(h.which, 1);
        assert!((h.t - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_double_crossing_is_found_by_sampling() {
        // g = (t - 0.3)(t - 0.6) + 0.01: positive at both ends of [0, 1],
        // negative between 0.32 and 0.58.
        let f = |t: f64| (t - 0.3) * (t - 0.6) - 0.01;
        let g = |_: usize, t: f64| Ok(f(t));
        let (g0, g1) = ([f(0.0)], [f(1.0)]);
        let ends = Watch {
            either_way: false,
            sampled: false,
        };
        assert!(earliest(
            g,
            &[ends],
            0.0,
            1.0,
            &g0,
            &g1,
            &samples_of(f, 0.0, 1.0, 4),
            1e-13
        )
        .unwrap()
        .is_none());
        let sampled = Watch {
            either_way: false,
            sampled: true,
        };
        let h = earliest(
            g,
            &[sampled],
            0.0,
            1.0,
            &g0,
            &g1,
            &samples_of(f, 0.0, 1.0, 4),
            1e-13,
        )
        .unwrap()
        .unwrap();
        let root = 0.45 - (0.0225f64 + 0.01).sqrt();
        assert!((h.t - root).abs() < 1e-12, "{} vs {root}", h.t);
    }

    #[test]
    fn a_hop_shorter_than_the_samples_is_found_by_deflation() {
        // g = t (1e-3 - t): a hop of length 1e-3 off zero in a step of 1.
        let f = |t: f64| t * (1e-3 - t);
        let g = |_: usize, t: f64| Ok(f(t));
        let w = Watch {
            either_way: false,
            sampled: true,
        };
        let h = earliest(
            g,
            &[w],
            0.0,
            1.0,
            &[0.0],
            &[f(1.0)],
            &samples_of(f, 0.0, 1.0, 4),
            1e-15,
        )
        .unwrap()
        .unwrap();
        assert!((h.t - 1e-3).abs() < 1e-14, "{}", h.t);
    }

    #[test]
    fn maximum_refines_an_interior_peak() {
        let f = |t: f64| 1.0 - (t - 0.3137).powi(2);
        let t: Vec<f64> = (0..=4).map(|j| j as f64 / 4.0).collect();
        let v: Vec<f64> = t.iter().map(|&t| f(t)).collect();
        let (tm, vm) = maximum(f, &t, &v);
        assert!(
            (tm - 0.3137).abs() < 1e-7 && (vm - 1.0).abs() < 1e-14,
            "{tm} {vm}"
        );
        let v: Vec<f64> = t.clone();
        assert_eq!(maximum(|t| t, &t, &v).0, 1.0);
        // A peak between the first sample and the start.
        let f = |t: f64| 1.0 - (t - 0.05).powi(2);
        let v: Vec<f64> = t.iter().map(|&t| f(t)).collect();
        let (tm, vm) = maximum(f, &t, &v);
        assert!(
            (tm - 0.05).abs() < 1e-7 && (vm - 1.0).abs() < 1e-14,
            "{tm} {vm}"
        );
    }
}
