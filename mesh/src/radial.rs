//! Radial meshes of the seat land `[R_i, R_o]` (docs/model.md, the film).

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
        Ok(Self {
            nodes: segment_nodes(r_inner, r_outer, n, grading),
        })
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

    /// `n` elements on `[r_inner, r_outer]` with a node on every breakpoint
    /// (a groove edge, where the gap jumps), so that no element straddles a
    /// discontinuity of the coefficient and the elements keep their order.
    ///
    /// The segments between breakpoints receive elements in proportion to
    /// their length (largest remainder, at least one each) and are graded
    /// toward both of their ends with ratio `grading`. The allocation is
    /// nested: doubling `n` doubles every segment's count whenever the
    /// segment lengths are commensurate with `n`, so refinement studies see a
    /// clean sequence of meshes. Without breakpoints this is [`Self::graded`].
    pub fn piecewise(
        r_inner: f64,
        r_outer: f64,
        n: usize,
        grading: f64,
        breakpoints: &[f64],
    ) -> Result<Self, MeshError> {
        if breakpoints.is_empty() {
            return Self::graded(r_inner, r_outer, n, grading);
        }
        // Validate the interval and grading once through the simple path.
        Self::graded(r_inner, r_outer, n.max(2), grading)?;
        let mut edges = vec![r_inner];
        let mut sorted = breakpoints.to_vec();
        sorted.sort_by(f64::total_cmp);
        for &r in &sorted {
            if !(r.is_finite() && r > r_inner && r < r_outer) {
                return Err(MeshError::BreakpointOutside {
                    r,
                    r_inner,
                    r_outer,
                });
            }
            if r > edges[edges.len() - 1] {
                edges.push(r);
            }
        }
        edges.push(r_outer);
        let segments = edges.len() - 1;
        if n < segments.max(2) {
            return Err(MeshError::BreakpointsUnresolved {
                elements: n,
                points: sorted,
            });
        }
        let len = r_outer - r_inner;
        let share: Vec<f64> = edges
            .windows(2)
            .map(|w| n as f64 * (w[1] - w[0]) / len)
            .collect();
        let mut counts: Vec<usize> = share.iter().map(|s| (s.floor() as usize).max(1)).collect();
        while counts.iter().sum::<usize>() < n {
            // Largest remainder first; ties go to the longer segment.
            let k = (0..segments)
                .max_by(|&a, &b| {
                    let ra = share[a] - counts[a] as f64;
                    let rb = share[b] - counts[b] as f64;
                    ra.total_cmp(&rb).then(share[a].total_cmp(&share[b]))
                })
                .unwrap_or(0);
            counts[k] += 1;
        }
        while counts.iter().sum::<usize>() > n {
            let k = (0..segments)
                .filter(|&k| counts[k] > 1)
                .min_by(|&a, &b| {
                    (share[a] - counts[a] as f64).total_cmp(&(share[b] - counts[b] as f64))
                })
                .ok_or_else(|| MeshError::BreakpointsUnresolved {
                    elements: n,
                    points: sorted.clone(),
                })?;
            counts[k] -= 1;
        }
        let mut nodes = vec![r_inner];
        for (w, &c) in edges.windows(2).zip(&counts) {
            let seg = segment_nodes(w[0], w[1], c, grading);
            nodes.extend_from_slice(&seg[1..]);
        }
        Ok(Self { nodes })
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

/// Nodes of `n >= 1` elements on `[a, b]`, sizes geometric toward both
/// ends with largest/smallest ratio `grading`.
fn segment_nodes(a: f64, b: f64, n: usize, grading: f64) -> Vec<f64> {
    // Distance (in elements) from the nearer end: 0 at both ends.
    let m = n.div_ceil(2);
    let q = if m > 1 {
        grading.powf(1.0 / (m - 1) as f64)
    } else {
        1.0
    };
    let sizes: Vec<f64> = (0..n).map(|k| q.powi(k.min(n - 1 - k) as i32)).collect();
    let total: f64 = sizes.iter().sum();
    let len = b - a;
    let mut nodes = Vec::with_capacity(n + 1);
    nodes.push(a);
    let mut acc = 0.0;
    for s in &sizes[..n - 1] {
        acc += s;
        nodes.push(a + len * (acc / total));
    }
    nodes.push(b);
    nodes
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
    fn breakpoints_become_nodes_and_refinement_is_nested() {
        let m = RadialMesh::piecewise(1.0, 2.0, 10, 1.0, &[1.33, 1.71]).unwrap();
        assert_eq!(m.elements(), 10);
        assert!(m.nodes().contains(&1.33) && m.nodes().contains(&1.71));
        assert!(m.nodes().windows(2).all(|w| w[1] > w[0]));
        // Commensurate segments (1/4, 1/4, 1/2): halving nests exactly.
        let coarse = RadialMesh::piecewise(1.0, 2.0, 8, 1.0, &[1.25, 1.5]).unwrap();
        let fine = RadialMesh::piecewise(1.0, 2.0, 16, 1.0, &[1.25, 1.5]).unwrap();
        for r in coarse.nodes() {
            assert!(
                fine.nodes().iter().any(|f| (f - r).abs() < 1e-15),
                "{r} not in the fine mesh"
            );
        }
        assert!(matches!(
            RadialMesh::piecewise(1.0, 2.0, 2, 1.0, &[1.3, 1.7]),
            Err(MeshError::BreakpointsUnresolved { .. })
        ));
        assert!(matches!(
            RadialMesh::piecewise(1.0, 2.0, 8, 1.0, &[2.5]),
            Err(MeshError::BreakpointOutside { .. })
        ));
        // Every element count from the minimum up is honoured.
        for n in 3..40 {
            assert_eq!(
                RadialMesh::piecewise(1.0, 2.0, n, 2.0, &[1.01, 1.9])
                    .unwrap()
                    .elements(),
                n
            );
        }
    }
}
