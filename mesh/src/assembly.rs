//! Global assembly of the P1 Reynolds operator on a radial mesh.
//!
//! In one dimension the P1 stiffness is tridiagonal; it is stored as its
//! diagonal and first super-diagonal, the form both faer's sparse Cholesky
//! (through the solver crate) and a Thomas sweep consume.

use crate::element::{stiffness_entry, weighted_shape_integrals};
use crate::RadialMesh;

/// A symmetric tridiagonal matrix over all `N + 1` mesh nodes:
/// `A[i][i] = diag[i]`, `A[i][i+1] = A[i+1][i] = upper[i]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Tridiagonal {
    pub diag: Vec<f64>,
    pub upper: Vec<f64>,
}

impl Tridiagonal {
    /// The zero matrix of order `n`.
    pub fn zeros(n: usize) -> Self {
        Self {
            diag: vec![0.0; n],
            upper: vec![0.0; n.saturating_sub(1)],
        }
    }

    /// Order of the matrix.
    pub fn order(&self) -> usize {
        self.diag.len()
    }

    /// `(A x)_i`.
    pub fn row_times(&self, i: usize, x: &[f64]) -> f64 {
        let mut s = self.diag[i] * x[i];
        if i > 0 {
            s += self.upper[i - 1] * x[i - 1];
        }
        if i + 1 < self.diag.len() {
            s += self.upper[i] * x[i + 1];
        }
        s
    }
}

/// Assembles `K_ij = integral r k(r) phi_i' phi_j' dr` into `out`, where
/// `weighted_coefficient(e, a, b)` returns `integral_a^b r k(r) dr` over
/// element `e = [a, b]` (exactly: the caller knows its coefficient).
/// `out` is overwritten; it must have order `N + 1`. No allocation.
pub fn assemble_stiffness_into(
    mesh: &RadialMesh,
    out: &mut Tridiagonal,
    mut weighted_coefficient: impl FnMut(usize, f64, f64) -> f64,
) {
    let n = mesh.elements();
    debug_assert_eq!(out.order(), n + 1);
    out.diag.iter_mut().for_each(|d| *d = 0.0);
    for e in 0..n {
        let (a, b) = mesh.element(e);
        let k = stiffness_entry(a, b, weighted_coefficient(e, a, b));
        out.diag[e] += k;
        out.diag[e + 1] += k;
        out.upper[e] = -k;
    }
}

/// Allocating convenience form of [`assemble_stiffness_into`].
pub fn assemble_stiffness(
    mesh: &RadialMesh,
    weighted_coefficient: impl FnMut(usize, f64, f64) -> f64,
) -> Tridiagonal {
    let mut out = Tridiagonal::zeros(mesh.elements() + 1);
    assemble_stiffness_into(mesh, &mut out, weighted_coefficient);
    out
}

/// `w_i = integral_{R_i}^{R_o} r phi_i dr` at every node, m^2.
///
/// It is the load of a unit uniform `dh/dt`, the lumped `r`-weighted mass,
/// and the weight that integrates a P1 field exactly:
/// `integral r p_h dr = sum_i w_i p_i`.
pub fn weighted_load(mesh: &RadialMesh) -> Vec<f64> {
    let mut w = vec![0.0; mesh.elements() + 1];
    for e in 0..mesh.elements() {
        let (a, b) = mesh.element(e);
        let (wa, wb) = weighted_shape_integrals(a, b);
        w[e] += wa;
        w[e + 1] += wb;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stiffness_rows_sum_to_zero_and_load_integrates_r() {
        let m = RadialMesh::graded(1.0, 3.0, 7, 2.0).unwrap();
        let k = assemble_stiffness(&m, |_, a, b| (b * b - a * a) / 2.0);
        let ones = vec![1.0; 8];
        for i in 0..8 {
            assert!(k.row_times(i, &ones).abs() < 1e-13);
        }
        let w = weighted_load(&m);
        let total: f64 = w.iter().sum();
        assert!((total - 4.0).abs() < 1e-14); // integral_1^3 r dr
                                              // a linear field r is integrated exactly: integral_1^3 r^2 dr = 26/3
        let lin: f64 = w.iter().zip(m.nodes()).map(|(w, r)| w * r).sum();
        assert!((lin - 26.0 / 3.0).abs() < 1e-13);
    }
}
