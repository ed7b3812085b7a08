//! The valve's edge on the seat in its film phase (docs/model.md, edge
//! contact): a tilting plate's thin edge or a reed's land end, its
//! clearance, the seat's force on it while the valve pivots there, and
//! the coordinates a held valve has; the mechanics are [`super::contact`]'s.

use super::{contact, coords, Body, Coords, Phase, Valve, MAX_COORDS};
use crate::SolverError;

impl Valve<'_> {
    /// The plate's rim and inertia, for its edge contact.
    pub fn rim(&self) -> contact::Rim {
        contact::Rim {
            mass: self.data.mass,
            inertia: self.tilt.inertia,
            radius: self.data.outer_radius(),
            initial_gap: self.initial_gap,
            contact_gap: self.tilt.contact_gap,
        }
    }

    /// Whether the valve's edge can reach the seat in its film phase: a
    /// plate that tilts, or a reed on a 2-D film (its land's ends).
    pub fn has_edge(&self) -> bool {
        match &self.body {
            Body::Plate => self.tilting(),
            Body::Reed(r) => r.over_a_land() && self.film_tilts(),
        }
    }

    /// A reed's land end `end` as an edge on the seat (None for a plate,
    /// or a reed on a level film).
    pub(crate) fn land_end(&self, end: usize) -> Option<contact::LandEnd> {
        self.reed()?
            .land_end(end, self.initial_gap, self.tilt.contact_gap)
    }

    /// The edge's gap above the contact gap at coordinates `q`: the
    /// plate's thin edge, or a reed's thinner land end, m.
    pub(super) fn edge_clearance(&self, q: &[f64]) -> f64 {
        match &self.body {
            Body::Plate => self.rim().clearance(&coords(q)),
            Body::Reed(r) => r
                .thinner_end(q)
                .and_then(|e| self.land_end(e))
                .map_or(f64::INFINITY, |l| l.clearance(q)),
        }
    }

    /// The seat's force on a valve pivoting on its edge at time `t`,
    /// coordinates `q` on the constraint, the cylinder at `p_c`, the
    /// spring or stop on the branch `above_stop`, N (the force the edge
    /// would need: a release when it turns negative).
    pub(crate) fn contact_force(
        &mut self,
        t: f64,
        q: &Coords,
        p_c: f64,
        above_stop: bool,
    ) -> Result<f64, SolverError> {
        match &self.body {
            Body::Plate => Ok(self.held(t, q, p_c, above_stop)?.force),
            Body::Reed(r) => {
                let n = r.dim();
                let mut out = [0.0; MAX_COORDS];
                self.reed_rates(t, f64::NAN, &q[..n], p_c, above_stop, &mut out[..n])
            }
        }
    }

    /// Whether the plate pivots on its thin edge.
    pub fn pivoting(&self) -> bool {
        self.phase == Phase::Film && matches!(self.contact, Some(contact::Contact::Edge { .. }))
    }

    /// Ends the contact at `t`: a pivot on the edge by a release (the
    /// contact force through zero) or otherwise (logged), or the hold at
    /// the rest lift.
    pub(crate) fn end_contact(&mut self, t: f64, released: bool) {
        if let Some(contact::Contact::Edge { since, .. }) = self.contact {
            self.log.pivot_ended(since, t, released);
        }
        self.contact = None;
    }

    /// The coordinates a held plate has at the state's `q`: the lift and
    /// its rate on the contact's constraint (else `q` as it is).
    pub(crate) fn settle(&self, q: &mut Coords) {
        match self.contact {
            _ if self.phase != Phase::Film => {}
            Some(contact::Contact::Edge { end, .. }) => match self.land_end(end) {
                Some(l) => l.constrain(q),
                None => self.rim().constrain(q),
            },
            Some(contact::Contact::Floor { floor }) => {
                q[0] = floor;
                q[1] = 0.0;
            }
            None => {}
        }
    }

    /// The accelerations and the contact force of a held plate at time
    /// `t` and coordinates `q` on its constraint, the cylinder at `p_c`,
    /// the spring on the branch `above_stop` (a free plate is taken as
    /// pivoting: the force its edge would need).
    pub(crate) fn held(
        &mut self,
        t: f64,
        q: &Coords,
        p_c: f64,
        above_stop: bool,
    ) -> Result<contact::Pivoting, SolverError> {
        let d = self.data;
        let pose = self.pose(q, p_c);
        let l = self.film_loads(t, &pose)?;
        let k_t = self.tilt.stiffness;
        let loads = contact::Loads {
            lift: l.force.f_film - d.spring_force_branch(q[0], above_stop) - d.preload,
            tilt: [l.moment_x - k_t * q[2], l.moment_y - k_t * q[4]],
        };
        Ok(match self.contact {
            Some(contact::Contact::Floor { .. }) => self.rim().turn(loads),
            _ => self.rim().pivot(q, loads),
        })
    }
}
