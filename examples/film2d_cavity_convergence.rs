//! The cavitating 2-D force under mesh refinement (n_phi = 4 n_r), tilted
//! opening valve, against the finest mesh: `cargo run --release --example
//! film2d_cavity_convergence`.

use stiction_solver::film2d::{Film2dParams, Film2dSettings, Film2dSolver, Pose};
use stiction_solver::QpMethod;

fn main() {
    let params = Film2dParams::default();
    let pose = Pose {
        gap: 25.4e-6,
        tilt_x: 1e-3,
        gap_rate: 5e-3,
        p_suction: 2e5,
        p_cylinder: 2e5,
        ..Default::default()
    };
    let mut rows = Vec::new();
    for n_r in [4usize, 8, 16, 32, 64, 128] {
        let t = std::time::Instant::now();
        let mut s = Film2dSolver::new(
            params,
            Film2dSettings {
                n_r,
                n_phi: 4 * n_r,
                ..Default::default()
            },
        )
        .unwrap();
        let sol = s
            .solve_reynolds(&pose, 30e3, QpMethod::ActiveSet, &mut Vec::new())
            .unwrap();
        println!(
            "{n_r:>4} x {:>4}: F = {:.12e} N, M_x = {:.12e}, area {:.6}, {} sweeps, {:.2} s",
            4 * n_r,
            sol.force,
            sol.moment_x,
            sol.cavitated_area_fraction,
            sol.qp_iterations,
            t.elapsed().as_secs_f64()
        );
        rows.push((n_r, sol.force, sol.moment_x));
    }
    let (_, f_ref, m_ref) = rows[rows.len() - 1];
    for w in rows.windows(2).take(rows.len() - 2) {
        let (e0, e1) = ((w[0].1 / f_ref - 1.0).abs(), (w[1].1 / f_ref - 1.0).abs());
        println!(
            "{} -> {}: F error {e0:.3e} -> {e1:.3e}, order {:.2}; M_x error {:.3e}",
            w[0].0,
            w[1].0,
            (e0 / e1).log2(),
            (w[1].2 / m_ref - 1.0).abs()
        );
    }
}
