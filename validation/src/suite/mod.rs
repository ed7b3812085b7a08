//! The validation suite run by `stiction validate`, by case family:
//!
//! * [`film_cases`]: every closed form of docs/model.md, closed forms against the
//!   finite-element solver (P1 and P2), and the seats without a closed form
//!   against the quadrature reference.
//! * [`limits`]: the narrow-land and Stefan limits of the closed forms.
//! * [`cavitation`]: the `reynolds` free boundary, the full film's return
//!   and the `jfo` oil balance and time order.
//! * [`film2d`]: the film under a tilting valve against the closed forms,
//!   a finer mesh, and the 1-D solver.
//! * [`jfo2d`]: the 2-D mass-conserving film: its time order, oil
//!   balance, the level valve against the 1-D film, the dilating film
//!   against `reynolds` on its own operator and against the Q1 solver.
//! * [`contact`]: the edge contact of a tilting plate, the pivot's
//!   kinematics.
//! * [`cycle`]: the compressor cycle's balances, settling, ideal limits,
//!   cycle 0 against the stroke and the squeeze closed form.
//! * [`dome`]: the cylinder through the vapour dome: the sealed entropy,
//!   the closed mixture's first law, the entry angle against an
//!   independent scan, tables against flashes, a cycle's energy balance.
//! * `reed`: the reed's clamped-free modes against independently found
//!   roots, their orthonormality, and the static deflection of the modal
//!   sum against the cantilever's `P x_p^3/(3 EI)`.
//!
//! Tolerances and minimum orders come from the measured convergence of each
//! case (see BENCHMARKS.md, "Validation"): P1 with exact integration gives
//! order 2 in nodal pressure and forces on every case; errors below the
//! round-off floor take no part in the order check.

mod cavitation;
mod contact;
mod cycle;
mod dome;
mod film2d;
mod film_cases;
mod jfo2d;
mod limits;
mod real_gas;
mod reed;

use serde::Serialize;
use stiction_solver::{ElementOrder, SolverError};

use crate::convergence::Series;

pub use cavitation::{cavitation_series, sine_squeeze, CAVITY_ELEMENTS};
pub use contact::RELEASE_CASE;
pub use cycle::cycle_series;
pub use dome::dome_series;
pub use film2d::{film2d_series, FILM2D_REFERENCE_RINGS, FILM2D_RINGS};
pub use film_cases::{cases, run_case, Case, Quantity, Reference};
pub use limits::{narrow_land_series, stefan_limit_series};
pub use real_gas::real_gas_series;
pub use reed::{reed_series, reed_stroke_series};

/// The representative geometry of docs/model.md, the representative case: `R_i = 7 mm`, `X = 1.2`,
/// `h_0 = 25.4 um`, 400 cSt at 950 kg/m^3.
pub const R_I: f64 = 7e-3;
pub const X: f64 = 1.2;
pub const H0: f64 = 25.4e-6;
pub const MU: f64 = 400e-6 * 950.0;

/// Meshes of the P1 study.
pub const P1_ELEMENTS: [usize; 8] = [8, 16, 32, 64, 128, 256, 512, 1024];

/// Meshes of the P2 study: P2 reaches round-off near N = 128.
pub const P2_ELEMENTS: [usize; 8] = [4, 8, 16, 32, 64, 128, 256, 512];

/// The whole suite's result.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub series: Vec<Series>,
    pub passed: bool,
}

/// Runs every case (P1 over [`P1_ELEMENTS`], P2 over [`P2_ELEMENTS`]) plus
/// the two limit checks.
pub fn run() -> Result<Report, SolverError> {
    let mut series = Vec::new();
    for case in cases() {
        let meshes: &[usize] = match case.order {
            ElementOrder::Linear => &P1_ELEMENTS,
            ElementOrder::Quadratic => &P2_ELEMENTS,
        };
        series.extend(run_case(&case, meshes)?);
    }
    series.push(narrow_land_series());
    series.push(stefan_limit_series());
    series.extend(cavitation_series()?);
    series.extend(film2d_series()?);
    series.extend(contact::contact_series()?);
    series.extend(jfo2d::jfo2d_series()?);
    series.extend(cycle_series()?);
    series.extend(real_gas_series()?);
    series.extend(dome_series()?);
    series.extend(reed_series()?);
    series.extend(reed_stroke_series()?);
    let passed = series.iter().all(|s| s.passed);
    Ok(Report { series, passed })
}
