//! The 2-D mass-conserving (`jfo`) film under a bending reed (docs/model.md,
//! the reed valve): the operator of [`super::jfo`] on the gap
//! `h = h_0 + w(x_p + x)`, `w = sum_n q_n phi_n`, exact at the quadrature
//! points (not linearised).
//!
//! The linear gap's conductances and volumes are integrated in closed form;
//! under the bent reed each is a product Gauss rule instead: 3 points per
//! radial interval (in `r`) and 3 per angular strip (in `phi`) for the
//! radial conductances `1/(12 mu dr^2) int int r h^3 dphi dr` and the
//! volumes `int phi_i(r) int_strip h r dphi dr`, and 3 points per radial
//! interval for the angular conductances `1/(12 mu dphi) int phi_i(r)
//! h(r, phi_{j+1/2})^3 / r dr`. On the linear gap the rule is exact in `r`
//! and its error in `phi` is of the strip's width to the sixth power
//! (2e-10 at 32 strips: a test). The mode shapes at the points are
//! computed once; each shape costs one pass over the conductances' points,
//! and the volumes, linear in the gap, are moments of the shapes kept per
//! node. The operator keeps
//! its two-point form, so it is still an M-matrix: `theta_f` stays in
//! `[0, 1]` whatever the reed's shape.

use stiction_mesh::quadrature::GaussLegendre;

use super::Jfo2dFilm;
use crate::film2d::{BentState, Pose, Shapes, MAX_BEND_MODES};
use crate::SolverError;

/// Gauss points per radial interval and per angular strip: exact in `r`
/// for the linear gap's `r h^3` (degree 4).
const RULE: usize = 3;

/// The mode shapes at the operator's quadrature points and their weights.
#[derive(Debug, Clone)]
pub(super) struct BentCells {
    modes: usize,
    /// `phi_n(x_p)`, `phi_n'(x_p)` (the pose at the port).
    at: [f64; MAX_BEND_MODES],
    slope: [f64; MAX_BEND_MODES],
    /// Radial cells `(e, j)`, `RULE^2` points each: weight `r dr dphi /
    /// dr^2` and the shapes (`modes` values per point).
    radial: Rule,
    /// Interior rings' angular faces `(i, j + 1/2)`, `2 RULE` points each:
    /// weight `phi_i(r) dr / (r dphi)`.
    face: Rule,
    /// The shapes at the boundary nodes (ring 0, then ring `n_r`); the
    /// weight is the node's `r cos phi`.
    edge: Rule,
    /// The volumes are linear in the gap: per interior node `(int phi_i r
    /// dr dphi, int phi_i phi_n r dr dphi ...)` over its strip (`1 +
    /// modes` values per node), and the rims' half cells' together.
    volume: Vec<f64>,
    rim: Vec<f64>,
}

/// Quadrature points: a weight and `modes` shape values each.
#[derive(Debug, Clone, Default)]
struct Rule {
    weight: Vec<f64>,
    phi: Vec<f64>,
}

impl Rule {
    fn push(&mut self, weight: f64, phi: &[f64]) {
        self.weight.push(weight);
        self.phi.extend_from_slice(phi);
    }

    /// The gap `h_0 + sum_n q_n phi_n` at point `k`.
    fn gap(&self, k: usize, h_0: f64, q: &[f64]) -> f64 {
        let m = q.len();
        h_0 + self.phi[k * m..(k + 1) * m]
            .iter()
            .zip(q)
            .map(|(p, q)| p * q)
            .sum::<f64>()
    }

    /// `sum_k w_k h_k^3` over the points `cell * per ..` and the thinnest
    /// gap among them.
    fn cube(&self, cell: usize, per: usize, h_0: f64, q: &[f64]) -> (f64, f64) {
        (cell * per..(cell + 1) * per).fold((0.0, f64::INFINITY), |(sum, thin), k| {
            let h = self.gap(k, h_0, q);
            (sum + self.weight[k] * h * h * h, thin.min(h))
        })
    }
}

/// Adds `w (1, phi_1, ..., phi_N)` to `moments`.
fn add_moments(moments: &mut [f64], w: f64, phi: &[f64]) {
    moments[0] += w;
    for (m, p) in moments[1..].iter_mut().zip(phi) {
        *m += w * p;
    }
}

/// `h_0 M_0 + sum_n q_n M_n` of the moments `M`.
fn linear(moments: &[f64], h_0: f64, q: &[f64]) -> f64 {
    h_0 * moments[0] + moments[1..].iter().zip(q).map(|(m, q)| m * q).sum::<f64>()
}

impl BentCells {
    /// The shapes `shapes` of `modes` modes on the operator's points, the
    /// port's centre `x_p` from the clamp (m), over rings `radii` and
    /// `n_phi` strips.
    fn new(shapes: Shapes, x_p: f64, modes: usize, radii: &[f64], n_phi: usize) -> Self {
        let g = GaussLegendre::new(RULE);
        let dphi = std::f64::consts::TAU / n_phi as f64;
        let at_x = |r: f64, phi: f64| -> Vec<f64> {
            let (s, _) = shapes(x_p + r * phi.cos());
            s[..modes].to_vec()
        };
        let strip = |j: usize| -> Vec<(f64, f64)> {
            let c = j as f64 * dphi;
            g.points(c - 0.5 * dphi, c + 0.5 * dphi).collect()
        };
        let n = radii.len() - 1;
        let mut radial = Rule::default();
        for e in 0..n {
            let (a, b) = (radii[e], radii[e + 1]);
            let dr2 = (b - a).powi(2);
            for j in 0..n_phi {
                for (r, wr) in g.points(a, b) {
                    for &(phi, wp) in &strip(j) {
                        radial.push(wr * wp * r / dr2, &at_x(r, phi));
                    }
                }
            }
        }
        // phi_i's two halves, rising on [r_{i-1}, r_i], falling on [r_i, r_{i+1}].
        let halves = |i: usize| -> Vec<(f64, f64)> {
            let (a, b, c) = (radii[i - 1], radii[i], radii[i + 1]);
            let mut p: Vec<(f64, f64)> = g
                .points(a, b)
                .map(|(r, w)| (r, w * (r - a) / (b - a)))
                .collect();
            p.extend(g.points(b, c).map(|(r, w)| (r, w * (c - r) / (c - b))));
            p
        };
        let per = 1 + modes;
        let mut face = Rule::default();
        let mut volume = vec![0.0; (n - 1) * n_phi * per];
        for i in 1..n {
            let hat = halves(i);
            for j in 0..n_phi {
                let m = (i - 1) * n_phi + j;
                for &(r, w) in &hat {
                    for &(phi, wp) in &strip(j) {
                        add_moments(
                            &mut volume[m * per..(m + 1) * per],
                            w * wp * r,
                            &at_x(r, phi),
                        );
                    }
                    face.push(w / (r * dphi), &at_x(r, (j as f64 + 0.5) * dphi));
                }
            }
        }
        let (r0, r1, rm, rn) = (radii[0], radii[1], radii[n - 1], radii[n]);
        let mut rim = vec![0.0; per];
        for j in 0..n_phi {
            let inner = g.points(r0, r1).map(|(r, w)| (r, w * (r1 - r) / (r1 - r0)));
            let outer = g.points(rm, rn).map(|(r, w)| (r, w * (r - rm) / (rn - rm)));
            for (r, w) in inner.chain(outer) {
                for &(phi, wp) in &strip(j) {
                    add_moments(&mut rim, w * wp * r, &at_x(r, phi));
                }
            }
        }
        let mut edge = Rule::default();
        for r in [r0, rn] {
            for j in 0..n_phi {
                let phi = j as f64 * dphi;
                edge.push(r * phi.cos(), &at_x(r, phi));
            }
        }
        let (at, slope) = shapes(x_p);
        Self {
            modes,
            at,
            slope,
            radial,
            face,
            edge,
            volume,
            rim,
        }
    }
}

impl Jfo2dFilm {
    /// Bends the film with the reed's `modes` modes `shapes`, the port's
    /// centre at `x_p` from the clamp (m); the film's own solver bends too
    /// (its load vectors of the modes, `int N phi_n dA`).
    pub fn set_bend(&mut self, shapes: Shapes, x_p: f64, modes: usize) -> Result<(), SolverError> {
        self.solver.set_bend(shapes, x_p, modes)?;
        let mesh = self.solver.mesh();
        self.bend = Some(Box::new(BentCells::new(
            shapes,
            x_p,
            modes,
            mesh.radii(),
            mesh.n_phi(),
        )));
        self.steps.clear();
        Ok(())
    }

    /// Writes the operator under the reed `s` into the solver's values
    /// (as [`Self::assemble`] for a pose), the rim conductances, the
    /// volumes and the Dirichlet pressures; returns the reed's pose at the
    /// port. An error if the reed reaches the seat at a point of the land.
    pub(super) fn assemble_bent(&mut self, s: &BentState) -> Result<Pose, SolverError> {
        let Some(b) = self.bend.take() else {
            return Err(SolverError::Case(
                "the 2-D jfo film has no reed modes (set_bend)".into(),
            ));
        };
        let r = self.fill_bent(&b, s);
        self.bend = Some(b);
        r
    }

    fn fill_bent(&mut self, b: &BentCells, s: &BentState) -> Result<Pose, SolverError> {
        let q = &s.q[..b.modes];
        let pose = s.pose(&b.at[..b.modes], &b.slope[..b.modes]);
        let (n_r, n_phi) = (self.solver.mesh().n_r(), self.solver.mesh().n_phi());
        let c12 = 1.0 / (12.0 * self.solver.params.viscosity);
        let mut thinnest = (0..b.edge.weight.len())
            .map(|k| b.edge.gap(k, s.h_0, q))
            .fold(f64::INFINITY, f64::min);
        self.reset_operator();
        for e in 0..n_r {
            for j in 0..n_phi {
                let (t, thin) = b.radial.cube(e * n_phi + j, RULE * RULE, s.h_0, q);
                thinnest = thinnest.min(thin);
                self.add_radial(e, j, c12 * t);
            }
        }
        let per = 1 + b.modes;
        self.rim_volume = linear(&b.rim, s.h_0, q);
        for ring in 0..n_r - 1 {
            for j in 0..n_phi {
                let m = ring * n_phi + j;
                self.volume[m] = linear(&b.volume[m * per..(m + 1) * per], s.h_0, q);
                let (t, thin) = b.face.cube(m, 2 * RULE, s.h_0, q);
                thinnest = thinnest.min(thin);
                self.add_angular(ring, j, c12 * t);
            }
        }
        if thinnest.is_nan() || thinnest <= 0.0 {
            return Err(SolverError::Case(format!(
                "the bending reed touches the seat on the land: its thinnest gap is {thinnest:e} m"
            )));
        }
        // The edges' gaps through the solver's bend residual (the meniscus).
        let residual: Vec<f64> = (0..b.edge.weight.len())
            .map(|k| b.edge.gap(k, s.h_0, q) - pose.gap - b.edge.weight[k] * pose.tilt_x)
            .collect();
        self.solver.bend_residual = Some((Vec::new(), residual));
        self.boundary_pressures_floored(&pose);
        self.solver.bend_residual = None;
        Ok(pose)
    }

    /// The squeeze term of the modal rates at the interior nodes,
    /// `int phi_i int_strip (sum_n q_n' phi_n) r dphi dr`, m^3/s.
    pub(super) fn bent_rate_terms(&self, rate: &[f64], out: &mut [f64]) {
        let Some(b) = self.bend.as_deref() else {
            return;
        };
        let per = 1 + b.modes;
        for (m, o) in out.iter_mut().enumerate() {
            *o = linear(&b.volume[m * per..(m + 1) * per], 0.0, &rate[..b.modes]);
        }
    }

    /// Whether the film bends with a reed's modes.
    pub fn bent(&self) -> bool {
        self.bend.is_some()
    }
}
