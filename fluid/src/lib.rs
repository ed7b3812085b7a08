//! Real-fluid properties for stiction: CoolProp's `AbstractState` through
//! the coolprop-sys binding (the library, its lock and its indices in
//! [`library`], a fluid's state in [`state`], one error type in [`error`]).
//!
//! A [`State`] is one CoolProp state of one fluid and backend: `update`
//! it from an input pair, then read what it holds. States of the Helmholtz
//! backend (`HEOS`) are independent and are used from several threads at
//! once; tabular backends (`BICUBIC&HEOS`, `TTSE&HEOS`) share global
//! tables and take the library's lock for each call.

mod error;
mod library;
mod state;

pub use error::FluidError;
pub use library::library_path;
pub use state::{call_counts, is_single_phase, Input, Output, State};
