//! Contacts of a tilting plate or a reed in its film phase (docs/model.md,
//! edge contact): the thin edge's gap, the impact without rebound when it
//! reaches the roughness `h_r`, and the body pivoting on the contact point
//! under a contact force `lambda >= 0`; and the plate held at its rest
//! lift while it still turns.
//!
//! A reed ([`LandEnd`]) touches at the thinner end `x_c` of the land's
//! centre line: the constraint `h_0 + w(x_c) = h_r` is linear in the modal
//! coordinates, `w(x_c) = a . q` with `a_n = phi_n(x_c)`, and the modal
//! mass is `m_r` for every mode, so the point impulse and the contact
//! force act along `a`.
//!
//! Coordinates `q = (z, v, a_x, w_x, a_y, w_y)` ([`super::Coords`]); the
//! centre gap is `h_v = h_0 + z`, the rim's thinnest point is at
//! `c = -R_o a/|a|`, its gap `g = h_v - R_o |a|`. The contact constraint
//! `g = h_r` has the gradient `(1, c)` in `(z, a)`, so the contact force
//! acts as `+lambda` on `z` and `+lambda c` on `a`.

use super::reed::MAX_MODES;
use super::Coords;

/// What holds a tilting plate in its film phase, and since when (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Contact {
    /// Pivoting on the thin edge: `h_v - R_o |a| = h_r` (a reed: on its
    /// land's end `end`, 0 toward the clamp, 1 toward the tip).
    Edge { since: f64, end: usize },
    /// Held at its rest lift `z = floor` (`z' = 0`) while it turns: it
    /// came down onto its rest with the tilt still moving and the film at
    /// rest would push it open at once (without the hold it would hop off
    /// and back in ever shorter flights).
    Floor { floor: f64 },
}

/// The plate's inertia and rim, for the contact mechanics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rim {
    /// Mass m, kg.
    pub mass: f64,
    /// Moment of inertia J about a diameter, kg m^2.
    pub inertia: f64,
    /// Outer radius R_o, m.
    pub radius: f64,
    /// Film thickness h_0 at rest, m (`h_v = h_0 + z`).
    pub initial_gap: f64,
    /// The gap at contact, `film.roughness_m`, m.
    pub contact_gap: f64,
}

/// The generalised loads on the plate away from contact: on the lift,
/// `F_z = F_film - F_k - F_0` (N), and on each slope `G = M - k_t a` (N m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loads {
    pub lift: f64,
    pub tilt: [f64; 2],
}

/// The accelerations while pivoting, and the contact force that holds
/// the constraint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pivoting {
    /// `z''`, m/s^2.
    pub lift: f64,
    /// `a''`, rad/s^2.
    pub tilt: [f64; 2],
    /// `lambda`, N (the constraint holds while it is `>= 0`).
    pub force: f64,
}

/// The unit tilt direction `u = a/|a|` and `|a|` (u along x for a level
/// plate, which touches all round: any direction is as good).
fn direction(q: &Coords) -> ([f64; 2], f64) {
    let rho = q[2].hypot(q[4]);
    match rho > 0.0 {
        true => ([q[2] / rho, q[4] / rho], rho),
        false => ([1.0, 0.0], 0.0),
    }
}

impl Rim {
    /// The gap above the contact gap at the rim's thinnest point,
    /// `g - h_r = h_0 + z - R_o |a| - h_r`, m (positive off the seat).
    pub fn clearance(&self, q: &Coords) -> f64 {
        self.initial_gap + q[0] - self.radius * q[2].hypot(q[4]) - self.contact_gap
    }

    /// Puts the lift and its rate on the contact constraint:
    /// `z = h_r - h_0 + R_o |a|`, `z' = R_o u . a'` (the tilts and their
    /// rates are the pivot's free coordinates).
    pub fn constrain(&self, q: &mut Coords) {
        let (u, rho) = direction(q);
        q[0] = self.contact_gap - self.initial_gap + self.radius * rho;
        q[1] = self.radius * (u[0] * q[3] + u[1] * q[5]);
    }

    /// The contact point's normal velocity `g' = z' + c . a'` and the
    /// scale of the velocities it is a difference of, `|z'| + R_o |a'|`,
    /// m/s.
    pub fn normal_velocity(&self, q: &Coords) -> (f64, f64) {
        let (u, _) = direction(q);
        let r = self.radius;
        let normal = q[1] - r * (u[0] * q[3] + u[1] * q[5]);
        (normal, q[1].abs() + r * q[3].hypot(q[5]))
    }

    /// The impact without rebound at the contact point: the impulse `P`
    /// through `m` and `J` that stops the contact point's normal velocity
    /// `g' = z' + c . a'`,
    /// `P = -g' / (1/m + R_o^2/J)`, `z' += P/m`, `a' += P c/J`;
    /// returns `P`, N s (positive: the seat pushes).
    pub fn impact(&self, q: &mut Coords) -> f64 {
        let (u, _) = direction(q);
        let c = [-self.radius * u[0], -self.radius * u[1]];
        let (approach, _) = self.normal_velocity(q);
        let impulse = -approach / (1.0 / self.mass + self.radius.powi(2) / self.inertia);
        q[1] += impulse / self.mass;
        q[3] += impulse * c[0] / self.inertia;
        q[5] += impulse * c[1] / self.inertia;
        impulse
    }

    /// The accelerations and the seat's reaction of a plate held at its
    /// rest lift: `z'' = 0`, `a'' = G/J`, reaction `-F_z`, N (held while
    /// it is `>= 0`).
    pub fn turn(&self, loads: Loads) -> Pivoting {
        Pivoting {
            lift: 0.0,
            tilt: [loads.tilt[0] / self.inertia, loads.tilt[1] / self.inertia],
            force: -loads.lift,
        }
    }

    /// The pivot's accelerations and contact force at a state on the
    /// constraint under `loads`. With `u = a/|a|`,
    /// `kappa = (|a'|^2 - (u . a')^2)/|a|` (the constraint's curvature,
    /// `z'' = R_o (u . a'' + kappa)`), the slope's part along `u`,
    /// `alpha = (u . G + R_o F_z - m R_o^2 kappa)/(J + m R_o^2)`, the part
    /// across it `G_perp/J`, and `lambda = m z'' - F_z`.
    pub fn pivot(&self, q: &Coords, loads: Loads) -> Pivoting {
        let (u, rho) = direction(q);
        let (m, j, r) = (self.mass, self.inertia, self.radius);
        let w = [q[3], q[5]];
        let along = u[0] * w[0] + u[1] * w[1];
        let kappa = match rho > 0.0 {
            true => ((w[0] * w[0] + w[1] * w[1]) - along * along).max(0.0) / rho,
            false => 0.0,
        };
        let g = loads.tilt;
        let g_along = u[0] * g[0] + u[1] * g[1];
        let alpha = (g_along + r * loads.lift - m * r * r * kappa) / (j + m * r * r);
        let across = [(g[0] - g_along * u[0]) / j, (g[1] - g_along * u[1]) / j];
        let lift = r * (alpha + kappa);
        Pivoting {
            lift,
            tilt: [across[0] + alpha * u[0], across[1] + alpha * u[1]],
            force: m * lift - loads.lift,
        }
    }
}

/// A reed's land end `x_c` in its film phase: `w(x_c) = a . q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LandEnd {
    /// `a_n`, the film's `w(x_c)` per unit `q_n`.
    pub shape: [f64; MAX_MODES],
    /// The modal coordinates of the static shape of a point load at `x_c`
    /// with a unit deflection there, `(a_n / omega_n^2) / sum_k a_k^2 /
    /// omega_k^2`: how a position is moved onto the constraint.
    pub static_shape: [f64; MAX_MODES],
    pub modes: usize,
    /// `m_r`, kg.
    pub mass: f64,
    /// Film thickness `h_0` at rest, m.
    pub initial_gap: f64,
    /// The gap at contact, `film.roughness_m`, m.
    pub contact_gap: f64,
}

impl LandEnd {
    /// `(a . q, a . q')` of `(q_1, q_1', ...)`, and `|a|^2`.
    fn dot(&self, q: &[f64]) -> (f64, f64, f64) {
        (0..self.modes).fold((0.0, 0.0, 0.0), |(w, r, n), k| {
            let a = self.shape[k];
            (w + a * q[2 * k], r + a * q[2 * k + 1], n + a * a)
        })
    }

    /// The gap above the contact gap, `h_0 + w(x_c) - h_r`, m.
    pub fn clearance(&self, q: &[f64]) -> f64 {
        self.initial_gap + self.dot(q).0 - self.contact_gap
    }

    /// Moves `w(x_c)` to `w` along the static shape (the rates kept).
    pub fn place(&self, q: &mut Coords, w: f64) {
        let d = w - self.dot(q).0;
        for k in 0..self.modes {
            q[2 * k] += d * self.static_shape[k];
        }
    }

    /// Puts the reed on the constraint: `w(x_c) = h_r - h_0` and its rate
    /// zero (the rate's defect removed along `a`, as an impulse would).
    pub fn constrain(&self, q: &mut Coords) {
        self.place(q, self.contact_gap - self.initial_gap);
        let (_, rate, norm) = self.dot(q);
        for k in 0..self.modes {
            q[2 * k + 1] -= rate * self.shape[k] / norm;
        }
    }

    /// The contact point's normal velocity `a . q'` and the scale of the
    /// velocities it is a sum of, `sum |a_n q_n'|`, m/s.
    pub fn normal_velocity(&self, q: &[f64]) -> (f64, f64) {
        let scale = (0..self.modes)
            .map(|k| (self.shape[k] * q[2 * k + 1]).abs())
            .sum();
        (self.dot(q).1, scale)
    }

    /// The impact without rebound at `x_c`: the point impulse `P` that
    /// stops it, `q_n' += P a_n / m_r`, `P = -m_r (a . q') / |a|^2`;
    /// returns `P`, N s (positive: the seat pushes).
    pub fn impact(&self, q: &mut Coords) -> f64 {
        let (_, rate, norm) = self.dot(q);
        let impulse = -self.mass * rate / norm;
        for k in 0..self.modes {
            q[2 * k + 1] += impulse * self.shape[k] / self.mass;
        }
        impulse
    }

    /// The pivot: the rates `out` of the reed free of the seat (`(q_n',
    /// q_n'')`, as the reed's equations give them) become those that hold
    /// `a . q'' = 0` under the contact force `lambda` at `x_c`,
    /// `q_n'' += lambda a_n / m_r`, `lambda = -m_r (a . q'') / |a|^2`;
    /// returns `lambda`, N.
    pub fn pivot(&self, out: &mut [f64]) -> f64 {
        let (mut along, mut norm) = (0.0, 0.0);
        for k in 0..self.modes {
            along += self.shape[k] * out[2 * k + 1];
            norm += self.shape[k] * self.shape[k];
        }
        let force = -self.mass * along / norm;
        for k in 0..self.modes {
            out[2 * k + 1] += force * self.shape[k] / self.mass;
        }
        force
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rim() -> Rim {
        Rim {
            mass: 2e-3,
            inertia: 2e-3 * 0.011f64.powi(2) / 4.0,
            radius: 0.011,
            initial_gap: 1e-4,
            contact_gap: 5e-7,
        }
    }

    /// The impact leaves the contact point at rest and conserves the
    /// angular momentum about it (the impulse acts there).
    #[test]
    fn the_impact_stops_the_contact_point() {
        let r = rim();
        let mut q = super::super::coords(&[0.0, -0.3, 3e-3, 20.0, -1e-3, 5.0]);
        r.constrain(&mut q);
        q[1] = -0.3;
        let before = q;
        let p = r.impact(&mut q);
        assert!(p > 0.0);
        let (u, _) = direction(&q);
        let c = [-r.radius * u[0], -r.radius * u[1]];
        let normal = q[1] + c[0] * q[3] + c[1] * q[5];
        assert!(normal.abs() < 1e-15, "contact point velocity {normal}");
        // Linear momentum changes by P, each slope's by P c_k.
        assert!((r.mass * (q[1] - before[1]) - p).abs() < 1e-15);
        assert!((r.inertia * (q[3] - before[3]) - p * c[0]).abs() < 1e-18);
        assert!((r.inertia * (q[5] - before[5]) - p * c[1]).abs() < 1e-18);
    }

    fn reed(full: bool) -> (crate::valve::ReedBody, f64) {
        use crate::valve::reed::{Reed, ReedKeys};
        let r_o = 8.4e-3;
        let keys = ReedKeys::representative();
        let mut b = crate::valve::ReedBody::new(Reed::new("reed", &keys, r_o).unwrap());
        b.over_land(r_o, full);
        if full {
            b.bend_over_port(r_o / 1.2);
        }
        (b, r_o)
    }

    /// A bent reed: the tip dipping, the port up, every mode moving.
    fn bent() -> Coords {
        super::super::coords(&[3e-5, -0.2, 2e-5, 0.3, 1e-6, -0.1])
    }

    /// The land's ends are where the film sees the reed: its deflection at
    /// `x_p -+ R_o` with the full gap, the linear gap's there otherwise.
    #[test]
    fn the_land_ends_are_the_films_gap_at_the_lands_edge() {
        let q = bent();
        for full in [true, false] {
            let (b, r_o) = reed(full);
            let x_p = b.reed.keys.port_position;
            for (e, sign) in [(0, -1.0), (1, 1.0)] {
                let w = b.at_end(&q, e).unwrap().0;
                let expect = match full {
                    true => b.deflection(&q, x_p + sign * r_o),
                    false => b.port(&q).0 + sign * r_o * b.slope(&q).0,
                };
                assert!((w - expect).abs() < 1e-18, "{full} {e}: {w} {expect}");
            }
        }
        // This shape dips toward the tip: the tip-side end is the thinner.
        assert_eq!(reed(true).0.thinner_end(&q), Some(1));
    }

    /// The point impulse stops the land end and moves each mode by
    /// `P a_n / m_r`; the constraint puts the end at the contact gap at
    /// rest; the pivot's contact force holds `a . q'' = 0`.
    #[test]
    fn a_land_end_lands_without_rebound_and_pivots_under_its_force() {
        let (b, _) = reed(true);
        let edge = b.land_end(1, 25.4e-6, 5e-7).unwrap();
        let mut q = bent();
        let before = q;
        let p = edge.impact(&mut q);
        let (rate, _) = edge.normal_velocity(&q);
        assert!(rate.abs() < 1e-16, "{rate}");
        for k in 0..3 {
            let dv = q[2 * k + 1] - before[2 * k + 1];
            assert!((dv * edge.mass - p * edge.shape[k]).abs() < 1e-18, "{k}");
        }
        edge.constrain(&mut q);
        assert!(edge.clearance(&q).abs() < 1e-19, "{}", edge.clearance(&q));
        assert!(edge.normal_velocity(&q).0.abs() < 1e-16);
        // The free rates of some load, then the pivot's.
        let free = [q[1], 30.0, q[3], -4000.0, q[5], 2.5e4];
        let mut out = free;
        let force = edge.pivot(&mut out);
        let along: f64 = (0..3).map(|k| edge.shape[k] * out[2 * k + 1]).sum();
        assert!(along.abs() < 1e-9, "{along}");
        for k in 0..3 {
            let dv = out[2 * k + 1] - free[2 * k + 1];
            assert!(
                (dv * edge.mass - force * edge.shape[k]).abs() < 1e-12,
                "{k}"
            );
        }
    }

    /// With the full gap a reed lands at its lower land end: the seat
    /// event's lift is that end's, and the impact projects it onto the
    /// seat (reversing every mode).
    #[test]
    fn a_bent_reed_lands_on_its_lower_land_end() {
        let (b, _) = reed(true);
        let mut q = bent();
        let w = b.at_end(&q, 1).unwrap().0;
        assert_eq!(b.seat_lift(&q), w);
        b.impact(&mut q, 0.3);
        assert!(b.at_end(&q, 1).unwrap().0.abs() < 1e-19);
        assert!(b.at_end(&q, 0).unwrap().0 > 0.0);
        // On the level approximation it lands at the port.
        let (level, _) = reed(false);
        let mut q = bent();
        level.impact(&mut q, 0.3);
        assert!(level.port(&q).0.abs() < 1e-19);
    }

    /// The pivot's accelerations keep the constraint's second derivative
    /// zero, and satisfy the equations of motion with the contact force:
    /// `m z'' = F_z + lambda`, `J a'' = G + lambda c`.
    #[test]
    fn the_pivot_holds_the_constraint_with_its_force() {
        let r = rim();
        let mut q = super::super::coords(&[0.0, 0.0, 2e-3, 3.0, 1e-3, -4.0]);
        r.constrain(&mut q);
        let loads = Loads {
            lift: -12.0,
            tilt: [0.03, -0.01],
        };
        let p = r.pivot(&q, loads);
        let (u, _) = direction(&q);
        let c = [-r.radius * u[0], -r.radius * u[1]];
        let lhs = [
            r.mass * p.lift,
            r.inertia * p.tilt[0],
            r.inertia * p.tilt[1],
        ];
        let rhs = [
            loads.lift + p.force,
            loads.tilt[0] + p.force * c[0],
            loads.tilt[1] + p.force * c[1],
        ];
        for (l, rr) in lhs.iter().zip(rhs) {
            assert!((l - rr).abs() <= 1e-12 * rr.abs().max(1e-3), "{l} vs {rr}");
        }
        // g'' = z'' - R_o d^2|a|/dt^2 = 0: the central difference along
        // the path of these accelerations is then its own O(dt^2)
        // truncation alone (measured 1.4e-5 of the scale at dt = 1e-7,
        // a hundred times that at 1e-6).
        let path = |s: f64| {
            let a = [
                q[2] + q[3] * s + 0.5 * p.tilt[0] * s * s,
                q[4] + q[5] * s + 0.5 * p.tilt[1] * s * s,
            ];
            let z = q[0] + q[1] * s + 0.5 * p.lift * s * s;
            r.initial_gap + z - r.radius * a[0].hypot(a[1]) - r.contact_gap
        };
        let g2 = |dt: f64| (path(dt) - 2.0 * path(0.0) + path(-dt)) / (dt * dt);
        let scale = r.radius * (q[3].hypot(q[5])).powi(2) / q[2].hypot(q[4]);
        let (coarse, fine) = (g2(1e-6), g2(1e-7));
        assert!(fine.abs() < 1e-4 * scale, "g'' = {fine}, scale {scale}");
        assert!((coarse / fine - 100.0).abs() < 5.0, "{coarse} {fine}");
        // A lift load pulling the plate down presses the contact: lambda > 0.
        assert!(p.force > 0.0);
    }
}
