//! Solvers of the suction-valve stiction model (SPEC sections 2, 4–6).
//!
//! * [`reynolds`]: the Reynolds assembly, exact P1/P2 element integrals with
//!   static condensation of the P2 midpoints.
//! * [`film`]: the full-film solve: boundary conditions, forces, damping.
//! * [`seat`]: seat profiles `s(r)` (flat, cone, relief groove).
//! * [`linalg`]: the sparse Cholesky of the interior-node stiffness (faer,
//!   symbolic analysis done once) and the Thomas reference sweep.

mod error;
pub mod film;
pub mod linalg;
pub mod reynolds;
pub mod seat;

pub use error::SolverError;
pub use film::{FilmParams, FilmSettings, FilmSolution, FilmSolver, FilmState};
pub use linalg::LinearSolver;
pub use seat::Seat;
pub use stiction_mesh::ElementOrder;
