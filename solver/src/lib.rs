//! Solvers of the suction-valve stiction model, by physics:
//!
//! * [`film`]: the oil film as a PDE: the radial Reynolds equation, its
//!   finite elements and sparse solve, seat profiles, cavitation as a QP
//!   (docs/model.md, the film to cavitation), prescribed-motion squeeze runs.
//! * [`film2d`]: the film under a tilting valve: Reynolds on the whole
//!   annular land, its loads and 3 x 3 damping matrix, the mass-conserving
//!   2-D film (docs/model.md, the 2-D film).
//! * [`gas`]: the working fluid's properties: the real gas through
//!   CoolProp and its tables (docs/model.md, real refrigerants).
//! * [`cylinder`]: the cylinder as a control volume: kinematics, plenums,
//!   the orifice flow, its gas over the cycle, capacity references
//!   (docs/model.md, cylinder).
//! * [`valve`]: a valve on its film, for either side of the cylinder: its
//!   hardware, phase machine, edge contact, and the film couplings that
//!   give its loads (docs/model.md, valve dynamics).
//! * [`integrator`]: the time integrators with error control, dense output
//!   and events.
//! * [`machine`]: the hybrid system that advances the valves and the gas
//!   from event to event, and what it puts out.
//! * [`stroke`] and [`cycle`]: the machine's two drivers, one suction
//!   stroke (`stiction run`) and the compressor cycle at periodic steady
//!   state (docs/model.md, the compressor cycle).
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
pub mod cylinder;
mod error;
pub mod film;
pub mod film2d;
pub mod gas;
pub mod integrator;
pub mod machine;
mod numbers;
pub mod stroke;
pub mod study;
pub mod valve;

pub use error::{RangeLimit, SolverError};
pub use film::cavitation::{CavitatingFilm, CavitationModel, CavitationSolution};
pub use film::jfo::JfoScheme;
pub use film::linalg::LinearSolver;
pub use film::qp::{QpMethod, QpSettings};
pub use film::seat::Seat;
pub use film::{FilmParams, FilmSettings, FilmSolution, FilmSolver, FilmState};
pub use numbers::{decimal, significant};
pub use stiction_mesh::ElementOrder;
