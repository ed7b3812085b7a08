//! Which branch of each kinked law of a valve a step uses: the spring stop
//! and the throat's full opening are kinks of the right-hand side; each
//! step keeps the branch it started on and the kinks are events, so no
//! step integrates across one.

use super::{Body, Valve, ValveData};
use crate::cylinder;

/// Which branch of each kinked law a step uses (fixed from the step's
/// start; the kinks are events).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Branches {
    /// Above the spring stop `h_s`.
    pub above_stop: bool,
    /// Throat at the full port area (lift above `R_i/2`).
    pub full_throat: bool,
}

impl Branches {
    /// The branches at a state `(z, v, ...)` on or beside the kinks: at a
    /// kink itself the direction of motion decides.
    pub fn at(valve: &ValveData, lift: f64, velocity: f64) -> Self {
        let side = |kink: f64| lift > kink || (lift == kink && velocity > 0.0);
        Self {
            above_stop: side(valve.stop_height),
            full_throat: side(cylinder::full_throat_lift(valve.port_radius)),
        }
    }

    /// The branches of valve `v` at its coordinates `q`: a plate's at its
    /// lift; a reed's stop at `w(x_s)`, its throat at the port's lift.
    pub fn of(v: &Valve, q: &[f64]) -> Self {
        match &v.body {
            Body::Plate => Self::at(&v.data, q[0], q[1]),
            Body::Reed(r) => {
                // The throat's rate, as its lift's: the curtain's.
                let lift = r.throat_lift(q);
                let mut rates = [0.0; crate::valve::MAX_COORDS];
                for k in 0..r.modes() {
                    rates[2 * k] = q[2 * k + 1];
                }
                Self {
                    above_stop: r.above_stop(q),
                    ..Self::at(&v.data, lift, r.throat_lift(&rates))
                }
            }
        }
    }
}
