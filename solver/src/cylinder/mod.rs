//! The cylinder as a control volume (docs/model.md, cylinder, the cylinder
//! over the whole cycle, real refrigerants):
//!
//! * [`compressor`]: slider-crank kinematics, Eq. 18, the plenums;
//! * [`orifice`]: the valve flow between a plenum and the cylinder
//!   (Eqs. 19–21);
//! * [`gas`]: the gas in the cylinder, sealed, open or delivering ideally,
//!   and its rates;
//! * [`real`]: a run's working gas (perfect or CoolProp), the first law of
//!   the open cylinder for a real fluid, its plenums and isentropes;
//! * [`capacity`]: the references a run's capacity is measured against.
//!
//! The fluid's own properties are [`crate::gas`].

pub mod capacity;
pub mod compressor;
pub mod gas;
pub mod orifice;
pub mod real;

pub use compressor::{polytropic_pressure, Compressor, Plenum};
pub use orifice::{
    critical_ratio, full_throat_lift, orifice_flux, plenum_flow, smoothed_orifice_flux,
    throat_area, throat_area_branch, CylinderGas,
};
