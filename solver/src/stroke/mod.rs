//! The compressor's valves and cylinder in time (docs/model.md, valve
//! dynamics to the cycle): one valve type on either side of the cylinder,
//! the gas, and the hybrid machine that advances them from event to event.
//!
//! * [`valve`]: a valve, its film and its phase machine (resting on the
//!   film, moving on it, free, seated), its hardware and rupture criteria,
//!   and the record of its openings.
//! * [`cylinder`]: slider-crank, Eq. 18, the plenums and the orifice flow.
//! * [`gas`]: the gas in the cylinder: sealed, open, delivering ideally.
//! * [`real_gas`]: the gas as a real fluid (CoolProp through
//!   `stiction-fluid`): its states in `(rho, T)`, and those of a pressure
//!   or an entropy by Newton's method; [`real_cylinder`]: a run's real gas,
//!   the first law of the open cylinder in temperature form, the
//!   isentropes, the plenums;
//!   [`eos_table`]: its single-phase states interpolated in `(ln rho, T)`;
//!   [`isentrope`] and [`dew_line`]: the closed phases' isentropes and the
//!   saturation curve, interpolated.
//! * [`film_model`]: the film force law a valve sees (FEM or closed form).
//! * [`tilting_film`]: the 2-D film's loads on a valve that lifts and tilts.
//! * [`integrator`]: the time integrators (Radau IIA(5), Dopri5, SDIRK2)
//!   with error control and dense output.
//! * [`layout`]: where each part sits in the integrated state; `systems`:
//!   the ODE of the moving parts.
//! * [`events`]: event location and peaks on the dense output.
//! * [`machine`]: the hybrid system: the valves, the gas, the state;
//!   `moving` and `exact`: its integrated and exact intervals.
//! * `exact`: the exact intervals, where nothing moves; `settings`: the
//!   integration settings of `[run]`.
//! * [`transitions`]: the state resets at the events.
//! * [`output`]: the rows, profiles and tally a run puts out; [`sampling`]:
//!   what each interval contributes to them.
//! * [`simulation`]: one suction stroke (`stiction run`): the machine with
//!   the suction valve alone.

pub mod capacity;
pub mod cylinder;
pub mod dew_line;
pub mod eos_table;
pub mod events;
mod exact;
pub mod film_model;
pub mod gas;
pub mod integrator;
pub mod isentrope;
pub(crate) mod layout;
pub mod machine;
mod moving;
pub mod output;
pub mod real_cylinder;
pub mod real_gas;
pub mod sampling;
mod settings;
pub mod simulation;
mod systems;
pub mod tilting_film;
mod transitions;
pub mod valve;
