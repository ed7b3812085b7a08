//! The `stiction` program as a library: each command's arguments and its
//! work, so that the command line (`src/main.rs`) and the Python package
//! (`python/`) run the same code and report the same errors.
//!
//! * [`run_cmd`]: one suction stroke (`stiction run`, `stiction case`),
//!   with its figure in [`run_plot`];
//! * [`cycle_cmd`]: the compressor cycle at periodic steady state
//!   (`stiction cycle`), with its figures in [`cycle_plots`];
//! * [`film_cmd`]: one quasi-static film solve (`stiction film`);
//! * [`film2d_cmd`]: the film under a tilting valve (`stiction film2d`);
//! * [`study`]: sweeps, Monte Carlo, merge and stats, run durably;
//! * [`figures`], [`validate_cmd`], [`squeeze_cmd`], [`hbc_cmd`]: the
//!   figures (by subject: the stroke's, the tilting valve's, the cavity's,
//!   the cycle's, the real gas's), the validation suite, prescribed
//!   squeezes, the helical blade chamber;
//! * [`plot`], [`timeseries`]: charts and CSV output;
//! * [`error`]: the program's one error type.

pub mod cycle_cmd;
pub mod cycle_plots;
pub mod error;
pub mod figures;
pub mod film2d_cmd;
pub mod film_cmd;
pub mod hbc_cmd;
pub mod land;
pub mod plot;
pub mod run_cmd;
pub mod run_plot;
pub mod squeeze_cmd;
pub mod study;
pub mod timeseries;
pub mod validate_cmd;

pub use error::CliError;
