//! The integration settings of `[run]`: the integrators of the moving
//! intervals, the tolerances, the event tolerance, the largest step and
//! the step budget.

use std::str::FromStr;

use crate::integrator::Method;
use crate::SolverError;

/// The integrators of the two kinds of moving interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StrokeMethod {
    /// Radau IIA(5) while a valve moves on its film, Dopri5 otherwise (the default).
    RadauDopri,
    /// Radau IIA(5) throughout.
    Radau,
    /// The order-2 SDIRK throughout (for comparison).
    Sdirk2,
}

impl StrokeMethod {
    pub fn name(self) -> &'static str {
        match self {
            Self::RadauDopri => "radau5-dopri5",
            Self::Radau => "radau5",
            Self::Sdirk2 => "sdirk2",
        }
    }

    pub(crate) fn film_phase(self) -> Method {
        match self {
            Self::RadauDopri | Self::Radau => Method::Radau5,
            Self::Sdirk2 => Method::Sdirk2,
        }
    }

    pub(crate) fn free_phase(self) -> Method {
        match self {
            Self::RadauDopri => Method::Dopri5,
            Self::Radau => Method::Radau5,
            Self::Sdirk2 => Method::Sdirk2,
        }
    }
}

impl FromStr for StrokeMethod {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "radau5-dopri5" => Ok(Self::RadauDopri),
            "radau5" => Ok(Self::Radau),
            "sdirk2" => Ok(Self::Sdirk2),
            other => Err(format!(
                "method must be \"radau5-dopri5\", \"radau5\" or \"sdirk2\", got {other:?}"
            )),
        }
    }
}

/// The integration settings of `[run]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Relative tolerance of the local error.
    pub rtol: f64,
    /// Event location tolerance, s.
    pub event_tolerance: f64,
    /// Largest step, degrees of crank.
    pub max_step_deg: f64,
    pub method: StrokeMethod,
    /// Step attempts (accepted and rejected) before the run fails.
    pub max_steps: usize,
}

/// The numeric `[run]` settings of a run, for [`check_run_settings`].
pub(crate) struct RunSettings {
    pub end_deg: f64,
    pub rtol: f64,
    pub output_step_deg: f64,
    pub event_tolerance_s: f64,
    pub max_step_deg: f64,
}

/// The admissible ranges of the `[run]` settings, checked alike by the case
/// file and by the simulation; messages name the case key.
pub(crate) fn check_run_settings(r: &RunSettings) -> Result<(), SolverError> {
    use crate::error::check;
    check("run.end_deg", r.end_deg, "in (0, 360]", |v| {
        v > 0.0 && v <= 360.0
    })?;
    check("run.rtol", r.rtol, "in [1e-12, 1e-3]", |v| {
        (1e-12..=1e-3).contains(&v)
    })?;
    check(
        "run.output_step_deg",
        r.output_step_deg,
        "finite and > 0",
        |v| v > 0.0,
    )?;
    check(
        "run.event_tolerance_s",
        r.event_tolerance_s,
        "finite and > 0",
        |v| v > 0.0,
    )?;
    check("run.max_step_deg", r.max_step_deg, "in (0, 30]", |v| {
        v > 0.0 && v <= 30.0
    })?;
    Ok(())
}
