//! The film as the valve sees it: a force law `F(h, hdot, P_s, P_c)` and the
//! full-film damping `c(h)` of the rupture criterion. The axisymmetric
//! finite-element film ([`FemFilm`], in `fem.rs`) is one implementation; the closed forms (docs/model.md,
//! closed forms) are another (in `stiction-validation`). A film under a
//! tilting valve ([`fem2d::Fem2dFilm`]) also gives the moments
//! `M_x`, `M_y` at a pose ([`FilmForceModel::loads_at`]).

mod fem;
pub mod fem2d;

pub use crate::film2d::{BentState, FilmGap, Pose};
use crate::SolverError;
pub use fem::FemFilm;

/// Film force on the valve, N (positive: opening).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FilmForce {
    /// The split of docs/model.md, the film (full film only; with cavitation `f_gas`
    /// carries the whole film force and the other two are 0).
    pub f_gas: f64,
    pub f_surface: f64,
    pub f_viscous: f64,
    pub f_film: f64,
    /// Fraction of the interior nodes at `p = p_cav` (0 for a full film).
    pub cavity_fraction: f64,
}

impl FilmForce {
    /// The full film's force from its split, `F = F_g + F_s + F_v`.
    pub fn full(f_gas: f64, f_surface: f64, f_viscous: f64) -> Self {
        Self {
            f_gas,
            f_surface,
            f_viscous,
            f_film: f_gas + f_surface + f_viscous,
            cavity_fraction: 0.0,
        }
    }
}

/// A pressure profile across the land: one value per node at `radii`, and
/// for a 2-D film also at the node angles `phi` (empty for a 1-D film).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Profile {
    pub radii: Vec<f64>,
    pub pressure: Vec<f64>,
    pub theta: Vec<f64>,
    /// Node angles, rad (2-D films only).
    pub phi: Vec<f64>,
}

/// The film loads on a valve that may tilt: the force (with its split) and
/// the moments `M_x = integral (p - P_c) x dA`, `M_y = integral (p - P_c) y dA`, N m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FilmLoads {
    pub force: FilmForce,
    pub moment_x: f64,
    pub moment_y: f64,
}

/// What an accepted or a trial state does to a film with a history
/// (`jfo`), [`FilmForceModel::history`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum History {
    /// Restarts it: a full film at rest.
    Reset,
    /// The local error of the step to the state (not committed).
    StepError,
    /// Accepts the step to the state.
    Commit,
}

/// What the valve dynamics need from a film model.
pub trait FilmForceModel {
    /// The film force at gap `h`, rate `hdot`, port and cylinder pressures.
    fn force(
        &mut self,
        gap: f64,
        gap_rate: f64,
        p_s: f64,
        p_c: f64,
    ) -> Result<FilmForce, SolverError>;
    /// Full-film damping coefficient `c(h) = -dF_v/dhdot`, N s/m.
    fn damping(&mut self, gap: f64) -> Result<f64, SolverError>;
    /// The pressure profile at a state (None if the model has none).
    fn profile(
        &mut self,
        gap: f64,
        gap_rate: f64,
        p_s: f64,
        p_c: f64,
    ) -> Result<Option<Profile>, SolverError>;
    /// Short name for reports.
    fn name(&self) -> &'static str;

    /// The force at time `t` of a trial state inside a step from the last
    /// committed time (film models with a history, `jfo`, step their film
    /// state over `t - t_commit` without committing it). Default: [`force`](Self::force).
    fn force_at(
        &mut self,
        t: f64,
        gap: f64,
        gap_rate: f64,
        p_s: f64,
        p_c: f64,
    ) -> Result<FilmForce, SolverError> {
        let _ = t;
        self.force(gap, gap_rate, p_s, p_c)
    }

    /// `dF/dhdot` at a state when the model knows it exactly (the full film:
    /// `-c(h)`, by linearity), else None (the integrator differences it).
    fn rate_derivative(
        &mut self,
        gap: f64,
        gap_rate: f64,
        p_s: f64,
        p_c: f64,
    ) -> Result<Option<f64>, SolverError> {
        let _ = (gap, gap_rate, p_s, p_c);
        Ok(None)
    }

    /// Whether the force depends on a film history (`jfo`).
    fn has_history(&self) -> bool {
        false
    }

    /// `op` on the film's history (`jfo`; nothing for a model without one)
    /// at time `t` under `at` (a valve's pose, or a bent reed on a film
    /// that bends): `Reset` restarts it, a full film at rest; `StepError`
    /// gives the local error of the film's own step from the committed
    /// time to `t`, relative to the full film's contents, and the step's
    /// order (its local error `~ dt^(order + 1)`; None while the history
    /// is too short for an estimate); `Commit` accepts that step. Only
    /// `StepError` answers (else None).
    fn history(
        &mut self,
        t: f64,
        at: FilmGap,
        op: History,
    ) -> Result<Option<(f64, u8)>, SolverError> {
        let _ = (t, at, op);
        Ok(None)
    }

    /// Whether the valve can tilt on this film (the 2-D film): then its
    /// film phase moves the lift and both tilts, with the loads of
    /// [`loads_at`](Self::loads_at).
    fn tilts(&self) -> bool {
        false
    }

    /// The loads at `pose` (gap, tilts, their rates, the two pressures),
    /// without a time, as [`force`](Self::force). Default, for a film that
    /// does not tilt: the force at the centre gap and no moments.
    fn loads(&mut self, pose: &Pose) -> Result<FilmLoads, SolverError> {
        let force = self.force(pose.gap, pose.gap_rate, pose.p_suction, pose.p_cylinder)?;
        Ok(FilmLoads {
            force,
            ..Default::default()
        })
    }

    /// The loads at time `t` of a trial state, as
    /// [`force_at`](Self::force_at). Default, for a film that does not
    /// tilt: the force at the centre gap and no moments.
    fn loads_at(&mut self, t: f64, pose: &Pose) -> Result<FilmLoads, SolverError> {
        let force = self.force_at(t, pose.gap, pose.gap_rate, pose.p_suction, pose.p_cylinder)?;
        Ok(FilmLoads {
            force,
            ..Default::default()
        })
    }

    /// The lift damping `C_11 = -dF/dhdot_v` of the full film at a pose,
    /// N s/m (the rupture criterion). Default: `c(h_v)`.
    fn lift_damping(&mut self, pose: &Pose) -> Result<f64, SolverError> {
        self.damping(pose.gap)
    }

    /// Bends the film with a reed's `modes` mode `shapes` (docs/model.md,
    /// the reed valve: the gap `h_0 + w(x)` under the bending reed), the
    /// port's centre `x_p` from the clamp (m). Ok(false): this film does
    /// not bend (the level films see the port's lift alone).
    fn set_bend(
        &mut self,
        _shapes: crate::film2d::Shapes,
        _x_p: f64,
        _modes: usize,
    ) -> Result<bool, SolverError> {
        Ok(false)
    }

    /// The loads on the bent reed `s` (the full film's affine in its modal
    /// rates, which set the returned pressure field only; a cavitating
    /// film's at those rates), at time `t` of a trial state for a film
    /// with a history (a step from its last commit, as
    /// [`loads_at`](Self::loads_at)), or without a time (`None`: the film
    /// at rest as `reynolds` sees it); None: the film does not bend.
    fn bent_loads(
        &mut self,
        _t: Option<f64>,
        _s: &BentState,
    ) -> Result<Option<crate::film2d::BentSolution>, SolverError> {
        Ok(None)
    }

    /// The full film under the bent reed `s` (whatever the cavitation
    /// model; its rates ignored), for its modal damping: the rupture
    /// criterion's; None: the film does not bend.
    fn bent_full_film(
        &mut self,
        _s: &BentState,
    ) -> Result<Option<crate::film2d::BentSolution>, SolverError> {
        Ok(None)
    }

    /// The pressure profile under the bent reed `s` (as
    /// [`bent_loads`](Self::bent_loads) at its rates; a film with a
    /// history: the last commit's); None: the film does not bend.
    fn bent_profile(&mut self, _s: &BentState) -> Result<Option<Profile>, SolverError> {
        Ok(None)
    }

    /// The full film's damping matrix `C_ij = -dQ_i/dqdot_j` at a pose,
    /// rows `F, M_x, M_y`, columns `hdot_v, adot_x, adot_y` (N s/m, N s,
    /// N m s): a reed's first-mode damping on a tilting film. Default, for
    /// a film that does not tilt: `c(h_v)` alone.
    fn damping_matrix(&mut self, pose: &Pose) -> Result<[[f64; 3]; 3], SolverError> {
        let c = self.lift_damping(pose)?;
        Ok([[c, 0.0, 0.0], [0.0; 3], [0.0; 3]])
    }

    /// `dQ/dqdot = -C` at a pose when the model knows it exactly (the full
    /// film, by linearity), rows `F, M_x, M_y`, columns `hdot_v, adot_x,
    /// adot_y`; None: the integrator differences it. Default: from
    /// [`rate_derivative`](Self::rate_derivative), no tilt coupling.
    fn rate_jacobian(&mut self, pose: &Pose) -> Result<Option<[[f64; 3]; 3]>, SolverError> {
        let d = self.rate_derivative(pose.gap, pose.gap_rate, pose.p_suction, pose.p_cylinder)?;
        Ok(d.map(|d| [[d, 0.0, 0.0], [0.0; 3], [0.0; 3]]))
    }

    /// The loads at time `t` of a trial state of a valve squeezing the film
    /// it landed on (docs/model.md, film memory: `dh/dt <= 0` while the net
    /// force holds it shut). Default: [`loads_at`](Self::loads_at); a
    /// cavitating film whose full-film solution is known to stay above
    /// `p_cav` may return that (it is then the complementarity solution).
    fn squeeze_loads_at(&mut self, t: f64, pose: &Pose) -> Result<FilmLoads, SolverError> {
        self.loads_at(t, pose)
    }

    /// `dQ/dqdot` for a squeezing valve, as [`squeeze_loads_at`](Self::squeeze_loads_at)
    /// to [`loads_at`](Self::loads_at). Default: [`rate_jacobian`](Self::rate_jacobian).
    fn squeeze_rate_jacobian(&mut self, pose: &Pose) -> Result<Option<[[f64; 3]; 3]>, SolverError> {
        self.rate_jacobian(pose)
    }

    /// The pressure at a pose (None if the model has none). Default: the
    /// profile at the centre gap.
    fn profile_at(&mut self, pose: &Pose) -> Result<Option<Profile>, SolverError> {
        self.profile(pose.gap, pose.gap_rate, pose.p_suction, pose.p_cylinder)
    }
}
