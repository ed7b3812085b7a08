//! Case files (TOML): the tables and keys of a run, their defaults (the
//! representative case of docs/model.md, the representative case) and checks, and `--set
//! table.key=value` overrides.
//!
//! * [`file`]: the case tables, their defaults and the checked model data
//!   they build.
//! * [`overrides`]: `--set table.key=value` for any case structure.

mod file;
pub mod overrides;

pub use file::*;
