//! The time discretisation of the mass-conserving (`jfo`) film: the film
//! contents `m_i = theta_i V_i` of the interior nodes (lumped volumes
//! `V_i = integral r phi_i h dr`, per radian) at the committed times, the
//! weights of a step, and its local error estimate.
//!
//! A step of length `dt` from `t_n` replaces `dm/dt` at `t_{n+1}` by
//! `a0 m^{n+1} + a1 m^n + a2 m^{n-1}`:
//!
//! * implicit Euler: `a0 = 1/dt`, `a1 = -1/dt`, `a2 = 0` (first order);
//! * variable-step BDF2, `w = dt / (t_n - t_{n-1})`:
//!   `a0 = (1 + 2w) / ((1 + w) dt)`, `a1 = -(1 + w)/dt`,
//!   `a2 = w^2 / ((1 + w) dt)` (second order; zero-stable for
//!   `w < 1 + sqrt 2`, beyond which the step is taken by Euler).
//!
//! Either way the step is the same bound-constrained QP with
//! `q = (Dirichlet terms) + a0 V^{n+1} + a1 m^n + a2 m^{n-1}` and
//! `theta^{n+1} = 1 - lambda / (a0 V^{n+1})`, and the oil balance
//! `a0 M^{n+1} + a1 M^n + a2 M^{n-1} = inflow` holds to round-off (rows of
//! `K` sum to zero). BDF2 does not preserve `theta >= 0` as Euler does (an
//! M-matrix argument); a BDF2 step that leaves a node below zero is taken
//! again by Euler.
//!
//! The local error is Milne's estimate: the step against the polynomial
//! through the committed contents, extrapolated (linear for Euler,
//! quadratic for BDF2: predictors of the step's own order), scaled by the
//! ratio of the two error constants. With `h1 = t_n - t_{n-1}` and
//! `h2 = t_{n-1} - t_{n-2}`, the error of the step is `C/(C + P)` times
//! `m - m_pred`, where `C = dt^2 (dt + h1)^2 / (6 (2 dt + h1))` and
//! `P = dt (dt + h1)(dt + h1 + h2)/6` for BDF2, `C = dt^2/2` and
//! `P = dt (dt + h1)/2` for Euler. Its size is `|e| / |V^{n+1}|` (2-norms
//! over the nodes): relative to the full film's contents.
//!
//! A node that cavitates or refills has a kink in `m_i(t)` (full, `m = V`;
//! cavitated, `m` moved by the fluxes): no polynomial follows it, and its
//! error is first order at any step, so no step size would make it
//! small; so do its neighbours', whose fluxes from it start or stop. They
//! are left out of the estimate while the kink lies in the estimate's
//! window (the step and the committed steps its predictor spans). This is the error a discrete JFO film makes anyway: its force
//! jumps when a node changes state and converges at first order.

/// How the `jfo` film's contents advance in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JfoScheme {
    /// Implicit Euler, first order (kept for comparison).
    Euler,
    /// Variable-step BDF2, second order.
    #[default]
    Bdf2,
}

impl JfoScheme {
    /// Name as in the case file.
    pub fn name(self) -> &'static str {
        match self {
            JfoScheme::Euler => "euler",
            JfoScheme::Bdf2 => "bdf2",
        }
    }
}

impl std::str::FromStr for JfoScheme {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "euler" => Ok(JfoScheme::Euler),
            "bdf2" => Ok(JfoScheme::Bdf2),
            _ => Err(format!("jfo scheme must be bdf2 or euler, got {s:?}")),
        }
    }
}

/// The largest step ratio at which BDF2 is zero-stable, `1 + sqrt 2`.
pub const MAX_RATIO: f64 = 1.0 + std::f64::consts::SQRT_2;

/// The weights of one step: `dm/dt ~ a[0] m^{n+1} + a[1] m^n + a[2] m^{n-1}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepWeights {
    pub a: [f64; 3],
    /// 1 (Euler) or 2 (BDF2).
    pub order: u8,
    pub dt: f64,
}

/// The committed film contents and step lengths.
#[derive(Debug, Clone)]
pub struct JfoHistory {
    scheme: JfoScheme,
    /// `m` at `t_n`, `t_{n-1}`, `t_{n-2}` (interior nodes).
    mass: [Vec<f64>; 3],
    /// `t_n - t_{n-1}` and `t_{n-1} - t_{n-2}`, once there were such steps.
    steps: [Option<f64>; 2],
    /// Whether each node was cavitated at `t_n`, and for how many
    /// committed steps it has been in that state (saturating).
    cavitated: Vec<bool>,
    age: Vec<u8>,
    /// Workspace of [`Self::error`]: the nodes whose state changed within
    /// the estimate's window.
    kinked: Vec<bool>,
}

/// An absent neighbour in [`JfoHistory::error`]'s lists.
pub const NO_NEIGHBOUR: usize = usize::MAX;

/// The neighbours of [`JfoHistory::error`] for `nodes` nodes on a line
/// (the 1-D film's interior nodes).
pub fn line_neighbours(nodes: usize) -> impl Fn(usize) -> [usize; 4] {
    move |i| {
        [
            i.checked_sub(1).unwrap_or(NO_NEIGHBOUR),
            if i + 1 < nodes { i + 1 } else { NO_NEIGHBOUR },
            NO_NEIGHBOUR,
            NO_NEIGHBOUR,
        ]
    }
}

impl JfoHistory {
    /// A history of `nodes` interior nodes, empty until [`Self::reset`].
    pub fn new(scheme: JfoScheme, nodes: usize) -> Self {
        Self {
            scheme,
            mass: [vec![0.0; nodes], vec![0.0; nodes], vec![0.0; nodes]],
            steps: [None, None],
            cavitated: vec![false; nodes],
            age: vec![u8::MAX; nodes],
            kinked: vec![false; nodes],
        }
    }

    /// A full film of volumes `volume` at rest, no step before it.
    pub fn reset(&mut self, volume: &[f64]) {
        self.mass[0].copy_from_slice(volume);
        self.steps = [None, None];
        self.cavitated.iter_mut().for_each(|c| *c = false);
        self.age.iter_mut().for_each(|a| *a = u8::MAX);
    }

    /// The committed contents `m^n`.
    pub fn mass(&self) -> &[f64] {
        &self.mass[0]
    }

    /// The weights of a step of `dt`: BDF2 when the scheme is BDF2, a step
    /// came before and the ratio is zero-stable (and `euler` is false),
    /// else Euler.
    pub fn weights(&self, dt: f64, euler: bool) -> StepWeights {
        match self.steps[0] {
            Some(h1) if !euler && self.scheme == JfoScheme::Bdf2 && dt / h1 < MAX_RATIO => {
                let w = dt / h1;
                StepWeights {
                    a: [
                        (1.0 + 2.0 * w) / ((1.0 + w) * dt),
                        -(1.0 + w) / dt,
                        w * w / ((1.0 + w) * dt),
                    ],
                    order: 2,
                    dt,
                }
            }
            _ => StepWeights {
                a: [1.0 / dt, -1.0 / dt, 0.0],
                order: 1,
                dt,
            },
        }
    }

    /// `a1 m^n + a2 m^{n-1}` at node `i`: the known part of the step's
    /// rate.
    pub fn known_rate(&self, w: &StepWeights, i: usize) -> f64 {
        let older = if w.a[2] != 0.0 {
            w.a[2] * self.mass[1][i]
        } else {
            0.0
        };
        w.a[1] * self.mass[0][i] + older
    }

    /// `a1 M^n + a2 M^{n-1}` over the nodes (`M = sum m`): the known part of
    /// the oil balance.
    pub fn known_total(&self, w: &StepWeights) -> f64 {
        let sum = |v: &[f64]| v.iter().sum::<f64>();
        let older = if w.a[2] != 0.0 {
            w.a[2] * sum(&self.mass[1])
        } else {
            0.0
        };
        w.a[1] * sum(&self.mass[0]) + older
    }

    /// Milne's estimate of the local error of a step with weights `w` to
    /// the contents `mass` at the volumes `volume`, the nodes `cavitated`
    /// at its end (see the module docs), relative to the full film; None
    /// while the history is too short for a predictor of the step's order
    /// (the first step after a reset, and the first BDF2 step). A node
    /// whose state changed within the estimate's window is not counted,
    /// nor are its `neighbours` (the norm of the volumes is still over
    /// every node).
    pub fn error(
        &mut self,
        w: &StepWeights,
        mass: &[f64],
        volume: &[f64],
        cavitated: &[bool],
        neighbours: impl Fn(usize) -> [usize; 4],
    ) -> Option<f64> {
        let dt = w.dt;
        // The committed steps the predictor spans: one (linear), two
        // (quadratic).
        let window = w.order.max(1);
        for (i, k) in self.kinked.iter_mut().enumerate() {
            *k = cavitated[i] != self.cavitated[i] || self.age[i] < window;
        }
        let kinked = &self.kinked;
        let counted = |i: usize| {
            !kinked[i]
                && neighbours(i)
                    .iter()
                    .all(|&j| j == NO_NEIGHBOUR || !kinked[j])
        };
        let (m0, m1, m2) = (&self.mass[0], &self.mass[1], &self.mass[2]);
        let (e2, v2) = match w.order {
            1 => {
                let h1 = self.steps[0]?;
                let scale = dt / (2.0 * dt + h1);
                let r = dt / h1;
                sums(
                    mass,
                    volume,
                    |i| m0[i] + r * (m0[i] - m1[i]),
                    scale,
                    &counted,
                )
            }
            _ => {
                let (h1, h2) = (self.steps[0]?, self.steps[1]?);
                let c = dt * dt * (dt + h1) * (dt + h1) / (6.0 * (2.0 * dt + h1));
                let p = dt * (dt + h1) * (dt + h1 + h2) / 6.0;
                let l0 = (dt + h1) * (dt + h1 + h2) / (h1 * (h1 + h2));
                let l1 = -dt * (dt + h1 + h2) / (h1 * h2);
                let l2 = dt * (dt + h1) / ((h1 + h2) * h2);
                sums(
                    mass,
                    volume,
                    |i| l0 * m0[i] + l1 * m1[i] + l2 * m2[i],
                    c / (c + p),
                    &counted,
                )
            }
        };
        Some(if v2 > 0.0 { (e2 / v2).sqrt() } else { 0.0 })
    }

    /// Accepts a step of `dt` to the contents `mass`, the nodes
    /// `cavitated` at its end.
    pub fn commit(&mut self, mass: &[f64], dt: f64, cavitated: &[bool]) {
        self.mass.rotate_right(1);
        self.mass[0].copy_from_slice(mass);
        self.steps = [Some(dt), self.steps[0]];
        for ((now, was), age) in cavitated.iter().zip(&mut self.cavitated).zip(&mut self.age) {
            *age = if now == was { age.saturating_add(1) } else { 0 };
            *was = *now;
        }
    }
}

/// `(sum e_i^2, sum V_i^2)` with `e_i = scale (m_i - pred(i))` over the
/// `counted` nodes (the volumes over all).
fn sums(
    mass: &[f64],
    volume: &[f64],
    pred: impl Fn(usize) -> f64,
    scale: f64,
    counted: &impl Fn(usize) -> bool,
) -> (f64, f64) {
    mass.iter()
        .zip(volume)
        .enumerate()
        .fold((0.0, 0.0), |(e, v), (i, (m, vol))| {
            let d = match counted(i) {
                true => scale * (m - pred(i)),
                false => 0.0,
            };
            (e + d * d, v + vol * vol)
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The weights are exact for quadratics in t (BDF2) and lines (Euler),
    /// at unequal steps.
    #[test]
    fn weights_differentiate_polynomials_of_their_order_exactly() {
        let f = |t: f64| 1.0 + 2.0 * t - 3.0 * t * t;
        let df = |t: f64| 2.0 - 6.0 * t;
        let (t2, t1, t0) = (0.0, 0.3, 0.5);
        let mut h = JfoHistory::new(JfoScheme::Bdf2, 1);
        h.reset(&[f(t2)]);
        h.commit(&[f(t1)], t1 - t2, &[false]);
        h.commit(&[f(t0)], t0 - t1, &[false]);
        for dt in [0.05, 0.2, 0.4] {
            let w = h.weights(dt, false);
            assert_eq!(w.order, 2);
            let rate = w.a[0] * f(t0 + dt) + h.known_rate(&w, 0);
            assert!((rate - df(t0 + dt)).abs() < 1e-12, "{dt}: {rate}");
        }
        // Past the zero-stable ratio, and on request: Euler, exact for lines.
        assert_eq!(h.weights(0.5, false).order, 1);
        let w = h.weights(0.1, true);
        let line = |t: f64| 3.0 - t;
        let mut e = JfoHistory::new(JfoScheme::Bdf2, 1);
        e.reset(&[line(t0)]);
        let rate = w.a[0] * line(t0 + 0.1) + e.known_rate(&w, 0);
        assert!((rate + 1.0).abs() < 1e-12);
    }

    /// Milne's estimate of a BDF2 step on `m' = m` equals the step's true
    /// local error to leading order: their ratio tends to 1 as dt -> 0.
    #[test]
    fn the_error_estimate_is_the_local_error_to_leading_order() {
        let exact = |t: f64| t.exp();
        for (dt, tol) in [(1e-2, 0.05), (1e-3, 0.005)] {
            let (h1, h2) = (0.8 * dt, 1.1 * dt);
            let t0 = 1.0;
            let mut h = JfoHistory::new(JfoScheme::Bdf2, 1);
            h.reset(&[exact(t0 - h1 - h2)]);
            h.commit(&[exact(t0 - h1)], h2, &[false]);
            h.commit(&[exact(t0)], h1, &[false]);
            let w = h.weights(dt, false);
            // The step from the exact history: a0 m + known = m.
            let m = -h.known_rate(&w, 0) / (w.a[0] - 1.0);
            let true_error = exact(t0 + dt) - m;
            let est = h
                .error(&w, &[m], &[1.0], &[false], |_| [NO_NEIGHBOUR; 4])
                .unwrap();
            let ratio = est / true_error.abs();
            assert!((ratio - 1.0).abs() < tol, "dt {dt}: ratio {ratio}");
        }
    }

    /// A node that changed state, and its neighbours, are left out of the
    /// estimate while the change lies in the predictor's window (two
    /// committed steps for BDF2), and counted again after it.
    #[test]
    fn nodes_next_to_a_change_of_state_are_left_out_while_it_is_in_the_window() {
        // Three nodes on a line; node 2's contents follow a cubic (an error
        // BDF2's predictor sees), the others are constant.
        let m = |t: f64| [1.0, 1.0, 1.0 + t * t * t];
        let line = line_neighbours(3);
        let dt = 0.1;
        let mut h = JfoHistory::new(JfoScheme::Bdf2, 3);
        h.reset(&m(0.0));
        let full = [false; 3];
        h.commit(&m(dt), dt, &full);
        h.commit(&m(2.0 * dt), dt, &full);
        let w = h.weights(dt, false);
        let error = |h: &mut JfoHistory, cavitated: &[bool]| {
            h.error(&w, &m(3.0 * dt), &[1.0; 3], cavitated, &line)
                .unwrap()
        };
        let all = error(&mut h, &full);
        assert!(all > 1e-6, "{all}");
        // Node 1 cavitates within the step: its neighbour 2 is left out.
        assert_eq!(error(&mut h, &[false, true, false]), 0.0);
        // Node 0 does: node 2 is not its neighbour.
        assert_eq!(error(&mut h, &[true, false, false]), all);
        // Committed, the change stays in the window for two more steps.
        let cav = [false, true, false];
        h.commit(&m(3.0 * dt), dt, &cav);
        let w = h.weights(dt, false);
        let later =
            |h: &mut JfoHistory, k: f64| h.error(&w, &m(k * dt), &[1.0; 3], &cav, &line).unwrap();
        assert_eq!(later(&mut h, 4.0), 0.0);
        h.commit(&m(4.0 * dt), dt, &cav);
        assert_eq!(later(&mut h, 5.0), 0.0);
        h.commit(&m(5.0 * dt), dt, &cav);
        assert!(later(&mut h, 6.0) > 1e-6);
    }

    #[test]
    fn schemes_parse_by_name() {
        assert_eq!("BDF2".parse::<JfoScheme>(), Ok(JfoScheme::Bdf2));
        assert_eq!(" euler".parse::<JfoScheme>(), Ok(JfoScheme::Euler));
        assert!("rk4"
            .parse::<JfoScheme>()
            .unwrap_err()
            .contains("bdf2 or euler"));
    }
}
