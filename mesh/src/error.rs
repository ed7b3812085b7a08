use thiserror::Error;

/// Errors of mesh construction. Every message names the parameter and the
/// offending value so that a user can correct the input.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum MeshError {
    /// The radial interval is empty, reversed or not finite.
    #[error("mesh interval must satisfy 0 < r_inner < r_outer (finite), got r_inner = {r_inner:e} m, r_outer = {r_outer:e} m")]
    BadInterval { r_inner: f64, r_outer: f64 },
    /// Fewer than two elements: no interior node, no system to solve.
    #[error("the mesh needs at least 2 elements, got {0}")]
    TooFewElements(usize),
    /// Too few angular divisions of an annulus.
    #[error("the angular divisions n_phi must be >= 8, got {0}")]
    TooFewAngles(usize),
    /// Grading ratio below one, or not finite.
    #[error("grading ratio G must be finite and >= 1 (largest / smallest element), got {0}")]
    BadGrading(f64),
    /// A breakpoint to be fitted lies outside the open interval.
    #[error("breakpoint r = {r:e} m lies outside the open interval ({r_inner:e}, {r_outer:e}) m")]
    BreakpointOutside { r: f64, r_inner: f64, r_outer: f64 },
    /// Two breakpoints would be fitted to the same node.
    #[error("{elements} elements are too few to put a node on each of the breakpoints {points:?} m; use more elements")]
    BreakpointsUnresolved { elements: usize, points: Vec<f64> },
}
