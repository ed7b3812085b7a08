//! The compressor's valves and cylinder in time (docs/model.md, valve
//! dynamics to the cycle): one valve type on either side of the cylinder,
//! the gas, and the hybrid machine that advances them from event to event.
//!
//! * [`valve`]: a valve, its film and its phase machine (resting on the
//!   film, moving on it, free, seated), its hardware and rupture criteria,
//!   and the record of its openings.
//! * [`cylinder`]: slider-crank, Eq. 18, the plenums and the orifice flow.
//! * [`gas`]: the gas in the cylinder: sealed, open, delivering ideally.
//! * [`film_model`]: the film force law a valve sees (FEM or closed form).
//! * [`tilting_film`]: the 2-D film's loads on a valve that lifts and tilts.
//! * [`integrator`]: the time integrators (Radau IIA(5), Dopri5, SDIRK2)
//!   with error control and dense output.
//! * [`systems`]: the ODE of the moving parts and its layout.
//! * [`events`]: event location and peaks on the dense output.
//! * [`machine`]: the hybrid system: exact and integrated intervals, events.
//! * [`transitions`]: the state resets at the events.
//! * [`sampling`]: rows, profiles, peaks and integrals of each interval.
//! * [`simulation`]: one suction stroke (`stiction run`): the machine with
//!   the suction valve alone.

pub mod cylinder;
pub mod events;
pub mod film_model;
pub mod gas;
pub mod integrator;
pub mod machine;
pub mod sampling;
pub mod simulation;
pub(crate) mod systems;
pub mod tilting_film;
mod transitions;
pub mod valve;
