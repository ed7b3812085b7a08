//! The 2-D film's system split in two halves of the ring, factorised in
//! parallel (substructuring).
//!
//! Two radial grid lines, `j = 0` and `j = n_phi / 2`, form the interface
//! `S`; they cut the ring into the strips `A` and `B`. Every cell lies on
//! one side, so `K = K^A + K^B`, each assembled from its own cells over its
//! strip and the interface. Each half is ordered by nested dissection of
//! its strip with the interface last, so its Cholesky factor ends in the
//! block `L_SS^h` with `L_SS^h L_SS^h^T = K_SS^h - K_Sh K_hh^{-1} K_hS`: the
//! half's Schur complement. The interface's Schur complement is the dense
//! `S = sum_h L_SS^h L_SS^h^T`, and with `S = L_S L_S^T` a solve is:
//!
//! 1. each half (in parallel): `L^h [y_h; z_h] = [f_h; f_S^h]` (`f_S`
//!    given to half `A` whole, `0` to `B`);
//! 2. `x_S = S^{-1} sum_h L_SS^h z_h` (dense);
//! 3. each half (in parallel): `L^h^T [x_h; x_S] = [y_h; L_SS^h^T x_S]`.
//!
//! The two factorisations, the bulk of the work, run on two threads
//! (`rayon::join`); the interface has `2 (n_r - 1)` unknowns.
//!
//! A row pinned to the identity (the cavitating QP's active set) is pinned
//! in the half that owns it; on the interface each half carries `1/2` on
//! the diagonal, so that `S` holds the identity's row.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::matmul::triangular::{matmul, BlockStructure};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::sparse::linalg::cholesky::supernodal::SupernodalLltRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Accum, Conj, MatMut, MatRef, Par, Side};

use super::cells::Cells;
use super::ordering::{compress_columns, nd_rect};
use super::Pose;
use crate::SolverError;

const NONE: usize = usize::MAX;

/// The supernodal factor of a half (its analysis forces supernodal).
fn supernodal<'a>(
    symbolic: &'a SymbolicCholesky<usize>,
    l_values: &'a [f64],
) -> SupernodalLltRef<'a, usize, f64> {
    match symbolic.raw() {
        SymbolicCholeskyRaw::Supernodal(s) => SupernodalLltRef::new(s, l_values),
        SymbolicCholeskyRaw::Simplicial(_) => unreachable!("the split factors are supernodal"),
    }
}

/// One half of the ring: its cells, its unknowns (strip, then interface),
/// the upper-triangle pattern in that order, the symbolic factorisation
/// and the workspaces.
struct Half {
    /// Angular cells `j0..j1` (every ring).
    j0: usize,
    j1: usize,
    /// Local index of each of the cells' four nodes (NONE: a Dirichlet
    /// node), and the index into `bc` of the Dirichlet ones.
    rows: Vec<[usize; 4]>,
    bc_index: Vec<[usize; 4]>,
    /// Per cell, per local pair `4 a + b`: the slot of an upper entry.
    slots: Vec<[usize; 16]>,
    /// The global unknown of each local one, and the global CSC slot of
    /// each local slot.
    global: Vec<usize>,
    /// The global unknown at each position of the factor (faer
    /// postorders the elimination tree; the interface stays last).
    factor_global: Vec<usize>,
    global_slot: Vec<usize>,
    n_own: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    values: Vec<f64>,
    /// The values factorised (pinned rows for the cavitating QP).
    factored: Vec<f64>,
    /// `-K_hD p_D` at the local unknowns.
    lift: Vec<f64>,
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    work: MemBuffer,
    /// Local right-hand sides and solutions, column after column.
    x: Vec<f64>,
    /// `L_SS^h`, dense, column-major (lower triangle).
    l_ss: Vec<f64>,
}

impl Half {
    /// The half over angular cells `j0..j1` whose strip is grid lines
    /// `j0 + 1 .. j1 - 1`, with the interface `interface` (global unknowns).
    #[allow(clippy::too_many_arguments)] // one half: its extent and the global pattern
    fn new(
        n_r: usize,
        n_phi: usize,
        j0: usize,
        j1: usize,
        interface: &[usize],
        global_col_ptr: &[usize],
        global_row_idx: &[usize],
        max_rhs: usize,
    ) -> Result<Self, SolverError> {
        let m = n_r - 1;
        let n_global = m * n_phi;
        let mut global = Vec::new();
        nd_rect(0, m, j0 + 1, j1, n_phi, &mut global);
        let n_own = global.len();
        global.extend_from_slice(interface);
        let n = global.len();
        let mut local = vec![NONE; n_global];
        for (k, &g) in global.iter().enumerate() {
            local[g] = k;
        }
        // The local unknown of a node, NONE on the Dirichlet rings.
        let node_local = |node: usize| {
            let ring = node / n_phi;
            if ring == 0 || ring == n_r {
                NONE
            } else {
                local[node - n_phi]
            }
        };
        // The corners in the order of the shape functions
        // (`AnnulusMesh::cell_nodes`).
        let cell_nodes = |i: usize, j: usize| {
            let jn = (j + 1) % n_phi;
            [
                i * n_phi + j,
                (i + 1) * n_phi + j,
                (i + 1) * n_phi + jn,
                i * n_phi + jn,
            ]
        };
        let mut columns: Vec<Vec<usize>> = vec![Vec::with_capacity(9); n];
        let mut rows = Vec::with_capacity(n_r * (j1 - j0));
        let mut bc_index = Vec::with_capacity(rows.capacity());
        for i in 0..n_r {
            for j in j0..j1 {
                let nodes = cell_nodes(i, j);
                let r = nodes.map(node_local);
                let b = nodes.map(|node| {
                    if node < n_phi {
                        node
                    } else {
                        n_phi + node % n_phi
                    }
                });
                for &a in &r {
                    for &c in &r {
                        if a != NONE && c != NONE && a <= c {
                            columns[c].push(a);
                        }
                    }
                }
                rows.push(r);
                bc_index.push(b);
            }
        }
        let (col_ptr, row_idx) = compress_columns(columns);
        let find = |ptr: &[usize], idx: &[usize], r: usize, c: usize| {
            idx[ptr[c]..ptr[c + 1]]
                .binary_search(&r)
                .map(|k| ptr[c] + k)
                .ok()
        };
        let slots = rows
            .iter()
            .map(|r| {
                let mut s = [NONE; 16];
                for la in 0..4 {
                    for lb in 0..4 {
                        let (a, b) = (r[la], r[lb]);
                        if a != NONE && b != NONE && a <= b {
                            s[4 * la + lb] = find(&col_ptr, &row_idx, a, b).unwrap_or(NONE);
                        }
                    }
                }
                s
            })
            .collect();
        let mut global_slot = vec![NONE; row_idx.len()];
        for c in 0..n {
            for k in col_ptr[c]..col_ptr[c + 1] {
                let (gr, gc) = (global[row_idx[k]], global[c]);
                let (gr, gc) = (gr.min(gc), gr.max(gc));
                global_slot[k] = find(global_col_ptr, global_row_idx, gr, gc).ok_or_else(|| {
                    SolverError::Factorization(
                        "the split's pattern is not inside the global one".into(),
                    )
                })?;
            }
        }
        let pattern = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
        let symbolic = factorize_symbolic_cholesky(
            pattern,
            Side::Upper,
            SymmetricOrdering::Identity,
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            },
        )
        .map_err(|e| SolverError::Factorization(format!("symbolic analysis (split): {e:?}")))?;
        let order: Vec<usize> = match symbolic.perm() {
            Some(p) => p.arrays().0.to_vec(),
            None => (0..n).collect(),
        };
        if order[n_own..]
            .iter()
            .enumerate()
            .any(|(k, &l)| l != n_own + k)
        {
            return Err(SolverError::Factorization(
                "the split's interface is not last in the factor's order".into(),
            ));
        }
        let factor_global = order.iter().map(|&l| global[l]).collect();
        let work = MemBuffer::new(StackReq::any_of(&[
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(max_rhs, Par::Seq),
        ]));
        let nnz = row_idx.len();
        let n_s = interface.len();
        Ok(Self {
            j0,
            j1,
            rows,
            bc_index,
            slots,
            global,
            factor_global,
            global_slot,
            n_own,
            col_ptr,
            row_idx,
            values: vec![0.0; nnz],
            factored: vec![0.0; nnz],
            lift: vec![0.0; n],
            l_values: vec![0.0; symbolic.len_val()],
            symbolic,
            work,
            x: vec![0.0; n * max_rhs],
            l_ss: vec![0.0; n_s * n_s],
        })
    }

    fn n(&self) -> usize {
        self.global.len()
    }

    /// `K^h` and `-K_hD p_D` from the half's cells.
    fn assemble(&mut self, cells: &Cells, pose: &Pose) {
        self.values.iter_mut().for_each(|v| *v = 0.0);
        self.lift.iter_mut().for_each(|v| *v = 0.0);
        let width = self.j1 - self.j0;
        for (k, (rows, slots)) in self.rows.iter().zip(&self.slots).enumerate() {
            let (i, j) = (k / width, self.j0 + k % width);
            let ke = cells.matrix(i, j, pose);
            let bci = &self.bc_index[k];
            for la in 0..4 {
                let r = rows[la];
                if r == NONE {
                    continue;
                }
                for lb in 0..4 {
                    let s = slots[4 * la + lb];
                    if s != NONE {
                        self.values[s] += ke[4 * la + lb];
                    } else if rows[lb] == NONE {
                        self.lift[r] -= ke[4 * la + lb] * cells.bc[bci[lb]];
                    }
                }
            }
        }
    }

    /// The numeric factorisation of `K^h` with the rows and columns of the
    /// `active` global unknowns pinned, and `L_SS^h` copied out.
    fn factor(&mut self, active: Option<&[bool]>) -> Result<(), SolverError> {
        let n = self.n();
        self.factored.copy_from_slice(&self.values);
        if let Some(active) = active {
            for c in 0..n {
                for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                    let r = self.row_idx[k];
                    if active[self.global[r]] || active[self.global[c]] {
                        self.factored[k] = match (r == c, r >= self.n_own) {
                            (false, _) => 0.0,
                            (true, false) => 1.0,
                            (true, true) => 0.5,
                        };
                    }
                }
            }
        }
        let pattern =
            SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx);
        self.symbolic
            .factorize_numeric_llt(
                &mut self.l_values,
                SparseColMatRef::new(pattern, &self.factored),
                Side::Upper,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut self.work),
                Default::default(),
            )
            .map_err(|e| SolverError::Factorization(format!("{e:?}")))?;
        self.copy_interface_block();
        Ok(())
    }

    /// `L_SS^h` out of the supernodes holding the interface's columns.
    fn copy_interface_block(&mut self) {
        let (n_own, n_s) = (self.n_own, self.n() - self.n_own);
        let mut l_ss = std::mem::take(&mut self.l_ss);
        l_ss.iter_mut().for_each(|v| *v = 0.0);
        let llt = supernodal(&self.symbolic, &self.l_values);
        for s in 0..llt.symbolic().n_supernodes() {
            let node = llt.supernode(s);
            let block = node.val();
            let (start, ncols) = (node.start(), block.ncols());
            if start + ncols <= n_own {
                continue;
            }
            for c in start.max(n_own)..start + ncols {
                let (jc, col) = (c - start, c - n_own);
                for jr in jc..ncols {
                    l_ss[col * n_s + (start + jr - n_own)] = block[(jr, jc)];
                }
                for (p, &row) in node.pattern().iter().enumerate() {
                    l_ss[col * n_s + (row - n_own)] = block[(ncols + p, jc)];
                }
            }
        }
        self.l_ss = l_ss;
    }

    /// Step 1: the local right-hand sides from the global `rhs` (`k`
    /// columns of `n_global`; the interface's part only if `interface`),
    /// forward-substituted.
    fn forward(&mut self, rhs: &[f64], n_global: usize, k: usize, interface: bool) {
        let n = self.n();
        for col in 0..k {
            for (l, &g) in self.factor_global.iter().enumerate() {
                self.x[col * n + l] = if l < self.n_own || interface {
                    rhs[col * n_global + g]
                } else {
                    0.0
                };
            }
        }
        let mut x = std::mem::take(&mut self.x);
        supernodal(&self.symbolic, &self.l_values).l_solve_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut x[..n * k], n, k),
            Par::Seq,
            MemStack::new(&mut self.work),
        );
        self.x = x;
    }

    /// Step 3: with `x_S` (`n_s x k`), the back substitution; the strip's
    /// unknowns are left in the local solution.
    fn backward(&mut self, x_s: MatRef<'_, f64>) {
        let (n, n_own, k) = (self.n(), self.n_own, x_s.ncols());
        let n_s = n - n_own;
        let mut x = std::mem::take(&mut self.x);
        {
            let l = MatRef::from_column_major_slice(&self.l_ss, n_s, n_s);
            let mut xm = MatMut::from_column_major_slice_mut(&mut x[..n * k], n, k);
            matmul(
                xm.rb_mut().subrows_mut(n_own, n_s),
                BlockStructure::Rectangular,
                Accum::Replace,
                l.transpose(),
                BlockStructure::TriangularUpper,
                x_s,
                BlockStructure::Rectangular,
                1.0,
                Par::Seq,
            );
        }
        supernodal(&self.symbolic, &self.l_values).l_transpose_solve_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut x[..n * k], n, k),
            Par::Seq,
            MemStack::new(&mut self.work),
        );
        self.x = x;
    }

    /// The strip's unknowns of the local solution into the global `rhs`.
    fn gather(&self, rhs: &mut [f64], n_global: usize, k: usize) {
        let n = self.n();
        for col in 0..k {
            for l in 0..self.n_own {
                rhs[col * n_global + self.factor_global[l]] = self.x[col * n + l];
            }
        }
    }
}

/// The two halves and the interface's dense Schur complement.
pub(super) struct Split {
    halves: [Half; 2],
    /// Global unknowns of the interface, in the halves' order.
    interface: Vec<usize>,
    n_global: usize,
    /// `S`, then its Cholesky factor `L_S` (lower), column-major.
    schur: Vec<f64>,
    /// The interface's right-hand sides and solution, `n_s x k`.
    g: Vec<f64>,
    work: MemBuffer,
}

impl Split {
    /// The split of the `(n_r - 1) x n_phi` interior unknowns with the
    /// global upper-triangle pattern `(col_ptr, row_idx)`; solves take up
    /// to `max_rhs` columns.
    pub fn new(
        n_r: usize,
        n_phi: usize,
        col_ptr: &[usize],
        row_idx: &[usize],
        max_rhs: usize,
    ) -> Result<Self, SolverError> {
        let m = n_r - 1;
        let half = n_phi / 2;
        let interface: Vec<usize> = [0, half]
            .iter()
            .flat_map(|&j| (0..m).map(move |i| i * n_phi + j))
            .collect();
        let a = Half::new(n_r, n_phi, 0, half, &interface, col_ptr, row_idx, max_rhs)?;
        let b = Half::new(
            n_r, n_phi, half, n_phi, &interface, col_ptr, row_idx, max_rhs,
        )?;
        let n_s = interface.len();
        Ok(Self {
            halves: [a, b],
            interface,
            n_global: m * n_phi,
            schur: vec![0.0; n_s * n_s],
            g: vec![0.0; n_s * max_rhs],
            work: MemBuffer::new(cholesky_in_place_scratch::<f64>(
                n_s,
                Par::Seq,
                Default::default(),
            )),
        })
    }

    /// Stored entries of the two factors and of the dense `L_S`.
    pub fn factor_nnz(&self) -> usize {
        let n_s = self.interface.len();
        self.halves
            .iter()
            .map(|h| h.symbolic.len_val())
            .sum::<usize>()
            + n_s * (n_s + 1) / 2
    }

    /// Both halves' matrices and boundary lifts (in parallel), added into
    /// the global upper-triangle `values` and the global lift `lift`.
    pub fn assemble(&mut self, cells: &Cells, pose: &Pose, values: &mut [f64], lift: &mut [f64]) {
        let [a, b] = &mut self.halves;
        rayon::join(|| a.assemble(cells, pose), || b.assemble(cells, pose));
        values.iter_mut().for_each(|v| *v = 0.0);
        lift.iter_mut().for_each(|v| *v = 0.0);
        for h in &self.halves {
            for (k, &g) in h.global_slot.iter().enumerate() {
                values[g] += h.values[k];
            }
            for (l, &g) in h.global.iter().enumerate() {
                lift[g] += h.lift[l];
            }
        }
    }

    /// Factorises both halves (in parallel; `active` rows and columns
    /// pinned to the identity) and the interface's Schur complement.
    pub fn factor(&mut self, active: Option<&[bool]>) -> Result<(), SolverError> {
        let [a, b] = &mut self.halves;
        let (ra, rb) = rayon::join(|| a.factor(active), || b.factor(active));
        ra?;
        rb?;
        let n_s = self.interface.len();
        let mut s = MatMut::from_column_major_slice_mut(&mut self.schur, n_s, n_s);
        for (h, beta) in self.halves.iter().zip([Accum::Replace, Accum::Add]) {
            let l = MatRef::from_column_major_slice(&h.l_ss, n_s, n_s);
            matmul(
                s.rb_mut(),
                BlockStructure::TriangularLower,
                beta,
                l,
                BlockStructure::TriangularLower,
                l.transpose(),
                BlockStructure::TriangularUpper,
                1.0,
                Par::Seq,
            );
        }
        cholesky_in_place(
            s,
            Default::default(),
            Par::Seq,
            MemStack::new(&mut self.work),
            Default::default(),
        )
        .map_err(|e| SolverError::Factorization(format!("interface Schur complement: {e:?}")))?;
        Ok(())
    }

    /// Solves `K x = rhs` in place for the `k` columns of `rhs` (global
    /// unknowns, column after column) with the last factorisation.
    pub fn solve(&mut self, rhs: &mut [f64], k: usize) {
        let (ng, n_s) = (self.n_global, self.interface.len());
        let [a, b] = &mut self.halves;
        let rhs_ref = &*rhs;
        rayon::join(
            || a.forward(rhs_ref, ng, k, true),
            || b.forward(rhs_ref, ng, k, false),
        );
        let mut g = MatMut::from_column_major_slice_mut(&mut self.g[..n_s * k], n_s, k);
        for (h, beta) in self.halves.iter().zip([Accum::Replace, Accum::Add]) {
            let n = h.n();
            let l = MatRef::from_column_major_slice(&h.l_ss, n_s, n_s);
            let z = MatRef::from_column_major_slice(&h.x[..n * k], n, k).subrows(h.n_own, n_s);
            matmul(
                g.rb_mut(),
                BlockStructure::Rectangular,
                beta,
                l,
                BlockStructure::TriangularLower,
                z,
                BlockStructure::Rectangular,
                1.0,
                Par::Seq,
            );
        }
        let l_s = MatRef::from_column_major_slice(&self.schur, n_s, n_s);
        solve_lower_triangular_in_place(l_s, g.rb_mut(), Par::Seq);
        solve_upper_triangular_in_place(l_s.transpose(), g.rb_mut(), Par::Seq);
        let x_s = g.rb();
        for col in 0..k {
            for (r, &u) in self.interface.iter().enumerate() {
                rhs[col * ng + u] = x_s[(r, col)];
            }
        }
        let [a, b] = &mut self.halves;
        rayon::join(|| a.backward(x_s), || b.backward(x_s));
        for h in &self.halves {
            h.gather(rhs, ng, k);
        }
    }
}

#[cfg(test)]
#[path = "split_tests.rs"]
mod tests;
