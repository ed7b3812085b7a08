//! A reed on a 2-D film that sees it bend (`reed.gap = "full"`,
//! docs/model.md, the reed valve): the film's loads and modal damping
//! under the bent reed, its rupture margin and its pressure profile; the
//! rest of the phase machine is every body's ([`super::Valve`]).

use super::{coupling, reed, Body, RuptureCriterion, Valve};
use crate::SolverError;

impl Valve<'_> {
    /// A reed's modal positions and rates apart, from `(q_1, q_1', ...)`,
    /// and their number.
    fn modal_split(&self, q: &[f64]) -> ([f64; reed::MAX_MODES], [f64; reed::MAX_MODES], usize) {
        let n = self.reed().map_or(0, |r| r.modes());
        let (mut pos, mut rate) = ([0.0; reed::MAX_MODES], [0.0; reed::MAX_MODES]);
        for k in 0..n {
            (pos[k], rate[k]) = (q[2 * k], q[2 * k + 1]);
        }
        (pos, rate, n)
    }

    /// Whether the film sees the reed bend (a reed with the full gap on a
    /// 2-D film).
    pub fn bent(&self) -> bool {
        matches!(&self.body, Body::Reed(r) if r.full_gap) && self.film_tilts()
    }

    /// The bent film's loads on the reed at `q` with the cylinder at
    /// `p_c` (None unless [`Self::bent`]).
    pub(crate) fn bent_loads(
        &mut self,
        q: &[f64],
        p_c: f64,
    ) -> Result<Option<crate::film2d::BentSolution>, SolverError> {
        self.bent_film(q, p_c, false)
    }

    /// The bent film at `q` (`full`: the full film whatever the
    /// cavitation model, for its damping).
    fn bent_film(
        &mut self,
        q: &[f64],
        p_c: f64,
        full: bool,
    ) -> Result<Option<crate::film2d::BentSolution>, SolverError> {
        if !self.bent() {
            return Ok(None);
        }
        let (pos, rate, n) = self.modal_split(q);
        let (port, back) = self.pressures(p_c);
        let h_0 = self.initial_gap;
        match (self.film.as_mut(), full) {
            (Some(f), true) => f.bent_full_film(h_0, &pos[..n], port, back),
            (Some(f), false) => f.bent_loads(h_0, &pos[..n], &rate[..n], port, back),
            (None, _) => Ok(None),
        }
    }

    /// The film's pressure profile at coordinates `q` with the cylinder at
    /// `p_c` (None without a film or a profile); a bent film's under the
    /// bent reed at its modal rates.
    pub(crate) fn film_profile(
        &mut self,
        q: &[f64],
        p_c: f64,
    ) -> Result<Option<coupling::Profile>, SolverError> {
        if self.bent() {
            let (pos, rate, n) = self.modal_split(q);
            let (port, back) = self.pressures(p_c);
            let h_0 = self.initial_gap;
            return match self.film.as_mut() {
                Some(f) => f.bent_profile(h_0, &pos[..n], &rate[..n], port, back),
                None => Ok(None),
            };
        }
        let pose = self.pose(q, p_c);
        match self.film.as_mut() {
            Some(f) => f.profile_at(&pose),
            None => Ok(None),
        }
    }

    /// The rupture criterion's margin at coordinates `q` with the cylinder
    /// at `p_c` (see [`Self::zeta_margin`]); on a bent film the first
    /// mode's damping `C_11` of the film under the bent reed, capped by the
    /// largest gap on the land, `h_0 + max w`.
    pub fn zeta_margin_at(&mut self, q: &[f64], p_c: f64) -> Result<f64, SolverError> {
        let pose = self.pose(q, p_c);
        let zr = match self.rupture {
            RuptureCriterion::DampingRatio(zr) if self.bent() => zr,
            _ => return self.zeta_margin(&pose),
        };
        let Some(s) = self.bent_film(q, p_c, true)? else {
            return self.zeta_margin(&pose);
        };
        let Some(r) = self.reed() else {
            return self.zeta_margin(&pose);
        };
        let zeta = r.first_mode_damping_ratio(s.damping[0][0]);
        let g_max = self.initial_gap + r.largest_on_land(q, self.data.outer_radius());
        let cap = self.gap_cap(zr, &pose)?;
        Ok((zeta - zr).min(3.0 * zr * (cap - g_max) / cap))
    }
}
