//! Case files (TOML): the tables and keys of a run, their defaults (the
//! representative case of docs/model.md, the representative case) and checks, and `--set
//! table.key=value` overrides.
//!
//! * [`file`]: the case tables, their defaults and the checked model data
//!   they build.
//! * `tables`: the tables and their defaults; `cycle`: the checked data of
//!   the cycle's discharge valve and settings.
//! * [`overrides`]: `--set table.key=value` for any case structure;
//!   `reed`: the reed valve's tables; `removed`: the keys that were removed, refused with what replaced
//!   them.

mod cycle;
mod file;
pub mod overrides;
mod reed;
mod removed;
mod tables;

pub use cycle::DischargeKind;
pub use file::*;
pub use reed::{ReedCase, StopPosition};
