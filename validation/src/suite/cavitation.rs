//! The cavitation cases: the `reynolds` model against the semi-analytic
//! free boundary, the full film's return, and the `jfo` oil balance and
//! order in time (BDF2 second, Euler first; the force first for both).

use stiction_solver::{FilmSettings, FilmSolver, FilmState, SolverError};

use super::{H0, R_I, X};
use crate::convergence::{Criteria, Series};

/// Meshes of the cavitation study.
pub const CAVITY_ELEMENTS: [usize; 7] = [16, 32, 64, 128, 256, 512, 1024];

/// The `reynolds` model against the semi-analytic free boundary for both
/// QP solvers, the return of the full film when `p_cav` is below its
/// minimum, and the `jfo` model's oil balance and order in time.
///
/// Measured (BENCHMARKS.md): force error 2.4e-6 at N = 1024 and fitted
/// order 2.08; edge errors 3e-7 of the land at N = 1024, fitted order 2.0 to
/// 2.5; successive orders scatter (1.3 to 3.0 for the force) because the
/// error depends on where the free boundary falls inside its cell, so the
/// fitted order is checked against 1.8.
/// The sinusoidal squeeze of the suite: the representative land, 25.4 um
/// +- 60 % at 100 Hz, P_s = 0.2 MPa, P_c = 0.18 MPa, p_cav = 30 kPa, the
/// active-set QP; the film cavitates while the gap opens and reforms while
/// it closes. Run it on 100 elements.
pub fn sine_squeeze(
    model: stiction_solver::CavitationModel,
    dt: f64,
    t_end: f64,
) -> stiction_solver::film::squeeze::SqueezeRun {
    use stiction_solver::film::squeeze::{GapMotion, SqueezeRun};
    use stiction_solver::{QpMethod, QpSettings};
    SqueezeRun {
        motion: GapMotion::Sine {
            h0: H0,
            amplitude: 0.6,
            frequency: 100.0,
        },
        p_suction: 2e5,
        p_cylinder: 1.8e5,
        dt,
        t_end,
        model,
        p_cav: 3e4,
        qp: QpSettings {
            method: QpMethod::ActiveSet,
            ..Default::default()
        },
        scheme: stiction_solver::JfoScheme::Bdf2,
    }
}

pub fn cavitation_series() -> Result<Vec<Series>, SolverError> {
    use crate::cavity::ReynoldsCavity;
    use stiction_solver::film::squeeze;
    use stiction_solver::{CavitatingFilm, CavitationModel, JfoScheme, QpMethod, QpSettings};

    let exact = ReynoldsCavity::opening_case();
    let (params, st) = exact.film();
    let p_cav = exact.p_cav;
    let cav = exact
        .cavity()
        .ok_or_else(|| SolverError::Qp("the validation case must cavitate".into()))?;
    let f = exact.film_force(&cav);
    let land = (X - 1.0) * R_I;
    let mut out = Vec::new();
    for method in [QpMethod::Clarabel, QpMethod::ActiveSet] {
        let mut force = Vec::new();
        let mut edges = Vec::new();
        for &n in &CAVITY_ELEMENTS {
            let qp = QpSettings {
                method,
                ..Default::default()
            };
            let mut s =
                CavitatingFilm::new(params, FilmSettings::default().elements(n), p_cav, qp)?;
            let sol = s.solve_reynolds(&st)?;
            let h = s.film().mesh().max_size();
            force.push((n, h, (sol.f_film / f - 1.0).abs()));
            let e = |v: Option<f64>, x: f64| v.map_or(f64::INFINITY, |v| (v - x).abs() / land);
            edges.push((
                n,
                h,
                e(sol.cavity_inner, cav.inner).max(e(sol.cavity_outer, cav.outer)),
            ));
        }
        let name = format!("reynolds-cavity [{}]", method.name());
        out.push(Series::new(
            &name,
            "F_film (rel)",
            &force,
            Criteria::fitted(1.8).with_tolerance_at(1024, 1e-4),
        ));
        out.push(Series::new(
            &name,
            "edges (max, of land)",
            &edges,
            Criteria::fitted(1.8),
        ));
    }

    // Full film back when p_cav is 1 kPa below the full-film minimum.
    let squeeze_state = FilmState {
        gap_rate: 1e-3,
        p_cylinder: 2e5,
        ..st
    };
    let mut full = Vec::new();
    for &n in &[32usize, 256] {
        let ff =
            FilmSolver::new(params, FilmSettings::default().elements(n))?.solve(&squeeze_state)?;
        let qp = QpSettings {
            method: QpMethod::Clarabel,
            ..Default::default()
        };
        let mut s = CavitatingFilm::new(
            params,
            FilmSettings::default().elements(n),
            ff.p_min - 1e3,
            qp,
        )?;
        let sol = s.solve_reynolds(&squeeze_state)?;
        let err = sol
            .pressure
            .iter()
            .zip(&ff.pressure)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs() / b.abs()));
        full.push((n, 1.0 / n as f64, err));
    }
    // Measured: 6e-15 (N = 32) and 8e-14 (N = 256), clarabel polished.
    out.push(Series::new(
        "reynolds-full-film",
        "max |p - p_full|/p",
        &full,
        Criteria::exact(1e-12),
    ));

    // jfo on the sinusoidal squeeze: balance per step under the step's
    // weights, order 2 (BDF2) and 1 (Euler) in the oil volume, and the
    // force's first order (it jumps where a node refills).
    let sine =
        |scheme: JfoScheme, dt: f64, t_end: f64| -> Result<(f64, Vec<f64>, f64), SolverError> {
            let mut run = sine_squeeze(CavitationModel::Jfo, dt, t_end);
            run.scheme = scheme;
            let mut last = 0.0;
            // The force at the coarsest run's output times, t_end / 100 apart.
            let every = (t_end / 100.0 / dt).round() as usize;
            let mut forces = Vec::new();
            let mut k = 0usize;
            let summary = squeeze::run(params, FilmSettings::default().elements(100), &run, |r| {
                last = r.oil_volume;
                if k % every.max(1) == 0 {
                    forces.push(r.f_film);
                }
                k += 1;
                Ok(())
            })?;
            Ok((last, forces, summary.max_relative_balance_error))
        };
    for (scheme, name) in [(JfoScheme::Bdf2, "bdf2"), (JfoScheme::Euler, "euler")] {
        let (_, _, balance) = sine(scheme, 2e-5, 0.02)?;
        // Measured 1.2e-15 (Euler), 2.8e-15 (BDF2).
        out.push(Series::new(
            &format!("jfo-balance [{name}] (2 periods)"),
            "max step error / volume",
            &[(100, 1.0, balance)],
            Criteria::exact(1e-10),
        ));
        let t_end = 2e-3;
        let (reference, f_ref, _) = sine(scheme, t_end / 12800.0, t_end)?;
        let f_scale = f_ref.iter().fold(0.0f64, |m, f| m.max(f.abs()));
        let (mut volume, mut force) = (Vec::new(), Vec::new());
        for k in [100usize, 200, 400, 800] {
            let dt = t_end / k as f64;
            let (v, f, _) = sine(scheme, dt, t_end)?;
            volume.push((k, dt, ((v - reference) / reference).abs()));
            let mean = f
                .iter()
                .zip(&f_ref)
                .map(|(a, b)| (a - b).abs())
                .sum::<f64>()
                / f.len() as f64;
            force.push((k, dt, mean / f_scale));
        }
        // Measured orders 2.01, 2.01, 2.01 (BDF2) and 1.01, 1.02, 1.05
        // (Euler; the last step pair feels the reference's own error).
        let (p, slack) = match scheme {
            JfoScheme::Bdf2 => (2.0, 0.1),
            JfoScheme::Euler => (1.0, 0.1),
        };
        out.push(Series::new(
            &format!("jfo-dt [{name}] (N = steps)"),
            "oil volume at 2 ms (rel)",
            &volume,
            Criteria::order(p, slack, 0.0),
        ));
        out.push(Series::new(
            &format!("jfo-dt-force [{name}] (N = steps)"),
            "mean |F - F_ref| over 100 times / max |F_ref|",
            &force,
            // Measured fits 1.01 (BDF2) and 1.02 (Euler): first order for
            // both, the jumps at refilling nodes.
            Criteria::fitted(0.9),
        ));
    }
    // BDF2's order on the oil-volume history: the largest error over the
    // run, at 100 instants, the step halved twice, on a ramp (5 mm/s: the
    // cavity is there from the start and closes again at 2.7 ms as the gap
    // grows and the suction weakens) and on a whole period of the sine
    // (the cavity opens and re-forms).
    let history = |mut run: squeeze::SqueezeRun| -> Result<Vec<f64>, SolverError> {
        run.scheme = JfoScheme::Bdf2;
        let every = (run.t_end / 100.0 / run.dt).round().max(1.0) as usize;
        let (mut volumes, mut k) = (Vec::new(), 0usize);
        squeeze::run(params, FilmSettings::default().elements(100), &run, |r| {
            if k % every == 0 {
                volumes.push(r.oil_volume);
            }
            k += 1;
            Ok(())
        })?;
        Ok(volumes)
    };
    let ramp = |dt: f64, t_end: f64| {
        let mut r = sine_squeeze(CavitationModel::Jfo, dt, t_end);
        r.motion = squeeze::GapMotion::Ramp {
            h0: H0,
            velocity: 5e-3,
        };
        r
    };
    let sine_period = |dt: f64, t_end: f64| sine_squeeze(CavitationModel::Jfo, dt, t_end);
    for (name, t_end, make) in [
        (
            "ramp, 4 ms",
            4e-3,
            &ramp as &dyn Fn(f64, f64) -> squeeze::SqueezeRun,
        ),
        ("sine, one period", 1e-2, &sine_period),
    ] {
        let reference = history(make(t_end / 12800.0, t_end))?;
        let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut rows = Vec::new();
        for k in [200usize, 400, 800] {
            let v = history(make(t_end / k as f64, t_end))?;
            let worst = v
                .iter()
                .zip(&reference)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            rows.push((k, t_end / k as f64, worst / scale));
        }
        out.push(Series::new(
            &format!("jfo-dt-history [bdf2] ({name}; N = steps)"),
            "max over the run |V - V_ref| / max V_ref",
            &rows,
            // Measured orders 2.00, 2.00 on both runs.
            Criteria::order(2.0, 0.2, 0.0),
        ));
    }
    Ok(out)
}
