//! One suction stroke (docs/model.md, valve dynamics to the representative case): the valve on its film, film
//! rupture, the filling cylinder and seat impacts, integrated in time.
//!
//! * [`valve`]: the two-stage spring, the gas force after rupture and the
//!   rupture criteria.
//! * [`cylinder`]: slider-crank, Eq. 18, the filling model and orifice flow.
//! * [`film_model`]: the film force law the valve sees (FEM or closed form).
//! * [`tilting_film`]: the 2-D film's loads on a valve that lifts and tilts.
//! * [`integrator`]: the time integrators (Radau IIA(5), Dopri5, SDIRK2)
//!   with error control and dense output.
//! * [`systems`]: the ODEs of the moving phases (film intact, ruptured).
//! * [`events`]: event location and peaks on the dense output.
//! * [`simulation`]: the coupled stroke: phases, events, outputs.

pub mod cylinder;
pub mod events;
pub mod film_model;
pub mod integrator;
pub mod simulation;
mod systems;
pub mod tilting_film;
pub mod valve;
