//! Where each part of the machine sits in the integrated state.
//!
//! The state packs each moving valve's coordinates in valve order (`(z, v)`,
//! or `(z, v, a_x, w_x, a_y, w_y)` on a tilting film), then `(P_c, M)` of
//! the open cylinder, then `Q_k = integral mdot_k dt` of each free valve.
//! One suction valve on its film is `(z, v)`; free, `(z, v, P_c, M, Q)`.

/// Valves a machine has, at most.
pub const MAX_VALVES: usize = 2;

/// Components of the integrated state, at most: two reeds of the most
/// modes and the open cylinder with two flows.
pub const MAX_DIM: usize = MAX_VALVES * crate::valve::MAX_COORDS + 4;

/// Where each part sits in the integrated state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Layout {
    /// `(offset, dim)` of each valve; `dim` 0 while it is not integrated.
    pub valve: [(usize, usize); MAX_VALVES],
    /// Offset of `(P_c, M)` while the cylinder is open.
    pub gas: Option<usize>,
    /// Offset of each free valve's flow integral.
    pub flow: [Option<usize>; MAX_VALVES],
    pub dim: usize,
}

impl Layout {
    /// The slice of valve `k` in `y` (empty while it is not integrated).
    pub fn slice<'y>(&self, k: usize, y: &'y [f64]) -> &'y [f64] {
        let (o, d) = self.valve[k];
        &y[o..o + d]
    }
}
