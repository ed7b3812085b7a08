//! Seat profiles `s(r) >= 0` (docs/model.md, geometry): the film gap is
//! `h(r, t) = h_v(t) + s(r)` with `h_v` the rigid valve's gap over a flat seat.

use std::fmt;
use std::str::FromStr;

use crate::SolverError;

/// Largest cone angle accepted, degrees. Reynolds' equation drops terms of
/// order `(dh/dr)^2 = tan^2(angle)`: about 3 % at 10 degrees.
pub const MAX_CONE_ANGLE_DEG: f64 = 10.0;

/// Largest groove aspect ratio `depth / (r2 - r1)` accepted: beyond 1 the
/// flow in the groove is no longer a thin film and Reynolds' equation is no
/// model of it.
pub const MAX_GROOVE_ASPECT: f64 = 1.0;

/// The seat profile under the valve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Seat {
    /// `s = 0`: uniform gap; every closed form of docs/model.md, closed forms applies.
    Flat,
    /// A coned seat, `s = (r - R_i) tan(angle)`, opening toward the rim.
    Cone { angle_deg: f64 },
    /// A relief groove: `s = depth` on `r1 < r < r2`, 0 elsewhere (metres).
    Groove { r1: f64, r2: f64, depth: f64 },
}

impl Seat {
    /// Checks the profile against the land `(r_i, r_o)`.
    pub fn validate(&self, r_i: f64, r_o: f64) -> Result<(), SolverError> {
        match *self {
            Seat::Flat => Ok(()),
            Seat::Cone { angle_deg } => {
                if angle_deg.is_finite() && (0.0..MAX_CONE_ANGLE_DEG).contains(&angle_deg) {
                    Ok(())
                } else {
                    Err(SolverError::Seat(format!(
                        "cone angle must be in [0, {MAX_CONE_ANGLE_DEG}) degrees (thin-film limit), got {angle_deg}"
                    )))
                }
            }
            Seat::Groove { r1, r2, depth } => {
                if !(r1.is_finite() && r2.is_finite() && r_i < r1 && r1 < r2 && r2 < r_o) {
                    return Err(SolverError::Seat(format!(
                        "groove radii must satisfy R_i < r1 < r2 < R_o = ({r_i:e} m, {r_o:e} m), got r1 = {r1:e} m, r2 = {r2:e} m"
                    )));
                }
                let max_depth = MAX_GROOVE_ASPECT * (r2 - r1);
                if !(depth.is_finite() && depth > 0.0 && depth <= max_depth) {
                    return Err(SolverError::Seat(format!(
                        "groove depth must be in (0, {max_depth:.4e}] m (at most {MAX_GROOVE_ASPECT} x its width: thin-film limit), got {depth:e} m"
                    )));
                }
                Ok(())
            }
        }
    }

    /// `s(r)`, metres, for `r_i <= r <= r_o`. At a groove edge the value of
    /// the land (0) is returned; interior integrals never sample an edge.
    pub fn offset(&self, r_i: f64, r: f64) -> f64 {
        match *self {
            Seat::Flat => 0.0,
            Seat::Cone { angle_deg } => (r - r_i) * angle_deg.to_radians().tan(),
            Seat::Groove { r1, r2, depth } => {
                if r > r1 && r < r2 {
                    depth
                } else {
                    0.0
                }
            }
        }
    }

    /// Radii where `s` is not smooth and a mesh node belongs.
    pub fn breakpoints(&self) -> Vec<f64> {
        match *self {
            Seat::Groove { r1, r2, .. } => vec![r1, r2],
            _ => Vec::new(),
        }
    }

    /// True for the flat seat.
    pub fn is_flat(&self) -> bool {
        matches!(self, Seat::Flat) || matches!(self, Seat::Cone { angle_deg } if *angle_deg == 0.0)
    }
}

impl fmt::Display for Seat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Seat::Flat => write!(f, "flat"),
            Seat::Cone { angle_deg } => write!(f, "cone:{angle_deg}"),
            Seat::Groove { r1, r2, depth } => write!(f, "groove:{r1}:{r2}:{depth}"),
        }
    }
}

impl FromStr for Seat {
    type Err = SolverError;

    /// Parses `flat`, `cone:DEG` or `groove:R1:R2:DEPTH` (metres).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let parts: Vec<&str> = s.trim().split(':').collect();
        let num = |t: &str, what: &str| -> Result<f64, SolverError> {
            t.trim().parse::<f64>().map_err(|_| {
                SolverError::Seat(format!("{what} must be a number, got {t:?} in {s:?}"))
            })
        };
        match parts.as_slice() {
            ["flat"] => Ok(Seat::Flat),
            ["cone", a] => Ok(Seat::Cone {
                angle_deg: num(a, "cone angle")?,
            }),
            ["groove", r1, r2, d] => Ok(Seat::Groove {
                r1: num(r1, "groove r1")?,
                r2: num(r2, "groove r2")?,
                depth: num(d, "groove depth")?,
            }),
            _ => Err(SolverError::Seat(format!(
                "expected flat, cone:DEG or groove:R1:R2:DEPTH (metres), got {s:?}"
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_and_display_round_trip() {
        for s in ["flat", "cone:1.5", "groove:0.0075:0.008:0.0001"] {
            let seat: Seat = s.parse().unwrap();
            assert_eq!(seat.to_string(), s);
        }
        assert!("cone".parse::<Seat>().is_err());
        assert!("groove:1:2".parse::<Seat>().is_err());
        assert!("cone:abc"
            .parse::<Seat>()
            .unwrap_err()
            .to_string()
            .contains("\"abc\""));
    }

    #[test]
    fn offsets() {
        let g = Seat::Groove {
            r1: 1.2,
            r2: 1.7,
            depth: 0.1,
        };
        assert_eq!(g.offset(1.0, 1.1), 0.0);
        assert_eq!(g.offset(1.0, 1.5), 0.1);
        assert_eq!(g.offset(1.0, 1.2), 0.0);
        let c = Seat::Cone { angle_deg: 45.0 };
        assert!((c.offset(1.0, 1.5) - 0.5).abs() < 1e-15);
        assert!(Seat::Cone { angle_deg: 0.0 }.is_flat());
    }

    #[test]
    fn validation_rejects_bad_profiles() {
        let (ri, ro) = (7e-3, 8.4e-3);
        assert!(Seat::Cone { angle_deg: -1.0 }.validate(ri, ro).is_err());
        assert!(Seat::Cone {
            angle_deg: f64::NAN
        }
        .validate(ri, ro)
        .is_err());
        assert!(Seat::Groove {
            r1: 6e-3,
            r2: 8e-3,
            depth: 1e-5
        }
        .validate(ri, ro)
        .is_err());
        assert!(Seat::Groove {
            r1: 7.5e-3,
            r2: 8.5e-3,
            depth: 1e-5
        }
        .validate(ri, ro)
        .is_err());
        let deep = Seat::Groove {
            r1: 7.5e-3,
            r2: 7.7e-3,
            depth: 3e-4,
        }
        .validate(ri, ro)
        .unwrap_err();
        assert!(deep.to_string().contains("groove depth"), "{deep}");
        assert!(Seat::Groove {
            r1: 7.5e-3,
            r2: 7.7e-3,
            depth: 5e-5
        }
        .validate(ri, ro)
        .is_ok());
    }
}
