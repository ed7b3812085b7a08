//! The working fluid's properties (docs/model.md, real refrigerants): the
//! real gas through CoolProp and the tables that make it fast.
//!
//! * [`real`]: the fluid's states at `(rho, T)`, `(P, T)`, `(P, s)`, and
//!   those of a density with a pressure or an entropy, the dome's mixture
//!   among them;
//! * [`eos_table`]: its single-phase states interpolated in `(ln rho, T)`;
//! * [`isentrope`]: a closed phase's isentrope, interpolated;
//! * [`dew_line`]: the saturation densities against temperature,
//!   interpolated (a single-phase state's dome check);
//! * [`saturation`]: the saturation curve against pressure and the
//!   two-phase mixture of the vapour dome.
//!
//! The perfect gas of the paper needs no table: its laws are the closed
//! forms of [`crate::cylinder`] (Eq. 18, the orifice flux in `n`).

pub mod dew_line;
pub mod eos_table;
pub mod isentrope;
pub mod real;
pub mod saturation;
