//! Linear algebra for the P1 Reynolds system.
//!
//! The interior-node stiffness `K_II` is symmetric positive definite and
//! tridiagonal (docs/model.md, the film). [`TridiagonalCholesky`] factors it with
//! faer's simplicial sparse Cholesky: the symbolic analysis (elimination
//! tree, pattern of `L`) is computed once per mesh, and every numeric
//! factorisation reuses it and a workspace owned by the solver object, so
//! the time loop neither allocates nor re-analyses. The identity ordering is
//! optimal here (a tridiagonal matrix has no fill), so no AMD pass is spent.
//!
//! [`thomas_factor`] / [`thomas_solve_factored`] are the hand-written
//! tridiagonal factorisation and sweep: the floor against which the sparse
//! solve is benchmarked, and an independent check in tests.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::simplicial::{
    self, SimplicialLltRef, SymbolicSimplicialCholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par};

use crate::SolverError;

/// Sparse Cholesky `K = L L^T` of a symmetric positive definite tridiagonal
/// matrix of order `n`, stored as its upper triangle in CSC form.
pub struct TridiagonalCholesky {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// Upper-triangle values in CSC order: column j holds `(j-1, j)` then `(j, j)`.
    values: Vec<f64>,
    symbolic: SymbolicSimplicialCholesky<usize>,
    l_values: Vec<f64>,
    work: MemBuffer,
    factored: bool,
}

impl std::fmt::Debug for TridiagonalCholesky {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TridiagonalCholesky")
            .field("n", &self.n)
            .field("factored", &self.factored)
            .finish()
    }
}

impl TridiagonalCholesky {
    /// Symbolic analysis for order `n >= 1`; allocates all workspaces.
    pub fn new(n: usize) -> Result<Self, SolverError> {
        if n == 0 {
            return Err(SolverError::Factorization(
                "empty system (no interior node)".into(),
            ));
        }
        let (col_ptr, row_idx) = upper_tridiagonal_pattern(n);
        let pattern = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
        let mut etree = vec![0isize; n];
        let mut col_counts = vec![0usize; n];
        let req = StackReq::any_of(&[
            simplicial::prefactorize_symbolic_cholesky_scratch::<usize>(n, row_idx.len()),
            simplicial::factorize_simplicial_symbolic_cholesky_scratch::<usize>(n),
        ]);
        let mut buf = MemBuffer::new(req);
        let stack = MemStack::new(&mut buf);
        let etree_ref =
            simplicial::prefactorize_symbolic_cholesky(&mut etree, &mut col_counts, pattern, stack);
        let symbolic = simplicial::factorize_simplicial_symbolic_cholesky(
            pattern,
            etree_ref,
            &col_counts,
            stack,
        )
        .map_err(|e| SolverError::Factorization(format!("symbolic analysis: {e:?}")))?;
        let l_len = symbolic.len_val();
        let work_req = StackReq::any_of(&[
            simplicial::factorize_simplicial_numeric_llt_scratch::<usize, f64>(n),
            symbolic.solve_in_place_scratch::<f64>(3),
        ]);
        let nnz = row_idx.len();
        Ok(Self {
            n,
            col_ptr,
            row_idx,
            values: vec![0.0; nnz],
            symbolic,
            l_values: vec![0.0; l_len],
            work: MemBuffer::new(work_req),
            factored: false,
        })
    }

    /// Order of the matrix.
    pub fn order(&self) -> usize {
        self.n
    }

    /// Numeric factorisation of the matrix with diagonal `diag` (length `n`)
    /// and super-diagonal `upper` (length `n - 1`). Reuses the symbolic
    /// analysis and the workspace; allocates nothing.
    pub fn factorize(&mut self, diag: &[f64], upper: &[f64]) -> Result<(), SolverError> {
        assert_eq!(diag.len(), self.n, "diagonal length must equal the order");
        assert_eq!(
            upper.len(),
            self.n - 1,
            "super-diagonal length must be order - 1"
        );
        pack_upper_tridiagonal(diag, upper, &mut self.values);
        let pattern = SymbolicSparseColMatRef::new_checked(
            self.n,
            self.n,
            &self.col_ptr,
            None,
            &self.row_idx,
        );
        let a = SparseColMatRef::new(pattern, &self.values);
        self.factored = false;
        simplicial::factorize_simplicial_numeric_llt(
            &mut self.l_values,
            a,
            LltRegularization::default(),
            &self.symbolic,
            MemStack::new(&mut self.work),
        )
        .map_err(|e| SolverError::Factorization(format!("{e}")))?;
        self.factored = true;
        Ok(())
    }

    /// Solves `K X = B` in place for `ncols` right-hand sides stored column
    /// after column in `rhs` (length `n * ncols`). Requires a successful
    /// [`factorize`](Self::factorize).
    pub fn solve_in_place(&mut self, rhs: &mut [f64], ncols: usize) {
        assert!(self.factored, "solve before a successful factorisation");
        assert_eq!(
            rhs.len(),
            self.n * ncols,
            "right-hand side has the wrong length"
        );
        let llt = SimplicialLltRef::new(&self.symbolic, &self.l_values);
        let x = MatMut::from_column_major_slice_mut(rhs, self.n, ncols);
        llt.solve_in_place_with_conj(Conj::No, x, Par::Seq, MemStack::new(&mut self.work));
    }
}

/// CSC pattern `(col_ptr, row_idx)` of the upper triangle of a tridiagonal
/// matrix of order `n`: column `j` holds rows `j - 1` (for `j > 0`) and `j`.
pub fn upper_tridiagonal_pattern(n: usize) -> (Vec<usize>, Vec<usize>) {
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::with_capacity((2 * n).saturating_sub(1));
    col_ptr.push(0);
    for j in 0..n {
        if j > 0 {
            row_idx.push(j - 1);
        }
        row_idx.push(j);
        col_ptr.push(row_idx.len());
    }
    (col_ptr, row_idx)
}

/// Values of `(diag, upper)` in the order of [`upper_tridiagonal_pattern`].
pub fn pack_upper_tridiagonal(diag: &[f64], upper: &[f64], out: &mut [f64]) {
    let mut k = 0;
    for j in 0..diag.len() {
        if j > 0 {
            out[k] = upper[j - 1];
            k += 1;
        }
        out[k] = diag[j];
        k += 1;
    }
}

/// Which factorisation solves the interior system.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LinearSolver {
    /// faer's sparse Cholesky with the symbolic analysis reused (default).
    #[default]
    Cholesky,
    /// The hand-written Thomas sweep: the floor the sparse solve is
    /// benchmarked against, and an independent check.
    Thomas,
}

impl std::str::FromStr for LinearSolver {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "cholesky" | "faer" => Ok(LinearSolver::Cholesky),
            "thomas" => Ok(LinearSolver::Thomas),
            _ => Err(format!(
                "linear solver must be cholesky or thomas, got {s:?}"
            )),
        }
    }
}

/// A factored symmetric tridiagonal system, by either method.
#[derive(Debug)]
pub enum TridiagonalSolver {
    Cholesky(TridiagonalCholesky),
    Thomas {
        upper: Vec<f64>,
        inv_pivot: Vec<f64>,
        mult: Vec<f64>,
    },
}

impl TridiagonalSolver {
    /// Workspaces for order `n`.
    pub fn new(kind: LinearSolver, n: usize) -> Result<Self, SolverError> {
        Ok(match kind {
            LinearSolver::Cholesky => TridiagonalSolver::Cholesky(TridiagonalCholesky::new(n)?),
            LinearSolver::Thomas => {
                if n == 0 {
                    return Err(SolverError::Factorization(
                        "empty system (no interior node)".into(),
                    ));
                }
                TridiagonalSolver::Thomas {
                    upper: vec![0.0; n - 1],
                    inv_pivot: vec![0.0; n],
                    mult: vec![0.0; n],
                }
            }
        })
    }

    /// Factorises (Cholesky) or stores (Thomas) the matrix.
    pub fn factorize(&mut self, d: &[f64], u: &[f64]) -> Result<(), SolverError> {
        match self {
            TridiagonalSolver::Cholesky(c) => c.factorize(d, u),
            TridiagonalSolver::Thomas {
                upper,
                inv_pivot,
                mult,
            } => {
                upper.copy_from_slice(u);
                thomas_factor(d, u, inv_pivot, mult)
            }
        }
    }

    /// Solves for `ncols` right-hand sides stored column after column.
    pub fn solve_in_place(&mut self, rhs: &mut [f64], ncols: usize) {
        match self {
            TridiagonalSolver::Cholesky(c) => c.solve_in_place(rhs, ncols),
            TridiagonalSolver::Thomas {
                upper,
                inv_pivot,
                mult,
            } => {
                for col in rhs.chunks_exact_mut(inv_pivot.len()) {
                    thomas_solve_factored(upper, inv_pivot, mult, col);
                }
            }
        }
    }
}

/// Thomas factorisation (LU without pivoting, stable for the diagonally
/// dominant P1 stiffness) of `(diag, upper)`: `inv_pivot[i] = 1/d_i` and the
/// multipliers `mult[i] = u_i / d_i`, so that each solve after it needs
/// multiplications only. Fails on a non-positive pivot (the matrix is not
/// positive definite). Allocates nothing.
pub fn thomas_factor(
    diag: &[f64],
    upper: &[f64],
    inv_pivot: &mut [f64],
    mult: &mut [f64],
) -> Result<(), SolverError> {
    let n = diag.len();
    let mut pivot = diag[0];
    for i in 0..n {
        if i > 0 {
            pivot = diag[i] - upper[i - 1] * mult[i - 1];
        }
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must fail too
        if !(pivot > 0.0) {
            return Err(SolverError::Factorization(format!(
                "non-positive pivot {pivot:e} at row {i}"
            )));
        }
        inv_pivot[i] = 1.0 / pivot;
        if i + 1 < n {
            mult[i] = upper[i] * inv_pivot[i];
        }
    }
    Ok(())
}

/// Solves with a [`thomas_factor`]ed matrix, in place.
pub fn thomas_solve_factored(upper: &[f64], inv_pivot: &[f64], mult: &[f64], rhs: &mut [f64]) {
    let n = rhs.len();
    rhs[0] *= inv_pivot[0];
    for i in 1..n {
        rhs[i] = (rhs[i] - upper[i - 1] * rhs[i - 1]) * inv_pivot[i];
    }
    for i in (0..n - 1).rev() {
        rhs[i] -= mult[i] * rhs[i + 1];
    }
}

/// Factor and solve in one call (`scratch` of length `2n`), no allocation.
pub fn thomas_solve(
    diag: &[f64],
    upper: &[f64],
    rhs: &mut [f64],
    scratch: &mut [f64],
) -> Result<(), SolverError> {
    let n = diag.len();
    let (inv_pivot, mult) = scratch.split_at_mut(n);
    thomas_factor(diag, upper, inv_pivot, mult)?;
    thomas_solve_factored(upper, inv_pivot, mult, rhs);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn system(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let diag: Vec<f64> = (0..n).map(|i| 2.3 + 0.1 * (i as f64).sin()).collect();
        let upper: Vec<f64> = (0..n - 1).map(|i| -1.0 + 0.05 * (i as f64).cos()).collect();
        let rhs: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).cos()).collect();
        (diag, upper, rhs)
    }

    #[test]
    fn faer_cholesky_matches_thomas_and_residual_is_small() {
        for n in [1usize, 2, 3, 17, 500] {
            let (d, u, b) = system(n);
            let mut chol = TridiagonalCholesky::new(n).unwrap();
            chol.factorize(&d, &u).unwrap();
            let mut x = b.clone();
            chol.solve_in_place(&mut x, 1);
            let mut y = b.clone();
            let mut s = vec![0.0; 2 * n];
            thomas_solve(&d, &u, &mut y, &mut s).unwrap();
            for i in 0..n {
                let mut r = d[i] * x[i] - b[i];
                if i > 0 {
                    r += u[i - 1] * x[i - 1];
                }
                if i + 1 < n {
                    r += u[i] * x[i + 1];
                }
                assert!(r.abs() < 1e-13, "n={n} residual {r}");
                assert!((x[i] - y[i]).abs() < 1e-12 * (1.0 + y[i].abs()));
            }
        }
    }

    #[test]
    fn refactorisation_reuses_the_analysis() {
        let (d, u, b) = system(40);
        let mut chol = TridiagonalCholesky::new(40).unwrap();
        for scale in [1.0, 1e-9, 1e6] {
            let ds: Vec<f64> = d.iter().map(|v| v * scale).collect();
            let us: Vec<f64> = u.iter().map(|v| v * scale).collect();
            chol.factorize(&ds, &us).unwrap();
            let mut x = b.clone();
            chol.solve_in_place(&mut x, 1);
            let mut y = b.clone();
            let mut s = vec![0.0; 80];
            thomas_solve(&ds, &us, &mut y, &mut s).unwrap();
            for i in 0..40 {
                assert!((x[i] - y[i]).abs() <= 1e-12 * y[i].abs().max(1.0 / scale));
            }
        }
    }

    #[test]
    fn indefinite_matrix_is_an_error_not_a_panic() {
        for kind in [LinearSolver::Cholesky, LinearSolver::Thomas] {
            let mut s = TridiagonalSolver::new(kind, 3).unwrap();
            let err = s.factorize(&[1.0, -1.0, 1.0], &[0.0, 0.0]).unwrap_err();
            assert!(matches!(err, SolverError::Factorization(_)), "{kind:?}");
        }
    }
}
