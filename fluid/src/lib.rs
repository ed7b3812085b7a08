//! Real-fluid properties for stiction: CoolProp's `AbstractState` through
//! the coolprop-sys binding (the names it is asked in, `keys`; the library,
//! its lock and its indices, `library`; a fluid's state, `state`; one
//! error type, `error`).
//!
//! A [`State`] is one CoolProp state of one fluid and backend: `update`
//! it from an input pair, then read what it holds. States of the Helmholtz
//! backend (`HEOS`) are independent and are used from several threads at
//! once; tabular backends (`BICUBIC&HEOS`, `TTSE&HEOS`) share global
//! tables and take the library's lock for each call.

mod error;
mod keys;
mod library;
mod state;

pub use error::FluidError;
pub use keys::{is_single_phase, Input, Output};
pub use library::library_path;
pub use state::{call_counts, State};
