//! The oil film between valve and seat (docs/model.md, the film to cavitation): the radial
//! Reynolds equation, its finite-element assembly and solve, the seat
//! profile, cavitation as a bound-constrained QP, and prescribed-motion
//! squeeze runs.
//!
//! * [`reynolds`]: the Reynolds assembly, exact P1/P2 element integrals with
//!   static condensation of the P2 midpoints.
//! * [`full`]: the full-film solve: boundary conditions, forces, damping.
//! * [`seat`]: seat profiles `s(r)` (flat, cone, relief groove).
//! * [`linalg`]: the sparse Cholesky of the interior-node stiffness (faer,
//!   symbolic analysis done once) and the Thomas reference sweep.
//! * [`cavitation`]: the `reynolds` and `jfo` cavitation models
//!   (docs/model.md, cavitation) as bound-constrained QPs.
//! * [`jfo`]: the `jfo` film's time steps (BDF2, Euler) and their error.
//! * [`qp`]: the bound-constrained QP of cavitation, solved by clarabel
//!   (reference) or a warm-started active-set method (exact, fast).
//! * [`squeeze`]: prescribed gap motion with fixed pressures, any model.
//! * `step_cache`: the two latest steps of a film with a history.

pub mod cavitation;
pub mod full;
pub mod jfo;
pub mod linalg;
pub mod oil;
pub mod qp;
pub mod reynolds;
pub mod seat;
pub mod squeeze;
pub(crate) mod step_cache;

pub use full::{FilmParams, FilmSettings, FilmSolution, FilmSolver, FilmState};
