//! The Reynolds assembly: the discrete operator of docs/model.md, the film.
//!
//! Weak form of `dh/dt = (1/r) d/dr (r h^3/(12 mu) dp/dr)`: for every test
//! function `v` vanishing at both rims,
//! `integral r k(r) p' v' dr + integral r (dh/dt) v dr = 0`, `k = h^3/(12 mu)`,
//! i.e. `K p + b = 0` at the free nodes.
//!
//! Every integral is exact. Breakpoints of the seat profile are mesh nodes
//! ([`RadialMesh::piecewise`]), so on each element `s(r)` is linear and the
//! integrands are polynomials: `r k(r) N_i' N_j'` has degree at most
//! 1 + 3 + 2 = 6, `r N_i` degree 3; the 4-point Gauss rule (exact to degree 7)
//! integrates all of them exactly. Expanding `(h_v + s)^3` in powers of `h_v`,
//! every stiffness entry is `sum_k C(3,k) h_v^(3-k) M_k` with gap-independent
//! moments `M_k = sum_q w_q r_q s_q^k N_i'(t_q) N_j'(t_q) / L^2`, stored once
//! per mesh; a new gap costs four multiply-adds per entry.
//!
//! P2 elements carry a midpoint unknown that couples only inside its
//! element. It is condensed out (static condensation), so the global system
//! is tridiagonal on the vertices for both orders and the same Cholesky
//! serves; the midpoints are recovered element by element afterwards.

use stiction_mesh::element::{
    p2_shape_derivative, p2_weighted_shape_integrals, weighted_shape_integrals,
};
use stiction_mesh::quadrature::GaussLegendre;
use stiction_mesh::{ElementOrder, RadialMesh, Tridiagonal};

use crate::Seat;

/// Gauss points per element (exact to degree 7).
const QP: usize = 4;

/// Gap-dependent part of the discrete operator, owned by the caller and
/// refilled by [`ReynoldsOperator::assemble_into`] without allocation.
#[derive(Debug, Clone)]
pub struct Assembled {
    /// Stiffness on the vertices (condensed for P2), all `N + 1` of them.
    pub vertex: Tridiagonal,
    /// Load of a unit `dh/dt` on the vertices (condensed for P2), m^2.
    pub vertex_load: Vec<f64>,
    /// P2 only, per element: `(K_mm, K_ma, K_mb)` of the midpoint row.
    midpoint_rows: Vec<[f64; 3]>,
    /// Gap of this assembly.
    pub gap: f64,
}

/// The discrete Reynolds operator on one mesh: geometry and quadrature data
/// that do not change with the gap.
#[derive(Debug, Clone)]
pub struct ReynoldsOperator {
    order: ElementOrder,
    mesh: RadialMesh,
    inv_12mu: f64,
    /// Per element: the moments `M_k`, k = 0..=3, of each stiffness entry;
    /// P1 uses entry 0 (`integral r s^k dr / L^2`), P2 the six pairs
    /// `(a,a), (a,b), (a,m), (b,b), (b,m), (m,m)`.
    moments: Vec<[[f64; 4]; 6]>,
    /// Exact `integral r N_i dr` per element, `[a, b, midpoint]` (midpoint 0 for P1).
    shape_weights: Vec<[f64; 3]>,
    /// `integral r phi_i s dr` at every vertex (P1 hats), m^3.
    seat_volume: Vec<f64>,
    /// Radii of all nodes in order (vertices, and midpoints between them for P2).
    radii: Vec<f64>,
}

impl ReynoldsOperator {
    /// Precomputes the quadrature data for `seat` on `mesh`, whose nodes must
    /// include the seat's breakpoints.
    pub fn new(
        mesh: RadialMesh,
        seat: Seat,
        r_inner: f64,
        viscosity: f64,
        order: ElementOrder,
    ) -> Self {
        let rule = GaussLegendre::new(QP);
        let reference: Vec<(f64, f64)> = rule.points(0.0, 1.0).collect();
        let n = mesh.elements();
        let mut moments = Vec::with_capacity(n);
        let mut shape_weights = Vec::with_capacity(n);
        let mut radii = Vec::with_capacity(if order == ElementOrder::Quadratic {
            2 * n + 1
        } else {
            n + 1
        });
        radii.push(mesh.r_inner());
        let mut seat_volume = vec![0.0; n + 1];
        for e in 0..n {
            let (a, b) = mesh.element(e);
            let inv_l2 = 1.0 / ((b - a) * (b - a));
            let mut me = [[0.0; 4]; 6];
            for &(t, w) in &reference {
                let r = a + t * (b - a);
                let s = seat.offset(r_inner, r);
                let wr = w * (b - a) * r * inv_l2;
                let d = match order {
                    ElementOrder::Linear => [1.0, 0.0, 0.0],
                    ElementOrder::Quadratic => p2_shape_derivative(t),
                };
                let pairs = [
                    d[0] * d[0],
                    d[0] * d[1],
                    d[0] * d[2],
                    d[1] * d[1],
                    d[1] * d[2],
                    d[2] * d[2],
                ];
                let mut sk = 1.0;
                for k in 0..4 {
                    for (m, pij) in me.iter_mut().zip(&pairs) {
                        m[k] += wr * sk * pij;
                    }
                    sk *= s;
                }
            }
            moments.push(me);
            // P1 hats phi_a = 1 - t, phi_b = t against r s(r): degree 3, exact.
            for &(t, w) in &reference {
                let r = a + t * (b - a);
                let wrs = w * (b - a) * r * seat.offset(r_inner, r);
                seat_volume[e] += wrs * (1.0 - t);
                seat_volume[e + 1] += wrs * t;
            }
            shape_weights.push(match order {
                ElementOrder::Linear => {
                    let (wa, wb) = weighted_shape_integrals(a, b);
                    [wa, wb, 0.0]
                }
                ElementOrder::Quadratic => p2_weighted_shape_integrals(a, b),
            });
            if order == ElementOrder::Quadratic {
                radii.push(0.5 * (a + b));
            }
            radii.push(b);
        }
        Self {
            order,
            mesh,
            inv_12mu: 1.0 / (12.0 * viscosity),
            moments,
            shape_weights,
            seat_volume,
            radii,
        }
    }

    /// Lumped film volume per vertex over `2 pi`, `V_i = integral r phi_i h dr
    /// = h_v w_i + integral r phi_i s dr` (P1 hats `phi_i`), m^3 / rad: the
    /// `M_i h_i` of docs/model.md, cavitation, exact for any seat profile.
    pub fn nodal_volume(&self, gap: f64, out: &mut [f64]) {
        let n = self.mesh.elements();
        out[..=n].copy_from_slice(&self.seat_volume);
        for (e, w) in self.shape_weights.iter().enumerate() {
            let (wa, wb) = match self.order {
                ElementOrder::Linear => (w[0], w[1]),
                ElementOrder::Quadratic => {
                    let (a, b) = self.mesh.element(e);
                    weighted_shape_integrals(a, b)
                }
            };
            out[e] += gap * wa;
            out[e + 1] += gap * wb;
        }
    }

    /// The element order.
    pub fn order(&self) -> ElementOrder {
        self.order
    }

    /// The mesh (vertices).
    pub fn mesh(&self) -> &RadialMesh {
        &self.mesh
    }

    /// Radii of every pressure value a solve returns, m.
    pub fn radii(&self) -> &[f64] {
        &self.radii
    }

    /// An empty workspace for [`assemble_into`](Self::assemble_into).
    pub fn workspace(&self) -> Assembled {
        let n = self.mesh.elements();
        Assembled {
            vertex: Tridiagonal::zeros(n + 1),
            vertex_load: vec![0.0; n + 1],
            midpoint_rows: vec![
                [0.0; 3];
                if self.order == ElementOrder::Quadratic {
                    n
                } else {
                    0
                }
            ],
            gap: f64::NAN,
        }
    }

    /// Assembles the operator at valve gap `gap` (h = gap + s(r)).
    pub fn assemble_into(&self, gap: f64, out: &mut Assembled) {
        out.vertex.diag.fill(0.0);
        out.vertex_load.fill(0.0);
        out.gap = gap;
        // (h_v + s)^3 / (12 mu) = sum_k c_k s^k
        let c = [
            gap * gap * gap * self.inv_12mu,
            3.0 * gap * gap * self.inv_12mu,
            3.0 * gap * self.inv_12mu,
            self.inv_12mu,
        ];
        let entry = |m: &[f64; 4]| c[0] * m[0] + c[1] * m[1] + c[2] * m[2] + c[3] * m[3];
        for (e, m) in self.moments.iter().enumerate() {
            let w = &self.shape_weights[e];
            let (kaa, kab, kbb, load_a, load_b) = match self.order {
                ElementOrder::Linear => {
                    let k = entry(&m[0]);
                    (k, -k, k, w[0], w[1])
                }
                ElementOrder::Quadratic => {
                    let (kaa, kab, kam) = (entry(&m[0]), entry(&m[1]), entry(&m[2]));
                    let (kbb, kbm, kmm) = (entry(&m[3]), entry(&m[4]), entry(&m[5]));
                    out.midpoint_rows[e] = [kmm, kam, kbm];
                    // Schur complement on the vertices; load condensed alike.
                    (
                        kaa - kam * kam / kmm,
                        kab - kam * kbm / kmm,
                        kbb - kbm * kbm / kmm,
                        w[0] - kam * w[2] / kmm,
                        w[1] - kbm * w[2] / kmm,
                    )
                }
            };
            out.vertex.diag[e] += kaa;
            out.vertex.diag[e + 1] += kbb;
            out.vertex.upper[e] = kab;
            out.vertex_load[e] += load_a;
            out.vertex_load[e + 1] += load_b;
        }
    }

    /// Expands vertex values `u` (length `N + 1`) of a solution with load
    /// `load_scale * b` (unit-`hdot` load times `hdot`) into all node values
    /// `out` (length `radii().len()`), recovering P2 midpoints from
    /// `K_mm u_m + K_ma u_a + K_mb u_b + load_scale b_m = 0`.
    pub fn expand(&self, asm: &Assembled, u: &[f64], load_scale: f64, out: &mut [f64]) {
        match self.order {
            ElementOrder::Linear => out.copy_from_slice(u),
            ElementOrder::Quadratic => {
                for (e, row) in asm.midpoint_rows.iter().enumerate() {
                    let [kmm, kam, kbm] = *row;
                    let bm = self.shape_weights[e][2];
                    out[2 * e] = u[e];
                    out[2 * e + 1] = -(load_scale * bm + kam * u[e] + kbm * u[e + 1]) / kmm;
                }
                let n = self.mesh.elements();
                out[2 * n] = u[n];
            }
        }
    }

    /// `integral_{R_i}^{R_o} r p_h dr` of a field given at all nodes, exact.
    pub fn integrate_r(&self, values: &[f64]) -> f64 {
        self.integrate_r_shifted(values, 0.0)
    }

    /// `integral r (p_h - shift) dr`, without the cancellation of
    /// subtracting `shift integral r dr` afterwards.
    pub fn integrate_r_shifted(&self, values: &[f64], shift: f64) -> f64 {
        let v = |i: usize| values[i] - shift;
        let mut sum = 0.0;
        for (e, w) in self.shape_weights.iter().enumerate() {
            sum += match self.order {
                ElementOrder::Linear => w[0] * v(e) + w[1] * v(e + 1),
                ElementOrder::Quadratic => {
                    w[0] * v(2 * e) + w[1] * v(2 * e + 2) + w[2] * v(2 * e + 1)
                }
            };
        }
        sum
    }

    /// Minimum of the finite-element field over the land and its radius:
    /// nodal values, and for P2 the interior vertex of each element's parabola.
    pub fn minimum(&self, values: &[f64]) -> (f64, f64) {
        let mut best = (f64::INFINITY, self.radii[0]);
        for (v, r) in values.iter().zip(&self.radii) {
            if *v < best.0 {
                best = (*v, *r);
            }
        }
        if self.order == ElementOrder::Quadratic {
            for e in 0..self.mesh.elements() {
                let (pa, pm, pb) = (values[2 * e], values[2 * e + 1], values[2 * e + 2]);
                let curv = pa - 2.0 * pm + pb;
                if curv > 0.0 {
                    let t = (3.0 * pa - 4.0 * pm + pb) / (4.0 * curv);
                    if t > 0.0 && t < 1.0 {
                        let v = pa * (1.0 - t) * (1.0 - 2.0 * t)
                            + pb * t * (2.0 * t - 1.0)
                            + pm * 4.0 * t * (1.0 - t);
                        if v < best.0 {
                            let (a, b) = self.mesh.element(e);
                            best = (v, a + t * (b - a));
                        }
                    }
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p2_condensed_stiffness_annihilates_constants_and_is_exact_for_quadratics() {
        // A field p = r^2 lies in P2; with a constant coefficient the weak
        // residual of -(r k p')' = f must vanish for f = -(1/r)(r k 2r)' = -4k.
        let mesh = RadialMesh::uniform(1.0, 2.0, 5).unwrap();
        let op = ReynoldsOperator::new(mesh, Seat::Flat, 1.0, 1.0 / 12.0, ElementOrder::Quadratic);
        let mut asm = op.workspace();
        op.assemble_into(1.0, &mut asm); // k = h^3/(12 mu) = 1
        let ones = vec![1.0; 6];
        for i in 0..6 {
            assert!(asm.vertex.row_times(i, &ones).abs() < 1e-12);
        }
        // Unit-hdot load b = integral r v; K p + hdot b = 0 with hdot = -4 gives
        // (1/r)(r p')' = -4 ... choose p = -r^2: (1/r)(r (-2r))' = -4 = hdot.
        let exact = |r: f64| -r * r;
        let nodes = op.mesh().nodes().to_vec();
        let u: Vec<f64> = nodes.iter().map(|&r| exact(r)).collect();
        for i in 1..5 {
            let res = asm.vertex.row_times(i, &u) + -4.0 * asm.vertex_load[i];
            assert!(res.abs() < 1e-12, "vertex {i}: residual {res}");
        }
        let mut all = vec![0.0; op.radii().len()];
        op.expand(&asm, &u, -4.0, &mut all);
        for (r, v) in op.radii().iter().zip(&all) {
            assert!((v - exact(*r)).abs() < 1e-12, "r={r}: {v} vs {}", exact(*r));
        }
        // integral_1^2 r (-r^2) dr = -15/4
        assert!((op.integrate_r(&all) + 3.75).abs() < 1e-13);
    }
}
