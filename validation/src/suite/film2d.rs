//! The film under a tilting valve (the 2-D solver) against the closed forms
//! and against itself: level-valve forces and lift damping (Eqs. 15, 17),
//! the pure tilt-rate damping `C_22`, a tilted case with a pressure
//! difference and meniscus against a much finer mesh, the symmetry of the
//! damping matrix, the exact reduction to the 1-D solver, the split
//! factorisation against the whole one, and the coupled stroke of a level
//! valve against the 1-D stroke.
//!
//! Meshes refine both directions together, `n_phi = 4 n_r`, so that the
//! order is measured in `h = max(dr, R_o dphi)`. Measured: order 2.00 on
//! every quantity; Q1 on exact polar cells (BENCHMARKS.md, "The 2-D film").

use std::f64::consts::PI;

use stiction_solver::film2d::{Film2dParams, Film2dSettings, Film2dSolver, Pose};
use stiction_solver::{FilmParams, FilmSettings, FilmSolver, FilmState, SolverError};

use super::{H0, MU, R_I, X};
use crate::closed_form::FlatFilm;
use crate::convergence::{Criteria, Series};

/// Radial cells of the study (`n_phi = 4 n_r`).
pub const FILM2D_RINGS: [usize; 5] = [4, 8, 16, 32, 64];

/// Radial cells of the reference mesh of the tilted case.
pub const FILM2D_REFERENCE_RINGS: usize = 256;

fn params(sigma: f64) -> Film2dParams {
    Film2dParams {
        r_inner: R_I,
        r_outer: X * R_I,
        viscosity: MU,
        surface_tension: sigma,
        contact_angle_deg: 0.0,
        inner_meniscus: false,
    }
}

fn solver(sigma: f64, n_r: usize) -> Result<Film2dSolver, SolverError> {
    Film2dSolver::new(
        params(sigma),
        Film2dSettings {
            n_r,
            n_phi: 4 * n_r,
            ..Default::default()
        },
    )
}

/// The level valve squeezed open with a tilt rate: F, C_11 and C_22.
fn level(n_r: usize) -> Result<(f64, [f64; 3]), SolverError> {
    let mut s = solver(0.0, n_r)?;
    let sol = s.solve(&Pose {
        gap: H0,
        gap_rate: 1e-3,
        tilt_rate_x: 0.5,
        p_suction: 2.2e5,
        p_cylinder: 2e5,
        ..Default::default()
    })?;
    let f = FlatFilm {
        r_inner: R_I,
        land_ratio: X,
        viscosity: MU,
        gap: H0,
        gap_rate: 1e-3,
        p_suction: 2.2e5,
        p_cylinder: 2e5,
        delta_outer: 0.0,
        delta_inner: 0.0,
    };
    let c22 = PI * MU * ((X * R_I).powi(2) - R_I * R_I).powi(3) / (8.0 * H0.powi(3));
    Ok((
        s.mesh().size(),
        [
            (sol.force / f.film_force() - 1.0).abs(),
            (sol.damping[0][0] / f.damping() - 1.0).abs(),
            (sol.damping[1][1] / c22 - 1.0).abs(),
        ],
    ))
}

/// The tilted case: a_x = 1 mrad, a_y = -0.5 mrad, opening, 20 kPa across
/// the land, sigma = 0.03 N/m.
fn tilted(n_r: usize) -> Result<(f64, [f64; 3]), SolverError> {
    let mut s = solver(0.03, n_r)?;
    let sol = s.solve(&Pose {
        gap: H0,
        tilt_x: 1e-3,
        tilt_y: -0.5e-3,
        gap_rate: 1e-3,
        tilt_rate_x: 0.2,
        tilt_rate_y: 0.0,
        p_suction: 2.2e5,
        p_cylinder: 2e5,
    })?;
    Ok((
        s.mesh().size(),
        [sol.force, sol.moment_x, sol.damping[0][1]],
    ))
}

/// The 2-D convergence series and the exact checks.
pub fn film2d_series() -> Result<Vec<Series>, SolverError> {
    let mut out = Vec::new();
    let level_rows: Vec<(usize, f64, [f64; 3])> = FILM2D_RINGS
        .iter()
        .map(|&n| level(n).map(|(h, e)| (n, h, e)))
        .collect::<Result<_, _>>()?;
    let order = || Criteria::order(2.0, 0.1, 0.0).from_elements(8);
    for (k, name) in ["F_film (rel)", "C_11 (rel)", "C_22 (rel)"]
        .iter()
        .enumerate()
    {
        let data: Vec<(usize, f64, f64)> = level_rows.iter().map(|r| (r.0, r.1, r.2[k])).collect();
        out.push(Series::new("film2d-level", name, &data, order()));
    }
    let (_, reference) = tilted(FILM2D_REFERENCE_RINGS)?;
    let rows: Vec<(usize, f64, [f64; 3])> = FILM2D_RINGS
        .iter()
        .map(|&n| tilted(n).map(|(h, v)| (n, h, v)))
        .collect::<Result<_, _>>()?;
    for (k, name) in ["F (rel)", "M_x (rel)", "C_12 (rel)"].iter().enumerate() {
        let data: Vec<(usize, f64, f64)> = rows
            .iter()
            .map(|r| (r.0, r.1, (r.2[k] / reference[k] - 1.0).abs()))
            .collect();
        out.push(Series::new("film2d-tilted", name, &data, order()));
    }
    out.push(symmetry_series()?);
    out.push(reduction_series()?);
    out.push(split_series()?);
    out.push(coupled_series()?);
    out.extend(cavity_series()?);
    Ok(out)
}

/// Radial cells of the cavitating study's reference (`n_phi = 4 n_r`).
pub const FILM2D_CAVITY_REFERENCE_RINGS: usize = 128;

/// A tilted valve opening at 5 mm/s (a_x = 1 mrad, p_cav = 30 kPa): the
/// force and the cavitated area fraction against 128 x 512 cells.
/// Measured: the force converges at about order 2 (2.11, 2.19, 2.01, then
/// 2.32 with the reference's own error; 2.0e-4 at 64 x 256), the area, a
/// free boundary's, at about order 1 (fitted over the rows).
fn cavity_series() -> Result<Vec<Series>, SolverError> {
    use stiction_solver::QpMethod;
    let solve = |n_r: usize| -> Result<(f64, f64, f64), SolverError> {
        let mut s = solver(0.0, n_r)?;
        let sol = s.solve_reynolds(
            &Pose {
                gap: H0,
                tilt_x: 1e-3,
                gap_rate: 5e-3,
                p_suction: 2e5,
                p_cylinder: 2e5,
                ..Default::default()
            },
            30e3,
            QpMethod::ActiveSet,
            &mut Vec::new(),
        )?;
        Ok((s.mesh().size(), sol.force, sol.cavitated_area_fraction))
    };
    let (_, f_ref, a_ref) = solve(FILM2D_CAVITY_REFERENCE_RINGS)?;
    let rows: Vec<(usize, (f64, f64, f64))> = FILM2D_RINGS
        .iter()
        .map(|&n| solve(n).map(|r| (n, r)))
        .collect::<Result<_, _>>()?;
    let force: Vec<(usize, f64, f64)> = rows
        .iter()
        .map(|(n, (h, f, _))| (*n, *h, (f / f_ref - 1.0).abs()))
        .collect();
    let area: Vec<(usize, f64, f64)> = rows
        .iter()
        .map(|(n, (h, _, a))| (*n, *h, (a - a_ref).abs()))
        .collect();
    Ok(vec![
        Series::new(
            "film2d-cavity [reynolds]",
            "F_film (rel to 128 x 512)",
            &force,
            Criteria::fitted(1.8),
        ),
        Series::new(
            "film2d-cavity [reynolds]",
            "cavitated area fraction (abs)",
            &area,
            Criteria::fitted(0.8),
        ),
    ])
}

/// `|C_ij - C_ji| / C_22` of the tilted case on every mesh: exact.
fn symmetry_series() -> Result<Series, SolverError> {
    let data: Vec<(usize, f64, f64)> = FILM2D_RINGS
        .iter()
        .map(|&n| {
            let mut s = solver(0.03, n)?;
            let sol = s.solve(&Pose {
                gap: H0,
                tilt_x: 1e-3,
                tilt_y: -0.5e-3,
                p_suction: 2.2e5,
                p_cylinder: 2e5,
                ..Default::default()
            })?;
            let c = sol.damping;
            let worst = (0..3)
                .flat_map(|i| (0..3).map(move |k| (c[i][k] - c[k][i]).abs()))
                .fold(0.0, f64::max);
            Ok((n, s.mesh().size(), worst / c[1][1]))
        })
        .collect::<Result<_, SolverError>>()?;
    Ok(Series::new(
        "film2d-symmetry",
        "max |C_ij - C_ji| / C_22",
        &data,
        Criteria::exact(1e-12),
    ))
}

/// Axisymmetric data (level, meniscus at both edges, graded mesh): the
/// 2-D force equals the 1-D P1 solver's on the same radial mesh.
fn reduction_series() -> Result<Series, SolverError> {
    let data: Vec<(usize, f64, f64)> = FILM2D_RINGS
        .iter()
        .map(|&n| {
            let p = Film2dParams {
                inner_meniscus: true,
                ..params(0.03)
            };
            let mut s2 = Film2dSolver::new(
                p,
                Film2dSettings {
                    n_r: n,
                    n_phi: 16,
                    grading: 2.0,
                    ..Default::default()
                },
            )?;
            let f2 = s2
                .solve(&Pose {
                    gap: H0,
                    gap_rate: -2e-3,
                    p_suction: 2.3e5,
                    p_cylinder: 2e5,
                    ..Default::default()
                })?
                .force;
            let fp = FilmParams::new(R_I, X * R_I, MU)
                .meniscus(0.03, 0.0)
                .inner_meniscus(true);
            let mut s1 = FilmSolver::new(fp, FilmSettings::default().elements(n).grading(2.0))?;
            let f1 = s1
                .solve(&FilmState {
                    gap: H0,
                    gap_rate: -2e-3,
                    p_suction: 2.3e5,
                    p_cylinder: 2e5,
                })?
                .f_film;
            Ok((n, s2.mesh().size(), (f2 / f1 - 1.0).abs()))
        })
        .collect::<Result<_, SolverError>>()?;
    Ok(Series::new(
        "film2d-reduces-to-1d",
        "F (rel to the 1-D P1 solve)",
        &data,
        Criteria::exact(1e-11),
    ))
}

/// The two halves factorised apart and joined through their interface
/// (the default) against one factorisation of the whole system: the
/// tilted case's nodal pressures, `max |p_split - p_whole| / max |p|`.
fn split_series() -> Result<Series, SolverError> {
    let pose = Pose {
        gap: H0,
        tilt_x: 1e-3,
        tilt_y: -0.5e-3,
        gap_rate: 1e-3,
        tilt_rate_x: 0.1,
        p_suction: 2.2e5,
        p_cylinder: 2e5,
        ..Default::default()
    };
    let data: Vec<(usize, f64, f64)> = FILM2D_RINGS
        .iter()
        .map(|&n| {
            let solve = |split: bool| -> Result<(Vec<f64>, f64), SolverError> {
                let mut s = Film2dSolver::new(
                    params(0.03),
                    Film2dSettings {
                        n_r: n,
                        n_phi: 4 * n,
                        split,
                        ..Default::default()
                    },
                )?;
                Ok((s.solve(&pose)?.pressure, s.mesh().size()))
            };
            let ((a, size), (b, _)) = (solve(true)?, solve(false)?);
            let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let worst = a
                .iter()
                .zip(&b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            Ok((n, size, worst / scale))
        })
        .collect::<Result<_, SolverError>>()?;
    Ok(Series::new(
        "film2d-split",
        "max |p_split - p_whole| / max |p|",
        &data,
        Criteria::exact(1e-11),
    ))
}

/// The coupled stroke of the default case on the 2-D film with a level
/// valve (`film.model = "fem2d"`, `n_phi = 4 n_r`) against the 1-D stroke
/// on P1 with the same `n_r` radial cells: `|rupture_2d - rupture_1d|`,
/// degrees. Symmetry keeps the tilts at zero, and the level 2-D solve is
/// the 1-D one, so only the integrator's steps on six components instead
/// of two differ (measured 1.5e-7 deg at 16 x 64).
fn coupled_series() -> Result<Series, SolverError> {
    use stiction_solver::case::Case;
    use stiction_solver::stroke::Simulation;
    let rupture = |sets: &[String]| -> Result<f64, SolverError> {
        let mut case = Case::default();
        case.run.output = "none".into();
        case.run.profile_angles_deg.clear();
        for s in sets {
            case.set(s)?;
        }
        let mut film = crate::closed_form_film::film_for_case(&case)?
            .ok_or_else(|| SolverError::Case("the default case has a film".into()))?;
        let mut sim = Simulation::from_case(&case, Some(film.as_mut()))?;
        let summary = sim.run(|_| Ok(()), |_, _| Ok(()))?;
        summary
            .rupture_deg
            .ok_or_else(|| SolverError::Case("the film did not rupture".into()))
    };
    let data: Vec<(usize, f64, f64)> = [8usize, 16]
        .iter()
        .map(|&n| {
            let two = rupture(&[
                "film.model=fem2d".into(),
                format!("film.nr={n}"),
                format!("film.nphi={}", 4 * n),
            ])?;
            let one = rupture(&[format!("film.elements={n}")])?;
            let size = (X - 1.0) * R_I / n as f64;
            Ok((n, size, (two - one).abs()))
        })
        .collect::<Result<_, SolverError>>()?;
    Ok(Series::new(
        "film2d-coupled",
        "|rupture fem2d - rupture fem| (deg)",
        &data,
        Criteria::exact(1e-5),
    ))
}
