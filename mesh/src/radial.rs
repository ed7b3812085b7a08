//! Radial meshes of the seat land `[R_i, R_o]` (SPEC section 2).

use crate::MeshError;

/// Nodes `r_0 = R_i < r_1 < ... < r_N = R_o` of a one-dimensional radial
/// mesh with `N` elements. Node 0 is the port edge, node `N` the outer rim.
#[derive(Debug, Clone, PartialEq)]
pub struct RadialMesh {
    nodes: Vec<f64>,
}

impl RadialMesh {
    /// `n` equal elements on `[r_inner, r_outer]` (metres).
    pub fn uniform(r_inner: f64, r_outer: f64, n: usize) -> Result<Self, MeshError> {
        Self::graded(r_inner, r_outer, n, 1.0)
    }

    /// `n` elements refined geometrically toward both rims, where the
    /// Reynolds pressure has its steepest gradients.
    ///
    /// `grading = G >= 1` is the ratio of the largest element (at the centre
    /// of the land) to the smallest (at each rim); successive sizes from a
    /// rim inward grow by the constant factor `G^(1/(m-1))`, `m = ceil(n/2)`.
    /// `G = 1` is the uniform mesh. The sizes are symmetric about the centre.
    pub fn graded(r_inner: f64, r_outer: f64, n: usize, grading: f64) -> Result<Self, MeshError> {
        if !(r_inner.is_finite() && r_outer.is_finite() && r_inner > 0.0 && r_outer > r_inner) {
            return Err(MeshError::BadInterval { r_inner, r_outer });
        }
        if n < 2 {
            return Err(MeshError::TooFewElements(n));
        }
        if !(grading.is_finite() && grading >= 1.0) {
            return Err(MeshError::BadGrading(grading));
        }
        // Distance (in elements) from the nearer rim: 0 at both rims.
        let m = n.div_ceil(2);
        let q = if m > 1 {
            grading.powf(1.0 / (m - 1) as f64)
        } else {
            1.0
        };
        let sizes: Vec<f64> = (0..n).map(|k| q.powi(k.min(n - 1 - k) as i32)).collect();
        let total: f64 = sizes.iter().sum();
        let len = r_outer - r_inner;
        let mut nodes = Vec::with_capacity(n + 1);
        nodes.push(r_inner);
        let mut acc = 0.0;
        for s in &sizes[..n - 1] {
            acc += s;
            nodes.push(r_inner + len * (acc / total));
        }
        nodes.push(r_outer);
        Ok(Self { nodes })
    }

    /// Builds a mesh from explicit nodes, which must be finite, positive and
    /// strictly increasing, with at least 3 of them.
    pub fn from_nodes(nodes: Vec<f64>) -> Result<Self, MeshError> {
        if nodes.len() < 3 {
            return Err(MeshError::TooFewElements(nodes.len().saturating_sub(1)));
        }
        let (a, b) = (nodes[0], nodes[nodes.len() - 1]);
        let ok =
            nodes.iter().all(|r| r.is_finite()) && a > 0.0 && nodes.windows(2).all(|w| w[1] > w[0]);
        if !ok {
            return Err(MeshError::BadInterval {
                r_inner: a,
                r_outer: b,
            });
        }
        Ok(Self { nodes })
    }

    /// Moves, for each breakpoint, the nearest interior node onto it, so that
    /// a discontinuous gap (a groove edge) falls on an element boundary and
    /// P1 keeps its second-order convergence. Fails when two breakpoints
    /// would claim the same node or the order of nodes would change.
    pub fn fit_breakpoints(mut self, points: &[f64]) -> Result<Self, MeshError> {
        let (a, b) = (self.r_inner(), self.r_outer());
        let mut claimed = vec![false; self.nodes.len()];
        for &r in points {
            if !(r.is_finite() && r > a && r < b) {
                return Err(MeshError::BreakpointOutside {
                    r,
                    r_inner: a,
                    r_outer: b,
                });
            }
            let n = self.nodes.len() - 1;
            let k = (1..n)
                .min_by(|&i, &j| {
                    (self.nodes[i] - r)
                        .abs()
                        .total_cmp(&(self.nodes[j] - r).abs())
                })
                .unwrap_or(1);
            let left_ok = self.nodes[k - 1] < r;
            let right_ok = r < self.nodes[k + 1];
            if claimed[k] || !left_ok || !right_ok {
                return Err(MeshError::BreakpointsUnresolved {
                    elements: n,
                    points: points.to_vec(),
                });
            }
            claimed[k] = true;
            self.nodes[k] = r;
        }
        Ok(self)
    }

    /// Node radii, metres.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// Number of elements `N`.
    pub fn elements(&self) -> usize {
        self.nodes.len() - 1
    }

    /// Port-edge radius `R_i`.
    pub fn r_inner(&self) -> f64 {
        self.nodes[0]
    }

    /// Outer-rim radius `R_o`.
    pub fn r_outer(&self) -> f64 {
        self.nodes[self.nodes.len() - 1]
    }

    /// Element `e` as `(r_e, r_{e+1})`.
    pub fn element(&self, e: usize) -> (f64, f64) {
        (self.nodes[e], self.nodes[e + 1])
    }

    /// The largest element size, the `h` of convergence statements.
    pub fn max_size(&self) -> f64 {
        self.nodes
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_nodes_are_equally_spaced() {
        let m = RadialMesh::uniform(1.0, 2.0, 4).unwrap();
        assert_eq!(m.nodes(), &[1.0, 1.25, 1.5, 1.75, 2.0]);
    }

    #[test]
    fn grading_ratio_is_largest_over_smallest() {
        for n in [2usize, 3, 8, 9, 64] {
            let m = RadialMesh::graded(7e-3, 8.4e-3, n, 5.0).unwrap();
            let sizes: Vec<f64> = m.nodes().windows(2).map(|w| w[1] - w[0]).collect();
            let max = sizes.iter().cloned().fold(0.0, f64::max);
            let min = sizes.iter().cloned().fold(f64::INFINITY, f64::min);
            let expect = if n.div_ceil(2) > 1 { 5.0 } else { 1.0 };
            assert!((max / min - expect).abs() < 1e-9, "n={n}: {}", max / min);
            assert_eq!(m.elements(), n);
            assert_eq!(m.r_outer(), 8.4e-3);
            // symmetric about the centre
            for k in 0..n {
                assert!((sizes[k] - sizes[n - 1 - k]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        assert_eq!(
            RadialMesh::uniform(1.0, 2.0, 1),
            Err(MeshError::TooFewElements(1))
        );
        assert!(matches!(
            RadialMesh::uniform(2.0, 1.0, 4),
            Err(MeshError::BadInterval { .. })
        ));
        assert!(matches!(
            RadialMesh::uniform(f64::NAN, 1.0, 4),
            Err(MeshError::BadInterval { .. })
        ));
        assert_eq!(
            RadialMesh::graded(1.0, 2.0, 4, 0.5),
            Err(MeshError::BadGrading(0.5))
        );
        assert!(RadialMesh::graded(1.0, 2.0, 4, f64::INFINITY).is_err());
        let msg = RadialMesh::uniform(1.0, 2.0, 1).unwrap_err().to_string();
        assert!(msg.contains("at least 2 elements, got 1"), "{msg}");
    }

    #[test]
    fn breakpoints_become_nodes() {
        let m = RadialMesh::uniform(1.0, 2.0, 10)
            .unwrap()
            .fit_breakpoints(&[1.33, 1.71])
            .unwrap();
        assert!(m.nodes().contains(&1.33) && m.nodes().contains(&1.71));
        assert!(m.nodes().windows(2).all(|w| w[1] > w[0]));
        assert!(matches!(
            RadialMesh::uniform(1.0, 2.0, 2)
                .unwrap()
                .fit_breakpoints(&[1.3, 1.7]),
            Err(MeshError::BreakpointsUnresolved { .. })
        ));
        assert!(matches!(
            RadialMesh::uniform(1.0, 2.0, 8)
                .unwrap()
                .fit_breakpoints(&[2.5]),
            Err(MeshError::BreakpointOutside { .. })
        ));
    }
}
