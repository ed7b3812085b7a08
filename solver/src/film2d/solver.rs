//! The 2-D film solver: assembly of `K_II` and the four right-hand sides
//! on the polar Q1 mesh, faer's sparse Cholesky (symbolic analysis once per
//! mesh, numeric factorisation per pose into owned workspaces), and the
//! loads `F`, `M_x`, `M_y` and damping matrix by linearity.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky,
    SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};
use stiction_mesh::annulus::{CellPoint, RULE_POINTS};
use stiction_mesh::quadrature::GaussLegendre;
use stiction_mesh::AnnulusMesh;

use super::cells::{Cells, UPPER_PAIRS};
use super::ordering::{compress_columns, nested_dissection, Ordering2d};
use super::split::Split;
use super::{Film2dParams, Pose};
use crate::SolverError;

/// Mesh and factorisation settings of the 2-D film.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Film2dSettings {
    /// Radial cells (>= 2).
    pub n_r: usize,
    /// Angular cells (>= 8).
    pub n_phi: usize,
    /// Grading toward both rims, as the 1-D mesh (>= 1).
    pub grading: f64,
    /// Fill-reducing ordering of the unknowns.
    pub ordering: Ordering2d,
    /// Force faer's simplicial (Some(false)) or supernodal (Some(true))
    /// factorisation; None lets faer choose by its flop ratio (which picks
    /// simplicial at 64 x 256, three times slower there: see BENCHMARKS.md).
    pub supernodal: Option<bool>,
    /// Split the ring in two halves factorised in parallel and joined
    /// through their interface (with nested dissection only; the halves
    /// are always supernodal): see [`super::split`].
    pub split: bool,
}

impl Default for Film2dSettings {
    fn default() -> Self {
        Self {
            n_r: 32,
            n_phi: 128,
            grading: 1.0,
            ordering: Ordering2d::NestedDissection,
            supernodal: Some(true),
            split: true,
        }
    }
}

/// A solve at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Film2dSolution {
    /// Nodal pressures at the pose's rates (every node, ring by ring), Pa.
    pub pressure: Vec<f64>,
    /// `F = A_p (P_s - P_c) + integral (p - P_c) dA`, N.
    pub force: f64,
    /// `M_x = integral (p - P_c) x dA`, `M_y = integral (p - P_c) y dA`, N m.
    pub moment_x: f64,
    pub moment_y: f64,
    /// `C_ij = -dQ_i/dqdot_j`, rows `F, M_x, M_y`, columns `hdot_v, adot_x,
    /// adot_y` (N s/m, N s, N m s).
    pub damping: [[f64; 3]; 3],
    /// The smallest nodal pressure, Pa.
    pub p_min: f64,
}

const NONE: usize = usize::MAX;

/// The 2-D Reynolds solver on one mesh.
pub struct Film2dSolver {
    pub(super) mesh: AnnulusMesh,
    pub(super) params: Film2dParams,
    pub(super) settings: Film2dSettings,
    /// Interior unknowns: rings 1..n_r-1.
    pub(super) n: usize,
    pub(super) col_ptr: Vec<usize>,
    pub(super) row_idx: Vec<usize>,
    pub(super) values: Vec<f64>,
    /// Per cell, per local pair `(a, b)` (`4 a + b`): the CSC slot of an
    /// interior-interior upper entry, or NONE.
    pub(super) slots: Vec<[usize; 16]>,
    /// The quadrature points of ring `i`'s cell at angle index 0.
    pub(super) rules: Vec<Vec<CellPoint>>,
    /// `cos, sin` at the angular Gauss points of every angular cell.
    pub(super) trig: Vec<[(f64, f64); RULE_POINTS]>,
    /// `cos, sin` at the node angles.
    pub(super) node_trig: Vec<(f64, f64)>,
    /// Per ring, per quadrature point, per upper pair: `w (N_a,r N_b,r +
    /// N_a,phi N_b,phi / r^2) / (12 mu)`; the cell matrix is the sum of
    /// these times `h^3`.
    pub(super) stiffness: Vec<Vec<[f64; 10]>>,
    /// `-b` of a unit `hdot_v`, `adot_x`, `adot_y` at the unknowns.
    pub(super) rate_rhs: Vec<f64>,
    /// Dirichlet pressures of the two boundary rings at the current pose.
    pub(super) bc: Vec<f64>,
    /// A floor under the Dirichlet pressures (the cavitation pressure in a
    /// cavitating solve: a meniscus cannot pull the edge below it).
    pub(super) bc_floor: f64,
    /// `g_k[node] = integral N_node w_k dA`, `w = (1, x, y)`.
    pub(super) load: [Vec<f64>; 3],
    pub(super) factor: Factor,
    /// Four right-hand sides, column after column (lift, unit rates).
    pub(super) rhs: Vec<f64>,
    /// A bending reed's modes on this mesh (see [`super::bend`]).
    pub(super) bend: Option<Box<super::bend::Bend>>,
    /// The curvature's residual gap of the shape being assembled, at the
    /// quadrature points and the boundary nodes (None: the affine gap).
    pub(super) bend_residual: Option<(Vec<f64>, Vec<f64>)>,
}

/// The factorisation of `K_II` (or of its pinned form).
// One per solver: the size of the unboxed variant does not matter.
#[allow(clippy::large_enum_variant)]
pub(super) enum Factor {
    /// One sparse Cholesky of the whole system.
    Whole {
        symbolic: SymbolicCholesky<usize>,
        l_values: Vec<f64>,
        work: MemBuffer,
        /// The values factorised (pinned rows for the cavitating QP).
        factored: Vec<f64>,
    },
    /// Two halves in parallel and their interface.
    Split(Box<Split>),
}

impl std::fmt::Debug for Film2dSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Film2dSolver")
            .field("n_r", &self.mesh.n_r())
            .field("n_phi", &self.mesh.n_phi())
            .field("unknowns", &self.n)
            .field("factor_nnz", &self.factor_nnz())
            .finish()
    }
}

impl Film2dSolver {
    /// The mesh, the pattern of `K_II`, the ordering and the symbolic
    /// factorisation, and every workspace.
    pub fn new(params: Film2dParams, settings: Film2dSettings) -> Result<Self, SolverError> {
        Self::with_stencil(params, settings, false)
    }

    /// As [`Self::new`]; with `five_point` the pattern holds only the
    /// couplings along a ray and along a ring (the two-point fluxes of
    /// [`super::Jfo2dFilm`]: a third of Q1's fill), and the Q1 assembly is
    /// not to be used.
    pub(super) fn with_stencil(
        params: Film2dParams,
        settings: Film2dSettings,
        five_point: bool,
    ) -> Result<Self, SolverError> {
        params.validate()?;
        let mesh = AnnulusMesh::new(
            params.r_inner,
            params.r_outer,
            settings.n_r,
            settings.n_phi,
            settings.grading,
        )?;
        let (n_r, n_phi) = (mesh.n_r(), mesh.n_phi());
        let n = (n_r - 1) * n_phi;
        let unknown = |node: usize| {
            let ring = node / n_phi;
            (ring > 0 && ring < n_r).then(|| node - n_phi)
        };
        // The upper triangle's pattern, column by column.
        let mut columns: Vec<Vec<usize>> = vec![Vec::with_capacity(9); n];
        for i in 0..n_r {
            for j in 0..n_phi {
                let nodes = mesh.cell_nodes(i, j);
                for (la, &a) in nodes.iter().enumerate() {
                    for (lb, &b) in nodes.iter().enumerate() {
                        // Corners 0-2 and 1-3 are the cell's diagonals.
                        if five_point && (la + lb == 2 || la + lb == 4) && la != lb {
                            continue;
                        }
                        if let (Some(ia), Some(ib)) = (unknown(a), unknown(b)) {
                            if ia <= ib {
                                columns[ib].push(ia);
                            }
                        }
                    }
                }
            }
        }
        let (col_ptr, row_idx) = compress_columns(columns);
        let mut slots = Vec::with_capacity(n_r * n_phi);
        for i in 0..n_r {
            for j in 0..n_phi {
                let nodes = mesh.cell_nodes(i, j);
                let mut s = [NONE; 16];
                for (la, &a) in nodes.iter().enumerate() {
                    for (lb, &b) in nodes.iter().enumerate() {
                        if let (Some(ia), Some(ib)) = (unknown(a), unknown(b)) {
                            if ia <= ib {
                                let col = &row_idx[col_ptr[ib]..col_ptr[ib + 1]];
                                // The pattern was built from these pairs.
                                if let Ok(k) = col.binary_search(&ia) {
                                    s[4 * la + lb] = col_ptr[ib] + k;
                                }
                            }
                        }
                    }
                }
                slots.push(s);
            }
        }
        let gauss = GaussLegendre::new(RULE_POINTS);
        let rules: Vec<Vec<CellPoint>> = (0..n_r).map(|i| mesh.cell_rule(i, 0, &gauss)).collect();
        let dphi = mesh.dphi();
        let offsets: Vec<f64> = rules[0][..RULE_POINTS].iter().map(|p| p.phi).collect();
        let trig: Vec<[(f64, f64); RULE_POINTS]> = (0..n_phi)
            .map(|j| {
                std::array::from_fn(|q| {
                    let (s, c) = (j as f64 * dphi + offsets[q]).sin_cos();
                    (c, s)
                })
            })
            .collect();
        let mut load = [
            vec![0.0; mesh.nodes()],
            vec![0.0; mesh.nodes()],
            vec![0.0; mesh.nodes()],
        ];
        for i in 0..n_r {
            for j in 0..n_phi {
                let nodes = mesh.cell_nodes(i, j);
                for (q, p) in rules[i].iter().enumerate() {
                    let (c, s) = trig[j][q % RULE_POINTS];
                    let w = [p.weight, p.weight * p.r * c, p.weight * p.r * s];
                    for (la, &a) in nodes.iter().enumerate() {
                        for k in 0..3 {
                            load[k][a] += w[k] * p.n[la];
                        }
                    }
                }
            }
        }
        let c12 = 1.0 / (12.0 * params.viscosity);
        let stiffness: Vec<Vec<[f64; 10]>> = rules
            .iter()
            .map(|points| {
                points
                    .iter()
                    .map(|p| {
                        let inv_r2 = 1.0 / (p.r * p.r);
                        UPPER_PAIRS.map(|(a, b)| {
                            p.weight
                                * c12
                                * (p.dn_dr[a] * p.dn_dr[b] + p.dn_dphi[a] * p.dn_dphi[b] * inv_r2)
                        })
                    })
                    .collect()
            })
            .collect();
        // -b_k = -integral w_k N dA at the unknowns, w = (1, x, y): the load
        // vectors' interior part.
        let mut rate_rhs = vec![0.0; 3 * n];
        for k in 0..3 {
            for m in 0..n {
                rate_rhs[k * n + m] = -load[k][m + n_phi];
            }
        }
        let node_trig: Vec<(f64, f64)> = (0..n_phi)
            .map(|j| {
                let (s, c) = (j as f64 * dphi).sin_cos();
                (c, s)
            })
            .collect();
        let nnz = row_idx.len();
        let factor = if settings.split && settings.ordering == Ordering2d::NestedDissection {
            Factor::Split(Box::new(Split::new(n_r, n_phi, &col_ptr, &row_idx, 4)?))
        } else {
            whole_factor(n, n_phi, &col_ptr, &row_idx, &settings)?
        };
        Ok(Self {
            factor,
            rhs: vec![0.0; 4 * n],
            values: vec![0.0; nnz],
            mesh,
            params,
            settings,
            n,
            col_ptr,
            row_idx,
            slots,
            rules,
            trig,
            node_trig,
            stiffness,
            rate_rhs,
            bc: vec![0.0; 2 * n_phi],
            bend: None,
            bend_residual: None,
            bc_floor: f64::NEG_INFINITY,
            load,
        })
    }

    /// The mesh.
    pub fn mesh(&self) -> &AnnulusMesh {
        &self.mesh
    }

    /// The settings the solver was built with.
    pub fn settings(&self) -> &Film2dSettings {
        &self.settings
    }

    /// Interior unknowns.
    pub fn unknowns(&self) -> usize {
        self.n
    }

    /// Stored entries of the Cholesky factor `L`.
    pub fn factor_nnz(&self) -> usize {
        match &self.factor {
            Factor::Whole { symbolic, .. } => symbolic.len_val(),
            Factor::Split(s) => s.factor_nnz(),
        }
    }

    /// faer's factorisation in use: "supernodal" or "simplicial", and
    /// "split-supernodal" for the two halves.
    pub fn factorization_kind(&self) -> &'static str {
        match &self.factor {
            Factor::Whole { symbolic, .. } => match symbolic.raw() {
                SymbolicCholeskyRaw::Simplicial(_) => "simplicial",
                SymbolicCholeskyRaw::Supernodal(_) => "supernodal",
            },
            Factor::Split(_) => "split-supernodal",
        }
    }

    /// `g_k = integral N w_k dA` for `w = (1, x, y)` over every node: the
    /// loads of a nodal pressure field are `g_k . (p - P_c)`.
    pub fn load_vectors(&self) -> &[Vec<f64>; 3] {
        &self.load
    }

    /// The Dirichlet pressures of the port-edge ring and the rim ring at
    /// `pose`, `2 n_phi` values (ring 0, then ring n_r).
    pub(super) fn boundary_pressures(&mut self, pose: &Pose) {
        let n_phi = self.mesh.n_phi();
        let (ri, ro) = (self.params.r_inner, self.params.r_outer);
        let m = self.params.meniscus();
        let residual = |k: usize| match &self.bend_residual {
            Some((_, edges)) => edges[k],
            None => 0.0,
        };
        for j in 0..n_phi {
            let (c, s) = self.node_trig[j];
            let tilt = pose.tilt_x * c + pose.tilt_y * s;
            let inner = if self.params.inner_meniscus {
                m / (pose.gap + ri * tilt + residual(j))
            } else {
                0.0
            };
            self.bc[j] = (pose.p_suction - inner).max(self.bc_floor);
            self.bc[n_phi + j] = (pose.p_cylinder
                - m / (pose.gap + ro * tilt + residual(n_phi + j)))
            .max(self.bc_floor);
        }
    }

    /// The Dirichlet value of boundary node `node` (from [`Self::boundary_pressures`]).
    pub(super) fn bc_of(&self, node: usize) -> f64 {
        let n_phi = self.mesh.n_phi();
        if node < n_phi {
            self.bc[node]
        } else {
            self.bc[n_phi + node % n_phi]
        }
    }

    /// Assembles `K_II` (into the CSC values) and the four right-hand
    /// sides: `-K_ID p_D`, and `-b` of a unit `hdot_v`, `adot_x`, `adot_y`
    /// (pose-independent, copied). Only `h^3` at the quadrature points
    /// depends on the pose: the products of shape derivatives and weights
    /// are kept per ring. With the split, each half assembles its own
    /// cells (in parallel) and the global system is their sum.
    pub(super) fn assemble(&mut self, pose: &Pose) {
        let (n_r, n_phi, n) = (self.mesh.n_r(), self.mesh.n_phi(), self.n);
        self.rhs[n..].copy_from_slice(&self.rate_rhs);
        self.boundary_pressures(pose);
        let cells = Cells {
            rules: &self.rules,
            stiffness: &self.stiffness,
            trig: &self.trig,
            bc: &self.bc,
            residual: self.bend_residual.as_ref().map(|(r, _)| &r[..]),
        };
        if let Factor::Split(split) = &mut self.factor {
            split.assemble(&cells, pose, &mut self.values, &mut self.rhs[..n]);
            return;
        }
        self.values.iter_mut().for_each(|v| *v = 0.0);
        self.rhs[..n].iter_mut().for_each(|v| *v = 0.0);
        for i in 0..n_r {
            for j in 0..n_phi {
                let ke = cells.matrix(i, j, pose);
                let nodes = self.mesh.cell_nodes(i, j);
                let slots = &self.slots[i * n_phi + j];
                for (la, &a) in nodes.iter().enumerate() {
                    let ring = a / n_phi;
                    if ring == 0 || ring == n_r {
                        continue;
                    }
                    let ia = a - n_phi;
                    for (lb, &b) in nodes.iter().enumerate() {
                        let ring_b = b / n_phi;
                        if ring_b == 0 || ring_b == n_r {
                            self.rhs[ia] -= ke[4 * la + lb] * self.bc_of(b);
                        } else if slots[4 * la + lb] != NONE {
                            self.values[slots[4 * la + lb]] += ke[4 * la + lb];
                        }
                    }
                }
            }
        }
    }

    /// Factorises the assembled `K_II`, with the rows and columns of
    /// `active` replaced by the identity (same pattern: the symbolic
    /// analysis is reused).
    pub(super) fn factorize(&mut self, active: Option<&[bool]>) -> Result<(), SolverError> {
        let n = self.n;
        match &mut self.factor {
            Factor::Split(split) => split.factor(active),
            Factor::Whole {
                symbolic,
                l_values,
                work,
                factored,
            } => {
                factored.copy_from_slice(&self.values);
                if let Some(active) = active {
                    for c in 0..n {
                        for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                            let r = self.row_idx[k];
                            if active[r] || active[c] {
                                factored[k] = if r == c { 1.0 } else { 0.0 };
                            }
                        }
                    }
                }
                let pattern =
                    SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx);
                symbolic
                    .factorize_numeric_llt(
                        l_values,
                        SparseColMatRef::new(pattern, factored),
                        Side::Upper,
                        Default::default(),
                        Par::Seq,
                        MemStack::new(work),
                        Default::default(),
                    )
                    .map(|_| ())
                    .map_err(|e| SolverError::Factorization(format!("{e:?}")))
            }
        }
    }

    /// Solves the last factorised system for the `k` columns of `rhs` in place.
    pub(super) fn solve_factored(&mut self, rhs: &mut [f64], k: usize) {
        let n = self.n;
        match &mut self.factor {
            Factor::Split(split) => split.solve(rhs, k),
            Factor::Whole {
                symbolic,
                l_values,
                work,
                ..
            } => LltRef::new(symbolic, l_values).solve_in_place_with_conj(
                Conj::No,
                MatMut::from_column_major_slice_mut(&mut rhs[..n * k], n, k),
                Par::Seq,
                MemStack::new(work),
            ),
        }
    }

    /// The pressures, loads and damping at `pose`.
    pub fn solve(&mut self, pose: &Pose) -> Result<Film2dSolution, SolverError> {
        pose.validate(self.params.r_outer)?;
        self.assemble(pose);
        let n = self.n;
        self.factorize(None)?;
        let mut rhs = std::mem::take(&mut self.rhs);
        self.solve_factored(&mut rhs, 4);
        self.rhs = rhs;
        let n_phi = self.mesh.n_phi();
        let nodes = self.mesh.nodes();
        // The lift solution with its boundary values, and the three rate
        // responses (zero on the boundary), as nodal fields.
        let mut fields = vec![vec![0.0; nodes]; 4];
        for node in 0..nodes {
            let ring = node / n_phi;
            if ring == 0 || ring == self.mesh.n_r() {
                fields[0][node] = self.bc_of(node);
            } else {
                for k in 0..4 {
                    fields[k][node] = self.rhs[k * n + node - n_phi];
                }
            }
        }
        let dot = |g: &[f64], f: &[f64], shift: f64| -> f64 {
            g.iter().zip(f).map(|(g, p)| g * (p - shift)).sum()
        };
        let gas = self.params.port_area() * (pose.p_suction - pose.p_cylinder);
        let mut lift = [0.0; 3];
        let mut damping = [[0.0; 3]; 3];
        for i in 0..3 {
            lift[i] =
                dot(&self.load[i], &fields[0], pose.p_cylinder) + if i == 0 { gas } else { 0.0 };
            for k in 0..3 {
                damping[i][k] = -dot(&self.load[i], &fields[k + 1], 0.0);
            }
        }
        let rates = [pose.gap_rate, pose.tilt_rate_x, pose.tilt_rate_y];
        let loads: Vec<f64> = (0..3)
            .map(|i| lift[i] - (0..3).map(|k| damping[i][k] * rates[k]).sum::<f64>())
            .collect();
        let pressure: Vec<f64> = (0..nodes)
            .map(|m| fields[0][m] + (0..3).map(|k| rates[k] * fields[k + 1][m]).sum::<f64>())
            .collect();
        let p_min = pressure.iter().copied().fold(f64::INFINITY, f64::min);
        Ok(Film2dSolution {
            pressure,
            force: loads[0],
            moment_x: loads[1],
            moment_y: loads[2],
            damping,
            p_min,
        })
    }
}

/// The whole system's symbolic analysis with the ordering of `settings`.
fn whole_factor(
    n: usize,
    n_phi: usize,
    col_ptr: &[usize],
    row_idx: &[usize],
    settings: &Film2dSettings,
) -> Result<Factor, SolverError> {
    let pattern = SymbolicSparseColMatRef::new_checked(n, n, col_ptr, None, row_idx);
    let (fwd, inv) = nested_dissection(n / n_phi, n_phi);
    let symbolic = factorize_symbolic_cholesky(
        pattern,
        Side::Upper,
        match settings.ordering {
            Ordering2d::NestedDissection => {
                SymmetricOrdering::Custom(PermRef::new_checked(&fwd, &inv, n))
            }
            Ordering2d::Amd => SymmetricOrdering::Amd,
            Ordering2d::Natural => SymmetricOrdering::Identity,
        },
        CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: match settings.supernodal {
                Some(true) => SupernodalThreshold::FORCE_SUPERNODAL,
                Some(false) => SupernodalThreshold::FORCE_SIMPLICIAL,
                None => SupernodalThreshold::AUTO,
            },
            ..Default::default()
        },
    )
    .map_err(|e| SolverError::Factorization(format!("symbolic analysis: {e:?}")))?;
    let work = MemBuffer::new(StackReq::any_of(&[
        symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
        symbolic.solve_in_place_scratch::<f64>(4, Par::Seq),
    ]));
    Ok(Factor::Whole {
        l_values: vec![0.0; symbolic.len_val()],
        symbolic,
        work,
        factored: vec![0.0; row_idx.len()],
    })
}

#[cfg(test)]
#[path = "solver_tests.rs"]
mod tests;
