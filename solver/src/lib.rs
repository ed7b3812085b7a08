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
//! * [`case`]: TOML case files, defaults = SPEC section 7.
//! * [`chamber`]: the helical blade compressor chamber (SPEC section 9).
//! * [`overrides`]: `--set table.key=value` for any case structure.
//! * [`cylinder`]: slider-crank, Eq. 18, the filling model and orifice flow.
//! * [`valve`]: the two-stage spring and the rupture criteria.
//! * [`film_model`]: the film force law the valve sees (FEM or closed form).
//! * [`simulation`]: the coupled stroke: phases, events, outputs.
//! * [`integrator`]: the L-stable SDIRK2 with error control.
//! * [`linalg`]: the sparse Cholesky of the interior-node stiffness (faer,
//!   symbolic analysis done once) and the Thomas reference sweep.

// Index loops over several coupled arrays read closer to the equations.
#![allow(clippy::needless_range_loop)]

pub mod case;
pub mod cavitation;
pub mod chamber;
pub mod cylinder;
mod error;
pub mod film;
pub mod film_model;
pub mod integrator;
pub mod linalg;
pub mod overrides;
pub mod qp;
pub mod reynolds;
pub mod seat;
pub mod simulation;
pub mod squeeze;
pub mod valve;

pub use cavitation::{CavitatingFilm, CavitationModel, CavitationSolution};
pub use error::SolverError;
pub use film::{FilmParams, FilmSettings, FilmSolution, FilmSolver, FilmState};
pub use linalg::LinearSolver;
pub use qp::{QpMethod, QpSettings};
pub use seat::Seat;
pub use stiction_mesh::ElementOrder;
