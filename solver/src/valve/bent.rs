//! A reed on a 2-D film that sees it bend (`reed.gap = "full"`,
//! docs/model.md, the reed valve): the film's loads and modal damping
//! under the bent reed, its rupture margin and its pressure profile; the
//! rest of the phase machine is every body's ([`super::Valve`]).

use super::coupling::{BentState, FilmForceModel, History};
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
    /// `p_c` (None unless [`Self::bent`]), at time `t` of a trial state
    /// (a film with a history steps to it) or at rest without a time.
    pub(crate) fn bent_loads(
        &mut self,
        t: Option<f64>,
        q: &[f64],
        p_c: f64,
    ) -> Result<Option<crate::film2d::BentSolution>, SolverError> {
        self.bent_film(q, p_c, |f, s| f.bent_loads(t, s))
    }

    /// `each(film, reed)` on the bent film with the reed at `q` and the
    /// cylinder at `p_c` (None unless [`Self::bent`]).
    fn bent_film<T>(
        &mut self,
        q: &[f64],
        p_c: f64,
        each: impl FnOnce(&mut dyn FilmForceModel, &BentState) -> Result<Option<T>, SolverError>,
    ) -> Result<Option<T>, SolverError> {
        if !self.bent() {
            return Ok(None);
        }
        let (pos, rate, n) = self.modal_split(q);
        let (p_s, p_c) = self.pressures(p_c);
        let s = BentState {
            h_0: self.initial_gap,
            q: &pos[..n],
            rate: &rate[..n],
            p_s,
            p_c,
        };
        match self.film.as_mut() {
            Some(f) => each(&mut **f, &s),
            None => Ok(None),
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
            return self.bent_film(q, p_c, |f, s| f.bent_profile(s));
        }
        let pose = self.pose(q, p_c);
        match self.film.as_mut() {
            Some(f) => f.profile_at(&pose),
            None => Ok(None),
        }
    }

    /// `op` on the history of the valve's film (`jfo`) at time `t` with
    /// the valve at `q` and the cylinder at `p_c`: under the bent reed, or
    /// at the valve's pose (the step's error and order for
    /// `History::StepError`).
    pub(crate) fn film_history_at(
        &mut self,
        t: f64,
        q: &[f64],
        p_c: f64,
        op: History,
    ) -> Result<Option<(f64, u8)>, SolverError> {
        if self.bent() {
            return self.bent_film(q, p_c, |f, s| f.history(t, s.into(), op));
        }
        let pose = self.pose(q, p_c);
        match self.film.as_mut() {
            Some(f) => f.history(t, (&pose).into(), op),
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
        let Some(s) = self.bent_film(q, p_c, |f, s| f.bent_full_film(s))? else {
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
