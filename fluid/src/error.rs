//! The one error type of the crate.

/// What can go wrong with a fluid: each names the fluid and the state and
/// passes CoolProp's own message on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FluidError {
    /// The native library did not load.
    #[error("cannot load CoolProp from {path}: {reason}")]
    Load { path: String, reason: String },
    /// CoolProp refused the fluid or the backend.
    #[error("CoolProp does not know the fluid {fluid:?} with the backend {backend:?}: {message}")]
    Fluid {
        fluid: String,
        backend: String,
        message: String,
    },
    /// A state update failed (outside the equation of state's range, or no
    /// convergence).
    #[error("CoolProp cannot find the state of {fluid} at {input}: {message}")]
    State {
        fluid: String,
        /// The inputs with their values and units, as text.
        input: String,
        message: String,
    },
    /// An output could not be evaluated at the current state, or is not
    /// finite.
    #[error("CoolProp cannot evaluate {output} of {fluid} at {state}: {message}")]
    Output {
        fluid: String,
        output: &'static str,
        state: String,
        message: String,
    },
}
