//! What moves on a valve's film (docs/model.md, the reed valve): the
//! body's part of the phase machine. A rigid plate (level, or tilting on a
//! 2-D film) integrates `(z, v)` or `(z, v, a_x, w_x, a_y, w_y)`; a reed of
//! `N` modes integrates `(q_1, q_1', ..., q_N, q_N')`. The phase machine
//! ([`super::Valve`]) asks the body only for its port: the lift `w(x_p)`
//! and its rate, the stop's margin, how an impact and a rest set the
//! coordinates, and the rates under the port's load; everything else (the
//! film, the gas, the events, the phases) is the same for every body.

use super::contact::LandEnd;
use super::reed::{Reed, MAX_MODES};
use super::Coords;
use crate::machine::output::{ReedShape, SHAPE_POINTS};
use crate::SolverError;

/// Coordinates a body has, at most: a reed of [`MAX_MODES`] modes.
pub const MAX_COORDS: usize = 2 * MAX_MODES;

/// The body of a valve.
#[derive(Debug, Clone, PartialEq)]
pub enum Body {
    /// A rigid plate on its two-stage spring (tilting on a 2-D film).
    Plate,
    /// A cantilever reed of `N` modes on the level film.
    Reed(Box<ReedBody>),
}

impl Body {
    /// The reed, if the body is one.
    pub fn reed(&self) -> Option<&ReedBody> {
        match self {
            Body::Plate => None,
            Body::Reed(r) => Some(r),
        }
    }
}

/// A reed as a valve body: its beam and what the machine evaluates of it
/// at every right-hand side, computed once (the shapes at the port, the
/// stop and the tip, the frequencies, the static shape of a port load).
#[derive(Debug, Clone, PartialEq)]
pub struct ReedBody {
    pub reed: Reed,
    n: usize,
    /// `m_r`, kg.
    mass: f64,
    /// `omega_n`, rad/s.
    omega: [f64; MAX_MODES],
    /// `phi_n(x_p)`, `phi_n'(x_p)` (1/m), `phi_n(x_s)`, `phi_n(L)`.
    at_port: [f64; MAX_MODES],
    slope_at_port: [f64; MAX_MODES],
    at_stop: [f64; MAX_MODES],
    at_tip: [f64; MAX_MODES],
    /// The modal coordinates of the static shape under a point load at the
    /// port with a unit deflection there: `k_p phi_n(x_p) / (m_r omega_n^2)`.
    rest_shape: [f64; MAX_MODES],
    /// The `N`-mode static stiffness at the port, `1 / sum_n phi_n(x_p)^2
    /// / (m_r omega_n^2)`, N/m (`3 EI / x_p^3` as `N` grows).
    port_stiffness: f64,
    /// On a 2-D film: the gap `h_0 + w(x)` under the bending reed (true,
    /// `reed.gap = "full"`) or linearised about the port (false).
    pub full_gap: bool,
    /// With the full gap: `int_port phi_n dA` (m^2), the gas's load after
    /// rupture, and `R_i int_0^{2 pi} phi_n(x_p + R_i cos psi) dpsi` (m),
    /// the curtain under the bent reed.
    port_integral: [f64; MAX_MODES],
    curtain: [f64; MAX_MODES],
    /// The port radius `R_i`, m (0 until [`Self::bend_over_port`]).
    port_radius: f64,
    /// On a 2-D film: `w(x_c) = sum_n a_n q_n` at the land's two ends on
    /// its centre line, `x_c = x_p - R_o` and `x_p + R_o`, as the film sees
    /// the gap there (the full gap: `a_n = phi_n(x_c)`; the linear one:
    /// `phi_n(x_p) -+ R_o phi_n'(x_p)`); None on a level film.
    ends: Option<[[f64; MAX_MODES]; 2]>,
}

impl ReedBody {
    /// The body of the checked reed `reed`.
    pub fn new(reed: Reed) -> Self {
        let n = reed.modes.len();
        let mass = reed.mass();
        let x_p = reed.keys.port_position;
        let mut b = Self {
            n,
            mass,
            omega: [0.0; MAX_MODES],
            at_port: [0.0; MAX_MODES],
            slope_at_port: [0.0; MAX_MODES],
            at_stop: [0.0; MAX_MODES],
            at_tip: [0.0; MAX_MODES],
            rest_shape: [0.0; MAX_MODES],
            port_stiffness: 0.0,
            full_gap: false,
            port_integral: [0.0; MAX_MODES],
            curtain: [0.0; MAX_MODES],
            port_radius: 0.0,
            ends: None,
            reed,
        };
        let mut flexibility = 0.0;
        for k in 0..n {
            b.omega[k] = b.reed.omega(k);
            (b.at_port[k], b.slope_at_port[k]) = b.reed.shape(k, x_p);
            b.at_stop[k] = b.reed.shape(k, b.reed.stop_position).0;
            b.at_tip[k] = b.reed.shape(k, b.reed.keys.length).0;
            flexibility += b.at_port[k].powi(2) / (mass * b.omega[k].powi(2));
        }
        b.port_stiffness = 1.0 / flexibility;
        for k in 0..n {
            b.rest_shape[k] = b.port_stiffness * b.at_port[k] / (mass * b.omega[k].powi(2));
        }
        b
    }

    /// The reed on a 2-D film that sees it bend over a port of radius
    /// `r_i` (m): the gap `h_0 + w(x)` on the land, and after rupture the
    /// gas's load spread over the port, `Q_n = C_F (P_port - P_back)
    /// int_port phi_n dA`, and the throat the curtain under the bent reed,
    /// `min(R_i int_0^{2 pi} w(x_p + R_i cos psi) dpsi, A_p)`. The port's
    /// integrals by Gauss-Legendre in the radius and the trapezoid rule
    /// round it (periodic: exponentially convergent).
    pub fn bend_over_port(&mut self, r_i: f64) {
        self.full_gap = true;
        self.port_radius = r_i;
        let x_p = self.reed.keys.port_position;
        let angles = 128;
        let dpsi = std::f64::consts::TAU / angles as f64;
        let rule = stiction_mesh::quadrature::GaussLegendre::new(12);
        for k in 0..self.n {
            let round = |r: f64| -> f64 {
                (0..angles)
                    .map(|m| self.reed.shape(k, x_p + r * (m as f64 * dpsi).cos()).0 * dpsi)
                    .sum()
            };
            self.curtain[k] = r_i * round(r_i);
            self.port_integral[k] = rule.points(0.0, r_i).map(|(r, w)| w * r * round(r)).sum();
        }
    }

    /// The reed over a land of outer radius `r_o` (m) on a 2-D film, with
    /// the full gap `h_0 + w(x)` (`full`) or the one linearised about the
    /// port: the land's ends, where its edge touches the seat (docs/model.md,
    /// the reed valve: edge contact).
    pub fn over_land(&mut self, r_o: f64, full: bool) {
        let x_p = self.reed.keys.port_position;
        let mut ends = [[0.0; MAX_MODES]; 2];
        for k in 0..self.n {
            let (at, slope) = (self.at_port[k], self.slope_at_port[k]);
            for (e, sign) in [-1.0, 1.0].into_iter().enumerate() {
                ends[e][k] = match full {
                    true => self.reed.shape(k, x_p + sign * r_o).0,
                    false => at + sign * r_o * slope,
                };
            }
        }
        self.ends = Some(ends);
    }

    /// Whether the reed lies over a land of its 2-D film (its ends set by
    /// [`Self::over_land`]).
    pub fn over_a_land(&self) -> bool {
        self.ends.is_some()
    }

    /// The deflection at the land's end `e` (0: toward the clamp, 1:
    /// toward the tip) and its rate, as the film sees it; None on a level
    /// film.
    pub fn at_end(&self, q: &[f64], e: usize) -> Option<(f64, f64)> {
        self.ends.map(|a| self.sum(&a[e], q))
    }

    /// The land's end nearer the seat at `q` (None on a level film).
    pub fn thinner_end(&self, q: &[f64]) -> Option<usize> {
        let (w0, w1) = (self.at_end(q, 0)?.0, self.at_end(q, 1)?.0);
        Some(usize::from(w1 < w0))
    }

    /// The edge of the land's end `e`, for its contact mechanics (None on
    /// a level film): over a film of rest thickness `h_0` touching at the
    /// contact gap `h_r` (m).
    pub fn land_end(&self, e: usize, h_0: f64, h_r: f64) -> Option<LandEnd> {
        let a = self.ends?[e];
        let mut static_shape = [0.0; MAX_MODES];
        let mut norm = 0.0;
        for k in 0..self.n {
            static_shape[k] = a[k] / self.omega[k].powi(2);
            norm += a[k] * static_shape[k];
        }
        static_shape.iter_mut().for_each(|d| *d /= norm);
        Some(LandEnd {
            shape: a,
            static_shape,
            modes: self.n,
            mass: self.mass,
            initial_gap: h_0,
            contact_gap: h_r,
        })
    }

    /// The reed's lowest point over the seat after rupture, where it lands:
    /// with the full gap the lower of the land's ends (the reed is not
    /// level over the land), else the port's centre (the level
    /// approximation), m.
    pub fn seat_lift(&self, q: &[f64]) -> f64 {
        match (self.full_gap, self.thinner_end(q)) {
            (true, Some(e)) => self.at_end(q, e).map_or(0.0, |(w, _)| w),
            _ => self.port(q).0,
        }
    }

    /// The lift of the throat: the port's `w(x_p)`, or with the full gap the
    /// curtain's `sum_n q_n c_n / (2 pi R_i)` (the lift of a level valve
    /// with the same curtain area), m.
    pub fn throat_lift(&self, q: &[f64]) -> f64 {
        if self.port_radius == 0.0 {
            return self.port(q).0;
        }
        let a: f64 = (0..self.n).map(|k| q[2 * k] * self.curtain[k]).sum();
        a / (std::f64::consts::TAU * self.port_radius)
    }

    /// The generalised loads of the gas after rupture, `C_F A_p (P_port -
    /// P_back)` (`gas_force`, N) at the port's centre, or with the full gap
    /// spread over the port: `gas_force int_port phi_n dA / A_p`.
    pub fn gas_loads(&self, gas_force: f64) -> [f64; MAX_MODES] {
        let mut q = [0.0; MAX_MODES];
        let area = std::f64::consts::PI * self.port_radius * self.port_radius;
        for (k, qk) in q.iter_mut().enumerate().take(self.n) {
            *qk = match self.port_radius > 0.0 {
                true => gas_force * self.port_integral[k] / area,
                false => gas_force * self.at_port[k],
            };
        }
        q
    }

    /// `phi_1(x_p)`.
    pub fn port_shape(&self) -> f64 {
        self.at_port[0]
    }

    /// Modes `N`.
    pub fn modes(&self) -> usize {
        self.n
    }

    /// Components in the integrated state, `2 N`.
    pub fn dim(&self) -> usize {
        2 * self.n
    }

    /// `m_r`, kg.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// `omega_n / 2 pi` of every mode, Hz.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.omega[..self.n]
            .iter()
            .map(|w| w / std::f64::consts::TAU)
            .collect()
    }

    /// The `N`-mode static stiffness at the port, N/m.
    pub fn port_stiffness(&self) -> f64 {
        self.port_stiffness
    }

    /// `sum_n a_n q_n` and `sum_n a_n q_n'` of `(q_1, q_1', ...)`.
    fn sum(&self, a: &[f64; MAX_MODES], q: &[f64]) -> (f64, f64) {
        (0..self.n).fold((0.0, 0.0), |(w, r), k| {
            (w + a[k] * q[2 * k], r + a[k] * q[2 * k + 1])
        })
    }

    /// The port lift `w(x_p)` (m) and its rate (m/s).
    pub fn port(&self, q: &[f64]) -> (f64, f64) {
        self.sum(&self.at_port, q)
    }

    /// The slope `w'(x_p)` (rad) and its rate (rad/s).
    pub fn slope(&self, q: &[f64]) -> (f64, f64) {
        self.sum(&self.slope_at_port, q)
    }

    /// The tip's deflection `w(L)` (m) and its rate (m/s).
    pub fn tip(&self, q: &[f64]) -> (f64, f64) {
        self.sum(&self.at_tip, q)
    }

    /// The deflection `w(x_s)` at the stop (m) and its rate (m/s).
    pub fn at_stop(&self, q: &[f64]) -> (f64, f64) {
        self.sum(&self.at_stop, q)
    }

    /// The deflection `w(x)` of the coordinates `q`, m.
    pub fn deflection(&self, q: &[f64], x: f64) -> f64 {
        (0..self.n)
            .map(|k| q[2 * k] * self.reed.shape(k, x).0)
            .sum()
    }

    /// The shape `w(x)` on [`SHAPE_POINTS`] evenly spaced points from the
    /// clamp to the tip, m.
    pub fn shape_points(&self, q: &[f64]) -> ReedShape {
        let l = self.reed.keys.length;
        let mut s = ReedShape {
            x: [0.0; SHAPE_POINTS],
            w: [0.0; SHAPE_POINTS],
        };
        for j in 0..SHAPE_POINTS {
            s.x[j] = l * j as f64 / (SHAPE_POINTS - 1) as f64;
            // The clamp is at rest exactly (the modal sum there is rounding).
            s.w[j] = if j == 0 {
                0.0
            } else {
                self.deflection(q, s.x[j])
            };
        }
        s
    }

    /// Whether the reed has a stop.
    pub fn has_stop(&self) -> bool {
        self.reed.keys.stop_height > 0.0
    }

    /// `h_stop - w(x_s)`: positive below the stop, m (1 without a stop).
    pub fn stop_margin(&self, q: &[f64]) -> f64 {
        match self.has_stop() {
            true => self.reed.keys.stop_height - self.at_stop(q).0,
            false => 1.0,
        }
    }

    /// Whether the stop's stage acts at `q` (at the stop itself the
    /// direction of motion decides).
    pub fn above_stop(&self, q: &[f64]) -> bool {
        let (w, r) = self.at_stop(q);
        let h = self.reed.keys.stop_height;
        self.has_stop() && (w > h || (w == h && r > 0.0))
    }

    /// The stop's force on the reed at `x_s` on the branch `above`,
    /// `-k_stop (w(x_s) - h_stop)` (0 below), N.
    pub fn stop_force(&self, q: &[f64], above: bool) -> f64 {
        match above {
            true => {
                -self.reed.keys.stop_stiffness * (self.at_stop(q).0 - self.reed.keys.stop_height)
            }
            false => 0.0,
        }
    }

    /// The elastic force the port feels, as the plate's spring column:
    /// `k_p w(x_p)` (the point load at the port that holds the reed's
    /// static shape there) plus the stop's force, N. With one mode it is
    /// the equivalent plate's `k z`.
    pub fn port_spring_force(&self, q: &[f64]) -> f64 {
        self.port_stiffness * self.port(q).0 - self.stop_force(q, self.above_stop(q))
    }

    /// The generalised loads `Q_n = F phi_n(x_p) + M_x phi_n'(x_p)` of a
    /// force `F` (N) and a moment `M_x` (N m, about the port's centre,
    /// positive lifting the tip side) at the port: the virtual work of the
    /// film's loads on the reed's gap linearised about `x_p`.
    fn load(&self, k: usize, force: f64, moment: f64) -> f64 {
        force * self.at_port[k] + moment * self.slope_at_port[k]
    }

    /// The rates of `y = (q_1, q_1', ...)` under the force `force` (N) and
    /// the moment `moment` (N m) at the port: `q_n'' = (Q_n + F_s
    /// phi_n(x_s)) / m_r - 2 zeta_s omega_n q_n' - omega_n^2 q_n`, with the
    /// stop's force `F_s` on the branch `above_stop`.
    pub fn rates(&self, y: &[f64], force: f64, moment: f64, above_stop: bool, out: &mut [f64]) {
        let mut loads = [0.0; MAX_MODES];
        for (k, q) in loads.iter_mut().enumerate().take(self.n) {
            *q = self.load(k, force, moment);
        }
        self.rates_under(y, &loads, above_stop, out);
    }

    /// The rates of `y` under the generalised loads `loads` (N) of a film
    /// that sees the reed bend: as [`Self::rates`] with `Q_n` given.
    pub fn rates_under(&self, y: &[f64], loads: &[f64], above_stop: bool, out: &mut [f64]) {
        let f_s = self.stop_force(y, above_stop);
        let z = self.reed.keys.damping_ratio;
        for k in 0..self.n {
            let w = self.omega[k];
            out[2 * k] = y[2 * k + 1];
            out[2 * k + 1] = (loads[k] + f_s * self.at_stop[k]) / self.mass
                - 2.0 * z * w * y[2 * k + 1]
                - w * w * y[2 * k];
        }
    }

    /// The Jacobian columns of the modal rates under a film of modal
    /// damping `c` (`C_nm = -dQ_n/dq_m'`, N s/m): `d q_n'' / d q_m' =
    /// -C_nm / m_r - 2 zeta_s omega_n [n = m]`.
    pub fn modal_rate_columns(
        &self,
        c: &[[f64; MAX_MODES]; MAX_MODES],
        off: usize,
        n: usize,
        jac: &mut [f64],
        known: &mut [bool],
    ) {
        let z = self.reed.keys.damping_ratio;
        for m in 0..self.n {
            let col = off + 2 * m + 1;
            for row in 0..n {
                jac[row * n + col] = 0.0;
            }
            for k in 0..self.n {
                jac[(off + 2 * k) * n + col] = f64::from(k == m);
                let structural = if k == m { 2.0 * z * self.omega[k] } else { 0.0 };
                jac[(off + 2 * k + 1) * n + col] = -c[k][m] / self.mass - structural;
            }
            known[col] = true;
        }
    }

    /// The mode shapes and slopes at `x` (m from the clamp), for a film
    /// that bends with them.
    pub fn shapes_at(&self, x: f64) -> ([f64; MAX_MODES], [f64; MAX_MODES]) {
        let (mut phi, mut dphi) = ([0.0; MAX_MODES], [0.0; MAX_MODES]);
        for k in 0..self.n {
            (phi[k], dphi[k]) = self.reed.shape(k, x);
        }
        (phi, dphi)
    }

    /// The largest deflection on the land's centre line, `max w(x)` over
    /// `x_p - R_o .. x_p + R_o` (33 points), m.
    pub fn largest_on_land(&self, q: &[f64], outer_radius: f64) -> f64 {
        let x_p = self.reed.keys.port_position;
        (0..=32)
            .map(|j| self.deflection(q, x_p - outer_radius + outer_radius * j as f64 / 16.0))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The Jacobian columns of the modal rates `q_m'` in the state's
    /// row-major `n x n` matrix `jac` (the reed's slice from `off`), from
    /// the film's `d(F, M_x)/d(hdot_v, adot_x)` (`dq`, rows and columns in
    /// that order): `d q_n'' / d q_m' = [phi_n, phi_n'] dq [phi_m,
    /// phi_m']^T / m_r - 2 zeta_s omega_n [n = m]` at `x_p`.
    pub fn rate_columns(
        &self,
        dq: &[[f64; 3]; 3],
        off: usize,
        n: usize,
        jac: &mut [f64],
        known: &mut [bool],
    ) {
        // The modal damping of the loads of a unit q_m' (the film's at the
        // port's rates (phi_m(x_p), phi_m'(x_p))).
        let mut c = [[0.0; MAX_MODES]; MAX_MODES];
        for m in 0..self.n {
            let (u, s) = (self.at_port[m], self.slope_at_port[m]);
            let force = dq[0][0] * u + dq[0][1] * s;
            let moment = dq[1][0] * u + dq[1][1] * s;
            for (k, row) in c.iter_mut().enumerate().take(self.n) {
                row[m] = -self.load(k, force, moment);
            }
        }
        self.modal_rate_columns(&c, off, n, jac, known);
    }

    /// `zeta_1 = c_11 / (2 m_r omega_1)`, the first mode's damping ratio
    /// on a film of damping matrix `c` (rows `F, M_x, M_y`, columns
    /// `hdot_v, adot_x, adot_y`): `c_11 = [phi_1, phi_1'] C [phi_1,
    /// phi_1']^T` at `x_p` (a level film's `c phi_1(x_p)^2`).
    pub fn damping_ratio(&self, c: &[[f64; 3]; 3]) -> f64 {
        let v = [self.at_port[0], self.slope_at_port[0]];
        let mut c11 = 0.0;
        for i in 0..2 {
            for j in 0..2 {
                c11 += v[i] * c[i][j] * v[j];
            }
        }
        c11 / (2.0 * self.mass * self.omega[0])
    }

    /// `zeta_1 = c_11 / (2 m_r omega_1)` of the first mode's film damping
    /// `c_11 = -dQ_1/dq_1'` (N s/m).
    pub fn first_mode_damping_ratio(&self, c11: f64) -> f64 {
        c11 / (2.0 * self.mass * self.omega[0])
    }

    /// The reed at rest with the port lift `z`: the static shape of a port
    /// load with `w(x_p) = z`, every rate zero.
    pub fn rest_at(&self, z: f64) -> Coords {
        let mut q = [0.0; MAX_COORDS];
        for k in 0..self.n {
            q[2 * k] = z * self.rest_shape[k];
        }
        q
    }

    /// Moves the port to the lift `z` along the static shape, the rates
    /// kept.
    pub fn project_port(&self, q: &mut Coords, z: f64) {
        let d = z - self.port(q).0;
        for k in 0..self.n {
            q[2 * k] += d * self.rest_shape[k];
        }
    }

    /// Adds to the rates the static shape's, so that the port's rate is
    /// `speed`, m/s.
    pub fn set_port_rate(&self, q: &mut Coords, speed: f64) {
        let d = speed - self.port(q).1;
        for k in 0..self.n {
            q[2 * k + 1] += d * self.rest_shape[k];
        }
    }

    /// A landing on the seat along the whole reed: every modal rate `q_n'
    /// -> -e q_n'` and the point that lands projected onto the seat (the
    /// port, `w(x_p) = 0`, or with the full gap the lower land end)
    /// (docs/model.md, the reed valve: a point impulse at the port alone
    /// would leave the higher modes ringing).
    pub fn impact(&self, q: &mut Coords, restitution: f64) {
        for k in 0..self.n {
            q[2 * k + 1] *= -restitution;
        }
        // With the full gap it lands at the lower of the land's ends.
        let end = self.thinner_end(q).filter(|_| self.full_gap);
        match end.and_then(|e| self.land_end(e, 0.0, 0.0)) {
            Some(edge) => edge.place(q, 0.0),
            None => self.project_port(q, 0.0),
        }
    }

    /// Checks a trial state's coordinates (finite).
    pub fn check(&self, q: &[f64]) -> Result<(), SolverError> {
        match q.iter().all(|v| v.is_finite()) {
            true => Ok(()),
            false => Err(SolverError::Parameter {
                name: "reed modal coordinates during the step",
                requirement: "finite",
                value: f64::NAN,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::valve::reed::ReedKeys;

    fn body(modes: usize) -> ReedBody {
        let keys = ReedKeys {
            modes,
            ..ReedKeys::representative()
        };
        ReedBody::new(Reed::new("reed", &keys, 8.4e-3).unwrap())
    }

    #[test]
    fn one_mode_is_the_equivalent_plate() {
        let b = body(1);
        let (m, k) = b.reed.equivalent_plate();
        assert!((b.port_stiffness() / k - 1.0).abs() < 1e-14);
        // z'' = phi^2 F / m_r - omega^2 z: the plate's (F - k z) / m.
        let q = b.rest_at(1e-4);
        let mut out = [0.0; 2];
        b.rates(&q[..2], 0.7, 0.0, false, &mut out);
        let plate = (0.7 - k * 1e-4) / m;
        assert!((out[1] * b.at_port[0] / plate - 1.0).abs() < 1e-13);
        // zeta = c / (2 sqrt(k m)).
        let c = [[3.0, 0.0, 0.0], [0.0; 3], [0.0; 3]];
        assert!((b.damping_ratio(&c) / (3.0 / (2.0 * (k * m).sqrt())) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn the_rest_shape_is_the_static_deflection_and_the_port_stiffness_converges() {
        let b = body(12);
        let q = b.rest_at(1e-4);
        assert!((b.port(&q[..24]).0 - 1e-4).abs() < 1e-19);
        // The shape of a port load: the cantilever's w(L) / w(x_p) =
        // (3 L - x_p) / (2 x_p) (w(x) = P x_p^2 (3 x - x_p) / (6 EI) past x_p).
        let (l, x) = (b.reed.keys.length, b.reed.keys.port_position);
        let ratio = b.tip(&q[..24]).0 / 1e-4;
        assert!((ratio - (3.0 * l - x) / (2.0 * x)).abs() < 1e-4, "{ratio}");
        assert!((b.port_stiffness() / b.reed.port_stiffness() - 1.0).abs() < 1e-4);
    }

    #[test]
    fn the_curtain_and_the_port_load_tend_to_the_port_centres_as_the_port_shrinks() {
        let mut b = body(3);
        let q = b.rest_at(1e-4);
        // A vanishing port: the centre's lift and load, to the curvature's
        // (k R_i)^2 / 8 ~ 1e-8 at R_i = 1 um.
        b.bend_over_port(1e-6);
        assert!((b.throat_lift(&q) / 1e-4 - 1.0).abs() < 1e-7);
        let level = b.gas_loads(1.0);
        for k in 0..3 {
            assert!((level[k] / b.at_port[k] - 1.0).abs() < 1e-7, "mode {k}");
        }
        // The 7 mm port against the midpoint rule on a finer grid (1000
        // angles; 200 radii x 400 angles for the disc).
        let r_i = 7e-3;
        b.bend_over_port(r_i);
        let x_p = b.reed.keys.port_position;
        let tau = std::f64::consts::TAU;
        let edge: f64 = (0..1000)
            .map(|m| b.deflection(&q, x_p + r_i * (tau * (m as f64 + 0.5) / 1000.0).cos()))
            .sum::<f64>()
            / 1000.0;
        assert!(
            (b.throat_lift(&q) / edge - 1.0).abs() < 1e-12,
            "{}",
            b.throat_lift(&q) / edge
        );
        let loads = b.gas_loads(1.0);
        for k in 0..3 {
            let mut disc = 0.0;
            for i in 0..200 {
                let r = r_i * (i as f64 + 0.5) / 200.0;
                for m in 0..400 {
                    let x = x_p + r * (tau * (m as f64 + 0.5) / 400.0).cos();
                    disc += b.reed.shape(k, x).0 * r * (r_i / 200.0) * (tau / 400.0);
                }
            }
            let area = std::f64::consts::PI * r_i * r_i;
            assert!((loads[k] * area / disc - 1.0).abs() < 1e-5, "mode {k}");
        }
    }

    #[test]
    fn an_impact_seats_the_port_and_reverses_every_mode() {
        let b = body(3);
        let mut q = b.rest_at(2e-5);
        for k in 0..3 {
            q[2 * k + 1] = -0.1 * (k + 1) as f64;
        }
        let before = q;
        b.impact(&mut q, 0.3);
        assert!(b.port(&q).0.abs() < 1e-20);
        for k in 0..3 {
            assert!((q[2 * k + 1] + 0.3 * before[2 * k + 1]).abs() < 1e-16);
        }
        b.set_port_rate(&mut q, 1e-3);
        assert!((b.port(&q).1 - 1e-3).abs() < 1e-16);
    }
}
