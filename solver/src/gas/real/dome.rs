//! The two-phase mixture of the vapour dome as [`RealGas`] finds it
//! (docs/model.md, the vapour dome): the states of a density with a
//! pressure or an entropy inside the dome, the range's errors, and the
//! distance from the dew line that the dome's event watches. The
//! saturation curve and the lever rule are [`crate::gas::saturation`].

use super::{fluid_error, GasPoint, RealGas, NEWTON_ACCEPT, NEWTON_MAX};
use crate::gas::saturation::{Saturation, SaturationCurve};
use crate::{RangeLimit, SolverError};

impl RealGas {
    /// The saturation curve, built at the first call (its values
    /// interpolated when the single-phase states are: `gas.interpolate`).
    pub(super) fn saturation_curve(&mut self) -> Result<&mut SaturationCurve, SolverError> {
        let curve = match self.saturation.take() {
            Some(c) => c,
            None => SaturationCurve::new(&self.state, self.table.is_some())
                .map_err(|e| fluid_error("gas", e))?,
        };
        Ok(self.saturation.insert(curve))
    }

    /// The range error of a state at `(p, t)` of quality `x`.
    fn out_of_range(&self, limit: RangeLimit, p: f64, t: f64, x: f64) -> SolverError {
        SolverError::FluidRange {
            fluid: self.fluid().to_string(),
            limit,
            p,
            t,
            quality: x,
            crank_deg: None,
        }
    }

    /// The mixture of density `rho` at pressure `p` (docs/model.md, the
    /// vapour dome): the lever rule's quality
    /// `x = (1/rho - 1/rho_l(P))/(1/rho_v(P) - 1/rho_l(P))` and the
    /// mixture's state; None where `rho` is below the saturated vapour's
    /// density (a superheated gas) or `p` at or above the critical
    /// pressure. Past the bubble line (`x <= 0`) an error; below the
    /// curve's lowest pressure (the equation of state's `Tmin`) an error
    /// when `judged` (the single-phase solve failed too), else None.
    pub fn mixture_at_rho_p(
        &mut self,
        rho: f64,
        p: f64,
        judged: bool,
    ) -> Result<Option<GasPoint>, SolverError> {
        let curve = self.saturation_curve()?;
        let (p_min, t_min) = (curve.p_min(), curve.t_min);
        if p < p_min {
            return match judged {
                true => Err(self.out_of_range(RangeLimit::BelowTmin(t_min), p, t_min, f64::NAN)),
                false => Ok(None),
            };
        }
        let Some(sat) = curve.at(p).map_err(|e| fluid_error("gas", e))? else {
            return Ok(None);
        };
        self.accept(&sat, rho, judged)
    }

    /// The mixture of density `rho` at the saturation `sat`, if it is one:
    /// None for a quality of 1 or more (a superheated gas), an error at 0
    /// or less (past the bubble line). When `judged` (the single-phase
    /// solve called the state two-phase) a quality a hair above 1 is the
    /// dew line's position in the two curves (CoolProp's flashes agree to
    /// about 1e-9), not a vapour.
    fn accept(
        &mut self,
        sat: &Saturation,
        rho: f64,
        judged: bool,
    ) -> Result<Option<GasPoint>, SolverError> {
        let m = sat.mixture(rho);
        let top = if judged { 1.0 + 1e-6 } else { 1.0 };
        if m.x >= top {
            return Ok(None);
        }
        if m.x <= 0.0 {
            return Err(self.out_of_range(RangeLimit::PastBubbleLine, sat.p, m.t, m.x));
        }
        self.in_dome = Some(sat.p);
        Ok(Some(GasPoint::of_mixture(&m)))
    }

    /// The mixture of density `rho` and entropy `s`: Newton's method on
    /// `ln P` for `s_l + x (s_v - s_l) = s` at fixed `rho` from
    /// `p_guess`, with the slope `P (ds/dP)_rho` (positive: at fixed
    /// density the mixture's entropy rises with its pressure); None where
    /// the root is a superheated gas (`x >= 1`). An isentrope that reaches
    /// the curve's lowest pressure is below the equation of state's
    /// limit: an error when `judged`.
    pub fn mixture_on_isentrope(
        &mut self,
        rho: f64,
        s: f64,
        p_guess: f64,
        judged: bool,
    ) -> Result<Option<GasPoint>, SolverError> {
        let curve = self.saturation_curve()?;
        let (p_min, t_min) = (curve.p_min(), curve.t_min);
        let p_top = curve.p_critical() * (1.0 - 1e-6);
        let mut lnp = p_guess.clamp(p_min, p_top).ln();
        // exp(ln p) may round below p: the range's ends are held exactly.
        let at = |lnp: f64| lnp.exp().clamp(p_min, p_top);
        for _ in 0..NEWTON_MAX {
            let p = at(lnp);
            let curve = self.saturation_curve()?;
            let Some(sat) = curve.at(p).map_err(|e| fluid_error("gas", e))? else {
                return Ok(None);
            };
            let (s_mix, ds) = sat.entropy(rho);
            let step = (s_mix - s) / (ds * p);
            if !step.is_finite() {
                break;
            }
            let next = (lnp - step).clamp(p_min.ln(), p_top.ln());
            if next == lnp && step > 0.0 {
                // Held at the lowest pressure with the entropy still too
                // high: the isentrope leaves the curve below Tmin.
                // (The single-phase solve failed too: no gas state of this
                // density and entropy above the limit either.)
                let m = sat.mixture(rho);
                return match judged {
                    true => {
                        Err(self.out_of_range(RangeLimit::BelowTmin(t_min), p, m.t, m.x.min(1.0)))
                    }
                    false => Ok(None),
                };
            }
            lnp = next;
            if step.abs() <= NEWTON_ACCEPT {
                let p = at(lnp);
                let curve = self.saturation_curve()?;
                let Some(sat) = curve.at(p).map_err(|e| fluid_error("gas", e))? else {
                    return Ok(None);
                };
                return self.accept(&sat, rho, judged);
            }
        }
        Err(SolverError::Case(format!(
            "gas: no two-phase state of {} at rho = {rho} kg/m^3 with the entropy {s} J/(kg K) \
             (Newton's method on the pressure from {p_guess} Pa did not converge)",
            self.fluid()
        )))
    }
    /// How far a state is from the dew line, positive outside the dome:
    /// `ln(rho_v/rho)` with the saturated vapour's density at the state's
    /// temperature for a single-phase gas (or the critical density above
    /// the critical temperature), at its pressure for the mixture. Zero on
    /// the dew line from either side: the dome's event function.
    pub fn dew_margin(&mut self, g: &GasPoint) -> Result<f64, SolverError> {
        if g.two_phase() {
            let curve = self.saturation_curve()?;
            return match curve.at(g.p).map_err(|e| fluid_error("gas", e))? {
                Some(sat) => Ok((sat.vapour.rho / g.rho).ln()),
                None => Ok(-1.0),
            };
        }
        let rho_v = self
            .dew
            .vapour_density(g.t)
            .map_err(|e| fluid_error("gas", e))?;
        Ok((rho_v / g.rho).ln())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mixture_ends_at_the_dew_line_the_bubble_line_and_tmin() {
        let mut g = RealGas::new("R134a", "HEOS").expect("R134a");
        let p = 0.5e5;
        let sat = g
            .saturation_curve()
            .expect("curve")
            .at(p)
            .expect("flash")
            .expect("in range");
        let (rho_l, rho_v) = (sat.liquid.rho, sat.vapour.rho);
        // Lighter than the saturated vapour: a gas, not the mixture.
        assert!(g
            .mixture_at_rho_p(0.99 * rho_v, p, false)
            .unwrap()
            .is_none());
        let m = g
            .mixture_at_rho_p(1.01 * rho_v, p, false)
            .unwrap()
            .expect("the mixture");
        assert!(
            m.two_phase() && m.quality > 0.98 && m.quality < 1.0,
            "{}",
            m.quality
        );
        assert!(m.t > 0.0 && (m.p - p).abs() == 0.0);
        // Denser than the saturated liquid: past the bubble line.
        let e = g.mixture_at_rho_p(1.01 * rho_l, p, false).unwrap_err();
        assert!(
            matches!(
                e,
                SolverError::FluidRange {
                    limit: RangeLimit::PastBubbleLine,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("past R134a's bubble line"), "{e}");
        // The isentrope of a state of the mixture, back: the same pressure.
        let back = g
            .mixture_on_isentrope(m.rho, m.s, 0.8 * p, true)
            .unwrap()
            .expect("the mixture");
        assert!((back.p / p - 1.0).abs() < 1e-12, "{}", back.p);
        // Far expanded on that isentrope (1/20 of the density is still
        // 185 K) the state leaves CoolProp's range, 169.85 K for R134a.
        let e = g
            .mixture_on_isentrope(0.002 * m.rho, m.s, p, true)
            .unwrap_err();
        assert!(
            matches!(
                e,
                SolverError::FluidRange {
                    limit: RangeLimit::BelowTmin(_),
                    ..
                }
            ),
            "{e}"
        );
    }
}
