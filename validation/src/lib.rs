//! Validation of the stiction film solver.
//!
//! * [`closed_form`]: docs/model.md, closed forms (Eqs. 10, 13, 14, 15, 17, corrected)
//!   evaluated without cancellation; Stefan and narrow-land limits.
//! * [`cavity`]: the semi-analytic free-boundary solution of the
//!   `reynolds` cavitation model (flat seat, dilating film).
//! * [`reference`]: a semi-analytic solution of the radial Reynolds ODE for
//!   any seat profile by one-dimensional quadrature (cones, grooves).
//! * [`cycle_run`]: a case's compressor cycle with the films of both valves.
//! * [`convergence`]: the mesh-refinement harness and its table.
//! * [`suite`]: the cases run by `stiction validate`.

pub mod cavity;
pub mod closed_form;
pub mod closed_form_film;
pub mod convergence;
pub mod cycle_run;
pub mod reference;
pub mod suite;
