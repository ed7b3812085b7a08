//! The annular land `R_i <= r <= R_o`, `0 <= phi < 2 pi` as a structured
//! polar mesh for the 2-D film: `n_r` radial by `n_phi` angular cells, each
//! an exact polar rectangle `[r_0, r_1] x [phi_0, phi_1]` carrying bilinear
//! (Q1) shape functions in `(r, phi)`. The geometry is exact: integrals use
//! the measure `r dr dphi` on the true annulus, not an inscribed polygon
//! (whose area error `O(dphi^2)` a narrow land would amplify).
//!
//! Nodes are numbered ring by ring, `node(i, j) = i n_phi + j` with radial
//! index `i = 0..=n_r` (from the port edge to the rim) and angular index
//! `j = 0..n_phi` (periodic).

use crate::quadrature::GaussLegendre;
use crate::radial::RadialMesh;
use crate::MeshError;

/// A structured polar mesh of the annulus.
#[derive(Debug, Clone, PartialEq)]
pub struct AnnulusMesh {
    radii: Vec<f64>,
    n_phi: usize,
}

/// One point of a cell's quadrature rule: position, weight (including the
/// `r` of the measure) and the four Q1 shape functions with their `r` and
/// `phi` derivatives, corners ordered `(i, j), (i+1, j), (i+1, j+1), (i, j+1)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellPoint {
    pub r: f64,
    pub phi: f64,
    /// Gauss weight times `r`: `integral f dA ~ sum f(point) weight`.
    pub weight: f64,
    pub n: [f64; 4],
    pub dn_dr: [f64; 4],
    pub dn_dphi: [f64; 4],
}

/// Points per direction of the cell rule: 3-point Gauss–Legendre is exact
/// in `r` up to degree 5 (the radial stiffness term `r h^3 N_a' N_b'` of a
/// flat seat has degree 4) and its error in `phi` is `O(dphi^6)`.
pub const RULE_POINTS: usize = 3;

impl AnnulusMesh {
    /// `n_r >= 1` radial cells (graded toward both rims by `grading >= 1`,
    /// as the 1-D mesh) and `n_phi >= 8` angular cells.
    pub fn new(
        r_inner: f64,
        r_outer: f64,
        n_r: usize,
        n_phi: usize,
        grading: f64,
    ) -> Result<Self, MeshError> {
        if n_phi < 8 {
            return Err(MeshError::TooFewAngles(n_phi));
        }
        let radial = RadialMesh::graded(r_inner, r_outer, n_r, grading)?;
        Ok(Self {
            radii: radial.nodes().to_vec(),
            n_phi,
        })
    }

    /// The ring radii `r_0 = R_i < ... < r_{n_r} = R_o`.
    pub fn radii(&self) -> &[f64] {
        &self.radii
    }

    /// Radial cells.
    pub fn n_r(&self) -> usize {
        self.radii.len() - 1
    }

    /// Angular cells (and nodes per ring).
    pub fn n_phi(&self) -> usize {
        self.n_phi
    }

    /// Angular step, rad.
    pub fn dphi(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.n_phi as f64
    }

    /// Nodes in all: `(n_r + 1) n_phi`.
    pub fn nodes(&self) -> usize {
        self.radii.len() * self.n_phi
    }

    /// The node at ring `i`, angle index `j` (taken modulo `n_phi`).
    pub fn node(&self, i: usize, j: usize) -> usize {
        i * self.n_phi + j % self.n_phi
    }

    /// `(r, phi)` of a node.
    pub fn position(&self, node: usize) -> (f64, f64) {
        let (i, j) = (node / self.n_phi, node % self.n_phi);
        (self.radii[i], j as f64 * self.dphi())
    }

    /// The mesh size `max(dr, R_o dphi)`, m.
    pub fn size(&self) -> f64 {
        let dr = self
            .radii
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(0.0, f64::max);
        dr.max(self.radii[self.radii.len() - 1] * self.dphi())
    }

    /// The corner nodes of cell `(i, j)`, `0 <= i < n_r`, `0 <= j < n_phi`.
    pub fn cell_nodes(&self, i: usize, j: usize) -> [usize; 4] {
        [
            self.node(i, j),
            self.node(i + 1, j),
            self.node(i + 1, j + 1),
            self.node(i, j + 1),
        ]
    }

    /// The quadrature points of cell `(i, j)`: the tensor 3 x 3
    /// Gauss–Legendre rule on the polar rectangle.
    pub fn cell_rule(&self, i: usize, j: usize, gauss: &GaussLegendre) -> Vec<CellPoint> {
        let (r0, r1) = (self.radii[i], self.radii[i + 1]);
        let dphi = self.dphi();
        let p0 = j as f64 * dphi;
        let (dr, mut out) = (r1 - r0, Vec::with_capacity(gauss.len() * gauss.len()));
        for (r, wr) in gauss.points(r0, r1) {
            let s = (r - r0) / dr;
            for (phi, wp) in gauss.points(p0, p0 + dphi) {
                let t = (phi - p0) / dphi;
                out.push(CellPoint {
                    r,
                    phi,
                    weight: wr * wp * r,
                    n: [(1.0 - s) * (1.0 - t), s * (1.0 - t), s * t, (1.0 - s) * t],
                    dn_dr: [-(1.0 - t) / dr, (1.0 - t) / dr, t / dr, -t / dr],
                    dn_dphi: [-(1.0 - s) / dphi, -s / dphi, s / dphi, (1.0 - s) / dphi],
                });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_integrates_the_exact_annulus() {
        let m = AnnulusMesh::new(7e-3, 8.4e-3, 3, 8, 1.0).unwrap();
        assert_eq!(m.n_r(), 3);
        let g = GaussLegendre::new(RULE_POINTS);
        let (mut area, mut x2, mut ones) = (0.0, 0.0, 0.0);
        for i in 0..m.n_r() {
            for j in 0..m.n_phi() {
                for p in m.cell_rule(i, j, &g) {
                    area += p.weight;
                    x2 += p.weight * (p.r * p.phi.cos()).powi(2);
                    ones += p.weight * p.n.iter().sum::<f64>();
                }
            }
        }
        let exact = std::f64::consts::PI * (8.4e-3f64.powi(2) - 7e-3f64.powi(2));
        // Eight angular cells only, and still the true annulus (a polygon of
        // eight sides would miss 10 % of the area).
        assert!((area / exact - 1.0).abs() < 1e-14, "{area} vs {exact}");
        assert!((ones / exact - 1.0).abs() < 1e-14);
        let exact_x2 = std::f64::consts::PI * (8.4e-3f64.powi(4) - 7e-3f64.powi(4)) / 4.0;
        assert!((x2 / exact_x2 - 1.0).abs() < 1e-6, "{x2} vs {exact_x2}");
    }

    #[test]
    fn nodes_wrap_around_and_bad_meshes_are_refused() {
        let m = AnnulusMesh::new(1.0, 2.0, 4, 16, 1.0).unwrap();
        assert_eq!(m.nodes(), 5 * 16);
        assert_eq!(m.cell_nodes(0, 15), [15, 31, 16, 0]);
        assert!(AnnulusMesh::new(1.0, 2.0, 4, 4, 1.0).is_err());
        assert!(AnnulusMesh::new(2.0, 1.0, 4, 16, 1.0).is_err());
    }
}
