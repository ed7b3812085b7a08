//! The 2-D mass-conserving film (`film2d::Jfo2dFilm`): its time order on
//! the oil-volume history of a tilting squeeze with reformation, the oil
//! balance, the level valve against the 1-D `jfo` film, and the film that
//! only dilates against its own quasi-static `reynolds` solve (a growing
//! cavity has rupture fronts alone, where JFO's boundary condition is
//! Reynolds') and against the Q1 `reynolds` solver of the 2-D film, to the
//! discretisation error.

use stiction_solver::film2d::squeeze::{self as squeeze2d, Squeeze2dRecord, TiltMotion};
use stiction_solver::film2d::{Film2dParams, Film2dSettings, Film2dSolver, Jfo2dFilm, Pose};
use stiction_solver::{CavitationModel, JfoScheme, QpMethod, SolverError};

use super::cavitation::sine_squeeze;
use super::{H0, R_I, X};
use crate::convergence::{Criteria, Series};

/// The tilt of the squeezes: `a_x = A sin(2 pi 100 t)`, `R_o A = 0.3 h_0`
/// (the trough of the 0.6 sine leaves 0.4 h_0).
fn tilt() -> TiltMotion {
    TiltMotion {
        amplitude: 0.3 * H0 / (X * R_I),
        frequency: 100.0,
        phase_deg: 30.0,
    }
}

fn mesh(n_r: usize, n_phi: usize) -> Film2dSettings {
    Film2dSettings {
        n_r,
        n_phi,
        ..Default::default()
    }
}

/// The rows of a 2-D `jfo` squeeze of one period (10 ms) at `dt`.
fn squeeze(n_r: usize, n_phi: usize, dt: f64) -> Result<Vec<Squeeze2dRecord>, SolverError> {
    let run = sine_squeeze(CavitationModel::Jfo, dt, 1e-2);
    let mut rows = Vec::new();
    squeeze2d::run(
        Film2dParams::default(),
        mesh(n_r, n_phi),
        &run,
        tilt(),
        |r| {
            rows.push(*r);
            Ok(())
        },
    )?;
    Ok(rows)
}

/// Every series of the 2-D `jfo` film.
pub fn jfo2d_series() -> Result<Vec<Series>, SolverError> {
    let mut out = vec![order_series()?, balance_series()?];
    out.push(level_series()?);
    out.push(dilating_series()?);
    out.extend(q1_reynolds_series()?);
    Ok(out)
}

/// The oil-volume history's largest error over the period at 100
/// instants, the step halved twice from 10 ms/100, against 10 ms/6400, on
/// 8 x 32 cells. Measured: orders 1.99, 2.01.
fn order_series() -> Result<Series, SolverError> {
    let (n_r, n_phi) = (8, 32);
    let reference = squeeze(n_r, n_phi, 1e-2 / 6400.0)?;
    let at = |rows: &[Squeeze2dRecord], stride: usize| -> Vec<f64> {
        rows.iter().step_by(stride).map(|r| r.oil_volume).collect()
    };
    let v_ref = at(&reference, 64);
    let scale = v_ref.iter().fold(0.0f64, |m, v| m.max(*v));
    let mut rows = Vec::new();
    for k in [100usize, 200, 400] {
        let v = at(&squeeze(n_r, n_phi, 1e-2 / k as f64)?, k / 100);
        let worst = v
            .iter()
            .zip(&v_ref)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        rows.push((k, 1e-2 / k as f64, worst / scale));
    }
    Ok(Series::new(
        "jfo2d-dt-history [bdf2] (tilting sine; N = steps)",
        "max over the run |V - V_ref| / max V_ref",
        &rows,
        Criteria::order(2.0, 0.2, 0.0),
    ))
}

/// The oil balance under each step's weights on 16 x 64 cells, 400 steps
/// of the tilting squeeze (cavity opening and re-forming): its largest
/// error over the oil volume. Measured 7.9e-15.
fn balance_series() -> Result<Series, SolverError> {
    let rows = squeeze(16, 64, 1e-2 / 400.0)?;
    let worst = rows
        .iter()
        .filter_map(|r| r.balance_error.map(|e| (e / r.oil_volume).abs()))
        .fold(0.0, f64::max);
    let cavitated = rows.iter().any(|r| r.cavitated_area_fraction > 0.1);
    Ok(Series::new(
        "jfo2d-balance (tilting sine, 16 x 64)",
        if cavitated {
            "max |balance| / V"
        } else {
            "max |balance| / V (no cavity: not a test)"
        },
        &[(
            16,
            (X - 1.0) * R_I / 16.0,
            if cavitated { worst } else { 1.0 },
        )],
        Criteria::exact(1e-12),
    ))
}

/// A level valve on 12 x 16 cells against the 1-D `jfo` film on 12
/// elements, 200 BDF2 steps of the 0.6 sine: the largest difference of a
/// nodal pressure on any ray at any step over `P_s`. The radial operator
/// and volumes are the 1-D film's, so it is round-off (measured 4.4e-13).
fn level_series() -> Result<Series, SolverError> {
    use stiction_solver::{CavitatingFilm, FilmParams, FilmSettings, FilmState, QpSettings};
    let (n_r, n_phi) = (12, 16);
    let run = sine_squeeze(CavitationModel::Jfo, 1e-2 / 200.0, 1e-2);
    let mut f2 = Jfo2dFilm::new(
        Film2dParams::default(),
        mesh(n_r, n_phi),
        run.p_cav,
        QpMethod::ActiveSet,
        JfoScheme::Bdf2,
    )?;
    let mut f1 = CavitatingFilm::new(
        FilmParams::new(R_I, X * R_I, 0.38),
        FilmSettings::default().elements(n_r),
        run.p_cav,
        QpSettings {
            method: QpMethod::ActiveSet,
            ..Default::default()
        },
    )?;
    let pose = |t: f64| Pose {
        gap: run.motion.gap(t),
        p_suction: run.p_suction,
        p_cylinder: run.p_cylinder,
        ..Default::default()
    };
    f2.reset_full_film(&pose(0.0))?;
    f1.reset_full_film(run.motion.gap(0.0))?;
    let mut worst = 0.0f64;
    for k in 1..=200 {
        let t = k as f64 * run.dt;
        let s2 = f2.step(&pose(t), run.dt)?.clone();
        let st = FilmState::new(run.motion.gap(t), 0.0, run.p_suction, run.p_cylinder);
        let s1 = f1.step_jfo(&st, run.dt)?.clone();
        f2.commit();
        f1.commit();
        for (m, p2) in s2.pressure.iter().enumerate() {
            worst = worst.max((p2 - s1.pressure[m / n_phi]).abs() / run.p_suction);
        }
    }
    Ok(Series::new(
        "jfo2d-level (12 x 16 against the 1-D film on 12 elements)",
        "max |p_2d - p_1d| / P_s",
        &[(n_r, (X - 1.0) * R_I / n_r as f64, worst)],
        Criteria::exact(1e-9),
    ))
}

/// The dilating opening of [`dilating_series`] and
/// [`q1_reynolds_series`]: a plate tilted by 0.3 of the rest film over the
/// land's width, lifting at 5 m/s^2 from rest for 1.2 ms.
fn dilating_pose(t: f64) -> Pose {
    let acc = 5.0;
    Pose {
        gap: H0 + 0.5 * acc * t * t,
        gap_rate: acc * t,
        tilt_x: 0.3 * H0 / (X * R_I),
        p_suction: 2e5,
        p_cylinder: 2e5,
        ..Default::default()
    }
}

const DILATING_END: f64 = 1.2e-3;

/// The 2-D `jfo` film through the dilating opening on `n_r x 4 n_r` cells
/// in `steps` BDF2 steps, and its quasi-static `reynolds` solve on the
/// same operator at the end: the forces, N, and the `jfo` film's
/// cavitated area fraction.
fn dilating_jfo(n_r: usize, steps: usize) -> Result<(f64, f64, f64), SolverError> {
    let mut f = Jfo2dFilm::new(
        Film2dParams::default(),
        mesh(n_r, 4 * n_r),
        3e4,
        QpMethod::ActiveSet,
        JfoScheme::Bdf2,
    )?;
    f.reset_full_film(&dilating_pose(0.0))?;
    let dt = DILATING_END / steps as f64;
    let mut last = (0.0, 0.0);
    for k in 1..=steps {
        let s = f.step(&dilating_pose(k as f64 * dt), dt)?;
        last = (s.force, s.cavitated_area_fraction);
        f.commit();
    }
    let reynolds = f.solve_quasi_static(&dilating_pose(DILATING_END))?;
    if reynolds.p_min > 3e4 {
        return Err(SolverError::Case(
            "jfo2d-dilating: the opening did not cavitate".into(),
        ));
    }
    Ok((last.0, reynolds.force, last.1))
}

/// A tilted plate opening from rest at 5 m/s^2 from a full film at 25.4 um
/// for 1.2 ms (the suction `~ hdot/h^3` grows until 1.4 ms, and the cavity
/// with it; a ramp's cavity shrinks from the start, and JFO remembers what
/// Reynolds forgets): the force of the `jfo` step against the quasi-static
/// `reynolds` solve on the same operator at the end, relative, on three
/// meshes. While the cavity only grows the two problems are the same: a
/// full node's contents are its volume at every step, and BDF2 is exact on
/// the volumes' quadratic history, so the `jfo` step's load is the
/// squeeze `V'`, the cavity's nodes at `p_cav` in both (measured 1e-14,
/// 8e-15, 5e-14).
fn dilating_series() -> Result<Series, SolverError> {
    let mut rows = Vec::new();
    for (n_r, steps) in [(8usize, 50usize), (16, 100), (32, 200)] {
        let (jfo, reynolds, _) = dilating_jfo(n_r, steps)?;
        rows.push((
            n_r,
            DILATING_END / steps as f64,
            (jfo / reynolds - 1.0).abs(),
        ));
    }
    Ok(Series::new(
        "jfo2d-dilating (tilted opening; N = n_r, n_phi = 4 n_r, 50 n_r / 8 steps)",
        "|F_jfo / F_reynolds - 1|",
        &rows,
        Criteria::exact(1e-12),
    ))
}

/// The same opening: the 2-D `jfo` film against the Q1 `reynolds` solver
/// (the 2-D film's own cavitating solve, another spatial operator), force
/// and cavitated area, on 8 to 64 rings. They agree to the discretisation
/// error, so their difference falls with the mesh (a free boundary: the
/// fitted order is checked). Measured: the force 2.7e-4, 7.0e-5, 5.4e-6,
/// 6.0e-7 (fitted order 3.0); the cavitated area the same node set on 8
/// and 16 rings, then 1.5e-3 and 7.3e-4 (order 1.0: the cavity's edge to
/// a cell).
fn q1_reynolds_series() -> Result<Vec<Series>, SolverError> {
    let (mut force, mut area) = (Vec::new(), Vec::new());
    for n_r in [8usize, 16, 32, 64] {
        let (jfo, _, jfo_area) = dilating_jfo(n_r, 50)?;
        let mut q1 = Film2dSolver::new(Film2dParams::default(), mesh(n_r, 4 * n_r))?;
        let mut active = Vec::new();
        let r = q1.solve_reynolds(
            &dilating_pose(DILATING_END),
            3e4,
            QpMethod::ActiveSet,
            &mut active,
        )?;
        let size = (X - 1.0) * R_I / n_r as f64;
        force.push((n_r, size, (jfo / r.force - 1.0).abs()));
        area.push((n_r, size, (jfo_area - r.cavitated_area_fraction).abs()));
    }
    Ok(vec![
        Series::new(
            "jfo2d-q1-reynolds (tilted opening; N = n_r, n_phi = 4 n_r)",
            "|F_jfo / F_Q1 - 1|",
            &force,
            Criteria::fitted(2.5),
        ),
        Series::new(
            "jfo2d-q1-reynolds (tilted opening; N = n_r, n_phi = 4 n_r)",
            "|cavitated area jfo - Q1|",
            &area,
            Criteria::fitted(0.8).with_tolerance_at(64, 2e-3),
        ),
    ])
}
