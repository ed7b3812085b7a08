//! The 2-D film under a bending reed (docs/model.md, the reed valve): the
//! gap `h = h_0 + w(x_p + x)` with `w = sum_n q_n phi_n`, exact at the
//! quadrature points (not linearised), and the reed's generalised loads
//! `Q_n = int (p - P_c) phi_n dA + (P_s - P_c) int_port phi_n dA`.
//!
//! The gap is kept as the tilting plate's at the pose `(h_0 + w(x_p),
//! w'(x_p), 0)` plus the curvature's residual `sum_n q_n psi_n` with
//! `psi_n(x) = phi_n(x_p + x) - phi_n(x_p) - phi_n'(x_p) x`: with the
//! residual zero the film is the linear gap's exactly. The film is affine
//! in the modal rates: one factorisation per shape gives the static loads
//! and the modal damping `C_nm = -dQ_n/dq_m'` from `1 + N` right-hand
//! sides (the boundary lift, a unit rate of each mode).

use stiction_mesh::annulus::RULE_POINTS;
use stiction_mesh::quadrature::GaussLegendre;

use super::solver::Film2dSolver;
use super::Pose;
use crate::SolverError;

/// Modes the film can bend with, at most (the reed's).
pub const MAX_BEND_MODES: usize = 12;

/// A mode shape and its slope at a distance `x` from the clamp (m):
/// `(phi_n(x), phi_n'(x))` of every mode.
pub type Shapes<'a> = &'a dyn Fn(f64) -> ([f64; MAX_BEND_MODES], [f64; MAX_BEND_MODES]);

/// A bent reed over the film: its rest gap `h_0` (m), its modal
/// coordinates `q` (m) and rates `rate` (m/s), the pressures on the port
/// side `p_s` and behind the reed `p_c` (Pa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BentState<'a> {
    pub h_0: f64,
    pub q: &'a [f64],
    pub rate: &'a [f64],
    pub p_s: f64,
    pub p_c: f64,
}

impl BentState<'_> {
    /// The tilting plate's pose the reed has at the port, `(h_0 + w(x_p),
    /// w'(x_p), 0)` with the port's `phi_n(x_p)` `at` and slopes `slope`
    /// (the pose's rates zero).
    pub(super) fn pose(&self, at: &[f64], slope: &[f64]) -> Pose {
        let (mut w, mut dw) = (0.0, 0.0);
        for (k, q) in self.q.iter().enumerate() {
            w += q * at[k];
            dw += q * slope[k];
        }
        Pose {
            gap: self.h_0 + w,
            tilt_x: dw,
            p_suction: self.p_s,
            p_cylinder: self.p_c,
            ..Default::default()
        }
    }
}

/// The modes on the film's mesh, computed once.
#[derive(Debug, Clone)]
pub(super) struct Bend {
    pub modes: usize,
    /// `phi_n(x_p)` and `phi_n'(x_p)` (1/m).
    at: [f64; MAX_BEND_MODES],
    slope: [f64; MAX_BEND_MODES],
    /// `psi_n` at every quadrature point, cell by cell (`(i n_phi + j)
    /// points + q`), and at the boundary nodes (ring 0, then ring `n_r`).
    psi: Vec<[f64; MAX_BEND_MODES]>,
    psi_bc: Vec<[f64; MAX_BEND_MODES]>,
    /// `int N_node phi_n dA` over the land, node by node, per mode.
    weight: Vec<Vec<f64>>,
    /// `int_port phi_n dA`, m^2.
    port: [f64; MAX_BEND_MODES],
    /// The residual of the current shape at the quadrature points and the
    /// boundary nodes, m.
    pub residual: Vec<f64>,
    pub residual_bc: Vec<f64>,
}

impl Bend {
    /// `Q_n = int (p - P_c) phi_n dA + (P_s - P_c) int_port phi_n dA` of
    /// the nodal pressures `pressure`, N.
    fn modal_loads(&self, pressure: &[f64], p_s: f64, p_c: f64) -> [f64; MAX_BEND_MODES] {
        let mut q = [0.0; MAX_BEND_MODES];
        for (k, qk) in q.iter_mut().enumerate().take(self.modes) {
            *qk = self.weight[k]
                .iter()
                .zip(pressure)
                .map(|(w, p)| w * (p - p_c))
                .sum::<f64>()
                + self.port[k] * (p_s - p_c);
        }
        q
    }
}

/// The loads of the film under the bent reed: affine in the modal rates.
#[derive(Debug, Clone, PartialEq)]
pub struct BentSolution {
    /// `Q_n` with the rates zero, N.
    pub statics: [f64; MAX_BEND_MODES],
    /// `C_nm = -dQ_n/dq_m'`, N s/m.
    pub damping: [[f64; MAX_BEND_MODES]; MAX_BEND_MODES],
    /// The film's whole force `int (p - P_c) dA + A_p (P_s - P_c)` (N) and
    /// moment `int (p - P_c) x dA` (N m) with the rates zero, and their
    /// derivatives in each modal rate (N s/m, N s).
    pub force: f64,
    pub moment_x: f64,
    pub force_rate: [f64; MAX_BEND_MODES],
    pub moment_rate: [f64; MAX_BEND_MODES],
    /// Nodal pressures at the rates of the solve, ring by ring, Pa.
    pub pressure: Vec<f64>,
    pub p_min: f64,
    /// Whether the loads are affine in the rates (the full film); a
    /// cavitating film's are its loads at the rates of its solve.
    pub affine: bool,
    /// The cavitated fraction of the land.
    pub cavity_fraction: f64,
}

impl BentSolution {
    /// `Q_n = Q_n,0 - sum_m C_nm q_m'` at the modal rates `rate`, N.
    pub fn loads(&self, rate: &[f64]) -> [f64; MAX_BEND_MODES] {
        let mut q = self.statics;
        if !self.affine {
            return q;
        }
        for (k, qk) in q.iter_mut().enumerate().take(rate.len()) {
            *qk -= (0..rate.len())
                .map(|m| self.damping[k][m] * rate[m])
                .sum::<f64>();
        }
        q
    }

    /// The force (N) and moment (N m) at the modal rates `rate`.
    pub fn force_and_moment(&self, rate: &[f64]) -> (f64, f64) {
        if !self.affine {
            return (self.force, self.moment_x);
        }
        let dot =
            |d: &[f64; MAX_BEND_MODES]| -> f64 { rate.iter().zip(d).map(|(r, d)| r * d).sum() };
        (
            self.force + dot(&self.force_rate),
            self.moment_x + dot(&self.moment_rate),
        )
    }
}

impl Film2dSolver {
    /// Bends the film with the reed's `modes` modes `shapes`, the port's
    /// centre at `x_p` from the clamp (m); the land's `x` runs along the
    /// reed toward its tip.
    pub fn set_bend(&mut self, shapes: Shapes, x_p: f64, modes: usize) -> Result<(), SolverError> {
        if modes == 0 || modes > MAX_BEND_MODES {
            return Err(SolverError::Case(format!(
                "a bent 2-D film takes 1 to {MAX_BEND_MODES} modes, got {modes}"
            )));
        }
        let (at, slope) = shapes(x_p);
        let psi_of = |x: f64| {
            let (phi, _) = shapes(x_p + x);
            let mut p = [0.0; MAX_BEND_MODES];
            for k in 0..modes {
                p[k] = phi[k] - at[k] - slope[k] * x;
            }
            p
        };
        let (n_r, n_phi) = (self.mesh.n_r(), self.mesh.n_phi());
        let nq = self.rules[0].len();
        let mut psi = Vec::with_capacity(n_r * n_phi * nq);
        let mut weight = vec![vec![0.0; self.mesh.nodes()]; modes];
        for i in 0..n_r {
            for j in 0..n_phi {
                let nodes = self.mesh.cell_nodes(i, j);
                for (q, p) in self.rules[i].iter().enumerate() {
                    let (c, _) = self.trig[j][q % RULE_POINTS];
                    let x = p.r * c;
                    let v = psi_of(x);
                    let (phi, _) = shapes(x_p + x);
                    psi.push(v);
                    for (la, &a) in nodes.iter().enumerate() {
                        for k in 0..modes {
                            weight[k][a] += p.weight * p.n[la] * phi[k];
                        }
                    }
                }
            }
        }
        let (ri, ro) = (self.params.r_inner, self.params.r_outer);
        let mut psi_bc = Vec::with_capacity(2 * n_phi);
        for r in [ri, ro] {
            for j in 0..n_phi {
                psi_bc.push(psi_of(r * self.node_trig[j].0));
            }
        }
        // int_port phi_n dA: Gauss-Legendre in r, the trapezoid rule in the
        // angle (periodic: exponentially convergent).
        let gauss = GaussLegendre::new(12);
        let angles = 128;
        let mut port = [0.0; MAX_BEND_MODES];
        for (r, w) in gauss.points(0.0, ri) {
            for m in 0..angles {
                let theta = std::f64::consts::TAU * m as f64 / angles as f64;
                let (phi, _) = shapes(x_p + r * theta.cos());
                let da = w * r * std::f64::consts::TAU / angles as f64;
                for k in 0..modes {
                    port[k] += phi[k] * da;
                }
            }
        }
        self.bend = Some(Box::new(Bend {
            modes,
            at,
            slope,
            residual: vec![0.0; psi.len()],
            residual_bc: vec![0.0; psi_bc.len()],
            psi,
            psi_bc,
            weight,
            port,
        }));
        Ok(())
    }

    /// Whether the film bends with a reed's modes.
    pub fn bent(&self) -> bool {
        self.bend.is_some()
    }

    /// The reed's generalised loads of the nodal pressures `pressure`
    /// (every node, ring by ring), `Q_n = int (p - P_c) phi_n dA + (P_s -
    /// P_c) int_port phi_n dA`, N (zero without the modes).
    pub(super) fn modal_loads(
        &self,
        pressure: &[f64],
        p_s: f64,
        p_c: f64,
    ) -> [f64; MAX_BEND_MODES] {
        match self.bend.as_deref() {
            Some(bend) => bend.modal_loads(pressure, p_s, p_c),
            None => [0.0; MAX_BEND_MODES],
        }
    }

    /// The loads on the reed `s`: static, and their rate derivatives; the
    /// pressure field at its modal rates.
    pub fn solve_bent(&mut self, s: &BentState) -> Result<BentSolution, SolverError> {
        let Some(mut bend) = self.bend.take() else {
            return Err(no_modes());
        };
        let result = self.solve_with_bend(&mut bend, s);
        self.bend = Some(bend);
        result
    }

    /// Assembles the film under the reed `s`: the tilting plate's pose
    /// `(h_0 + w(x_p), w'(x_p), 0)` with the curvature's residual at every
    /// quadrature point and edge node; an error if the reed reaches the
    /// seat anywhere on the land.
    fn assemble_bent(&mut self, bend: &mut Bend, s: &BentState) -> Result<Pose, SolverError> {
        let (modes, q) = (bend.modes, s.q);
        let pose = s.pose(&bend.at[..modes], &bend.slope[..modes]);
        let dw = pose.tilt_x;
        for (r, psi) in bend.residual.iter_mut().zip(&bend.psi) {
            *r = (0..modes).map(|k| q[k] * psi[k]).sum();
        }
        for (r, psi) in bend.residual_bc.iter_mut().zip(&bend.psi_bc) {
            *r = (0..modes).map(|k| q[k] * psi[k]).sum();
        }
        // The thinnest gap on the land, at the quadrature points and the
        // edges: the reed must clear the seat.
        let n_phi = self.mesh.n_phi();
        let nq = self.rules[0].len();
        let mut thinnest = f64::INFINITY;
        for (k, r) in bend.residual.iter().enumerate() {
            let (cell, qp) = (k / nq, k % nq);
            let (i, j) = (cell / n_phi, cell % n_phi);
            let p = &self.rules[i][qp];
            let (c, _) = self.trig[j][qp % RULE_POINTS];
            thinnest = thinnest.min(pose.gap + p.r * c * dw + r);
        }
        for (k, r) in bend.residual_bc.iter().enumerate() {
            let radius = if k < n_phi {
                self.params.r_inner
            } else {
                self.params.r_outer
            };
            thinnest = thinnest.min(pose.gap + radius * self.node_trig[k % n_phi].0 * dw + r);
        }
        if thinnest.is_nan() || thinnest <= 0.0 {
            return Err(SolverError::Case(format!(
                "the bending reed touches the seat on the land: its thinnest gap is {thinnest:e} m"
            )));
        }
        self.bend_residual = Some((
            std::mem::take(&mut bend.residual),
            std::mem::take(&mut bend.residual_bc),
        ));
        self.assemble(&pose);
        if let Some((r, rb)) = self.bend_residual.take() {
            bend.residual = r;
            bend.residual_bc = rb;
        }
        Ok(pose)
    }

    /// The `reynolds` cavitating film under the bent reed (as
    /// [`Self::solve_bent`]) at the modal rates `rate`, cavitation pressure
    /// `p_cav` (Pa), the QP by `method` warm-started from `active`: the
    /// loads at those rates (not affine in them: `damping` is zero and
    /// `affine` false) with the cavitated fraction of the land.
    pub fn solve_bent_reynolds(
        &mut self,
        s: &BentState,
        p_cav: f64,
        method: crate::film::qp::QpMethod,
        active: &mut Vec<bool>,
    ) -> Result<BentSolution, SolverError> {
        let Some(mut bend) = self.bend.take() else {
            return Err(no_modes());
        };
        super::check_p_cav(p_cav)?;
        let (rate, p_s, p_c) = (s.rate, s.p_s, s.p_c);
        self.bc_floor = p_cav;
        let assembled = self.assemble_bent(&mut bend, s);
        self.bc_floor = f64::NEG_INFINITY;
        let result = assembled.and_then(|_| {
            let (n, n_phi) = (self.n, self.mesh.n_phi());
            let mut f = self.rhs[..n].to_vec();
            for (m, r) in rate.iter().enumerate().take(bend.modes) {
                for (i, fi) in f.iter_mut().enumerate() {
                    *fi -= r * bend.weight[m][i + n_phi];
                }
            }
            let (pressure, cavitated, _) = self.cavitating_pressure(&f, p_cav, method, active)?;
            let nodes = self.mesh.nodes();
            let land: f64 = self.load[0].iter().sum();
            let (mut force, mut moment_x) = (self.params.port_area() * (p_s - p_c), 0.0);
            for node in 0..nodes {
                let dp = pressure[node] - p_c;
                force += self.load[0][node] * dp;
                moment_x += self.load[1][node] * dp;
            }
            let statics = bend.modal_loads(&pressure, p_s, p_c);
            let p_min = pressure.iter().copied().fold(f64::INFINITY, f64::min);
            Ok(BentSolution {
                statics,
                damping: [[0.0; MAX_BEND_MODES]; MAX_BEND_MODES],
                force,
                moment_x,
                force_rate: [0.0; MAX_BEND_MODES],
                moment_rate: [0.0; MAX_BEND_MODES],
                pressure,
                p_min,
                affine: false,
                cavity_fraction: cavitated / land,
            })
        });
        self.bend = Some(bend);
        result
    }

    fn solve_with_bend(
        &mut self,
        bend: &mut Bend,
        s: &BentState,
    ) -> Result<BentSolution, SolverError> {
        let (modes, rate, p_s, p_c) = (bend.modes, s.rate, s.p_s, s.p_c);
        self.assemble_bent(bend, s)?;
        let factored = self.factorize(None);
        factored?;
        let (n, n_phi) = (self.n, self.mesh.n_phi());
        // Columns: the boundary lift, then a unit rate of each mode, whose
        // squeeze term is -int N phi_m dA at the unknowns.
        let cols = 1 + modes;
        let mut rhs = vec![0.0; cols * n];
        rhs[..n].copy_from_slice(&self.rhs[..n]);
        for m in 0..modes {
            for u in 0..n {
                rhs[(m + 1) * n + u] = -bend.weight[m][u + n_phi];
            }
        }
        let mut done = 0;
        while done < cols {
            let k = (cols - done).min(4);
            self.solve_factored(&mut rhs[done * n..(done + k) * n], k);
            done += k;
        }
        let nodes = self.mesh.nodes();
        let n_r = self.mesh.n_r();
        let field = |c: usize, node: usize| -> f64 {
            let ring = node / n_phi;
            if ring == 0 || ring == n_r {
                if c == 0 {
                    self.bc_of(node)
                } else {
                    0.0
                }
            } else {
                rhs[c * n + node - n_phi]
            }
        };
        let mut pressure = vec![0.0; nodes];
        let mut statics = [0.0; MAX_BEND_MODES];
        let mut damping = [[0.0; MAX_BEND_MODES]; MAX_BEND_MODES];
        let (mut force_rate, mut moment_rate) = ([0.0; MAX_BEND_MODES], [0.0; MAX_BEND_MODES]);
        let (mut force, mut moment_x) = (0.0, 0.0);
        for node in 0..nodes {
            let lift = field(0, node) - p_c;
            let mut p = field(0, node);
            force += self.load[0][node] * lift;
            moment_x += self.load[1][node] * lift;
            for m in 0..modes {
                let pm = field(m + 1, node);
                p += rate[m] * pm;
                force_rate[m] += self.load[0][node] * pm;
                moment_rate[m] += self.load[1][node] * pm;
            }
            pressure[node] = p;
            for k in 0..modes {
                statics[k] += bend.weight[k][node] * lift;
                for m in 0..modes {
                    damping[k][m] -= bend.weight[k][node] * field(m + 1, node);
                }
            }
        }
        force += self.params.port_area() * (p_s - p_c);
        for k in 0..modes {
            statics[k] += bend.port[k] * (p_s - p_c);
        }
        let p_min = pressure.iter().copied().fold(f64::INFINITY, f64::min);
        Ok(BentSolution {
            statics,
            damping,
            force,
            moment_x,
            force_rate,
            moment_rate,
            pressure,
            p_min,
            affine: true,
            cavity_fraction: 0.0,
        })
    }
}

fn no_modes() -> SolverError {
    SolverError::Case("the 2-D film has no reed modes (set_bend)".into())
}

/// A mode with no curvature for the tests, `phi(x) = 1 + 40 (x - x_p)`:
/// its shape and slope at `x`.
#[cfg(test)]
pub(super) fn straight_mode(x_p: f64, x: f64) -> ([f64; MAX_BEND_MODES], [f64; MAX_BEND_MODES]) {
    let mut phi = [0.0; MAX_BEND_MODES];
    let mut dphi = [0.0; MAX_BEND_MODES];
    phi[0] = 1.0 + 40.0 * (x - x_p);
    dphi[0] = 40.0;
    (phi, dphi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film2d::{Film2dParams, Film2dSettings};

    fn solver() -> Film2dSolver {
        let p = Film2dParams {
            r_inner: 7e-3,
            r_outer: 8.4e-3,
            viscosity: 0.38,
            ..Default::default()
        };
        let s = Film2dSettings {
            n_r: 6,
            n_phi: 24,
            ..Default::default()
        };
        Film2dSolver::new(p, s).unwrap()
    }

    #[test]
    fn a_straight_mode_is_the_tilting_plates_film() -> Result<(), SolverError> {
        // phi(x) = 1 + 40 (x - x_p): no curvature, the residual is zero.
        let x_p = 0.02;
        let shapes = |x: f64| straight_mode(x_p, x);
        let mut bent = solver();
        bent.set_bend(&shapes, x_p, 1)?;
        let (h0, q, rate) = (25.4e-6, 3e-6, -2e-3);
        let s = bent.solve_bent(&BentState {
            h_0: h0,
            q: &[q],
            rate: &[rate],
            p_s: 2e5,
            p_c: 1.2e5,
        })?;
        let plate = solver().solve(&Pose {
            gap: h0 + q,
            tilt_x: 40.0 * q,
            gap_rate: rate,
            tilt_rate_x: 40.0 * rate,
            p_suction: 2e5,
            p_cylinder: 1.2e5,
            ..Default::default()
        })?;
        // Q_1 = F phi(x_p) + M_x phi'(x_p); the port's part is A_p (P_s - P_c).
        let expect = plate.force + 40.0 * plate.moment_x;
        let got = s.loads(&[rate])[0];
        assert!((got / expect - 1.0).abs() < 1e-10, "{got} {expect}");
        let (f, m) = s.force_and_moment(&[rate]);
        assert!((f / plate.force - 1.0).abs() < 1e-10);
        assert!((m / plate.moment_x - 1.0).abs() < 1e-9);
        Ok(())
    }
}
