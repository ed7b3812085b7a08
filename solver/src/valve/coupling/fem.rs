//! The axisymmetric finite-element film as the valve sees it
//! (`film.model = "fem"`): full, `reynolds` or `jfo`, with the full film's
//! force scaled exactly from one solve on a flat seat.

use super::{FilmForce, FilmForceModel, FilmGap, FilmLoads, History, Pose, Profile};
use crate::film::cavitation::{CavitatingFilm, CavitationModel};
use crate::film::jfo::JfoScheme;
use crate::film::qp::QpSettings;
use crate::{FilmParams, FilmSettings, FilmSolver, FilmState, SolverError};

/// The `jfo` film's last commit: its time and the force there (the film's
/// contents are in its [`CavitatingFilm`]).
#[derive(Debug, Clone, Copy)]
struct JfoCommit {
    t_commit: f64,
    force: FilmForce,
}

/// The finite-element film: full, `reynolds` (quasi-static complementarity)
/// or `jfo` (mass-conserving; its film fraction advances with the
/// integrator's accepted steps: trial states inside a step are implicit
/// Euler steps from the committed state, a rejected step leaves the
/// committed state alone, an accepted one commits it; docs/model.md, cavitation).
#[derive(Debug)]
pub struct FemFilm {
    full: FilmSolver,
    cavitating: Option<CavitatingFilm>,
    /// Some for `jfo`: the film state advances with the accepted steps.
    jfo: Option<JfoCommit>,
    /// The full film is affine in `hdot` at a given gap and pressures:
    /// `(gap, P_s, P_c) -> (F_g, F_s, c)` of the last solve, so that the
    /// integrator's Jacobian column in the velocity and the output at an
    /// accepted state cost no solve.
    cache: Option<([f64; 3], [f64; 3])>,
    /// Flat seat, full film: the discrete operator is exactly
    /// `K(h) = (h/h_ref)^3 K(h_ref)` and the loads do not depend on `h`, so
    /// the FEM forces at any gap follow from one solve at `h_ref`:
    /// `F_g` is linear in `P_s - P_c` and independent of `h`, `F_s` is
    /// linear in the meniscus jump `delta(h)`, and `c(h) = c_ref (h_ref/h)^3`.
    /// These are identities of the discrete system (they hold to round-off,
    /// see the tests), not the closed forms: the force keeps the mesh's
    /// discretisation error.
    flat: Option<FlatScaling>,
    /// The same scaling for a cavitating film on a flat seat with P1
    /// elements, for a squeezing `reynolds` valve and for the quasi-static
    /// solve of either model (a valve at rest on its film): with
    /// `dh/dt <= 0` and both rim pressures at or above `p_cav`, the full
    /// film's discrete pressure is at least the smaller rim pressure (the
    /// P1 stiffness is an M-matrix and the load is of one sign: a discrete
    /// minimum principle), so the full film is the complementarity solution
    /// and no QP is needed.
    squeeze: Option<FlatScaling>,
}

#[derive(Debug, Clone, Copy)]
struct FlatScaling {
    gap_ref: f64,
    /// F_g per Pa of P_s - P_c.
    gas_per_pa: f64,
    /// F_s per Pa of the rim jump delta(h) (0 without surface tension).
    surface_per_pa: f64,
    /// c at gap_ref.
    damping_ref: f64,
}

impl FemFilm {
    /// Builds the film; `cavitation` is `None` or `Reynolds`.
    pub fn new(
        params: FilmParams,
        settings: FilmSettings,
        cavitation: CavitationModel,
        p_cav: f64,
        qp: QpSettings,
    ) -> Result<Self, SolverError> {
        let cavitating = match cavitation {
            CavitationModel::None => None,
            CavitationModel::Reynolds | CavitationModel::Jfo => {
                Some(CavitatingFilm::new(params, settings, p_cav, qp)?)
            }
        };
        let jfo = (cavitation == CavitationModel::Jfo).then_some(JfoCommit {
            t_commit: 0.0,
            force: FilmForce::default(),
        });
        let mut full = FilmSolver::new(params, settings)?;
        let squeeze_shortcut = cavitation != CavitationModel::None
            && settings.order == crate::ElementOrder::Linear
            && params.seat.is_flat();
        let flat = match (cavitating.is_none() || squeeze_shortcut) && params.seat.is_flat() {
            true => Some(FlatScaling::of(&mut full, &params)?),
            false => None,
        };
        let (flat, squeeze) = match cavitating.is_none() {
            true => (flat, None),
            false => (None, flat.filter(|_| squeeze_shortcut)),
        };
        Ok(Self {
            full,
            cavitating,
            jfo,
            cache: None,
            flat,
            squeeze,
        })
    }

    /// The `jfo` film's time scheme (default BDF2; no effect on other
    /// films).
    pub fn with_jfo_scheme(mut self, scheme: JfoScheme) -> Self {
        if self.jfo.is_some() {
            self.cavitating = self.cavitating.map(|c| c.with_scheme(scheme));
        }
        self
    }

    /// The squeezing valve's full-film scaling when it applies at `pose`:
    /// a `reynolds` film (a `jfo` film squeezed has a history), `dh/dt <= 0`,
    /// both rim pressures at or above `p_cav`.
    fn squeeze_scaling(&self, pose: &Pose) -> Option<FlatScaling> {
        if self.jfo.is_some() {
            return None;
        }
        self.full_film_holds(pose.gap, pose.gap_rate, pose.p_suction, pose.p_cylinder)
    }

    /// The full-film scaling when the quasi-static complementarity solution
    /// is the full film: a flat P1 film, `dh/dt <= 0` and both rim
    /// pressures at or above `p_cav` (the discrete minimum principle).
    fn full_film_holds(&self, gap: f64, gap_rate: f64, p_s: f64, p_c: f64) -> Option<FlatScaling> {
        let (fl, c) = (self.squeeze?, self.cavitating.as_ref()?);
        let p = self.full.params();
        let inner = match p.inner_meniscus {
            true => p.meniscus_jump(gap),
            false => 0.0,
        };
        let rims = [p_s + inner, p_c + p.meniscus_jump(gap)];
        (gap_rate <= 0.0 && rims.iter().all(|r| *r >= c.p_cav())).then_some(fl)
    }

    /// The full film's force by the flat seat's scaling.
    fn flat_force(
        &self,
        fl: FlatScaling,
        gap: f64,
        gap_rate: f64,
        p_s: f64,
        p_c: f64,
    ) -> Result<FilmForce, SolverError> {
        crate::error::check("film gap h (m)", gap, "finite and > 0", |v| v > 0.0)?;
        crate::error::check("gap rate hdot (m/s)", gap_rate, "finite", |_| true)?;
        let f_gas = fl.gas_per_pa * (p_s - p_c);
        let f_surface = fl.surface_per_pa * self.full.params().meniscus_jump(gap);
        let f_viscous = -fl.damping_ref * (fl.gap_ref / gap).powi(3) * gap_rate;
        Ok(FilmForce::full(f_gas, f_surface, f_viscous))
    }
}

impl FlatScaling {
    /// The scaling from one solve at the reference gap.
    fn of(full: &mut FilmSolver, params: &FilmParams) -> Result<Self, SolverError> {
        let gap_ref = 25.4e-6;
        let dp = 1e5;
        let s = full.solve(&FilmState {
            gap: gap_ref,
            gap_rate: 0.0,
            p_suction: 2.0 * dp,
            p_cylinder: dp,
        })?;
        let delta = params.meniscus_jump(gap_ref);
        Ok(Self {
            gap_ref,
            gas_per_pa: s.f_gas / dp,
            surface_per_pa: if delta != 0.0 {
                s.f_surface / delta
            } else {
                0.0
            },
            damping_ref: s.damping,
        })
    }
}

impl FilmForceModel for FemFilm {
    fn force(
        &mut self,
        gap: f64,
        gap_rate: f64,
        p_s: f64,
        p_c: f64,
    ) -> Result<FilmForce, SolverError> {
        let state = FilmState::new(gap, gap_rate, p_s, p_c);
        // Without a time (the valve resting on its film, hdot = 0): the
        // quasi-static complementarity solution, for jfo too (a film at rest
        // is full and its first jfo step is this solution).
        if let Some(fl) = self.full_film_holds(gap, gap_rate, p_s, p_c) {
            // Exact, not an approximation: the QP's solution is the full film.
            return self.flat_force(fl, gap, gap_rate, p_s, p_c);
        }
        if let Some(c) = self.cavitating.as_mut() {
            return Ok(cavitating_force(&c.solve_reynolds(&state)?));
        }
        if let Some(fl) = self.flat {
            return self.flat_force(fl, gap, gap_rate, p_s, p_c);
        }
        let key = [gap, p_s, p_c];
        let [f_gas, f_surface, c] = match self.cache {
            Some((k, v)) if k == key => v,
            _ => {
                let s = self.full.solve(&FilmState {
                    gap_rate: 0.0,
                    ..state
                })?;
                let v = [s.f_gas, s.f_surface, s.damping];
                self.cache = Some((key, v));
                v
            }
        };
        crate::error::check("gap rate hdot (m/s)", gap_rate, "finite", |_| true)?;
        let f_viscous = -c * gap_rate;
        Ok(FilmForce::full(f_gas, f_surface, f_viscous))
    }

    fn damping(&mut self, gap: f64) -> Result<f64, SolverError> {
        if let Some(fl) = self.flat {
            return Ok(fl.damping_ref * (fl.gap_ref / gap).powi(3));
        }
        if let Some((k, v)) = self.cache {
            if k[0] == gap {
                return Ok(v[2]); // c does not depend on the pressures
            }
        }
        let state = FilmState {
            gap,
            gap_rate: 0.0,
            p_suction: 1e5,
            p_cylinder: 1e5,
        };
        Ok(self.full.solve(&state)?.damping)
    }

    fn profile(
        &mut self,
        gap: f64,
        gap_rate: f64,
        p_s: f64,
        p_c: f64,
    ) -> Result<Option<Profile>, SolverError> {
        let state = FilmState::new(gap, gap_rate, p_s, p_c);
        if let Some(c) = self.cavitating.as_mut() {
            let s = c.solve_reynolds(&state)?;
            return Ok(Some(Profile {
                radii: c.film().radii().to_vec(),
                pressure: s.pressure,
                theta: s.theta,
                phi: Vec::new(),
            }));
        }
        let s = self.full.solve(&state)?;
        let n = s.pressure.len();
        Ok(Some(Profile {
            radii: self.full.radii().to_vec(),
            pressure: s.pressure,
            theta: vec![1.0; n],
            phi: Vec::new(),
        }))
    }

    fn name(&self) -> &'static str {
        "fem"
    }

    fn rate_derivative(
        &mut self,
        gap: f64,
        _gap_rate: f64,
        _p_s: f64,
        _p_c: f64,
    ) -> Result<Option<f64>, SolverError> {
        match (&self.cavitating, &self.jfo) {
            // jfo sees the change of the lumped volumes over its step, not
            // the rate: the force does not depend on hdot at all.
            (Some(_), Some(_)) => Ok(Some(0.0)),
            (Some(_), None) => Ok(None),
            (None, _) => Ok(Some(-self.damping(gap)?)),
        }
    }

    fn has_history(&self) -> bool {
        self.jfo.is_some()
    }

    fn force_at(
        &mut self,
        t: f64,
        gap: f64,
        gap_rate: f64,
        p_s: f64,
        p_c: f64,
    ) -> Result<FilmForce, SolverError> {
        let (Some(h), Some(c)) = (self.jfo, self.cavitating.as_mut()) else {
            return self.force(gap, gap_rate, p_s, p_c);
        };
        let dt = t - h.t_commit;
        if dt <= 0.0 {
            return Ok(h.force);
        }
        let s = c.step_jfo(&FilmState::new(gap, gap_rate, p_s, p_c), dt)?;
        Ok(cavitating_force(s))
    }

    fn history(
        &mut self,
        t: f64,
        at: FilmGap,
        op: History,
    ) -> Result<Option<(f64, u8)>, SolverError> {
        let FilmGap::Pose(pose) = at else {
            return Err(SolverError::Case(
                "the axisymmetric film does not bend under a reed".into(),
            ));
        };
        let state = FilmState::new(pose.gap, 0.0, pose.p_suction, pose.p_cylinder);
        let (Some(h), Some(c)) = (self.jfo.as_mut(), self.cavitating.as_mut()) else {
            return Ok(None);
        };
        let dt = t - h.t_commit;
        match op {
            History::Reset => {
                c.reset_full_film(pose.gap)?;
                h.force = cavitating_force(&c.solve_reynolds(&state)?);
                h.t_commit = t;
            }
            // The step the commit at the same state takes (the film caches it).
            History::StepError if dt > 0.0 => return c.step_error(&state, dt),
            History::Commit if dt > 0.0 => {
                h.force = cavitating_force(c.step_jfo(&state, dt)?);
                c.commit();
                h.t_commit = t;
            }
            History::StepError | History::Commit => {}
        }
        Ok(None)
    }

    fn squeeze_loads_at(&mut self, t: f64, pose: &Pose) -> Result<FilmLoads, SolverError> {
        match self.squeeze_scaling(pose) {
            Some(fl) => Ok(FilmLoads {
                force: self.flat_force(
                    fl,
                    pose.gap,
                    pose.gap_rate,
                    pose.p_suction,
                    pose.p_cylinder,
                )?,
                ..Default::default()
            }),
            None => self.loads_at(t, pose),
        }
    }

    fn squeeze_rate_jacobian(&mut self, pose: &Pose) -> Result<Option<[[f64; 3]; 3]>, SolverError> {
        match self.squeeze_scaling(pose) {
            Some(fl) => {
                let c = fl.damping_ref * (fl.gap_ref / pose.gap).powi(3);
                Ok(Some([[-c, 0.0, 0.0], [0.0; 3], [0.0; 3]]))
            }
            None => self.rate_jacobian(pose),
        }
    }
}

fn cavitating_force(s: &crate::CavitationSolution) -> FilmForce {
    let n = s.pressure.len().saturating_sub(2).max(1);
    FilmForce {
        f_gas: s.f_film,
        f_surface: 0.0,
        f_viscous: 0.0,
        f_film: s.f_film,
        cavity_fraction: s.cavitated_nodes as f64 / n as f64,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_scaling_equals_a_fresh_solve_to_round_off() {
        let params = FilmParams::new(7e-3, 8.4e-3, 0.38)
            .meniscus(0.03, 20.0)
            .inner_meniscus(true);
        let settings = FilmSettings::default().elements(150);
        let mut fem = FemFilm::new(
            params,
            settings,
            CavitationModel::None,
            3e4,
            QpSettings::default(),
        )
        .unwrap();
        assert!(fem.flat.is_some());
        let mut direct = FilmSolver::new(params, settings).unwrap();
        for (gap, rate, ps, pc) in [
            (25.4e-6, 1e-3, 2e5, 1.7e5),
            (3e-5, -0.2, 2e5, 4e5),
            (1.3e-3, 3.0, 1e5, 2e4),
        ] {
            let a = fem.force(gap, rate, ps, pc).unwrap();
            let b = direct
                .solve(&FilmState {
                    gap,
                    gap_rate: rate,
                    p_suction: ps,
                    p_cylinder: pc,
                })
                .unwrap();
            for (x, y) in [
                (a.f_gas, b.f_gas),
                (a.f_surface, b.f_surface),
                (a.f_viscous, b.f_viscous),
            ] {
                assert!((x - y).abs() <= 1e-12 * y.abs(), "{x} vs {y}");
            }
            assert!((fem.damping(gap).unwrap() / b.damping - 1.0).abs() < 1e-12);
        }
    }
}
