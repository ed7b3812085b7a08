//! A valve on its film (docs/model.md, valve dynamics and the discharge
//! valve): its hardware, its film and its phase machine. The suction and
//! the discharge valve are the same type on either side of the cylinder
//! ([`Side`]); the stroke has one, the cycle two.
//!
//! Phases ([`Phase`]):
//! * *resting* on the film at a fixed lift (`z = 0`, or the roughness floor
//!   of a squeezed film) while the net force holds it closed;
//! * *film*: moving on the intact film, `(z, v)` (and both tilts on a 2-D
//!   film); rupture, a return to the rest (the film absorbs the impact)
//!   and the spring stop are its events; a tilted plate whose thin edge,
//!   or a reed whose land's end, reaches the seat pivots on it until the
//!   contact force would turn negative ([`contact`]);
//! * *free*: ruptured and off its seat, `(z, v)` under the gas force;
//!   impacts with restitution, the stop, the plenum-pressure crossing and
//!   the throat's full opening are its events;
//! * *seated*: ruptured, on its seat, until the gas force opens it.
//!
//! After rupture a valve that comes to rest on its seat gets its film back
//! ([`FilmReform`]), or stays ruptured (the stroke of `stiction run`).

mod bent;
pub mod body;
pub(crate) mod branches;
pub mod contact;
pub mod coupling;
mod dynamics;
mod edge;
pub mod hardware;
mod opening;
pub mod reed;

pub use body::{Body, ReedBody, MAX_COORDS};
pub use dynamics::ValveRow;
pub use hardware::{RuptureCriterion, Side, Tilt, ValveData};
pub use opening::{Opening, ReedAtRupture, ValveLog};

use crate::cylinder::Plenum;
use crate::valve::coupling::{FilmForceModel, FilmLoads, Pose};
use crate::SolverError;
use branches::Branches;

/// Re-seating threshold of docs/model.md, valve dynamics: rebounds slower than this stop.
pub const RESEAT_SPEED: f64 = 1e-3;

/// The coordinates of a valve's body ([`Body`]): a plate's lift z (m),
/// velocity (m/s), the slopes `a_x`, `a_y` (rad) and their rates (rad/s),
/// as `(z, v, a_x, w_x, a_y, w_y)`; a reed's `(q_1, q_1', ..., q_N,
/// q_N')` (m, m/s); the rest zero.
pub type Coords = [f64; MAX_COORDS];

/// Full coordinates from a valve's slice of the state (the rest 0).
pub(crate) fn coords(q: &[f64]) -> Coords {
    let mut c = [0.0; MAX_COORDS];
    c[..q.len()].copy_from_slice(q);
    c
}

/// The phase of a valve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Film intact, at rest on it.
    Resting,
    /// Film intact, moving.
    Film,
    /// Ruptured, off its seat.
    Free,
    /// Ruptured, on its seat.
    Seated,
}

impl Phase {
    pub fn name(self) -> &'static str {
        match self {
            Phase::Resting => "film intact, resting",
            Phase::Film => "film intact",
            Phase::Free => "ruptured",
            Phase::Seated => "ruptured, seated",
        }
    }

    pub fn film_intact(self) -> bool {
        matches!(self, Phase::Resting | Phase::Film)
    }

    /// A number for the periodicity test and the tables: 0 resting, 1 on
    /// the film in motion, 2 free, 3 seated.
    pub fn index(self) -> u8 {
        self as u8
    }
}

/// What becomes of a valve's film when the valve comes to rest on its seat
/// after rupture (docs/model.md, film memory).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FilmReform {
    /// The film stays ruptured; the seated valve reopens under the gas
    /// force (one suction stroke, `stiction run`).
    Never,
    /// The film is whole again at `h_0`, the valve rests on it.
    Fixed,
    /// The valve lands on a film re-formed at `h_0` and squeezes it while
    /// the net force holds it shut, down to the roughness floor, m.
    Squeeze { roughness: f64 },
}

/// The event functions of a valve, by phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValveEvent {
    /// Film: the rupture criterion's margin.
    Rupture,
    /// Film: back at the rest lift (`z` minus the floor).
    Floor,
    /// Film and free: the spring stop `h_s - z`.
    Stop,
    /// Film, a squeezed valve before it lifts: `-v` (marker: the lift-off).
    LiftOff,
    /// Sealed: `P_back - P_port`, the plenum pressure crossed in the
    /// opening direction (marker: the reference of the delay).
    Crossing,
    /// Film, tilting: the thin edge's gap above the contact gap (an
    /// impact on the edge).
    Edge,
    /// Film, pivoting on the edge: the contact force (a release).
    Release,
    /// Free: the lift `z` (a seat impact).
    Seat,
    /// Free: `P_plenum - P_c` either way (the orifice flux has an infinite
    /// slope there).
    Plenum,
    /// Free: the throat's full opening `R_i/2 - z`.
    FullThroat,
    /// Resting or seated: minus the opening force.
    Opens,
}

/// A valve, its film and its phase machine.
pub struct Valve<'f> {
    pub side: Side,
    pub data: ValveData,
    /// The film thickness h_0 it rests on, m.
    pub initial_gap: f64,
    pub rupture: RuptureCriterion,
    /// Tilt inertia, stiffness and rest slope (on a film that tilts).
    pub tilt: Tilt,
    /// None: no film (ruptured from TDC).
    pub film: Option<&'f mut dyn FilmForceModel>,
    pub reform: FilmReform,
    /// The plenum on the far side of the valve from the cylinder.
    pub plenum: Plenum,
    /// What moves: a plate (the default) or a reed.
    pub body: Body,
    pub(crate) phase: Phase,
    /// The coordinates while the valve is not integrated (at rest, seated),
    /// else at the last restart.
    pub(crate) q: Coords,
    /// The lowest lift of the film phase: 0, or `h_r - h_0` once the valve
    /// has landed on a film it squeezes.
    pub(crate) floor: f64,
    /// In the film phase: whether it has lifted off (a squeezed valve moves
    /// down before it does).
    pub(crate) lifted: bool,
    /// In the film phase: what holds a tilting plate (its thin edge on
    /// the seat, or its rest lift), if anything.
    pub(crate) contact: Option<contact::Contact>,
    /// `integral mdot dt` through the valve up to its last leaving the
    /// integrated state (the state carries it while the valve is free), kg.
    pub(crate) flow: f64,
    pub(crate) last_crossing: Option<f64>,
    /// A tilting valve's rupture cap: the gap at which the level valve's
    /// damping ratio falls to `zeta_r` (found at the first check).
    gap_cap: Option<f64>,
    pub log: ValveLog,
}

impl<'f> Valve<'f> {
    /// A valve at rest on its film at `h_0` with the rest slope `tilt.initial`.
    #[allow(clippy::too_many_arguments)] // the parts a valve is made of
    pub fn new(
        side: Side,
        data: ValveData,
        initial_gap: f64,
        rupture: RuptureCriterion,
        tilt: Tilt,
        film: Option<&'f mut dyn FilmForceModel>,
        reform: FilmReform,
        plenum: Plenum,
    ) -> Self {
        Self {
            side,
            data,
            initial_gap,
            rupture,
            tilt,
            film,
            reform,
            plenum,
            body: Body::Plate,
            phase: Phase::Resting,
            q: coords(&[0.0, 0.0, tilt.initial]),
            floor: 0.0,
            lifted: false,
            contact: None,
            flow: 0.0,
            last_crossing: None,
            gap_cap: None,
            log: ValveLog::default(),
        }
    }

    /// The valve with the body `body` at rest (a reed lies flat); a reed
    /// with the full gap bends its 2-D film with its modes.
    pub fn with_body(mut self, body: Body) -> Result<Self, SolverError> {
        if let Body::Reed(r) = &body {
            self.q = [0.0; MAX_COORDS];
            if r.full_gap {
                if let Some(f) = self.film.as_mut() {
                    let shapes = |x: f64| r.shapes_at(x);
                    f.set_bend(&shapes, r.reed.keys.port_position, r.modes())?;
                }
            }
        }
        self.body = body;
        Ok(self)
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The lift at the port (m) and its rate (m/s) of coordinates `q`: a
    /// plate's `(z, v)`, a reed's `(w(x_p), w'(x_p))` in time.
    pub fn port(&self, q: &[f64]) -> (f64, f64) {
        match &self.body {
            Body::Plate => (q[0], q[1]),
            Body::Reed(r) => r.port(q),
        }
    }

    /// The throat's lift at coordinates `q`: a plate's lift, a reed's port
    /// lift, or the curtain's under a bent reed ([`ReedBody::throat_lift`]), m.
    pub fn throat_lift(&self, q: &[f64]) -> f64 {
        match &self.body {
            Body::Plate => q[0],
            Body::Reed(r) => r.throat_lift(q),
        }
    }

    /// The reed, if the body is one.
    pub fn reed(&self) -> Option<&ReedBody> {
        self.body.reed()
    }

    /// The body's elastic force at the port (the spring column), N.
    pub fn spring_force(&self, q: &[f64]) -> f64 {
        match &self.body {
            Body::Plate => self.data.spring_force(q[0]),
            Body::Reed(r) => r.port_spring_force(q),
        }
    }

    /// The body's damping ratio on a level film of lift damping `c` (N
    /// s/m): a plate's `c / (2 sqrt(k_1 m))`, a reed's first mode's.
    pub fn damping_ratio(&self, c: f64) -> f64 {
        match &self.body {
            Body::Plate => self.data.damping_ratio(c),
            Body::Reed(r) => r.damping_ratio(&[[c, 0.0, 0.0], [0.0; 3], [0.0; 3]]),
        }
    }

    /// Whether the film tilts (the 2-D film), whatever the body.
    pub fn film_tilts(&self) -> bool {
        self.film.as_ref().is_some_and(|f| f.tilts())
    }

    /// The coordinates at rest with the port at `lift`, rates zero (a
    /// plate keeps its slopes from `q`).
    pub(crate) fn rest_coords(&self, lift: f64, q: &Coords) -> Coords {
        match &self.body {
            Body::Plate => coords(&[lift, 0.0, q[2], 0.0, q[4], 0.0]),
            Body::Reed(r) => r.rest_at(lift),
        }
    }

    /// The coordinates at the last restart (at rest: where it rests).
    pub fn coords(&self) -> &Coords {
        &self.q
    }

    /// Whether the valve tilts on its film (its film phase then has six
    /// components).
    pub fn tilting(&self) -> bool {
        matches!(self.body, Body::Plate) && self.film.as_ref().is_some_and(|f| f.tilts())
    }

    /// Components of the valve in the integrated state (0 at rest or seated).
    pub fn dim(&self) -> usize {
        match (self.phase, &self.body) {
            (Phase::Resting | Phase::Seated, _) => 0,
            (_, Body::Reed(r)) => r.dim(),
            _ => self.plate_dim(),
        }
    }

    fn plate_dim(&self) -> usize {
        match self.phase {
            Phase::Film if self.tilting() => 6,
            Phase::Film | Phase::Free => 2,
            Phase::Resting | Phase::Seated => 0,
        }
    }

    /// Absolute tolerances of the valve's components: lift (m), velocity
    /// (m/s), and the tilts (rad) and their rates (rad/s) on a tilting
    /// film (1e-9 rad moves the rim by about the lift's 1e-11 m).
    pub fn atol(&self) -> &'static [f64] {
        const LEVEL: [f64; 2] = [1e-11, 1e-8];
        const TILTING: [f64; 6] = [1e-11, 1e-8, 1e-9, 1e-6, 1e-9, 1e-6];
        // A reed's modal coordinates are in metres at the port's scale
        // (`phi_n(x_p)` of order 1): the plate's lift and velocity.
        const REED: [f64; MAX_COORDS] = {
            let mut a = [1e-11; MAX_COORDS];
            let mut k = 1;
            while k < MAX_COORDS {
                a[k] = 1e-8;
                k += 2;
            }
            a
        };
        if let Body::Reed(_) = self.body {
            return &REED[..self.dim()];
        }
        match self.dim() {
            6 => &TILTING,
            2 => &LEVEL,
            _ => &[],
        }
    }

    /// `(P_port, P_back)` with the cylinder at `p_c`, Pa.
    pub fn pressures(&self, p_c: f64) -> (f64, f64) {
        self.side.pressures(self.plenum.pressure, p_c)
    }

    /// The film's pose at coordinates `q` with the cylinder at `p_c`.
    pub fn pose(&self, q: &[f64], p_c: f64) -> Pose {
        let (port, back) = self.pressures(p_c);
        let (lift, rate) = self.port(q);
        // A reed: the level approximation (the film at the port's lift),
        // or on a tilting film its gap linearised about the port, the
        // pose `(w(x_p), w'(x_p), 0)` and its rates.
        let slope = match (&self.body, self.film_tilts()) {
            (Body::Reed(r), true) => r.slope(q),
            _ => (0.0, 0.0),
        };
        let c = |k: usize| match self.body {
            Body::Plate => q.get(k).copied().unwrap_or(0.0),
            Body::Reed(_) if k == 2 => slope.0,
            Body::Reed(_) if k == 3 => slope.1,
            Body::Reed(_) => 0.0,
        };
        Pose {
            gap: self.initial_gap + lift,
            gap_rate: rate,
            tilt_x: c(2),
            tilt_rate_x: c(3),
            tilt_y: c(4),
            tilt_rate_y: c(5),
            p_suction: port,
            p_cylinder: back,
        }
    }

    /// The rupture criterion's margin at a pose of the film phase: positive
    /// while the film holds. For a tilting valve the damping-ratio rule is
    /// capped by the gap (docs/model.md, rupture): the film also ruptures
    /// when the largest gap on the land, `h_v + R_o |a|`, passes the gap
    /// `h_cap` at which a level valve's damping ratio falls to `zeta_r`.
    /// The two margins are in the units of `zeta` (the gap's linearised
    /// through `zeta ~ h^-3`: `3 zeta_r (h_cap - g_max)/h_cap`), and the
    /// smaller is the margin.
    pub fn zeta_margin(&mut self, pose: &Pose) -> Result<f64, SolverError> {
        match self.rupture {
            RuptureCriterion::DampingRatio(zr) => {
                let zeta = match (self.film.as_mut(), &self.body) {
                    (Some(f), Body::Reed(r)) => r.damping_ratio(&f.damping_matrix(pose)?),
                    (Some(f), Body::Plate) => self.data.damping_ratio(f.lift_damping(pose)?),
                    (None, _) => 0.0,
                };
                let margin = zeta - zr;
                if !self.film_tilts() {
                    return Ok(margin);
                }
                let cap = self.gap_cap(zr, pose)?;
                let g_max = pose.gap + self.data.outer_radius() * pose.tilt_x.hypot(pose.tilt_y);
                Ok(margin.min(3.0 * zr * (cap - g_max) / cap))
            }
            RuptureCriterion::Gap(g) => Ok(g - pose.gap),
            RuptureCriterion::Never => Ok(1.0),
        }
    }

    /// The gap `h_cap` at which the level valve's damping ratio is `zr`:
    /// on the flat seat's full film `c(h) = c(h_0) (h_0/h)^3` exactly (the
    /// stiffness is `h^3` times a fixed matrix), so one solve at `h_0`
    /// gives it, `h_cap = h_0 (zeta(h_0)/zr)^(1/3)`.
    pub fn gap_cap(&mut self, zr: f64, pose: &Pose) -> Result<f64, SolverError> {
        if let Some(cap) = self.gap_cap {
            return Ok(cap);
        }
        let level = Pose {
            gap: self.initial_gap,
            gap_rate: 0.0,
            tilt_x: 0.0,
            tilt_rate_x: 0.0,
            tilt_y: 0.0,
            tilt_rate_y: 0.0,
            ..*pose
        };
        let c0 = match self.film.as_mut() {
            Some(f) => f.lift_damping(&level)?,
            None => 0.0,
        };
        let cap = self.initial_gap * (self.damping_ratio(c0) / zr).cbrt();
        self.gap_cap = Some(cap);
        Ok(cap)
    }

    /// The net opening force on the sealed valve (resting or seated) with
    /// the cylinder at `p_c`: the film's force at rest (the gas force
    /// `C_F A_p (P_port - P_back)` without a film or once ruptured), minus
    /// the spring at the rest lift and the preload, N.
    pub fn opening_force(&mut self, p_c: f64) -> Result<f64, SolverError> {
        let q = self.q;
        self.opening_force_at(&q, self.phase == Phase::Resting, p_c)
    }

    /// The net opening force at rest at the lift and tilts of `q` (the
    /// rates zero): the film's force at rest when `on_film` (and the valve
    /// has a film), else the gas force, minus the spring and the preload, N.
    pub(crate) fn opening_force_at(
        &mut self,
        q: &Coords,
        on_film: bool,
        p_c: f64,
    ) -> Result<f64, SolverError> {
        let d = self.data;
        let rest = self.rest_coords(self.port(q).0, q);
        if on_film && self.bent() {
            // The first mode's load at rest, as a force at the port.
            if let (Some(s), Some(r)) = (self.bent_loads(None, &rest, p_c)?, self.reed()) {
                return Ok(s.statics[0] / r.port_shape() - self.spring_force(&rest));
            }
        }
        let pose = self.pose(&rest, p_c);
        let f = match (on_film, self.film.as_mut()) {
            (true, Some(m)) => m.loads(&pose)?.force.f_film,
            _ => d.ruptured_gas_force(pose.p_suction, pose.p_cylinder),
        };
        Ok(f - self.spring_force(&rest) - d.preload)
    }

    /// The spring's branch at `q`, as the integrator picks it
    /// ([`Branches::of`]).
    pub(crate) fn above_stop(&self, q: &Coords) -> bool {
        Branches::of(self, q).above_stop
    }

    /// Whether the valve squeezes the film it landed on (film phase, not
    /// yet lifted off).
    pub fn squeezing(&self) -> bool {
        self.phase == Phase::Film && !self.lifted
    }

    /// The film loads at time `t` of a trial state (the film phase).
    pub fn film_loads(&mut self, t: f64, pose: &Pose) -> Result<FilmLoads, SolverError> {
        let squeezing = self.squeezing();
        match self.film.as_mut() {
            Some(m) if squeezing => m.squeeze_loads_at(t, pose),
            Some(m) => m.loads_at(t, pose),
            None => Ok(FilmLoads::default()),
        }
    }

    /// The events watched in the current phase, in order (of two at the
    /// same instant the first wins: a level plate squeezed down to the
    /// roughness meets its floor, not an edge).
    pub fn events(&self) -> &'static [ValveEvent] {
        use contact::Contact as C;
        use ValveEvent::*;
        let edge = self.has_edge();
        match (self.phase, self.lifted, edge, self.contact) {
            (Phase::Film, _, _, Some(C::Floor { .. })) => &[Rupture, Release, Edge, Crossing],
            (Phase::Film, true, _, Some(C::Edge { .. })) => {
                &[Rupture, Release, Floor, Stop, Crossing]
            }
            (Phase::Film, false, _, Some(C::Edge { .. })) => {
                &[Rupture, Release, Floor, Stop, Crossing, LiftOff]
            }
            (Phase::Film, true, true, None) => &[Rupture, Floor, Edge, Stop, Crossing],
            (Phase::Film, false, true, None) => &[Rupture, Floor, Edge, Stop, Crossing, LiftOff],
            (Phase::Film, true, false, _) => &[Rupture, Floor, Stop, Crossing],
            (Phase::Film, false, false, _) => &[Rupture, Floor, Stop, Crossing, LiftOff],
            (Phase::Free, ..) => &[Seat, Stop, Plenum, FullThroat],
            (Phase::Resting | Phase::Seated, ..) => &[Opens, Crossing],
        }
    }

    /// Event function `e` at time `t` and coordinates `q` (the valve's
    /// slice of the state, or its rest coordinates) with the cylinder at
    /// `p_c`.
    pub fn event(
        &mut self,
        e: ValveEvent,
        t: f64,
        q: &[f64],
        p_c: f64,
    ) -> Result<f64, SolverError> {
        use ValveEvent::*;
        let (port, back) = self.pressures(p_c);
        Ok(match e {
            Rupture => self.zeta_margin_at(q, p_c)?,
            Edge => {
                let g = self.edge_clearance(q);
                // On the contact to round-off (a restart there): exactly
                // zero, so that the event is watched by its slope.
                match g.abs() <= 8.0 * f64::EPSILON * self.initial_gap {
                    true => 0.0,
                    false => g,
                }
            }
            Release => {
                let q = coords(q);
                let above = self.above_stop(&q);
                self.contact_force(t, &q, p_c, above)?
            }
            Floor => self.on_seat_exactly(self.port(q).0 - self.floor),
            Stop => match &self.body {
                Body::Plate => self.data.stop_height - q[0],
                Body::Reed(r) => r.stop_margin(q),
            },
            LiftOff => -self.port(q).1,
            Crossing => back - port,
            Seat => match &self.body {
                Body::Plate => q[0],
                Body::Reed(r) => self.on_seat_exactly(r.seat_lift(q)),
            },
            Plenum => self.plenum.pressure - p_c,
            FullThroat => {
                crate::cylinder::full_throat_lift(self.data.port_radius) - self.throat_lift(q)
            }
            Opens => -self.opening_force(p_c)?,
        })
    }

    /// A reed's port lift over its seat (or floor) as an event function:
    /// a reed projected onto the seat has its port there only to the
    /// rounding of a modal sum, whose sign would hide the next landing; on
    /// it to round-off it is exactly zero, so that the event is watched by
    /// its slope (a plate's lift is set to the seat exactly).
    fn on_seat_exactly(&self, g: f64) -> f64 {
        match &self.body {
            Body::Reed(_) if g.abs() <= 64.0 * f64::EPSILON * self.initial_gap => 0.0,
            _ => g,
        }
    }

    /// The film gap at lift `z`, checked.
    pub(crate) fn gap(&self, lift: f64) -> Result<f64, SolverError> {
        let gap = self.initial_gap + lift;
        if gap.is_nan() || gap <= 0.0 {
            return Err(SolverError::Parameter {
                name: "film gap during the step (m)",
                requirement: "> 0",
                value: gap,
            });
        }
        Ok(gap)
    }
}
