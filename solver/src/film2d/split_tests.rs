//! Tests of the split factorisation (`split.rs`).

use crate::film2d::{Film2dParams, Film2dSettings, Film2dSolver, Pose};
use crate::SolverError;

fn pair(n_r: usize, n_phi: usize) -> Result<(Film2dSolver, Film2dSolver), SolverError> {
    let params = Film2dParams {
        surface_tension: 0.03,
        contact_angle_deg: 20.0,
        inner_meniscus: true,
        ..Default::default()
    };
    let mk = |split| {
        Film2dSolver::new(
            params,
            Film2dSettings {
                n_r,
                n_phi,
                split,
                ..Default::default()
            },
        )
    };
    Ok((mk(false)?, mk(true)?))
}

const POSE: Pose = Pose {
    gap: 25.4e-6,
    tilt_x: 1e-3,
    tilt_y: 0.5e-3,
    gap_rate: 1e-3,
    tilt_rate_x: 0.1,
    tilt_rate_y: -0.05,
    p_suction: 2.2e5,
    p_cylinder: 2e5,
};

#[test]
fn the_halves_add_up_to_the_whole_system() -> Result<(), SolverError> {
    let (mut w, mut s) = pair(5, 16)?;
    w.assemble(&POSE);
    s.assemble(&POSE);
    let scale = w.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (a, b) in w.values.iter().zip(&s.values) {
        assert!((a - b).abs() <= 1e-13 * scale, "{a} vs {b}");
    }
    let scale = w.rhs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (a, b) in w.rhs.iter().zip(&s.rhs) {
        assert!((a - b).abs() <= 1e-13 * scale, "{a} vs {b}");
    }
    Ok(())
}

#[test]
fn the_split_solve_equals_the_whole_one() -> Result<(), SolverError> {
    for (n_r, n_phi) in [(2, 8), (5, 16), (16, 64), (9, 35)] {
        let (mut w, mut s) = pair(n_r, n_phi)?;
        let (a, b) = (w.solve(&POSE)?, s.solve(&POSE)?);
        let scale = a.pressure.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (x, y) in a.pressure.iter().zip(&b.pressure) {
            assert!((x - y).abs() <= 1e-11 * scale, "{n_r}x{n_phi}: {x} vs {y}");
        }
        assert!((a.force - b.force).abs() <= 1e-10 * a.damping[0][0] * 1e-3);
        for i in 0..3 {
            for k in 0..3 {
                let d = (a.damping[i][k] - b.damping[i][k]).abs();
                assert!(d <= 1e-11 * a.damping[i][i].abs().max(a.damping[k][k].abs()));
            }
        }
    }
    Ok(())
}

#[test]
fn pinned_rows_on_both_sides_and_the_interface_are_the_identity() -> Result<(), SolverError> {
    let (mut w, mut s) = pair(6, 16)?;
    w.assemble(&POSE);
    s.assemble(&POSE);
    let n = w.unknowns();
    // Pins in strip A, strip B and on both interface lines.
    let active: Vec<bool> = (0..n).map(|u| u % 7 == 0 || u % 16 == 8).collect();
    let rhs0: Vec<f64> = (0..n).map(|u| 1.0 + (u as f64 * 0.37).sin()).collect();
    let (mut x, mut y) = (rhs0.clone(), rhs0.clone());
    w.factorize(Some(&active))?;
    w.solve_factored(&mut x, 1);
    s.factorize(Some(&active))?;
    s.solve_factored(&mut y, 1);
    let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for u in 0..n {
        assert!(
            (x[u] - y[u]).abs() <= 1e-11 * scale,
            "{u}: {} vs {}",
            x[u],
            y[u]
        );
        if active[u] {
            assert!((y[u] - rhs0[u]).abs() <= 1e-12 * scale);
        }
    }
    Ok(())
}
