//! Solvers of the suction-valve stiction model (SPEC sections 2, 4–6).
//!
//! * [`reynolds`]: the Reynolds assembly, exact P1/P2 element integrals with
//!   static condensation of the P2 midpoints.
//! * [`film`]: the full-film solve: boundary conditions, forces, damping.
//! * [`squeeze`]: prescribed gap motion with fixed pressures, any model.
//! * [`seat`]: seat profiles `s(r)` (flat, cone, relief groove).
//! * [`cavitation`]: the `reynolds` and `jfo` cavitation models (SPEC
//!   section 4) as bound-constrained QPs.
//! * [`qp`]: the bound-constrained QP of cavitation, solved by clarabel
//!   (reference) or a warm-started active-set method (exact, fast).
//! * [`linalg`]: the sparse Cholesky of the interior-node stiffness (faer,
//!   symbolic analysis done once) and the Thomas reference sweep.

// Index loops over several coupled arrays read closer to the equations.
#![allow(clippy::needless_range_loop)]

pub mod cavitation;
mod error;
pub mod film;
pub mod linalg;
pub mod qp;
pub mod reynolds;
pub mod seat;
pub mod squeeze;

pub use cavitation::{CavitatingFilm, CavitationModel, CavitationSolution};
pub use error::SolverError;
pub use film::{FilmParams, FilmSettings, FilmSolution, FilmSolver, FilmState};
pub use linalg::LinearSolver;
pub use qp::{QpMethod, QpSettings};
pub use seat::Seat;
pub use stiction_mesh::ElementOrder;
