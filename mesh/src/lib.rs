//! Radial meshes, continuous piecewise-linear (P1) elements and assembly for
//! the axisymmetric Reynolds film of docs/model.md, the film.
//!
//! Everything here is geometry and linear algebra structure; the physics
//! (gap, viscosity, boundary pressures) lives in `stiction-solver`.
//!
//! * [`radial`]: meshes of `[R_i, R_o]`, uniform or graded toward both rims,
//!   with optional nodes fitted to interior breakpoints (groove edges).
//! * [`element`]: exact `r`-weighted integrals on one P1 element.
//! * [`assembly`]: the global tridiagonal stiffness and the weighted load.
//! * [`quadrature`]: Gauss–Legendre rules of any order.
//! * [`annulus`]: the polar mesh of the land for the 2-D film (exact polar
//!   cells with Q1 shape functions in `(r, phi)`).

pub mod annulus;
pub mod assembly;
pub mod element;
mod error;
pub mod quadrature;
pub mod radial;

pub use annulus::AnnulusMesh;
pub use assembly::{assemble_stiffness, weighted_load, Tridiagonal};
pub use element::ElementOrder;
pub use error::MeshError;
pub use radial::RadialMesh;
