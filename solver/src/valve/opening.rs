//! What a valve did, opening by opening: the record each cycle's valve
//! metrics and the stroke's summary are read from.
//!
//! An opening runs from a lift-off (off the film's rest, or off the seat
//! after rupture) to the valve's coming to rest on its seat after rupture
//! (its closing). It belongs to the cycle its lift-off falls in, also when
//! it closes after the next TDC. A valve that lifts on its film and
//! settles back without rupturing has not closed: its next lift-off
//! continues the same opening (unless that comes in a later cycle).

/// One opening of a valve; times in s from the start of the run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Opening {
    /// The cycle of the lift-off (0 for a stroke).
    pub cycle: usize,
    pub lift_off: f64,
    /// The film gap `h_v` at lift-off, m (None without a film: off the seat).
    pub film_at_lift_off: Option<f64>,
    /// The last crossing of the valve's plenum pressure by `P_c`, in the
    /// opening direction, while the valve was sealed before
    /// `max(lift-off, rupture)`.
    pub crossing: Option<f64>,
    pub rupture: Option<f64>,
    /// `sqrt(a_x^2 + a_y^2)` at rupture, rad.
    pub tilt_at_rupture: Option<f64>,
    /// A tilting plate's edge contact: the first arrival of its thin edge
    /// at the seat, the arrivals, the time spent pivoting on the edge, s,
    /// and the first release by the contact force falling through zero.
    pub edge_contact: Option<f64>,
    pub edge_contacts: usize,
    pub pivot_time: f64,
    pub pivot_release: Option<f64>,
    pub first_impact: Option<f64>,
    pub impacts: usize,
    pub closing: Option<f64>,
    /// Peaks of the first opening (up to the first impact): velocity, m/s,
    /// and spring force, N; and the spring force's peak over the opening.
    pub peak_velocity: f64,
    pub peak_spring_force_first: f64,
    pub peak_spring_force: f64,
    /// The valve loss integral at the closing, J.
    pub loss_at_close: Option<f64>,
    /// A reed at rupture: the port lift `w(x_p)`, the tip's deflection
    /// `w(L)`, m, and the slope `w'(x_p)`, rad.
    pub reed_at_rupture: Option<ReedAtRupture>,
    /// When the valve settled back on its film without rupturing.
    pub(crate) returned: Option<f64>,
}

impl Opening {
    /// `max(lift-off, rupture)`: when the valve is open, off its seat and
    /// free of the film.
    pub fn open_time(&self) -> f64 {
        self.rupture.map_or(self.lift_off, |r| r.max(self.lift_off))
    }
}

/// A reed's shape at rupture.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReedAtRupture {
    pub port_lift: f64,
    pub tip: f64,
    pub slope: f64,
}

/// Every opening of one valve, and the loss integral.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ValveLog {
    pub openings: Vec<Opening>,
    /// The film counted as ruptured from TDC (no film, or `zeta(h_0) < zeta_r`).
    pub ruptured_at_start: bool,
    /// The valve loss `integral (P_port - P_back) dV_open` since the first
    /// lift-off of the latest cycle that had one, J; it keeps running after
    /// the closing (the opening keeps its value at the closing).
    pub loss: f64,
    loss_running: bool,
    /// A reed's largest tip deflection `w(L)` so far, m.
    pub max_tip: f64,
    /// A reed's time against its stop so far, s, and since when it bears
    /// on it now.
    pub stop_time: f64,
    pub stop_since: Option<f64>,
}

impl ValveLog {
    /// The opening under way (lifted off, not closed).
    pub fn current(&mut self) -> Option<&mut Opening> {
        self.openings.last_mut().filter(|o| o.closing.is_none())
    }

    /// Whether the loss integral is running.
    pub fn loss_running(&self) -> bool {
        self.loss_running
    }

    /// A lift-off at `t` in `cycle` with the film gap and the last crossing.
    pub fn lift_off(&mut self, t: f64, cycle: usize, film: Option<f64>, crossing: Option<f64>) {
        if let Some(o) = self.openings.last_mut().filter(|o| o.closing.is_none()) {
            if o.cycle == cycle {
                o.returned = None;
                return;
            }
            // It settled on its film in an earlier cycle without rupturing.
            o.closing = o.returned;
        }
        if self.openings.last().is_none_or(|o| o.cycle != cycle) {
            self.loss = 0.0;
        }
        self.loss_running = true;
        self.openings.push(Opening {
            cycle,
            lift_off: t,
            film_at_lift_off: film,
            crossing,
            ..Default::default()
        });
    }

    /// Rupture of the film at `t` with the tilt then and the last crossing.
    pub fn rupture(&mut self, t: f64, tilt: f64, crossing: Option<f64>) {
        if let Some(o) = self.current() {
            o.rupture = Some(t);
            o.tilt_at_rupture = Some(tilt);
            o.crossing = crossing;
        }
    }

    /// A reed's shape at the rupture just logged.
    pub fn reed_rupture(&mut self, r: &super::ReedBody, q: &[f64]) {
        if let Some(o) = self.current() {
            o.reed_at_rupture = Some(ReedAtRupture {
                port_lift: r.port(q).0,
                tip: r.tip(q).0,
                slope: r.slope(q).0,
            });
        }
    }

    /// A reed's tip deflection seen in a state.
    pub fn observe_tip(&mut self, tip: f64) {
        self.max_tip = self.max_tip.max(tip);
    }

    /// A reed reached (`onto`) or left its stop at `t`.
    pub fn stop_crossed(&mut self, t: f64, onto: bool) {
        match (onto, self.stop_since) {
            (true, None) => self.stop_since = Some(t),
            (false, Some(since)) => {
                self.stop_time += t - since;
                self.stop_since = None;
            }
            _ => {}
        }
    }

    /// The time against the stop up to `t` (a stay under way counted to `t`), s.
    pub fn stop_time_at(&self, t: f64) -> f64 {
        self.stop_time + self.stop_since.map_or(0.0, |s| t - s)
    }

    /// The thin edge of a tilted plate reached the seat at `t`.
    pub fn edge_contact(&mut self, t: f64) {
        if let Some(o) = self.current() {
            o.edge_contacts += 1;
            o.edge_contact.get_or_insert(t);
        }
    }

    /// A pivot on the edge from `since` ended at `t`, by the contact force
    /// falling through zero (`released`) or otherwise (rupture, the rest).
    pub fn pivot_ended(&mut self, since: f64, t: f64, released: bool) {
        if let Some(o) = self.current() {
            o.pivot_time += t - since;
            if released {
                o.pivot_release.get_or_insert(t);
            }
        }
    }

    /// A seat impact at `t`.
    pub fn impact(&mut self, t: f64) {
        if let Some(o) = self.current() {
            o.impacts += 1;
            o.first_impact.get_or_insert(t);
        }
    }

    /// The valve came to rest on its seat at `t`.
    pub fn closing(&mut self, t: f64) {
        let loss = self.loss;
        if let Some(o) = self.current() {
            o.closing = Some(t);
            o.loss_at_close = Some(loss);
        }
    }

    /// The valve settled back on its film at `t` before rupturing.
    pub fn returned(&mut self, t: f64) {
        if let Some(o) = self.current() {
            o.returned = Some(t);
        }
    }

    /// A state of the valve: velocity and spring force, for the peaks.
    pub fn observe(&mut self, velocity: f64, spring_force: f64) {
        if let Some(o) = self.current() {
            o.peak_spring_force = o.peak_spring_force.max(spring_force);
            if o.first_impact.is_none() {
                o.peak_velocity = o.peak_velocity.max(velocity);
                o.peak_spring_force_first = o.peak_spring_force_first.max(spring_force);
            }
        }
    }

    /// The openings of `cycle`.
    pub fn of_cycle(&self, cycle: usize) -> impl Iterator<Item = &Opening> {
        self.openings.iter().filter(move |o| o.cycle == cycle)
    }

    /// Whether an opening of `cycle` is still under way.
    pub fn pending(&self, cycle: usize) -> bool {
        self.of_cycle(cycle).any(|o| o.closing.is_none())
    }
}
