//! The orderings of the 2-D film's unknowns for the sparse Cholesky
//! factorisation: nested dissection of the periodic polar grid (whole grid
//! lines as separators), and the compression of column lists into CSC.

/// How the unknowns are ordered for the Cholesky factorisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ordering2d {
    /// Geometric nested dissection of the polar grid (default): the ring
    /// is cut into two strips by two radial lines, then each strip
    /// recursively across its longer side; separators are numbered last.
    NestedDissection,
    /// faer's approximate minimum degree.
    Amd,
    /// Ring by ring, as the nodes are numbered (no reordering).
    Natural,
}

impl Ordering2d {
    pub fn name(&self) -> &'static str {
        match self {
            Self::NestedDissection => "nested-dissection",
            Self::Amd => "amd",
            Self::Natural => "natural",
        }
    }
}

/// The nested-dissection order of the unknowns of an `m`-ring by `n_phi`
/// periodic grid (unknown `(i, j)` at `i n_phi + j`), with a 9-point
/// stencil: a whole grid line separates the two sides. Returns
/// `(forward, inverse)`: `forward[k]` is the unknown placed `k`-th.
pub fn nested_dissection(m: usize, n_phi: usize) -> (Vec<usize>, Vec<usize>) {
    let mut fwd = Vec::with_capacity(m * n_phi);
    // Two radial lines, at j = 0 and j = n_phi / 2, cut the periodic ring.
    let half = n_phi / 2;
    nd_rect(0, m, 1, half, n_phi, &mut fwd);
    nd_rect(0, m, half + 1, n_phi, n_phi, &mut fwd);
    for j in [0, half] {
        fwd.extend((0..m).map(|i| i * n_phi + j));
    }
    let mut inv = vec![0; fwd.len()];
    for (k, &u) in fwd.iter().enumerate() {
        inv[u] = k;
    }
    (fwd, inv)
}

/// Nested dissection of the rectangle of rings `i0..i1` by grid lines
/// `j0..j1` (unknown `(i, j)` at `i n_phi + j`), appended to `out`: cut
/// across the longer side by a whole grid line, the separator numbered
/// after both sides; leaves of at most 16 unknowns in natural order.
pub(super) fn nd_rect(
    i0: usize,
    i1: usize,
    j0: usize,
    j1: usize,
    n_phi: usize,
    out: &mut Vec<usize>,
) {
    let (di, dj) = (i1 - i0, j1 - j0);
    if di == 0 || dj == 0 {
        return;
    }
    if di * dj <= 16 || di.min(dj) <= 1 {
        for i in i0..i1 {
            for j in j0..j1 {
                out.push(i * n_phi + j);
            }
        }
        return;
    }
    if dj >= di {
        let jm = j0 + dj / 2;
        nd_rect(i0, i1, j0, jm, n_phi, out);
        nd_rect(i0, i1, jm + 1, j1, n_phi, out);
        out.extend((i0..i1).map(|i| i * n_phi + jm));
    } else {
        let im = i0 + di / 2;
        nd_rect(i0, im, j0, j1, n_phi, out);
        nd_rect(im + 1, i1, j0, j1, n_phi, out);
        out.extend((j0..j1).map(|j| im * n_phi + j));
    }
}

/// The CSC arrays `(col_ptr, row_idx)` of per-column row lists (sorted
/// and deduplicated here).
pub(super) fn compress_columns(mut columns: Vec<Vec<usize>>) -> (Vec<usize>, Vec<usize>) {
    let mut col_ptr = Vec::with_capacity(columns.len() + 1);
    let mut row_idx = Vec::new();
    col_ptr.push(0);
    for c in &mut columns {
        c.sort_unstable();
        c.dedup();
        row_idx.extend_from_slice(c);
        col_ptr.push(row_idx.len());
    }
    (col_ptr, row_idx)
}
