//! The 2-D film solver against the closed forms, its symmetry and its
//! reduction to the 1-D solver: `solver.rs`'s unit tests, compiled only
//! as its `#[cfg(test)]` module (their `unwrap()`s are test code).

use super::*;
use std::f64::consts::PI;

fn params() -> Film2dParams {
    Film2dParams::default()
}

fn solver(n_r: usize, n_phi: usize) -> Film2dSolver {
    Film2dSolver::new(
        params(),
        Film2dSettings {
            n_r,
            n_phi,
            ..Default::default()
        },
    )
    .unwrap()
}

const H: f64 = 25.4e-6;

fn pose(gap_rate: f64, tilt_rate_x: f64, p_suction: f64) -> Pose {
    Pose {
        gap: H,
        gap_rate,
        tilt_rate_x,
        p_suction,
        p_cylinder: 2e5,
        ..Default::default()
    }
}

/// Relative error of the gas force, the viscous force and the lift
/// damping against docs/model.md's closed forms (Eqs. 13, 15, 17).
fn axisymmetric_errors(n_r: usize) -> [f64; 3] {
    let mut s = solver(n_r, 16);
    let gas = s.solve(&pose(0.0, 0.0, 2.2e5)).unwrap();
    let visc = s.solve(&pose(1e-3, 0.0, 2e5)).unwrap();
    let (ri, x, mu): (f64, f64, f64) = (7e-3, 1.2, 0.38);
    let lnx = x.ln();
    let fg = PI * ri * ri * 0.2e5 * (x * x - 1.0) / (2.0 * lnx);
    let bracket = 1.0 - x.powi(4) + (x * x - 1.0).powi(2) / lnx;
    let c = -3.0 * PI * mu * ri.powi(4) / (2.0 * H.powi(3)) * bracket;
    [
        (gas.force / fg - 1.0).abs(),
        (visc.force / (-c * 1e-3) - 1.0).abs(),
        (visc.damping[0][0] / c - 1.0).abs(),
    ]
}

/// Measured: at 64 radial cells the gas force is within 1.4e-6 and the
/// viscous force and lift damping within 2.5e-4 (second order: 1.0e-3
/// at 32). The angular mesh plays no part for axisymmetric data.
#[test]
fn no_tilt_matches_the_axisymmetric_closed_forms_at_second_order() {
    let coarse = axisymmetric_errors(32);
    let fine = axisymmetric_errors(64);
    assert!(fine[0] < 2e-6, "gas force {fine:?}");
    assert!(fine[1] < 3e-4 && fine[2] < 3e-4, "viscous {fine:?}");
    let order = (coarse[1] / fine[1]).log2();
    assert!((1.9..2.1).contains(&order), "order {order}");
}

/// `M_x = -C_22 adot_x`, `C_22 = pi mu (R_o^2 - R_i^2)^3 / (8 h^3)`;
/// measured 3.9e-3 at 16 x 64 and 9.8e-4 at 32 x 128 (order 2.0). The
/// tilt rate adds no force and the lift rate no moment: C is diagonal.
#[test]
fn tilt_rate_damping_matches_its_closed_form_at_second_order() {
    let c22 = PI * 0.38 * (8.4e-3f64.powi(2) - 7e-3f64.powi(2)).powi(3) / (8.0 * H.powi(3));
    let err = |n_r, n_phi| {
        let sol = solver(n_r, n_phi).solve(&pose(1e-3, 0.5, 2.2e5)).unwrap();
        for i in 0..3 {
            for k in 0..3 {
                if i != k {
                    assert!(
                        sol.damping[i][k].abs() < 1e-9 * sol.damping[1][1],
                        "C_{i}{k}"
                    );
                }
            }
        }
        assert!((sol.damping[2][2] / sol.damping[1][1] - 1.0).abs() < 1e-12);
        assert!((sol.moment_x / (-0.5 * sol.damping[1][1]) - 1.0).abs() < 1e-12);
        (sol.damping[1][1] / c22 - 1.0).abs()
    };
    let (coarse, fine) = (err(16, 64), err(32, 128));
    assert!(fine < 1.2e-3, "{fine:e}");
    let order = (coarse / fine).log2();
    assert!((1.9..2.1).contains(&order), "order {order}");
}

#[test]
fn tilted_damping_is_symmetric_and_rotates_with_the_tilt() {
    let mut s = solver(16, 64);
    let base = Pose {
        gap: 25.4e-6,
        tilt_x: 1.5e-3,
        gap_rate: 1e-3,
        p_suction: 2.2e5,
        p_cylinder: 2e5,
        ..Default::default()
    };
    let a = s.solve(&base).unwrap();
    for i in 0..3 {
        for k in 0..3 {
            assert!(
                (a.damping[i][k] - a.damping[k][i]).abs() < 1e-10 * a.damping[1][1],
                "C_{i}{k}"
            );
        }
    }
    // A tilt along y: the answer of a tilt along x turned by 90 deg.
    let b = s
        .solve(&Pose {
            tilt_x: 0.0,
            tilt_y: 1.5e-3,
            ..base
        })
        .unwrap();
    let rel = |x: f64, y: f64| (x - y).abs() / a.damping[0][0].abs().max(1e-300);
    assert!((a.force - b.force).abs() < 1e-10 * a.force.abs());
    assert!((a.moment_x - b.moment_y).abs() < 1e-9 * a.moment_x.abs());
    assert!(rel(a.damping[0][1], b.damping[0][2]) < 1e-10);
    assert!(rel(a.damping[1][1], b.damping[2][2]) < 1e-10);
    // The valve touching the seat is an error.
    let e = s
        .solve(&Pose {
            tilt_x: 4e-3,
            ..base
        })
        .unwrap_err()
        .to_string();
    assert!(e.contains("the valve touches the seat"), "{e}");
}

/// Axisymmetric data: the 2-D solution is the 1-D P1 solution on the
/// same radial mesh (Q1 reduces to P1 in r; both integrate exactly),
/// meniscus jumps at both edges included.
#[test]
fn reduces_to_the_one_dimensional_solver_for_axisymmetric_data() {
    use crate::{FilmParams, FilmSettings, FilmSolver, FilmState};
    let p = Film2dParams {
        surface_tension: 0.03,
        contact_angle_deg: 20.0,
        inner_meniscus: true,
        ..params()
    };
    let mut s2 = Film2dSolver::new(
        p,
        Film2dSettings {
            n_r: 24,
            n_phi: 32,
            grading: 2.0,
            ..Default::default()
        },
    )
    .unwrap();
    let sol2 = s2.solve(&pose(-2e-3, 0.0, 2.3e5)).unwrap();
    let fp = FilmParams::new(7e-3, 8.4e-3, 0.38)
        .meniscus(0.03, 20.0)
        .inner_meniscus(true);
    let mut s1 = FilmSolver::new(fp, FilmSettings::default().elements(24).grading(2.0)).unwrap();
    let sol1 = s1
        .solve(&FilmState {
            gap: H,
            gap_rate: -2e-3,
            p_suction: 2.3e5,
            p_cylinder: 2e5,
        })
        .unwrap();
    let n_phi = 32;
    let scale = sol1.pressure.iter().fold(0.0f64, |m, p| m.max(p.abs()));
    for (i, p1) in sol1.pressure.iter().enumerate() {
        for j in 0..n_phi {
            let p2 = sol2.pressure[i * n_phi + j];
            assert!(
                (p2 - p1).abs() < 1e-12 * scale,
                "ring {i}, angle {j}: {p2} vs {p1}"
            );
        }
    }
    assert!(
        (sol2.force / sol1.f_film - 1.0).abs() < 1e-11,
        "{} vs {}",
        sol2.force,
        sol1.f_film
    );
    assert!((sol2.damping[0][0] / sol1.damping - 1.0).abs() < 1e-11);
}
