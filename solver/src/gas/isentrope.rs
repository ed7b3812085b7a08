//! A closed phase's pressure on its isentrope as a function of the density
//! alone, interpolated (docs/model.md, real refrigerants): the sealed
//! cylinder is asked for `P(M/V(t), s)` at every evaluation of the valve
//! moving on its film, each an iterative CoolProp solve.
//!
//! `ln P` against `ln rho` is split into segments of width [`WIDTH`], each
//! interpolated at [`NODES`] Chebyshev points from exact solves, the
//! segments built when first asked for and kept (the most recent
//! [`KEPT`]). On a segment `[a, b]` of an analytic function the
//! interpolation error falls as `((b - a)/4)^n / n!` times the `n`-th
//! derivative: far below the exact solves' own scatter of about 1e-14
//! (tested against them: 1.8e-14). A segment whose nodes do not all lie in one phase
//! is not built; the exact solve answers there (and names the dome when it
//! is reached).

use crate::gas::dew_line::{chebyshev, clenshaw};
use crate::gas::real::{GasPoint, RealGas};
use crate::SolverError;

/// Width of a segment in `ln rho`.
pub const WIDTH: f64 = 0.05;
/// Chebyshev points per segment.
pub const NODES: usize = 12;
/// Segments kept.
const KEPT: usize = 64;

/// One segment: the isentrope `s`, its index `k` (`ln rho` in `[k W,
/// (k + 1) W]`) and the Chebyshev coefficients of `ln P` on it.
#[derive(Debug, Clone, Copy)]
struct Segment {
    s: f64,
    k: i64,
    c: [f64; NODES],
}

/// The segments built so far.
#[derive(Debug, Default)]
pub struct IsentropeTable {
    segments: Vec<Segment>,
    next: usize,
}

impl IsentropeTable {
    /// `P(rho, s)`, Pa, from the segment holding `rho` (built now if
    /// needed, by exact solves from `guess`, the temperature of a nearby
    /// state); None where a segment cannot be built.
    pub fn pressure(
        &mut self,
        gas: &mut RealGas,
        rho: f64,
        s: f64,
        guess: f64,
    ) -> Result<Option<f64>, SolverError> {
        let x = rho.ln();
        let k = (x / WIDTH).floor() as i64;
        let seg = match self.segments.iter().find(|g| g.k == k && g.s == s) {
            Some(g) => *g,
            None => match build(gas, k, s, guess)? {
                Some(g) => {
                    self.keep(g);
                    g
                }
                None => return Ok(None),
            },
        };
        let (mid, half) = ((k as f64 + 0.5) * WIDTH, 0.5 * WIDTH);
        Ok(Some(clenshaw(&seg.c, (x - mid) / half).exp()))
    }

    fn keep(&mut self, g: Segment) {
        if self.segments.len() < KEPT {
            self.segments.push(g);
        } else {
            self.segments[self.next] = g;
            self.next = (self.next + 1) % KEPT;
        }
    }
}

/// Segment `k` of the isentrope `s` from exact solves at its Chebyshev
/// points (`ln rho_j = mid + half cos(pi (j + 1/2)/n)`), `c_m = (2/n) sum_j
/// ln P_j cos(pi m (j + 1/2)/n)`; None unless its nodes and both ends lie
/// in one phase, the gas or the dome's mixture (the dew line is a kink of
/// the isentrope: no series spans it), or where a state is outside the
/// fluid's range (the exact solve then names it).
fn build(gas: &mut RealGas, k: i64, s: f64, guess: f64) -> Result<Option<Segment>, SolverError> {
    let (mid, half) = ((k as f64 + 0.5) * WIDTH, 0.5 * WIDTH);
    let n = NODES as f64;
    let mut f = [0.0; NODES];
    let mut t = guess;
    let mut phase = None;
    let mut solve = |x: f64, t: &mut f64| -> Result<Option<f64>, SolverError> {
        let point: GasPoint = match gas.on_isentrope((mid + half * x).exp(), s, *t) {
            Ok(p) => p,
            Err(SolverError::TwoPhase { .. } | SolverError::FluidRange { .. }) => return Ok(None),
            Err(e) => return Err(e),
        };
        *t = point.t;
        if *phase.get_or_insert(point.two_phase()) != point.two_phase() {
            return Ok(None);
        }
        Ok(Some(point.p.ln()))
    };
    for (j, fj) in f.iter_mut().enumerate() {
        let x = (std::f64::consts::PI * (j as f64 + 0.5) / n).cos();
        match solve(x, &mut t)? {
            Some(v) => *fj = v,
            None => return Ok(None),
        }
    }
    let mut t_end = t;
    for x in [-1.0, 1.0] {
        if solve(x, &mut t_end)?.is_none() {
            return Ok(None);
        }
    }
    let c = chebyshev(&f);
    Ok(Some(Segment { s, k, c }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interpolated_isentrope_is_the_exact_one() {
        let mut gas = RealGas::new("R404A", "HEOS").expect("R404A");
        let d = gas.at_p_t(2e5, 253.0).expect("suction");
        let top = gas.at_p_s(5e5, d.s).expect("discharge");
        let mut table = IsentropeTable::default();
        let mut worst: f64 = 0.0;
        // From the discharge state down past the suction density.
        for i in 0..200 {
            let rho = top.rho * (1.0 - 0.004 * i as f64);
            let p = table
                .pressure(&mut gas, rho, d.s, top.t)
                .expect("a state")
                .expect("one phase");
            let exact = gas.on_isentrope(rho, d.s, top.t).expect("a state");
            worst = worst.max((p / exact.p - 1.0).abs());
        }
        // Measured 1.8e-14: the exact solves' own scatter (Newton ends
        // within about 1e-14 of T, up to 6e-14 of P with dlnP/dlnT ~ 6).
        assert!(worst < 5e-14, "{worst:e}");
        assert_eq!(
            clenshaw(&[1.0, 2.0, 3.0], 0.5),
            1.0 + 2.0 * 0.5 + 3.0 * (2.0 * 0.25 - 1.0)
        );
    }
}
