//! The ODEs of the two moving phases of the stroke.
//!
//! * Film intact, `y = (z, v)`: `z' = v`,
//!   `m v' = F_film(h_0 + z, v, P_s, P_c(t)) - F_k(z) - F_0` with the sealed
//!   cylinder pressure of Eq. 18. The velocity column of the Jacobian is
//!   known exactly when the film model knows `dF/dhdot` (the full film:
//!   `-c(h)`, by linearity); the lift column is a finite difference.
//! * Film intact under a tilting valve, `y = (z, v, a_x, w_x, a_y, w_y)`:
//!   also `J w_x' = M_x - k_t a_x`, `J w_y' = M_y - k_t a_y`, the loads at
//!   the pose `h = h_0 + z + a_x x + a_y y`; the rate columns come from
//!   `-C` when the film knows it, the pose columns are differenced.
//! * Ruptured, `y = (z, v, P_c, M, Q)` with `Q = integral mdot dt`:
//!   `m v' = C_F A_p (P_s - P_c) - F_k(z) - F_0` and the filling model of
//!   docs/model.md, cylinder (the seated valve is an exact phase of its own).
//!
//! The spring stop and the throat's full opening are kinks of the right-hand
//! side; each step keeps the branch it started on ([`Branches`]) and the
//! kinks are events, so no step integrates across one.

use super::cylinder;
use super::simulation::Simulation;
use crate::stroke::integrator::OdeSystem;
use crate::SolverError;

/// Which branch of each kinked law a step uses (fixed from the step's
/// start; the kinks are events).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Branches {
    /// Above the spring stop `h_s`.
    pub above_stop: bool,
    /// Throat at the full port area (lift above `R_i/2`).
    pub full_throat: bool,
}

impl Branches {
    /// The branches at a state `(z, v, ...)` on or beside the kinks: at a
    /// kink itself the direction of motion decides.
    pub fn at(valve: &crate::stroke::valve::Valve, lift: f64, velocity: f64) -> Self {
        let side = |kink: f64| lift > kink || (lift == kink && velocity > 0.0);
        Self {
            above_stop: side(valve.stop_height),
            full_throat: side(cylinder::full_throat_lift(valve.port_radius)),
        }
    }
}

/// The valve on its intact film.
pub(crate) struct FilmSystem<'s, 'a> {
    pub sim: &'s mut Simulation<'a>,
    pub branches: Branches,
}

impl FilmSystem<'_, '_> {
    fn gap(&self, lift: f64) -> Result<f64, SolverError> {
        let gap = self.sim.initial_gap + lift;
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

impl FilmSystem<'_, '_> {
    /// The tilting valve's right-hand side.
    fn rhs_tilting(&mut self, t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SolverError> {
        self.gap(y[0])?;
        let s = &mut *self.sim;
        let pose = s.pose(t, y);
        let drop = s.valve.outer_radius() * pose.tilt_x.hypot(pose.tilt_y);
        if pose.gap <= drop {
            return Err(SolverError::Case(format!(
                "the valve's thin edge reached the seat at crank {:.4} deg (centre gap {:e} m, \
                 R_o |a| = {:e} m): the film holds the thin side down while the thick side opens, \
                 and the plate pivoting on its edge is not modelled; try film.cavitation = \"reynolds\" \
                 (the suction is bounded there), a smaller film.initial_tilt_rad or a larger \
                 valve.tilt_stiffness_n_m_rad",
                s.deg(t),
                pose.gap,
                drop
            )));
        }
        let l = match s.film.as_mut() {
            Some(m) => m.loads_at(t, &pose)?,
            None => Default::default(),
        };
        let f_k = s.valve.spring_force_branch(y[0], self.branches.above_stop);
        let (j, k_t) = (s.tilt.inertia, s.tilt.stiffness);
        out[0] = y[1];
        out[1] = (l.force.f_film - f_k - s.valve.preload) / s.valve.mass;
        out[2] = y[3];
        out[3] = (l.moment_x - k_t * y[2]) / j;
        out[4] = y[5];
        out[5] = (l.moment_y - k_t * y[4]) / j;
        Ok(())
    }

    /// The rate columns 1, 3, 5 of the tilting valve's Jacobian, from the
    /// film's `dQ/dqdot` when it knows it.
    fn jacobian_tilting(
        &mut self,
        t: f64,
        y: &[f64],
        jac: &mut [f64],
        known: &mut [bool],
    ) -> Result<(), SolverError> {
        self.gap(y[0])?;
        let s = &mut *self.sim;
        let pose = s.pose(t, y);
        let Some(d) = (match s.film.as_mut() {
            Some(m) => m.rate_jacobian(&pose)?,
            None => Some([[0.0; 3]; 3]),
        }) else {
            return Ok(());
        };
        let scale = [s.valve.mass, s.tilt.inertia, s.tilt.inertia];
        for (k, col) in [1, 3, 5].into_iter().enumerate() {
            for row in 0..6 {
                jac[row * 6 + col] = match row {
                    0 | 2 | 4 => f64::from(row + 1 == col),
                    _ => d[row / 2][k] / scale[row / 2],
                };
            }
            known[col] = true;
        }
        Ok(())
    }
}

impl OdeSystem for FilmSystem<'_, '_> {
    fn dim(&self) -> usize {
        if self.sim.tilting() {
            6
        } else {
            2
        }
    }

    fn rhs(&mut self, t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SolverError> {
        if y.len() == 6 {
            return self.rhs_tilting(t, y, out);
        }
        let gap = self.gap(y[0])?;
        let s = &mut *self.sim;
        let p_c = s.compressor.sealed_pressure(s.compressor.omega * t);
        let f = s.film.as_mut().map_or(Ok(0.0), |m| {
            m.force_at(t, gap, y[1], s.compressor.p_suction, p_c)
                .map(|f| f.f_film)
        })?;
        let f_k = s.valve.spring_force_branch(y[0], self.branches.above_stop);
        out[0] = y[1];
        out[1] = (f - f_k - s.valve.preload) / s.valve.mass;
        Ok(())
    }

    fn jacobian_columns(
        &mut self,
        t: f64,
        y: &[f64],
        _fy: &[f64],
        jac: &mut [f64],
        known: &mut [bool],
    ) -> Result<(), SolverError> {
        known.fill(false);
        if y.len() == 6 {
            return self.jacobian_tilting(t, y, jac, known);
        }
        let gap = self.gap(y[0])?;
        let s = &mut *self.sim;
        let p_c = s.compressor.sealed_pressure(s.compressor.omega * t);
        let rate = match s.film.as_mut() {
            Some(m) => m.rate_derivative(gap, y[1], s.compressor.p_suction, p_c)?,
            None => Some(0.0),
        };
        if let Some(d) = rate {
            jac[1] = 1.0;
            jac[3] = d / s.valve.mass;
            known[1] = true;
        }
        Ok(())
    }

    fn jacobian_depends_on_stage_time(&self) -> bool {
        self.sim.film.as_ref().is_some_and(|m| m.has_history())
    }
}

/// The valve after rupture, with the filling cylinder.
pub(crate) struct FreeSystem<'s, 'a> {
    pub sim: &'s Simulation<'a>,
    pub branches: Branches,
}

impl OdeSystem for FreeSystem<'_, '_> {
    fn dim(&self) -> usize {
        5
    }

    fn rhs(&mut self, t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SolverError> {
        let (c, v) = (&self.sim.compressor, &self.sim.valve);
        let th = c.omega * t;
        let (vol, vrate) = c.volume_and_rate(th);
        let (p, m) = (y[2], y[3]);
        let b = self.branches;
        let a = cylinder::throat_area_branch(v.port_radius, y[0], b.full_throat);
        let mdot = cylinder::mass_flow_through(c, v.discharge_coefficient, a, p, m, vol);
        let (dm, dp) = cylinder::filling_rates(c, mdot, p, m, vol, vrate);
        let f_k = v.spring_force_branch(y[0], b.above_stop);
        out[0] = y[1];
        out[1] = (v.ruptured_gas_force(c.p_suction, p) - f_k - v.preload) / v.mass;
        out[2] = dp;
        out[3] = dm;
        out[4] = mdot;
        Ok(())
    }
}
