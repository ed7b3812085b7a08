//! The state resets at the events of a run (docs/model.md, valve dynamics,
//! and the cycle's film memory): rupture (the cylinder opens), a return to
//! the film's rest, seat impacts and the valve's coming to rest on its
//! seat (the film re-forms, or the valve stays seated), openings from rest,
//! and the ideal discharge's delivery.

use crate::cylinder::gas::{Delivery, Gas, Sealed};
use crate::machine::output::{OutputMode, Sink};
use crate::machine::{EventId, Machine};
use crate::valve::contact::Contact;
use crate::valve::coupling::History;
use crate::valve::{coords, Body, FilmReform, Phase, ValveEvent, MAX_COORDS, RESEAT_SPEED};
use crate::SolverError;

impl Machine<'_> {
    /// The reset of an event found on a moving interval, with the rows
    /// just before and just after it.
    pub(crate) fn handle_event(&mut self, sink: &mut Sink, id: EventId) -> Result<(), SolverError> {
        let t = self.t;
        if sink.mode == OutputMode::Grid {
            let y = self.y.clone();
            self.emit_row(sink, t, &y)?;
        }
        let (p_c, _) = self.gas_at(t, &self.y)?;
        self.unpack();
        match id {
            EventId::Valve(k, e) => self.valve_event(k, e, t, p_c)?,
            EventId::DeliveryStarts => self.start_delivery(t)?,
            EventId::DewLine => self.tally.dew_line(t),
        }
        self.pack();
        let y = self.y.clone();
        self.observe_point(t, &y)?;
        self.emit_row(sink, t, &y)
    }

    /// The opening found by an exact interval: off the film's rest (with
    /// the row after it: the valve on its film), off the seat, or the ideal
    /// discharge's delivery.
    pub(crate) fn open_from_rest(
        &mut self,
        sink: &mut Sink,
        id: EventId,
    ) -> Result<(), SolverError> {
        let t = self.t;
        let (p_c, _) = self.gas_at(t, &[])?;
        match id {
            EventId::Valve(k, _) => {
                let from_film = self.valves[k].phase == Phase::Resting;
                self.open(k, t, p_c)?;
                self.pack();
                if from_film {
                    let y = self.y.clone();
                    self.emit_row(sink, t, &y)?;
                }
            }
            EventId::DeliveryStarts => {
                self.start_delivery(t)?;
                self.pack();
            }
            EventId::DewLine => self.tally.dew_line(t),
        }
        Ok(())
    }

    fn valve_event(
        &mut self,
        k: usize,
        e: ValveEvent,
        t: f64,
        p_c: f64,
    ) -> Result<(), SolverError> {
        let cycle = self.cycle;
        let v = &mut self.valves[k];
        match e {
            ValveEvent::Rupture => self.rupture(k, t, p_c)?,
            ValveEvent::Floor => self.floor(k, t, p_c)?,
            ValveEvent::LiftOff => {
                v.lifted = true;
                let gap = v.initial_gap + v.port(&v.q).0;
                v.log.lift_off(t, cycle, Some(gap), v.last_crossing);
            }
            ValveEvent::Edge => self.edge_impact(k, t, p_c)?,
            ValveEvent::Release => v.end_contact(t, true),
            ValveEvent::Seat => self.impact(k, t, p_c)?,
            ValveEvent::Opens => self.open(k, t, p_c)?,
            ValveEvent::Stop => {
                if let Some(r) = v.body.reed() {
                    let onto = r.at_stop(&v.q).1 > 0.0;
                    v.log.stop_crossed(t, onto);
                }
            }
            // P_c = P_plenum, the full throat: restart only.
            ValveEvent::Plenum | ValveEvent::FullThroat | ValveEvent::Crossing => {}
        }
        Ok(())
    }

    /// No valve may leave its seat while the ideal discharge delivers.
    fn check_not_delivering(&self, t: f64) -> Result<(), SolverError> {
        if matches!(self.gas, Gas::Delivering(_)) {
            return Err(SolverError::Integration {
                t,
                crank_deg: self.deg(t),
                detail: "a valve opens while the ideal discharge delivers at P_d; \
                         use discharge_valve.kind = \"dynamic\""
                    .into(),
            });
        }
        Ok(())
    }

    /// Rupture of valve `k`'s film: the force jumps, the plate levels, the
    /// cylinder opens (sealed since TDC of the first cycle: with section
    /// 6's mass at the handover).
    fn rupture(&mut self, k: usize, t: f64, p_c: f64) -> Result<(), SolverError> {
        self.check_not_delivering(t)?;
        let c = self.compressor;
        let v = &mut self.valves[k];
        let pose = v.pose(&v.q, p_c);
        // A rupture while pivoting ends the contact (not a release).
        v.end_contact(t, false);
        v.log
            .rupture(t, pose.tilt_x.hypot(pose.tilt_y), v.last_crossing);
        match &v.body {
            // The plate levels.
            Body::Plate => v.q = coords(&[v.q[0].max(0.0), v.q[1]]),
            // The reed keeps its shape (the port off the seat).
            Body::Reed(r) => {
                let (lift, _) = r.port(&v.q);
                v.log.reed_rupture(r, &v.q);
                let mut q = v.q;
                r.project_port(&mut q, lift.max(0.0));
                v.q = q;
            }
        }
        v.phase = Phase::Free;
        if let Gas::Sealed(s) = self.gas {
            let p = self.gas_at(t, &[])?.0;
            let m = match s.entropy {
                Some(_) => s.mass,
                None => s.handover_mass(&c, t, p),
            };
            self.handover_mass.get_or_insert(m);
            self.pm = (p, m);
            self.gas = Gas::Open;
        }
        Ok(())
    }

    /// The thin edge of tilting valve `k` reaches the seat: an impact
    /// without rebound at the contact point, then the plate pivots on it
    /// if the contact force that holds it there is not negative (else it
    /// moves on free of the seat).
    ///
    /// A touch at a normal speed below `GRAZING` of the plate's velocities
    /// that the contact force would not hold is not an arrival (it is not
    /// counted): right after a release the edge leaves the seat as `t^3`,
    /// below the integration's noise, which can graze the seat once more.
    fn edge_impact(&mut self, k: usize, t: f64, p_c: f64) -> Result<(), SolverError> {
        const GRAZING: f64 = 1e-6;
        let v = &mut self.valves[k];
        let mut q = v.q;
        let end = v.reed().and_then(|r| r.thinner_end(&q)).unwrap_or(0);
        let (approach, scale) = match v.land_end(end) {
            Some(l) => {
                let a = l.normal_velocity(&q);
                l.impact(&mut q);
                l.constrain(&mut q);
                a
            }
            None => {
                let rim = v.rim();
                let a = rim.normal_velocity(&q);
                rim.impact(&mut q);
                rim.constrain(&mut q);
                a
            }
        };
        v.q = q;
        let above = v.above_stop(&q);
        v.contact = Some(Contact::Edge { since: t, end });
        let force = v.contact_force(t, &q, p_c, above)?;
        if force < 0.0 {
            v.contact = None;
        }
        if force >= 0.0 || -approach > GRAZING * scale {
            v.log.edge_contact(t);
        }
        Ok(())
    }

    /// Valve `k` comes back down to its rest lift with the film intact:
    /// the film absorbs the impact (`z' = 0`) and the valve rests there,
    /// tilted as it came down. A tilting plate whose film at rest would
    /// push it open at once is held at the rest lift while it still turns
    /// ([`Contact::Floor`]) and leaves it when the seat's reaction turns
    /// negative, or, if it already is, goes on at once.
    fn floor(&mut self, k: usize, t: f64, p_c: f64) -> Result<(), SolverError> {
        let v = &mut self.valves[k];
        v.end_contact(t, false);
        // A plate keeps turning (its slopes' rates); a reed comes to rest.
        match &v.body {
            Body::Plate => {
                v.q[0] = v.floor;
                v.q[1] = 0.0;
            }
            Body::Reed(r) => v.q = r.rest_at(v.floor),
        }
        let q = v.q;
        if v.tilting() && v.opening_force_at(&q, true, p_c)? > 0.0 {
            let above = v.above_stop(&q);
            v.contact = Some(Contact::Floor { floor: v.floor });
            if v.held(t, &q, p_c, above)?.force < 0.0 {
                v.contact = None;
            }
            return Ok(());
        }
        v.log.returned(t);
        v.phase = Phase::Resting;
        v.q = v.rest_coords(v.floor, &v.q);
        Ok(())
    }

    /// A seat impact of free valve `k`: `v -> -e v`; it stays on the seat
    /// when the rebound is below [`RESEAT_SPEED`] while the gas force
    /// closes it (its closing), and its film re-forms as the machine's
    /// film memory says.
    fn impact(&mut self, k: usize, t: f64, p_c: f64) -> Result<(), SolverError> {
        let v = &mut self.valves[k];
        v.log.impact(t);
        let e = v.data.restitution;
        let mut q = v.q;
        let rebound = match &v.body {
            Body::Plate => {
                q[0] = 0.0;
                q[1] *= -e;
                q[1]
            }
            Body::Reed(r) => {
                r.impact(&mut q, e);
                r.port(&q).1
            }
        };
        let (port, back) = v.pressures(p_c);
        let closing = v.data.ruptured_gas_force(port, back) - v.data.preload <= 0.0;
        if !(rebound < RESEAT_SPEED && closing) {
            match &v.body {
                Body::Plate => q[1] = rebound.max(RESEAT_SPEED),
                Body::Reed(r) if rebound < RESEAT_SPEED => r.set_port_rate(&mut q, RESEAT_SPEED),
                Body::Reed(_) => {}
            }
            v.q = q;
            return Ok(());
        }
        v.q = [0.0; MAX_COORDS];
        v.log.closing(t);
        v.last_crossing = None;
        self.land(k, t, p_c)?;
        if self.valves.iter().all(|v| v.phase != Phase::Free) {
            self.seal(t, self.pm.0, self.pm.1)?;
        }
        Ok(())
    }

    /// Valve `k` has come to rest on its seat after rupture: on a film
    /// whole again at `h_0` (`fixed`), landing on one it squeezes
    /// (`squeeze`), or seated on a ruptured film (also when the film at
    /// `h_0` cannot hold, `zeta(h_0) < zeta_r`: it counts as ruptured from
    /// the start, as at TDC).
    fn land(&mut self, k: usize, t: f64, p_c: f64) -> Result<(), SolverError> {
        let cycle = self.cycle;
        let v = &mut self.valves[k];
        v.q = [0.0; MAX_COORDS];
        let holds = match v.reform {
            FilmReform::Never => false,
            _ if v.film.is_none() => false,
            _ => {
                let q = v.q;
                v.zeta_margin_at(&q, p_c)? > 0.0
            }
        };
        v.phase = match (holds, v.reform) {
            (true, FilmReform::Fixed) => {
                v.floor = 0.0;
                Phase::Resting
            }
            (true, FilmReform::Squeeze { roughness }) => {
                v.floor = roughness - v.initial_gap;
                let gap = v.initial_gap;
                let q = v.q;
                v.film_history_at(t, &q, p_c, History::Reset)?;
                // Held shut (W > 0) it squeezes the film before it lifts;
                // pushed open at once it lifts off on landing.
                v.phase = Phase::Resting;
                v.lifted = v.opening_force(p_c)? > 0.0;
                if v.lifted {
                    v.log.lift_off(t, cycle, Some(gap), v.last_crossing);
                }
                Phase::Film
            }
            _ => Phase::Seated,
        };
        Ok(())
    }

    /// Sealed valve `k` opens at `t`: off the film's rest onto the moving
    /// film (its history restarts: a full film at rest), or off the seat.
    fn open(&mut self, k: usize, t: f64, p_c: f64) -> Result<(), SolverError> {
        let cycle = self.cycle;
        let v = &mut self.valves[k];
        match v.phase {
            Phase::Resting => {
                let gap = v.initial_gap + v.port(&v.q).0;
                // At rest: the rates are zero.
                let q = v.q;
                v.film_history_at(t, &q, p_c, History::Reset)?;
                v.phase = Phase::Film;
                v.lifted = true;
                v.log.lift_off(t, cycle, Some(gap), v.last_crossing);
            }
            Phase::Seated => {
                v.phase = Phase::Free;
                v.log.lift_off(t, cycle, None, v.last_crossing);
                self.check_not_delivering(t)?;
                if let Gas::Sealed(s) = self.gas {
                    self.pm = (self.gas_at(t, &[])?.0, s.mass);
                    self.gas = Gas::Open;
                }
            }
            Phase::Film | Phase::Free => {}
        }
        Ok(())
    }

    /// The ideal discharge starts delivering at `t`: `P_c` held at `P_d`
    /// with the temperature `P_d V/(M R_g)` (the mass stays continuous).
    fn start_delivery(&mut self, t: f64) -> Result<(), SolverError> {
        let c = self.compressor;
        let Gas::Sealed(s) = self.gas else {
            return Err(SolverError::Integration {
                t,
                crank_deg: self.deg(t),
                detail: "the cylinder reaches the discharge pressure while the suction valve is \
                         open; the ideal discharge cannot deliver then (use discharge_valve.kind = \
                         \"dynamic\")"
                    .into(),
            });
        };
        let temperature = c.p_discharge * c.volume(c.omega * t) / (s.mass * c.gas_constant);
        let real = match s.entropy {
            Some(_) => self.real_point(t, c.p_discharge, s.mass)?,
            None => None,
        };
        self.gas = Gas::Delivering(Delivery {
            t_start: t,
            m_start: s.mass,
            temperature: real.map_or(temperature, |g| g.t),
            real,
        });
        if let Some(ideal) = self.ideal.as_mut() {
            ideal.deliveries.push((self.cycle, t, None));
        }
        Ok(())
    }

    /// The ideal discharge stops delivering at `t` (TDC): the gas is sealed
    /// at `P_d` with the mass left.
    pub(crate) fn end_delivery(&mut self, t: f64) {
        let c = self.compressor;
        let Gas::Delivering(d) = self.gas else {
            return;
        };
        let mass = d.mass(&c, t);
        if let Some(ideal) = self.ideal.as_mut() {
            ideal.flow += mass - d.m_start;
            if let Some(last) = ideal.deliveries.last_mut() {
                last.2 = Some(t);
            }
        }
        self.gas = Gas::Sealed(Sealed {
            // A real gas stays on the held state's isentrope.
            entropy: d.real.map(|g| g.s),
            ..Sealed::at(&c, t, c.p_discharge, mass)
        });
    }
}
