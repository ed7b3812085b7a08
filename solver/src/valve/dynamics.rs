//! The valve's equations of motion in its moving phases, its known
//! Jacobian columns, and its columns of an output row.
//!
//! * Film: `m z'' = F_film(h_0 + z, z', P_port, P_back) - F_k(z) - F_0`
//!   (docs/model.md, valve dynamics); on a tilting film also
//!   `J a'' = M - k_t a` for each slope, with the loads at the pose
//!   `h = h_0 + z + a_x x + a_y y` (docs/model.md, the 2-D film, coupled).
//! * Pivoting on the thin edge: the same loads with the contact force
//!   that holds `h_v - R_o |a| = h_r` ([`super::contact`]).
//! * Free: `m z'' = C_F A_p (P_port - P_back) - F_k(z) - F_0`.
//!
//! The spring law is the branch the step started on (the stop is an event).

use super::{coords, Body, Phase, Valve};
use crate::cylinder::{plenum_flow, throat_area, CylinderGas};
use crate::SolverError;

/// A valve's columns of an output row.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ValveRow {
    pub lift: f64,
    pub velocity: f64,
    pub film_gap: f64,
    /// The film's split while it is intact (with cavitation the whole
    /// film force is in `f_gas`); after rupture `f_gas` is the gas force
    /// `C_F A_p (P_port - P_back)`, N.
    pub f_gas: f64,
    pub f_surface: f64,
    pub f_viscous: f64,
    pub f_spring: f64,
    /// Flow into the cylinder through the valve, kg/s.
    pub mdot: f64,
    pub film_intact: bool,
    pub cavity_fraction: f64,
    /// Tilt slopes a_x, a_y, rad (0 unless the film tilts), and their rates, rad/s.
    pub tilt_x: f64,
    pub tilt_y: f64,
    pub tilt_rate_x: f64,
    pub tilt_rate_y: f64,
    /// The seat's force on a plate pivoting on its thin edge, N (0 off
    /// the edge).
    pub contact_force: f64,
    /// A reed's tip deflection `w(L)`, m, and its modal coordinates `q_n`,
    /// m (0 for a plate; a reed's slope `w'(x_p)` and its rate are in
    /// `tilt_x`, `tilt_rate_x`).
    pub tip: f64,
    pub modes: [f64; crate::valve::reed::MAX_MODES],
}

impl ValveRow {
    /// The numeric columns before `film_intact`, in the order of the
    /// output tables: lift, velocity, film gap, the three film forces, the
    /// spring force, the flow.
    pub fn motion_and_forces(&self) -> [f64; 8] {
        [
            self.lift,
            self.velocity,
            self.film_gap,
            self.f_gas,
            self.f_surface,
            self.f_viscous,
            self.f_spring,
            self.mdot,
        ]
    }
}

impl Valve<'_> {
    /// The rates of the valve's slice `y` of the state at time `t` with
    /// the cylinder at `p_c`, into `out` (the same length); `above_stop`
    /// picks the spring's branch.
    #[allow(clippy::too_many_arguments)] // the state, the cylinder and the branch
    pub(crate) fn rates(
        &mut self,
        t: f64,
        crank_deg: f64,
        y: &[f64],
        p_c: f64,
        above_stop: bool,
        out: &mut [f64],
    ) -> Result<(), SolverError> {
        if let Body::Reed(_) = self.body {
            return self
                .reed_rates(t, crank_deg, y, p_c, above_stop, out)
                .map(|_| ());
        }
        let d = self.data;
        let f_k = d.spring_force_branch(y[0], above_stop);
        out[0] = y[1];
        match self.phase {
            Phase::Film if self.contact.is_some() => {
                let mut q = coords(y);
                self.settle(&mut q);
                self.gap(q[0])?;
                let p = self.held(t, &q, p_c, above_stop)?;
                out.copy_from_slice(&[q[1], p.lift, q[3], p.tilt[0], q[5], p.tilt[1]]);
            }
            Phase::Film => {
                self.gap(y[0])?;
                let pose = self.pose(y, p_c);
                if y.len() == 6 {
                    self.check_edge(crank_deg, &pose)?;
                }
                let l = self.film_loads(t, &pose)?;
                out[1] = (l.force.f_film - f_k - d.preload) / d.mass;
                if y.len() == 6 {
                    let (j, k_t) = (self.tilt.inertia, self.tilt.stiffness);
                    out[2] = y[3];
                    out[3] = (l.moment_x - k_t * y[2]) / j;
                    out[4] = y[5];
                    out[5] = (l.moment_y - k_t * y[4]) / j;
                }
            }
            _ => {
                let (port, back) = self.pressures(p_c);
                out[1] = (d.ruptured_gas_force(port, back) - f_k - d.preload) / d.mass;
            }
        }
        Ok(())
    }

    /// A reed's rates: its modes under the port's load, the film's on the
    /// level approximation at the port's lift (film phase) or the gas
    /// force `C_F A_p (P_port - P_back)` (free), docs/model.md, the reed
    /// valve; pivoting on a land end, with the contact force that holds
    /// it there, which is returned (N; 0 off the seat).
    #[allow(clippy::too_many_arguments)] // as `rates`
    pub(super) fn reed_rates(
        &mut self,
        t: f64,
        crank_deg: f64,
        y: &[f64],
        p_c: f64,
        above_stop: bool,
        out: &mut [f64],
    ) -> Result<f64, SolverError> {
        let edge = match self.contact {
            Some(super::contact::Contact::Edge { end, .. }) if self.phase == Phase::Film => {
                self.land_end(end)
            }
            _ => None,
        };
        let Some(edge) = edge else {
            self.free_reed_rates(t, crank_deg, y, p_c, above_stop, out)?;
            return Ok(0.0);
        };
        let mut q = coords(y);
        edge.constrain(&mut q);
        self.free_reed_rates(t, crank_deg, &q[..y.len()], p_c, above_stop, out)?;
        Ok(edge.pivot(out))
    }

    /// A reed's rates off the seat ([`Self::reed_rates`]).
    #[allow(clippy::too_many_arguments)] // as `rates`
    fn free_reed_rates(
        &mut self,
        t: f64,
        crank_deg: f64,
        y: &[f64],
        p_c: f64,
        above_stop: bool,
        out: &mut [f64],
    ) -> Result<(), SolverError> {
        if self.phase == Phase::Film && self.bent() {
            self.gap(self.port(y).0)?;
            let Some(s) = self.bent_loads(Some(t), y, p_c)? else {
                return Ok(());
            };
            if let Body::Reed(r) = &self.body {
                r.check(y)?;
                let rates: Vec<f64> = (0..r.modes()).map(|k| y[2 * k + 1]).collect();
                r.rates_under(y, &s.loads(&rates), above_stop, out);
            }
            return Ok(());
        }
        let (force, moment) = match self.phase {
            Phase::Film => {
                let (lift, _) = self.port(y);
                self.gap(lift)?;
                let pose = self.pose(y, p_c);
                if self.film_tilts() {
                    self.check_edge(crank_deg, &pose)?;
                }
                let l = self.film_loads(t, &pose)?;
                (l.force.f_film, l.moment_x)
            }
            _ => {
                let (port, back) = self.pressures(p_c);
                (self.data.ruptured_gas_force(port, back), 0.0)
            }
        };
        if let Body::Reed(r) = &self.body {
            r.check(y)?;
            match self.phase {
                // After rupture the gas over the port (spread over it under
                // a bent reed).
                Phase::Free | Phase::Seated => {
                    r.rates_under(y, &r.gas_loads(force), above_stop, out)
                }
                _ => r.rates(y, force, moment, above_stop, out),
            }
        }
        Ok(())
    }

    /// A trial state of a tilted plate must keep its thin edge off the
    /// seat (the edge event stops an accepted step at the contact gap; a
    /// trial step that overshoots it is retaken shorter).
    fn check_edge(&self, crank_deg: f64, pose: &crate::film2d::Pose) -> Result<(), SolverError> {
        let drop = self.data.outer_radius() * pose.tilt_x.hypot(pose.tilt_y);
        if pose.gap > drop {
            return Ok(());
        }
        Err(SolverError::Case(format!(
            "a trial state puts the valve's thin edge through the seat at crank {crank_deg:.4} deg \
             (centre gap {:e} m, R_o |a| = {:e} m); tighten run.rtol or lower run.max_step_deg",
            pose.gap, drop
        )))
    }

    /// The Jacobian columns of the valve's rates (the velocity, and the
    /// tilt rates on a tilting film) in the film phase, from the film's
    /// `dQ/dqdot` when it knows it; `jac` is the `n x n` row-major
    /// Jacobian of the whole state, the valve's slice starts at `off`.
    #[allow(clippy::too_many_arguments)] // the slice, its place and the matrix
    pub(crate) fn rate_columns(
        &mut self,
        y: &[f64],
        p_c: f64,
        off: usize,
        n: usize,
        jac: &mut [f64],
        known: &mut [bool],
    ) -> Result<(), SolverError> {
        // A held plate's rates go through its constraint: its columns are
        // left to differences.
        if self.phase != Phase::Film || self.contact.is_some() {
            return Ok(());
        }
        self.gap(self.port(y).0)?;
        if self.bent() {
            // A step of a film with a history sees the volumes at the
            // shape, not the rates; a cavitating film is not affine in the
            // rates: its columns are left to differences.
            let damping = match self.film_history() {
                true => Some([[0.0; crate::film2d::MAX_BEND_MODES]; crate::film2d::MAX_BEND_MODES]),
                false => self
                    .bent_loads(None, y, p_c)?
                    .filter(|s| s.affine)
                    .map(|s| s.damping),
            };
            if let (Some(c), Body::Reed(r)) = (damping, &self.body) {
                r.modal_rate_columns(&c, off, n, jac, known);
            }
            return Ok(());
        }
        let pose = self.pose(y, p_c);
        let squeezing = self.squeezing();
        let Some(dq) = (match self.film.as_mut() {
            Some(m) if squeezing => m.squeeze_rate_jacobian(&pose)?,
            Some(m) => m.rate_jacobian(&pose)?,
            None => Some([[0.0; 3]; 3]),
        }) else {
            return Ok(());
        };
        if let Body::Reed(r) = &self.body {
            r.rate_columns(&dq, off, n, jac, known);
            return Ok(());
        }
        let dim = y.len();
        let scale = [self.data.mass, self.tilt.inertia, self.tilt.inertia];
        for (k, col) in [1, 3, 5].into_iter().take(dim / 2).enumerate() {
            let c = off + col;
            for row in 0..n {
                jac[row * n + c] = 0.0;
            }
            for row in 0..dim {
                jac[(off + row) * n + c] = match row {
                    0 | 2 | 4 => f64::from(row + 1 == col),
                    _ => dq[row / 2][k] / scale[row / 2],
                };
            }
            known[c] = true;
        }
        Ok(())
    }

    /// Whether the film carries a history (jfo) while the valve moves on it.
    pub(crate) fn film_history(&self) -> bool {
        self.phase == Phase::Film && self.film.as_ref().is_some_and(|f| f.has_history())
    }

    /// The valve's row at time `t`, coordinates `q`, with the cylinder's
    /// gas `g`.
    pub(crate) fn row(
        &mut self,
        t: f64,
        q: &[f64],
        g: &CylinderGas,
    ) -> Result<ValveRow, SolverError> {
        let p_c = g.p;
        let d = self.data;
        let (z, velocity) = self.port(q);
        let mut r = ValveRow {
            lift: z,
            velocity,
            film_gap: self.initial_gap + z,
            f_spring: self.spring_force(q),
            film_intact: self.phase.film_intact(),
            ..Default::default()
        };
        if let Body::Reed(b) = &self.body {
            (r.tilt_x, r.tilt_rate_x) = b.slope(q);
            r.tip = b.tip(q).0;
            for k in 0..b.modes() {
                r.modes[k] = q[2 * k];
            }
        }
        if self.phase.film_intact() {
            let pose = self.pose(q, p_c);
            if let Body::Plate = self.body {
                (r.tilt_x, r.tilt_y) = (pose.tilt_x, pose.tilt_y);
                (r.tilt_rate_x, r.tilt_rate_y) = (pose.tilt_rate_x, pose.tilt_rate_y);
            }
            if self.pivoting() {
                let q = super::coords(q);
                let above = self.above_stop(&q);
                r.contact_force = self.contact_force(t, &q, p_c, above)?;
            }
            if self.bent() {
                if let Some(s) = self.bent_loads(Some(t), q, p_c)? {
                    let n = self.reed().map_or(0, |r| r.modes());
                    let rates: Vec<f64> = (0..n).map(|k| q[2 * k + 1]).collect();
                    r.f_gas = s.force_and_moment(&rates).0;
                    r.cavity_fraction = s.cavity_fraction;
                }
            } else if self.film.is_some() {
                let ff = self.film_loads(t, &pose)?.force;
                r.f_gas = ff.f_gas;
                r.f_surface = ff.f_surface;
                r.f_viscous = ff.f_viscous;
                r.cavity_fraction = ff.cavity_fraction;
            }
        } else {
            let (port, back) = self.pressures(p_c);
            r.f_gas = d.ruptured_gas_force(port, back);
            r.mdot = self.flow_at(self.throat_lift(q), g);
        }
        Ok(r)
    }

    /// The flow into the cylinder through the valve at lift `z` (0 while
    /// sealed), kg/s.
    pub(crate) fn flow_at(&self, z: f64, g: &CylinderGas) -> f64 {
        if self.phase != Phase::Free {
            return 0.0;
        }
        let d = self.data;
        plenum_flow(
            &self.plenum,
            d.discharge_coefficient,
            d.orifice_smoothing,
            throat_area(d.port_radius, z),
            g,
        )
    }
}
