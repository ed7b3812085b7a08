//! The 2-D film as the valve sees it (`film.model = "fem2d"`, docs/model.md,
//! the 2-D film): the loads `Q = (F, M_x, M_y)` on a valve that lifts and
//! tilts, from [`Film2dSolver`].
//!
//! The full film is affine in the rates at a given pose:
//! `Q(qdot) = Q_0(h_v, a_x, a_y, P_s, P_c) - C qdot` with `qdot = (hdot_v,
//! adot_x, adot_y)`. One factorisation per pose gives `Q_0` and `C`; they
//! are kept for the last pose, so the integrator's Jacobian columns in the
//! rates and the output rows at an accepted state cost no new solve. The
//! `reynolds` film is not affine in the rates: every load is a QP solve,
//! warm-started from the last active set. The mass-conserving `jfo` film
//! ([`Jfo2dFilm`]) has a history: the loads of a trial state are a step
//! from the last committed time, and its step error joins the
//! integrator's; the rupture criterion still reads the full film's lift
//! damping.

use crate::film::jfo::JfoScheme;
use crate::film::qp::QpMethod;
use crate::film2d::{
    BentSolution, BentState, Film2dParams, Film2dSettings, Film2dSolver, FilmGap, Jfo2dFilm,
    Jfo2dSolution, Shapes, MAX_BEND_MODES,
};
use crate::valve::coupling::{FilmForce, FilmForceModel, FilmLoads, History, Pose, Profile};
use crate::SolverError;

/// The full film at the last pose: `Q_0` and `C`.
#[derive(Debug, Clone, Copy)]
struct PoseCache {
    /// `(h_v, a_x, a_y, P_s, P_c)`.
    key: [f64; 5],
    static_loads: [f64; 3],
    damping: [[f64; 3]; 3],
}

/// The `reynolds` cavitation of the 2-D film.
#[derive(Debug, Clone)]
struct Cavitation2d {
    p_cav: f64,
    method: QpMethod,
    /// The active set of the last solve (its warm start).
    active: Vec<bool>,
}

/// The cavitation of a 2-D film.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cavitation2dModel {
    /// The full film.
    None,
    /// `reynolds` at `p_cav` (Pa), the QP by `method`.
    Reynolds { p_cav: f64, method: QpMethod },
    /// The mass-conserving `jfo` film at `p_cav` (Pa), advanced by `scheme`.
    Jfo {
        p_cav: f64,
        method: QpMethod,
        scheme: JfoScheme,
    },
}

/// The `jfo` film of the 2-D film and its last commit.
#[derive(Debug)]
struct Jfo2d {
    film: Jfo2dFilm,
    t_commit: f64,
    /// The solution at the last commit (or at the reset).
    committed: Jfo2dSolution,
}

/// The 2-D finite-element film: full, `reynolds` or `jfo`.
#[derive(Debug)]
pub struct Fem2dFilm {
    solver: Film2dSolver,
    cavitation: Option<Cavitation2d>,
    jfo: Option<Jfo2d>,
    cache: Option<PoseCache>,
    /// A bent reed's last shape (`h_0`, `P_s`, `P_c`, then its modal
    /// coordinates) and the film there: the loads are affine in the modal
    /// rates, so the integrator's stages at one shape cost one solve.
    bent_cache: Option<(Vec<f64>, BentSolution)>,
}

/// The loads of a cavitating solution: the force all in `f_gas` (not
/// separable once the film cavitates), the moments and the cavitated area.
fn cavitating_loads(force: f64, moment_x: f64, moment_y: f64, area: f64) -> FilmLoads {
    FilmLoads {
        force: FilmForce {
            f_gas: force,
            f_film: force,
            cavity_fraction: area,
            ..Default::default()
        },
        moment_x,
        moment_y,
    }
}

/// The loads of a `jfo` solution.
fn jfo_loads(s: &Jfo2dSolution) -> FilmLoads {
    cavitating_loads(s.force, s.moment_x, s.moment_y, s.cavitated_area_fraction)
}

/// The loads on a bent reed of a `jfo` solution (not affine in the rates:
/// a step sees the volumes; its pressure field is the committed film's).
fn jfo_bent(s: &Jfo2dSolution) -> BentSolution {
    BentSolution {
        statics: s.modal,
        damping: [[0.0; MAX_BEND_MODES]; MAX_BEND_MODES],
        force: s.force,
        moment_x: s.moment_x,
        force_rate: [0.0; MAX_BEND_MODES],
        moment_rate: [0.0; MAX_BEND_MODES],
        pressure: Vec::new(),
        p_min: s.p_min,
        affine: false,
        cavity_fraction: s.cavitated_area_fraction,
    }
}

/// A cavitating profile's film fraction: 0 on the cavity (the pressure at
/// `p_cav`, within the QP's 1e-9 of the pressure range), 1 in the film.
fn cavity_theta(pressure: &[f64], p_cav: f64) -> Vec<f64> {
    let top = pressure.iter().fold(p_cav, |m, p| m.max(*p));
    let floor = p_cav + 1e-9 * (top - p_cav);
    pressure
        .iter()
        .map(|p| if *p <= floor { 0.0 } else { 1.0 })
        .collect()
}

fn key(pose: &Pose) -> [f64; 5] {
    [
        pose.gap,
        pose.tilt_x,
        pose.tilt_y,
        pose.p_suction,
        pose.p_cylinder,
    ]
}

impl Jfo2d {
    /// The film at time `t` under `at`: a step from the last commit (the
    /// committed film at it).
    fn at(&mut self, t: f64, at: FilmGap) -> Result<&Jfo2dSolution, SolverError> {
        let dt = t - self.t_commit;
        if dt <= 0.0 {
            return Ok(&self.committed);
        }
        self.film.step(at, dt)
    }
}

impl Fem2dFilm {
    /// The film with `cavitation` on `settings`' mesh.
    pub fn new(
        params: Film2dParams,
        settings: Film2dSettings,
        cavitation: Cavitation2dModel,
    ) -> Result<Self, SolverError> {
        let solver = Film2dSolver::new(params, settings)?;
        let (mut reynolds, mut jfo) = (None, None);
        match cavitation {
            Cavitation2dModel::None => {}
            Cavitation2dModel::Reynolds { p_cav, method } => {
                reynolds = Some(Cavitation2d {
                    p_cav,
                    method,
                    active: vec![false; solver.unknowns()],
                })
            }
            Cavitation2dModel::Jfo {
                p_cav,
                method,
                scheme,
            } => {
                jfo = Some(Jfo2d {
                    film: Jfo2dFilm::new(params, settings, p_cav, method, scheme)?,
                    t_commit: 0.0,
                    committed: Jfo2dSolution::default(),
                })
            }
        }
        Ok(Self {
            solver,
            cavitation: reynolds,
            jfo,
            cache: None,
            bent_cache: None,
        })
    }

    /// The solver (mesh, unknowns).
    pub fn solver(&self) -> &Film2dSolver {
        &self.solver
    }

    /// `Q_0` and `C` of the full film at the pose (rates ignored).
    fn full_film(&mut self, pose: &Pose) -> Result<PoseCache, SolverError> {
        let k = key(pose);
        if let Some(c) = self.cache.filter(|c| c.key == k) {
            return Ok(c);
        }
        let s = self.solver.solve(&Pose {
            gap_rate: 0.0,
            tilt_rate_x: 0.0,
            tilt_rate_y: 0.0,
            ..*pose
        })?;
        let c = PoseCache {
            key: k,
            static_loads: [s.force, s.moment_x, s.moment_y],
            damping: s.damping,
        };
        self.cache = Some(c);
        Ok(c)
    }

    /// A profile of every node of the mesh, ring by ring: its radius and
    /// angle, the pressure and the film fraction given.
    fn nodal_profile(&self, pressure: Vec<f64>, theta: Vec<f64>) -> Profile {
        let mesh = self.solver.mesh();
        let (radii, phi) = (0..mesh.nodes()).map(|m| mesh.position(m)).unzip();
        Profile {
            radii,
            pressure,
            theta,
            phi,
        }
    }

    fn level(gap: f64, gap_rate: f64, p_s: f64, p_c: f64) -> Pose {
        Pose {
            gap,
            gap_rate,
            p_suction: p_s,
            p_cylinder: p_c,
            ..Default::default()
        }
    }
}

impl FilmForceModel for Fem2dFilm {
    fn force(
        &mut self,
        gap: f64,
        gap_rate: f64,
        p_s: f64,
        p_c: f64,
    ) -> Result<FilmForce, SolverError> {
        Ok(self.loads(&Self::level(gap, gap_rate, p_s, p_c))?.force)
    }

    fn damping(&mut self, gap: f64) -> Result<f64, SolverError> {
        self.lift_damping(&Self::level(gap, 0.0, 1e5, 1e5))
    }

    fn profile(
        &mut self,
        gap: f64,
        gap_rate: f64,
        p_s: f64,
        p_c: f64,
    ) -> Result<Option<Profile>, SolverError> {
        self.profile_at(&Self::level(gap, gap_rate, p_s, p_c))
    }

    fn name(&self) -> &'static str {
        "fem2d"
    }

    fn rate_derivative(
        &mut self,
        gap: f64,
        gap_rate: f64,
        p_s: f64,
        p_c: f64,
    ) -> Result<Option<f64>, SolverError> {
        let j = self.rate_jacobian(&Self::level(gap, gap_rate, p_s, p_c))?;
        Ok(j.map(|j| j[0][0]))
    }

    fn tilts(&self) -> bool {
        true
    }

    /// Without a history the loads do not depend on the time; `jfo`: a
    /// step from the last commit to `t` (the committed loads at it).
    fn loads_at(&mut self, t: f64, pose: &Pose) -> Result<FilmLoads, SolverError> {
        match self.jfo.as_mut() {
            Some(j) => Ok(jfo_loads(j.at(t, pose.into())?)),
            None => self.loads(pose),
        }
    }

    fn has_history(&self) -> bool {
        self.jfo.is_some()
    }

    fn history(
        &mut self,
        t: f64,
        at: FilmGap,
        op: History,
    ) -> Result<Option<(f64, u8)>, SolverError> {
        let Some(j) = self.jfo.as_mut() else {
            return Ok(None);
        };
        let dt = t - j.t_commit;
        match op {
            History::Reset => {
                j.film.reset_full_film(at)?;
                j.committed = j.film.solve_quasi_static(at)?;
                j.t_commit = t;
            }
            // The step the commit at the same state takes (the film caches it).
            History::StepError if dt > 0.0 => return j.film.step_error(at, dt),
            History::StepError => {}
            History::Commit if dt > 0.0 => {
                j.committed = j.film.step(at, dt)?.clone();
                j.film.commit();
                j.t_commit = t;
            }
            History::Commit => {}
        }
        Ok(None)
    }

    /// Full film: `Q_0 - C qdot`, with `f_gas` the static force `F_0` (gas
    /// and meniscus together) and `f_viscous = -(C qdot)_F`. `reynolds`:
    /// the QP's loads, all in `f_gas`, and the cavitated area fraction;
    /// `jfo` without a time: the quasi-static film at the pose.
    fn loads(&mut self, pose: &Pose) -> Result<FilmLoads, SolverError> {
        if let Some(j) = self.jfo.as_mut() {
            return Ok(jfo_loads(&j.film.solve_quasi_static(pose)?));
        }
        if let Some(cav) = self.cavitation.as_mut() {
            let s = self
                .solver
                .solve_reynolds(pose, cav.p_cav, cav.method, &mut cav.active)?;
            return Ok(cavitating_loads(
                s.force,
                s.moment_x,
                s.moment_y,
                s.cavitated_area_fraction,
            ));
        }
        let c = self.full_film(pose)?;
        let rates = [pose.gap_rate, pose.tilt_rate_x, pose.tilt_rate_y];
        let viscous: [f64; 3] =
            std::array::from_fn(|i| -(0..3).map(|k| c.damping[i][k] * rates[k]).sum::<f64>());
        let f_gas = c.static_loads[0];
        Ok(FilmLoads {
            force: FilmForce {
                f_gas,
                f_surface: 0.0,
                f_viscous: viscous[0],
                f_film: f_gas + viscous[0],
                cavity_fraction: 0.0,
            },
            moment_x: c.static_loads[1] + viscous[1],
            moment_y: c.static_loads[2] + viscous[2],
        })
    }

    fn lift_damping(&mut self, pose: &Pose) -> Result<f64, SolverError> {
        Ok(self.full_film(pose)?.damping[0][0])
    }

    fn set_bend(&mut self, shapes: Shapes, x_p: f64, modes: usize) -> Result<bool, SolverError> {
        // The full film bends for the rupture criterion's modal damping.
        self.solver.set_bend(shapes, x_p, modes)?;
        if let Some(j) = self.jfo.as_mut() {
            j.film.set_bend(shapes, x_p, modes)?;
        }
        self.bent_cache = None;
        Ok(true)
    }

    fn bent_loads(
        &mut self,
        t: Option<f64>,
        s: &BentState,
    ) -> Result<Option<BentSolution>, SolverError> {
        if !self.solver.bent() {
            return Ok(None);
        }
        if let Some(j) = self.jfo.as_mut() {
            let sol = match t {
                Some(t) => jfo_bent(j.at(t, s.into())?),
                None => jfo_bent(&j.film.solve_quasi_static(s)?),
            };
            return Ok(Some(sol));
        }
        let Some(cav) = self.cavitation.as_mut() else {
            return self.bent_full_film(s);
        };
        // The cavitating film's loads at the rates (the rupture criterion
        // reads the full film's damping, `bent_full_film`).
        let s = self
            .solver
            .solve_bent_reynolds(s, cav.p_cav, cav.method, &mut cav.active)?;
        Ok(Some(s))
    }

    fn bent_full_film(&mut self, s: &BentState) -> Result<Option<BentSolution>, SolverError> {
        if !self.solver.bent() {
            return Ok(None);
        }
        let mut key = vec![s.h_0, s.p_s, s.p_c];
        key.extend_from_slice(s.q);
        if let Some((k, cached)) = &self.bent_cache {
            if *k == key {
                return Ok(Some(cached.clone()));
            }
        }
        let rest = [0.0; crate::film2d::MAX_BEND_MODES];
        let sol = self.solver.solve_bent(&BentState {
            rate: &rest[..s.q.len()],
            ..*s
        })?;
        self.bent_cache = Some((key, sol.clone()));
        Ok(Some(sol))
    }

    fn bent_profile(&mut self, s: &BentState) -> Result<Option<Profile>, SolverError> {
        if !self.solver.bent() {
            return Ok(None);
        }
        if let Some(j) = self
            .jfo
            .as_ref()
            .filter(|j| !j.committed.pressure.is_empty())
        {
            let (p, theta) = (j.committed.pressure.clone(), j.committed.theta.clone());
            return Ok(Some(self.nodal_profile(p, theta)));
        }
        let (pressure, theta) = match self.cavitation.as_ref().map(|c| c.p_cav) {
            // The full film's pressure at these rates (the cached solve's
            // is at its own).
            None => {
                let p = self.solver.solve_bent(s)?.pressure;
                let n = p.len();
                (p, vec![1.0; n])
            }
            Some(p_cav) => {
                let p = match self.bent_loads(None, s)? {
                    Some(sol) => sol.pressure,
                    None => return Ok(None),
                };
                let theta = cavity_theta(&p, p_cav);
                (p, theta)
            }
        };
        Ok(Some(self.nodal_profile(pressure, theta)))
    }

    fn damping_matrix(&mut self, pose: &Pose) -> Result<[[f64; 3]; 3], SolverError> {
        Ok(self.full_film(pose)?.damping)
    }

    fn rate_jacobian(&mut self, pose: &Pose) -> Result<Option<[[f64; 3]; 3]>, SolverError> {
        if self.cavitation.is_some() {
            return Ok(None);
        }
        if self.jfo.is_some() {
            // A step sees the volumes at the pose, not the rates.
            return Ok(Some([[0.0; 3]; 3]));
        }
        let c = self.full_film(pose)?;
        Ok(Some(c.damping.map(|row| row.map(|v| -v))))
    }

    /// Every node of the mesh, ring by ring: `radii`, `phi` and the
    /// pressure (`jfo`: the last committed step's, with its film fraction).
    fn profile_at(&mut self, pose: &Pose) -> Result<Option<Profile>, SolverError> {
        let jfo = self
            .jfo
            .as_ref()
            .filter(|j| !j.committed.pressure.is_empty())
            .map(|j| (j.committed.pressure.clone(), j.committed.theta.clone()));
        let (pressure, theta) = match (jfo, self.cavitation.as_mut()) {
            (Some(pt), _) => pt,
            (None, None) => {
                let p = self.solver.solve(pose)?.pressure;
                let n = p.len();
                (p, vec![1.0; n])
            }
            (None, Some(cav)) => {
                let s = self
                    .solver
                    .solve_reynolds(pose, cav.p_cav, cav.method, &mut cav.active)?;
                let theta = cavity_theta(&s.pressure, cav.p_cav);
                (s.pressure, theta)
            }
        };
        Ok(Some(self.nodal_profile(pressure, theta)))
    }
}
