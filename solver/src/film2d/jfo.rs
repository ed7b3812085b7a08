//! The mass-conserving (`jfo`) film on the annulus (docs/model.md, the 2-D
//! mass-conserving film): `(p - p_cav)(1 - theta_f) = 0`, `p >= p_cav`,
//! `theta_f <= 1`, with `div(h^3/(12 mu) grad p) = d(theta_f h)/dt`
//! advanced by [`crate::film::jfo`] (variable-step BDF2, or Euler).
//!
//! The operator keeps `theta_f` in `[0, 1]` at any cell aspect ratio: it
//! is an M-matrix, every coupling between two nodes a negative conductance.
//! Radially it is the 1-D film's P1 element on each angular strip
//! `[phi_j - dphi/2, phi_j + dphi/2]` (so a level valve is the 1-D film on
//! every ray, exactly); across the angular faces it is a two-point flux:
//!
//! * radial, rings `e`, `e + 1`, strip `j`:
//!   `T = 1/(12 mu dr^2) integral_{r_e}^{r_{e+1}} integral_strip r h^3 dphi dr`;
//! * angular, ring `i`, face `phi_{j+1/2}`:
//!   `T = 1/(12 mu dphi) integral phi_i(r) h(r, phi_{j+1/2})^3 / r dr`;
//! * the node's volume `V = integral phi_i(r) integral_strip h r dphi dr`,
//!   `phi_i` the ring's P1 hat;
//!
//! each integrated exactly for the linear gap
//! `h = h_v + r (a_x cos phi + a_y sin phi)` (the angular integrals in
//! closed form, the radial ones by an 8-point Gauss rule on polynomials and
//! on `r^-1` over a cell a thousandth of its radius wide: round-off).
//!
//! Each step is the bound-constrained QP of the 1-D film on this matrix,
//! `min 1/2 w^T K w + q^T w`, `w = p - p_cav >= 0`, with
//! `q = (Dirichlet terms) + a0 V^{n+1} + a1 m^n + a2 m^{n-1}` and
//! `theta^{n+1} = 1 - lambda/(a0 V^{n+1})`; the oil balance
//! `a0 M^{n+1} + a1 M^n + a2 M^{n-1} = inflow` holds to round-off. It is
//! solved on the pattern of [`Film2dSolver`] (the Q1 pattern holds the
//! five-point one) with its whole-system factorisation and active set.

use std::f64::consts::PI;

use stiction_mesh::quadrature::GaussLegendre;

use super::{BentState, Film2dParams, Film2dSettings, Film2dSolver, Pose, MAX_BEND_MODES};
use crate::error::check;
use crate::film::jfo::{JfoHistory, JfoScheme, StepWeights, NO_NEIGHBOUR};
use crate::film::qp::QpMethod;
use crate::film::step_cache::StepCache;
use crate::SolverError;

#[path = "jfo_bend.rs"]
mod bent;

/// A film fraction below zero by more than this is a lost positivity.
const THETA_ROUND_OFF: f64 = 1e-12;

/// A step or a quasi-static solve of the 2-D `jfo` film.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Jfo2dSolution {
    /// Nodal pressures of every node, ring by ring, Pa (`>= p_cav`).
    pub pressure: Vec<f64>,
    /// Film fraction of every node (1 on the rims).
    pub theta: Vec<f64>,
    /// `F = A_p (P_s - P_c) + integral (p - P_c) dA`, N, and the moments
    /// `integral (p - P_c) (x, y) dA`, N m.
    pub force: f64,
    pub moment_x: f64,
    pub moment_y: f64,
    pub p_min: f64,
    /// The lumped area of the nodes with `theta_f < 1` over the land's.
    pub cavitated_area_fraction: f64,
    /// The oil on the whole land, m^3: `sum theta_i V_i` over the interior
    /// control volumes and the rims' half cells (flooded, full). The
    /// balance is the interior's (the rims' reactions are its flux).
    pub oil_volume: f64,
    /// Flow into the film through both rims, m^3/s.
    pub boundary_inflow: f64,
    /// `dt (a0 M^{n+1} + a1 M^n + a2 M^{n-1} - inflow)`, m^3 (round-off).
    pub balance_error: f64,
    /// 1 Euler, 2 BDF2, 0 quasi-static.
    pub step_order: u8,
    pub positivity_fallback: bool,
    /// Milne's local error relative to the full film (None while the
    /// history is short).
    pub local_error: Option<f64>,
    pub theta_min: f64,
    pub qp_iterations: u32,
    /// Under a bent reed: its generalised loads `Q_n = int (p - P_c)
    /// phi_n dA + (P_s - P_c) int_port phi_n dA`, N (0 otherwise).
    pub modal: [f64; MAX_BEND_MODES],
}

/// The pose-independent geometry of the operator.
#[derive(Debug, Clone)]
struct Geometry {
    /// Ring radii.
    radii: Vec<f64>,
    /// Per radial cell `e`: `integral_{r_e}^{r_{e+1}} r^(1+k) dr / dr^2`,
    /// `k = 0..3`.
    radial: Vec<[f64; 4]>,
    /// Per interior ring `i` (index `i - 1`): `integral phi_i r^m dr`,
    /// `m = -1, 0, 1, 2`.
    hat: Vec<[f64; 4]>,
    /// The same integrals of the rims' half hats: the port edge's on
    /// `[r_0, r_1]`, the outer rim's on `[r_{n-1}, r_n]`.
    rim_hat: [[f64; 4]; 2],
    /// `cos, sin` at the angular faces `phi_{j+1/2}`.
    face_trig: Vec<(f64, f64)>,
    n_phi: usize,
    dphi: f64,
}

impl Geometry {
    fn new(radii: &[f64], n_phi: usize) -> Self {
        let g = GaussLegendre::new(8);
        let int = |a: f64, b: f64, f: &dyn Fn(f64) -> f64| -> f64 {
            g.points(a, b).map(|(x, w)| w * f(x)).sum()
        };
        let radial = radii
            .windows(2)
            .map(|w| {
                let dr2 = (w[1] - w[0]).powi(2);
                std::array::from_fn(|k| int(w[0], w[1], &|r| r.powi(1 + k as i32)) / dr2)
            })
            .collect();
        let hat = (1..radii.len() - 1)
            .map(|i| {
                let (a, b, c) = (radii[i - 1], radii[i], radii[i + 1]);
                std::array::from_fn(|k| {
                    let m = k as i32 - 1;
                    int(a, b, &|r| (r - a) / (b - a) * r.powi(m))
                        + int(b, c, &|r| (c - r) / (c - b) * r.powi(m))
                })
            })
            .collect();
        let n = radii.len() - 1;
        let (r0, r1, rm, rn) = (radii[0], radii[1], radii[n - 1], radii[n]);
        let rim_hat = [
            std::array::from_fn(|k| int(r0, r1, &|r| (r1 - r) / (r1 - r0) * r.powi(k as i32 - 1))),
            std::array::from_fn(|k| int(rm, rn, &|r| (r - rm) / (rn - rm) * r.powi(k as i32 - 1))),
        ];
        let dphi = 2.0 * PI / n_phi as f64;
        let face_trig = (0..n_phi)
            .map(|j| {
                let (s, c) = ((j as f64 + 0.5) * dphi).sin_cos();
                (c, s)
            })
            .collect();
        Self {
            radii: radii.to_vec(),
            radial,
            hat,
            rim_hat,
            face_trig,
            n_phi,
            dphi,
        }
    }

    /// `integral_strip_j g^k dphi`, `k = 0..3`, for
    /// `g = a_x cos phi + a_y sin phi = A cos(phi - psi)`.
    fn strip_powers(&self, j: usize, pose: &Pose) -> [f64; 4] {
        let amp = pose.tilt_x.hypot(pose.tilt_y);
        let psi = pose.tilt_y.atan2(pose.tilt_x);
        let centre = j as f64 * self.dphi;
        let (ta, tb) = (
            centre - 0.5 * self.dphi - psi,
            centre + 0.5 * self.dphi - psi,
        );
        let (sa, sb) = (ta.sin(), tb.sin());
        [
            self.dphi,
            amp * (sb - sa),
            amp * amp * (0.5 * (tb - ta) + 0.25 * ((2.0 * tb).sin() - (2.0 * ta).sin())),
            amp.powi(3) * ((sb - sb.powi(3) / 3.0) - (sa - sa.powi(3) / 3.0)),
        ]
    }
}

/// `sum_k C(3, k) h^(3-k) x_k` over `k = 0..3`: the `h^3` expansion of
/// `(h_v + r g)^3` against the moments `x_k` of `r^k g^k`.
fn cube(h: f64, x: [f64; 4]) -> f64 {
    h * h * h * x[0] + 3.0 * h * h * x[1] + 3.0 * h * x[2] + x[3]
}

/// The 2-D `jfo` film: the operator on a [`Film2dSolver`]'s pattern, the
/// committed film contents, and the QP's warm start.
#[derive(Debug)]
pub struct Jfo2dFilm {
    solver: Film2dSolver,
    geometry: Geometry,
    p_cav: f64,
    method: QpMethod,
    history: JfoHistory,
    /// Per unknown: the CSC slots of its diagonal, of its outer radial
    /// neighbour and of its next angular neighbour (NONE at the rim).
    slots: Vec<[usize; 3]>,
    /// Per unknown: its conductances to the port-edge node (ring 1) and
    /// to the rim node (ring n_r - 1), 0 elsewhere.
    rim: Vec<[f64; 2]>,
    volume: Vec<f64>,
    /// The rims' half cells' volume at the assembled pose (always full), m^3.
    rim_volume: f64,
    q: Vec<f64>,
    w: Vec<f64>,
    lambda: Vec<f64>,
    active: Vec<bool>,
    mass_pending: Vec<f64>,
    /// The two latest steps by length and shape (`(gap, a_x, a_y, p_s,
    /// p_c)`, then a bent reed's modal coordinates); the front one is
    /// committed.
    steps: StepCache<(f64, StepKey), Jfo2dSolution>,
    /// A bending reed's shapes at the operator's points.
    bend: Option<Box<bent::BentCells>>,
}

/// A step's shape: a pose's `(gap, a_x, a_y, p_s, p_c)` and a bent reed's
/// modal coordinates (0 for a rigid valve).
type StepKey = [f64; 5 + MAX_BEND_MODES];

/// What the film lies under: a rigid valve at its pose, or a bent reed
/// (the film bent with [`Jfo2dFilm::set_bend`]).
#[derive(Debug, Clone, Copy)]
pub enum FilmGap<'a> {
    Pose(&'a Pose),
    Bent(&'a BentState<'a>),
}

impl<'a> From<&'a Pose> for FilmGap<'a> {
    fn from(p: &'a Pose) -> Self {
        FilmGap::Pose(p)
    }
}

impl<'a> From<&'a BentState<'a>> for FilmGap<'a> {
    fn from(s: &'a BentState<'a>) -> Self {
        FilmGap::Bent(s)
    }
}

impl FilmGap<'_> {
    fn key(&self) -> StepKey {
        match self {
            FilmGap::Pose(p) => pose_key(p),
            FilmGap::Bent(s) => {
                let mut k = [0.0; 5 + MAX_BEND_MODES];
                k[0] = s.h_0;
                k[3] = s.p_s;
                k[4] = s.p_c;
                k[5..5 + s.q.len()].copy_from_slice(s.q);
                k
            }
        }
    }
}

fn pose_key(pose: &Pose) -> StepKey {
    let mut k = [0.0; 5 + MAX_BEND_MODES];
    k[..5].copy_from_slice(&[
        pose.gap,
        pose.tilt_x,
        pose.tilt_y,
        pose.p_suction,
        pose.p_cylinder,
    ]);
    k
}

const NONE: usize = usize::MAX;

impl Jfo2dFilm {
    /// The film on `settings`' mesh (factorised whole: the operator is
    /// written into the solver's values), cavitation pressure `p_cav` (Pa),
    /// the QP by `method`, the contents advanced by `scheme`.
    pub fn new(
        params: Film2dParams,
        settings: Film2dSettings,
        p_cav: f64,
        method: QpMethod,
        scheme: JfoScheme,
    ) -> Result<Self, SolverError> {
        super::check_p_cav(p_cav)?;
        let solver = Film2dSolver::with_stencil(
            params,
            Film2dSettings {
                split: false,
                // Measured on the stroke at 16 x 64: simplicial 15 % faster;
                // supernodal wins on the large meshes.
                supernodal: Some((settings.n_r.saturating_sub(1)) * settings.n_phi >= 4096),
                ..settings
            },
            true,
        )?;
        let mesh = solver.mesh();
        let (n_r, n_phi, n) = (mesh.n_r(), mesh.n_phi(), solver.unknowns());
        let geometry = Geometry::new(mesh.radii(), n_phi);
        let slot = |a: usize, b: usize| -> usize {
            let (r, c) = (a.min(b), a.max(b));
            let col = &solver.row_idx[solver.col_ptr[c]..solver.col_ptr[c + 1]];
            col.binary_search(&r)
                .map_or(NONE, |k| solver.col_ptr[c] + k)
        };
        let slots = (0..n)
            .map(|m| {
                let (ring, j) = (m / n_phi + 1, m % n_phi);
                let outer = if ring + 1 < n_r {
                    slot(m, m + n_phi)
                } else {
                    NONE
                };
                let next = (ring - 1) * n_phi + (j + 1) % n_phi;
                [slot(m, m), outer, slot(m, next)]
            })
            .collect();
        Ok(Self {
            geometry,
            p_cav,
            method,
            history: JfoHistory::new(scheme, n),
            slots,
            rim: vec![[0.0; 2]; n],
            volume: vec![0.0; n],
            rim_volume: 0.0,
            q: vec![0.0; n],
            w: vec![0.0; n],
            lambda: vec![0.0; n],
            active: vec![false; n],
            mass_pending: vec![0.0; n],
            steps: StepCache::default(),
            bend: None,
            solver,
        })
    }

    /// The solver (mesh, unknowns, load vectors).
    pub fn solver(&self) -> &Film2dSolver {
        &self.solver
    }

    /// The cavitation pressure, Pa.
    pub fn p_cav(&self) -> f64 {
        self.p_cav
    }

    /// Writes the operator at `pose` into the solver's values, the rim
    /// conductances, the volumes, and the Dirichlet pressures (floored at
    /// `p_cav`).
    fn assemble(&mut self, pose: &Pose) -> Result<(), SolverError> {
        pose.validate(self.solver.params.r_outer)?;
        let (n_r, n_phi) = (self.geometry.radii.len() - 1, self.geometry.n_phi);
        let c12 = 1.0 / (12.0 * self.solver.params.viscosity);
        let h = pose.gap;
        self.reset_operator();
        for j in 0..n_phi {
            let g = &self.geometry;
            let gk = g.strip_powers(j, pose);
            for hat in &g.rim_hat {
                self.rim_volume += h * g.dphi * hat[2] + gk[1] * hat[3];
            }
            for (ring, hat) in g.hat.iter().enumerate() {
                self.volume[ring * n_phi + j] = h * g.dphi * hat[2] + gk[1] * hat[3];
            }
            for e in 0..n_r {
                let rk = self.geometry.radial[e];
                self.add_radial(e, j, c12 * cube(h, std::array::from_fn(|k| gk[k] * rk[k])));
            }
            // Angular faces of the interior rings.
            let (c, s) = self.geometry.face_trig[j];
            let gf = pose.tilt_x * c + pose.tilt_y * s;
            for ring in 0..n_r - 1 {
                let hat = self.geometry.hat[ring];
                let x = [hat[0], gf * hat[1], gf * gf * hat[2], gf.powi(3) * hat[3]];
                self.add_angular(ring, j, c12 * cube(h, x) / self.geometry.dphi);
            }
        }
        self.boundary_pressures_floored(pose);
        Ok(())
    }

    /// Zeroes the operator's values, the rim conductances and the rims'
    /// volume before an assembly.
    fn reset_operator(&mut self) {
        self.solver.values.iter_mut().for_each(|v| *v = 0.0);
        self.rim.iter_mut().for_each(|v| *v = [0.0; 2]);
        self.rim_volume = 0.0;
    }

    /// Adds the conductance `t` of radial cell `e` (joining rings `e` and
    /// `e + 1`) on strip `j`.
    fn add_radial(&mut self, e: usize, j: usize, t: f64) {
        let (n_r, n_phi) = (self.geometry.radii.len() - 1, self.geometry.n_phi);
        let values = &mut self.solver.values;
        let inner = (e >= 1).then(|| (e - 1) * n_phi + j);
        let outer = (e + 1 < n_r).then(|| e * n_phi + j);
        match (inner, outer) {
            (Some(a), Some(b)) => {
                values[self.slots[a][0]] += t;
                values[self.slots[b][0]] += t;
                values[self.slots[a][1]] -= t;
            }
            (None, Some(b)) => {
                values[self.slots[b][0]] += t;
                self.rim[b][0] += t;
            }
            (Some(a), None) => {
                values[self.slots[a][0]] += t;
                self.rim[a][1] += t;
            }
            (None, None) => {}
        }
    }

    /// Adds the conductance `t` of interior ring `ring`'s angular face
    /// `phi_{j+1/2}`.
    fn add_angular(&mut self, ring: usize, j: usize, t: f64) {
        let n_phi = self.geometry.n_phi;
        let (m, next) = (ring * n_phi + j, ring * n_phi + (j + 1) % n_phi);
        let values = &mut self.solver.values;
        values[self.slots[m][0]] += t;
        values[self.slots[next][0]] += t;
        values[self.slots[m][2]] -= t;
    }

    /// The Dirichlet pressures at `pose`, floored at `p_cav`.
    fn boundary_pressures_floored(&mut self, pose: &Pose) {
        self.solver.bc_floor = self.p_cav;
        self.solver.boundary_pressures(pose);
        self.solver.bc_floor = f64::NEG_INFINITY;
    }

    /// `q += -sum_D T_iD (p_D - p_cav)`: the Dirichlet terms.
    fn add_boundary_terms(&mut self) {
        let (n_phi, n_r) = (self.geometry.n_phi, self.geometry.radii.len() - 1);
        for (m, q) in self.q.iter_mut().enumerate() {
            let [inner, outer] = self.rim[m];
            let j = m % n_phi;
            if inner != 0.0 {
                *q -= inner * (self.solver.bc_of(j) - self.p_cav);
            }
            if outer != 0.0 {
                *q -= outer * (self.solver.bc_of(n_r * n_phi + j) - self.p_cav);
            }
        }
    }

    /// The QP on the assembled operator with the current `q`; `w` and
    /// the active set warm-started from the last solve.
    fn solve_qp(&mut self) -> Result<u32, SolverError> {
        let n = self.q.len();
        let q = std::mem::take(&mut self.q);
        let mut w = std::mem::take(&mut self.w);
        let mut active = std::mem::take(&mut self.active);
        let r = match self.method {
            // An M-matrix: the active set terminates (Hintermueller, Ito,
            // Kunisch); the cap only guards against a bug.
            QpMethod::ActiveSet => self
                .solver
                .active_set(&q, &mut active, &mut w, n as u32 + 2),
            QpMethod::Clarabel => self.solver.clarabel(&q, &mut active, &mut w),
        };
        (self.q, self.w, self.active) = (q, w, active);
        r
    }

    /// `lambda = K w + q` into `self.lambda`, the multiplier (the flux
    /// defect of the cavitated nodes), from the exact residual.
    fn multiplier(&mut self) {
        self.solver.k_times(&self.w, &mut self.lambda);
        let q = &self.q;
        self.lambda.iter_mut().zip(q).for_each(|(l, q)| *l += q);
    }

    /// Pressures, loads and inflow from the QP's `w`, the film fraction
    /// from `theta` at the unknowns.
    fn finish(&self, pose: &Pose, theta_unknowns: &[f64], iterations: u32) -> Jfo2dSolution {
        let s = &self.solver;
        let (n_phi, n_r) = (self.geometry.n_phi, self.geometry.radii.len() - 1);
        let nodes = s.mesh.nodes();
        let mut pressure = vec![0.0; nodes];
        let mut theta = vec![1.0; nodes];
        for node in 0..nodes {
            let ring = node / n_phi;
            if ring == 0 || ring == n_r {
                pressure[node] = s.bc_of(node);
            } else {
                pressure[node] = self.p_cav + self.w[node - n_phi];
                theta[node] = theta_unknowns[node - n_phi];
            }
        }
        let mut inflow = 0.0;
        for (m, [inner, outer]) in self.rim.iter().enumerate() {
            let (j, p) = (m % n_phi, self.p_cav + self.w[m]);
            inflow += inner * (s.bc_of(j) - p) + outer * (s.bc_of(n_r * n_phi + j) - p);
        }
        let loads: [f64; 3] = std::array::from_fn(|k| {
            s.load[k]
                .iter()
                .zip(&pressure)
                .map(|(g, p)| g * (p - pose.p_cylinder))
                .sum()
        });
        let (mut cavitated, mut land) = (0.0, 0.0);
        for (g, t) in s.load[0].iter().zip(&theta) {
            land += g;
            if *t < 1.0 - 1e-9 {
                cavitated += g;
            }
        }
        let modal = match self.bend {
            Some(_) => s.modal_loads(&pressure, pose.p_suction, pose.p_cylinder),
            None => [0.0; MAX_BEND_MODES],
        };
        Jfo2dSolution {
            modal,
            p_min: pressure.iter().copied().fold(f64::INFINITY, f64::min),
            force: s.params.port_area() * (pose.p_suction - pose.p_cylinder) + loads[0],
            moment_x: loads[1],
            moment_y: loads[2],
            cavitated_area_fraction: cavitated / land,
            theta_min: theta.iter().copied().fold(1.0, f64::min),
            oil_volume: 0.0,
            boundary_inflow: inflow,
            balance_error: 0.0,
            step_order: 0,
            positivity_fallback: false,
            local_error: None,
            qp_iterations: iterations,
            pressure,
            theta,
        }
    }

    /// The film at rest as `reynolds` sees it at `pose` (its rates the
    /// squeeze `V'`): the quasi-static solve at the start of a history and
    /// for a film without a time.
    pub fn solve_quasi_static<'a>(
        &mut self,
        at: impl Into<FilmGap<'a>>,
    ) -> Result<Jfo2dSolution, SolverError> {
        let at = at.into();
        let pose = self.assemble_at(at)?;
        if let FilmGap::Bent(b) = at {
            let mut q = std::mem::take(&mut self.q);
            self.bent_rate_terms(b.rate, &mut q);
            self.q = q;
        } else {
            self.pose_rate_terms(&pose);
        }
        self.add_boundary_terms();
        let iterations = self.solve_qp()?;
        let n = self.q.len();
        let mut sol = self.finish(&pose, &vec![1.0; n], iterations);
        sol.oil_volume = self.volume.iter().sum::<f64>() + self.rim_volume;
        Ok(sol)
    }

    /// Assembles the operator under `at`; returns the pose (a bent reed's
    /// at the port).
    fn assemble_at(&mut self, at: FilmGap) -> Result<Pose, SolverError> {
        match at {
            FilmGap::Pose(p) => {
                if self.bend.is_some() {
                    return Err(SolverError::Case(
                        "the 2-D jfo film bends with a reed: it takes the reed's shape, not a pose"
                            .into(),
                    ));
                }
                self.assemble(p)?;
                Ok(*p)
            }
            FilmGap::Bent(s) => self.assemble_bent(s),
        }
    }

    /// The squeeze term of a pose's rates at the interior nodes.
    fn pose_rate_terms(&mut self, pose: &Pose) {
        let g = &self.geometry;
        let n_phi = g.n_phi;
        for (m, q) in self.q.iter_mut().enumerate() {
            let (ring, j) = (m / n_phi, m % n_phi);
            let hat = g.hat[ring];
            let centre = j as f64 * g.dphi;
            let (s, c) = centre.sin_cos();
            // integral_strip (cos, sin) dphi = 2 sin(dphi/2) (cos, sin) phi_j.
            let chord = 2.0 * (0.5 * g.dphi).sin();
            let tilt_rate = chord * (pose.tilt_rate_x * c + pose.tilt_rate_y * s);
            *q = pose.gap_rate * g.dphi * hat[2] + tilt_rate * hat[3];
        }
    }

    /// Sets the committed contents to a full film at `pose`, no step before.
    pub fn reset_full_film<'a>(&mut self, at: impl Into<FilmGap<'a>>) -> Result<(), SolverError> {
        self.assemble_at(at.into())?;
        self.history.reset(&self.volume);
        self.steps.clear();
        self.active.iter_mut().for_each(|a| *a = false);
        self.w.iter_mut().for_each(|w| *w = 0.0);
        Ok(())
    }

    /// One step of length `dt` from the committed contents to `pose` (its
    /// rates are not used: the step sees the change of the volumes): BDF2
    /// once a step has been committed, Euler for the first and for a BDF2
    /// step that would leave `theta_f < 0`. [`Self::commit`] accepts it.
    pub fn step<'a>(
        &mut self,
        at: impl Into<FilmGap<'a>>,
        dt: f64,
    ) -> Result<&Jfo2dSolution, SolverError> {
        check("time step dt (s)", dt, "finite and > 0", |v| v > 0.0)?;
        let at = at.into();
        let key = (dt, at.key());
        if self.steps.touch(&key) {
            return self.steps.front_solution().ok_or_else(|| {
                SolverError::Qp("the 2-D jfo film's step cache lost a step it holds".into())
            });
        }
        let pose = self.assemble_at(at)?;
        let mut sol = self.step_with(&pose, self.history.weights(dt, false))?;
        if sol.theta_min < -THETA_ROUND_OFF {
            sol = self.step_with(&pose, self.history.weights(dt, true))?;
            sol.positivity_fallback = true;
        }
        Ok(self
            .steps
            .insert(key, sol, &self.mass_pending, &self.active))
    }

    /// The local error of the step [`Self::step`] takes to `pose` in `dt`
    /// and its order (None while the history is short), as the 1-D film's
    /// [`crate::film::cavitation::CavitatingFilm::step_error`]; here the
    /// estimate comes with the step (its cost is small beside the
    /// factorisation's).
    pub fn step_error<'a>(
        &mut self,
        at: impl Into<FilmGap<'a>>,
        dt: f64,
    ) -> Result<Option<(f64, u8)>, SolverError> {
        let s = self.step(at, dt)?;
        Ok(s.local_error.map(|e| (e, s.step_order)))
    }

    /// The step with weights `w` on the assembled operator.
    fn step_with(&mut self, pose: &Pose, w: StepWeights) -> Result<Jfo2dSolution, SolverError> {
        for (i, q) in self.q.iter_mut().enumerate() {
            *q = w.a[0] * self.volume[i] + self.history.known_rate(&w, i);
        }
        self.add_boundary_terms();
        let iterations = self.solve_qp()?;
        self.multiplier();
        let lambda = &self.lambda;
        let mut theta = vec![1.0; self.q.len()];
        let mut oil = 0.0;
        for (i, t) in theta.iter_mut().enumerate() {
            // From the exact residual at every node (a free node's lambda
            // is round-off), so that the balance holds to round-off.
            *t = 1.0 - lambda[i] / (w.a[0] * self.volume[i]);
            self.mass_pending[i] = *t * self.volume[i];
            oil += self.mass_pending[i];
        }
        let mut sol = self.finish(pose, &theta, iterations);
        sol.oil_volume = oil + self.rim_volume;
        sol.step_order = w.order;
        sol.balance_error =
            w.dt * (w.a[0] * oil + self.history.known_total(&w) - sol.boundary_inflow);
        let (n_phi, n) = (self.solver.mesh().n_phi(), self.volume.len());
        sol.local_error =
            self.history
                .error(&w, &self.mass_pending, &self.volume, &self.active, |m| {
                    let (ring, j) = (m / n_phi, m % n_phi);
                    [
                        m.checked_sub(n_phi).unwrap_or(NO_NEIGHBOUR),
                        if m + n_phi < n {
                            m + n_phi
                        } else {
                            NO_NEIGHBOUR
                        },
                        ring * n_phi + (j + 1) % n_phi,
                        ring * n_phi + (j + n_phi - 1) % n_phi,
                    ]
                });
        Ok(sol)
    }

    /// Accepts the last [`Self::step`].
    pub fn commit(&mut self) {
        self.steps.commit_front(&mut self.history);
    }

    /// The committed oil volume of the interior control volumes (the
    /// balanced part; the solutions' `oil_volume` adds the rims'), m^3.
    pub fn committed_oil_volume(&self) -> f64 {
        self.history.mass().iter().sum()
    }
}

#[cfg(test)]
#[path = "jfo_tests.rs"]
mod tests;
