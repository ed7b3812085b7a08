//! The 2-D mass-conserving film (`film2d::Jfo2dFilm`): its time order on
//! the oil-volume history of a tilting squeeze with reformation, the oil
//! balance, the level valve against the 1-D `jfo` film, and the film that
//! only dilates against its own quasi-static `reynolds` solve (a growing
//! cavity has rupture fronts alone, where JFO's boundary condition is
//! Reynolds').

use stiction_solver::film2d::squeeze::{self as squeeze2d, Squeeze2dRecord, TiltMotion};
use stiction_solver::film2d::{Film2dParams, Film2dSettings, Jfo2dFilm, Pose};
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
    let (t_end, acc) = (1.2e-3, 5.0);
    let a = 0.3 * H0 / (X * R_I);
    let pose = |t: f64| Pose {
        gap: H0 + 0.5 * acc * t * t,
        gap_rate: acc * t,
        tilt_x: a,
        p_suction: 2e5,
        p_cylinder: 2e5,
        ..Default::default()
    };
    let mut rows = Vec::new();
    for (n_r, steps) in [(8usize, 50usize), (16, 100), (32, 200)] {
        let mut f = Jfo2dFilm::new(
            Film2dParams::default(),
            mesh(n_r, 4 * n_r),
            3e4,
            QpMethod::ActiveSet,
            JfoScheme::Bdf2,
        )?;
        f.reset_full_film(&pose(0.0))?;
        let dt = t_end / steps as f64;
        let mut last = None;
        for k in 1..=steps {
            last = Some(f.step(&pose(k as f64 * dt), dt)?.force);
            f.commit();
        }
        let jfo = last.unwrap_or(0.0);
        let reynolds = f.solve_quasi_static(&pose(t_end))?;
        if reynolds.p_min > 3e4 {
            return Err(SolverError::Case(
                "jfo2d-dilating: the opening did not cavitate".into(),
            ));
        }
        rows.push((n_r, dt, (jfo / reynolds.force - 1.0).abs()));
    }
    Ok(Series::new(
        "jfo2d-dilating (tilted opening; N = n_r, n_phi = 4 n_r, 50 n_r / 8 steps)",
        "|F_jfo / F_reynolds - 1|",
        &rows,
        Criteria::exact(1e-12),
    ))
}
