//! The Q1 cells of the 2-D film's annulus: the pose-independent data of
//! their 4 x 4 stiffness matrices and the matrix of a cell at a pose,
//! shared by the whole-ring assembly and the split factorisation.

use stiction_mesh::annulus::{CellPoint, RULE_POINTS};

use super::Pose;

/// The local pairs `(a, b)`, `a <= b`, of a cell's symmetric 4 x 4 matrix.
pub(super) const UPPER_PAIRS: [(usize, usize); 10] = [
    (0, 0),
    (0, 1),
    (0, 2),
    (0, 3),
    (1, 1),
    (1, 2),
    (1, 3),
    (2, 2),
    (2, 3),
    (3, 3),
];

/// The read-only data of the cell matrices: per ring the quadrature points
/// and the pose-independent products of shape derivatives and weights, per
/// angular cell `cos, sin` at the angular Gauss points.
pub(super) struct Cells<'a> {
    pub rules: &'a [Vec<CellPoint>],
    pub stiffness: &'a [Vec<[f64; 10]>],
    pub trig: &'a [[(f64, f64); RULE_POINTS]],
    /// Dirichlet pressures: ring 0, then ring n_r.
    pub bc: &'a [f64],
    /// A bending reed's residual gap at every quadrature point, cell by
    /// cell (`(i n_phi + j) points + q`), m (None: the affine gap).
    pub residual: Option<&'a [f64]>,
}

impl Cells<'_> {
    /// The 4 x 4 matrix of cell `(i, j)`: `sum_q h_q^3 S_q` with the gap
    /// `h = h_v + r (a_x cos(phi) + a_y sin(phi))` (plus a bending reed's
    /// residual) at each point.
    pub fn matrix(&self, i: usize, j: usize, pose: &Pose) -> [f64; 16] {
        let mut ke = [0.0; 16];
        let points = self.rules[i].len();
        let first = (i * self.trig.len() + j) * points;
        for (q, (p, s)) in self.rules[i].iter().zip(&self.stiffness[i]).enumerate() {
            let (c, sn) = self.trig[j][q % RULE_POINTS];
            let bend = self.residual.map_or(0.0, |r| r[first + q]);
            let h = pose.gap + p.r * (pose.tilt_x * c + pose.tilt_y * sn) + bend;
            let h3 = h * h * h;
            for (k, &(a, b)) in UPPER_PAIRS.iter().enumerate() {
                ke[4 * a + b] += h3 * s[k];
            }
        }
        for &(a, b) in &UPPER_PAIRS {
            ke[4 * b + a] = ke[4 * a + b];
        }
        ke
    }
}
