//! Solvers of the suction-valve stiction model, by concern:
//!
//! * [`film`]: the oil film as a PDE: the radial Reynolds equation, its
//!   finite elements and sparse solve, seat profiles, cavitation as a QP
//!   (docs/model.md, the film to cavitation), prescribed-motion squeeze runs.
//! * [`film2d`]: the film under a tilting valve: Reynolds on the whole
//!   annular land, its loads and 3 x 3 damping matrix (docs/model.md, the
//!   2-D film).
//! * [`stroke`]: one suction stroke: valve, cylinder, the film force law
//!   the valve sees, time integration with events (docs/model.md, valve
//!   dynamics to capacity metrics).
//! * [`cycle`]: the compressor cycle at periodic steady state: both valves
//!   on their films, cycle metrics (docs/model.md, the compressor cycle).
//! * [`case`]: TOML case files with the representative case of
//!   docs/model.md as defaults, and `--set` overrides.
//! * [`chamber`]: the helical blade compressor chamber (docs/model.md, the
//!   helical blade chamber).
//! * [`study`]: statistics over the runs of a study (sweeps, Monte Carlo).
//!
//! The types most callers need are re-exported here, with the one error
//! type and [`decimal`], numbers as tables and messages write them.

// Index loops over several coupled arrays read closer to the equations.
#![allow(clippy::needless_range_loop)]

pub mod case;
pub mod chamber;
pub mod cycle;
mod error;
pub mod film;
pub mod film2d;
mod numbers;
pub mod stroke;
pub mod study;

pub use error::SolverError;
pub use film::cavitation::{CavitatingFilm, CavitationModel, CavitationSolution};
pub use film::jfo::JfoScheme;
pub use film::linalg::LinearSolver;
pub use film::qp::{QpMethod, QpSettings};
pub use film::seat::Seat;
pub use film::{FilmParams, FilmSettings, FilmSolution, FilmSolver, FilmState};
pub use numbers::{decimal, significant};
pub use stiction_mesh::ElementOrder;
