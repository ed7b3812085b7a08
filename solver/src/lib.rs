//! Solvers of the suction-valve stiction model (SPEC sections 2, 4–6).
//!
//! * [`film`]: the full-film axisymmetric Reynolds solve on a radial P1 mesh
//!   (the Reynolds assembly lives here), its forces and damping.
//! * [`seat`]: seat profiles `s(r)` (flat, cone, relief groove) and the exact
//!   moments of the gap they need.
//! * [`linalg`]: the sparse Cholesky of the interior-node stiffness (faer,
//!   symbolic analysis done once) and the Thomas reference sweep.

mod error;
pub mod film;
pub mod linalg;
pub mod seat;

pub use error::SolverError;
pub use film::{FilmParams, FilmSettings, FilmSolution, FilmSolver, FilmState};
pub use seat::Seat;
