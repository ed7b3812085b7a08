use stiction_mesh::MeshError;
use thiserror::Error;

/// Errors of the solver crate. Messages name the parameter, the value and
/// the admissible range.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SolverError {
    /// A scalar parameter outside its admissible range (includes NaN/inf).
    #[error("{name} must be {requirement}, got {}", crate::decimal(*.value))]
    Parameter {
        name: &'static str,
        requirement: &'static str,
        value: f64,
    },
    /// The time integration could not continue.
    #[error("integration failed at t = {t:e} s (crank {crank_deg:.4} deg): {detail}")]
    Integration {
        t: f64,
        crank_deg: f64,
        detail: String,
    },
    /// A stepper could not take a step (the stroke adds the crank angle
    /// and phase and reports it as [`SolverError::Integration`]).
    #[error("integration failed at t = {t:e} s: {detail}")]
    Step { t: f64, detail: String },
    /// A case file or `--set` that cannot be read.
    #[error("case: {0}")]
    Case(String),
    /// The seat profile is inconsistent with the land.
    #[error("seat: {0}")]
    Seat(String),
    /// A real gas's state left the single phase (two-phase, or below the
    /// triple point).
    #[error(
        "the gas {fluid} is not a single phase{}: P = {} Pa, T = {} K (two-phase or \
         below the triple point; the model holds for a superheated or supercritical gas)",
        .crank_deg.map(|d| format!(" at crank {d:.3} deg")).unwrap_or_default(),
        crate::numbers::significant(*.p, 6),
        crate::numbers::significant(*.t, 6)
    )]
    TwoPhase {
        fluid: String,
        p: f64,
        t: f64,
        crank_deg: Option<f64>,
    },
    /// A real gas's state left its model's range: below the equation of
    /// state's lower temperature limit (CoolProp's `Tmin`), or past the
    /// bubble line (the cylinder would hold liquid).
    #[error(
        "the gas left its model's range{}: {} (P = {} Pa, T = {} K, quality {}; {})",
        .crank_deg.map(|d| format!(" at crank {d:.3} deg")).unwrap_or_default(),
        .limit.what(.fluid),
        crate::numbers::significant(*.p, 6),
        crate::numbers::significant(*.t, 6),
        crate::numbers::significant(*.quality, 4),
        .limit.why()
    )]
    FluidRange {
        fluid: String,
        limit: RangeLimit,
        p: f64,
        t: f64,
        quality: f64,
        crank_deg: Option<f64>,
    },
    /// Mesh construction failed.
    #[error("mesh: {0}")]
    Mesh(#[from] MeshError),
    /// A QP solver could not be set up or used.
    #[error("QP: {0}")]
    Qp(String),
    /// A QP solve ended without a solution: never a silently wrong pressure.
    #[error("{solver} QP solve did not succeed: status {status} after {iterations} iterations ({detail})")]
    QpNotSolved {
        solver: &'static str,
        status: String,
        iterations: u32,
        detail: String,
    },
    /// The sparse Cholesky factorisation failed (the stiffness is not
    /// positive definite: a degenerate mesh or gap).
    #[error("sparse Cholesky failed: {0}")]
    Factorization(String),
}

/// Which end of a real gas's model a state passed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RangeLimit {
    /// Below the equation of state's lower temperature limit, K.
    BelowTmin(f64),
    /// Past the bubble line.
    PastBubbleLine,
}

impl RangeLimit {
    /// Which limit, for `fluid`: the reason a study groups its failures by.
    fn what(&self, fluid: &str) -> String {
        match self {
            RangeLimit::BelowTmin(t_min) => format!(
                "below {fluid}'s {} K limit",
                crate::numbers::significant(*t_min, 6)
            ),
            RangeLimit::PastBubbleLine => format!("past {fluid}'s bubble line"),
        }
    }

    /// What the limit is.
    fn why(&self) -> &'static str {
        match self {
            RangeLimit::BelowTmin(_) => {
                "CoolProp's Tmin, the lower end of its equation of state, reached by the \
                 saturated liquid"
            }
            RangeLimit::PastBubbleLine => "the cylinder would hold liquid",
        }
    }
}

/// Checks `value` is finite and satisfies `ok`, else a [`SolverError::Parameter`].
pub(crate) fn check(
    name: &'static str,
    value: f64,
    requirement: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, SolverError> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(SolverError::Parameter {
            name,
            requirement,
            value,
        })
    }
}

/// As [`check`] for a key named at run time (a table that has two names,
/// `reed` and `discharge_reed`): the same message, as a case error.
pub(crate) fn check_key(
    key: &str,
    value: f64,
    requirement: &str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, SolverError> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(SolverError::Case(format!(
            "{key} must be {requirement}, got {}",
            crate::decimal(value)
        )))
    }
}
