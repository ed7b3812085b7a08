//! The 2-D film under a tilting valve: a repeated full-film solve (new pose
//! each call: assembly, numeric factorisation, four right-hand sides, loads)
//! at 64 x 256 cells (16,128 unknowns) and at 4x the size (128 x 512),
//! with faer's supernodal and simplicial Cholesky, AMD ordering, and the
//! natural ring order for comparison. The symbolic analysis is done once,
//! outside the timing.
//!
//! `film2d_cavitating_solve`: the warm active-set `reynolds` solve at
//! 64 x 256, and clarabel's (from the full film, polished) at the same size;
//! one step of the mass-conserving `jfo` film at the same size along its
//! trajectory (the tilted plate opening, the active set warm from the last
//! step; its operator assembled, factorised whole, the QP's sweeps).
//!
//! `nd_split` is the default: the ring split in two halves factorised in
//! parallel (two threads) and joined through their interface.
//!
//! Run: `cargo bench --bench film2d`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use stiction_solver::film2d::{
    Film2dParams, Film2dSettings, Film2dSolver, Jfo2dFilm, Ordering2d, Pose,
};
use stiction_solver::{JfoScheme, QpMethod};

fn params() -> Film2dParams {
    Film2dParams {
        surface_tension: 0.03,
        ..Default::default()
    }
}

fn repeated_solve(c: &mut Criterion) {
    let mut g = c.benchmark_group("film2d_repeated_solve");
    g.sample_size(20);
    for (n_r, n_phi) in [(64usize, 256usize), (128, 512)] {
        for (name, ordering, supernodal, split) in [
            ("nd_split", Ordering2d::NestedDissection, Some(true), true),
            (
                "nd_supernodal",
                Ordering2d::NestedDissection,
                Some(true),
                false,
            ),
            (
                "nd_simplicial",
                Ordering2d::NestedDissection,
                Some(false),
                false,
            ),
            ("amd_supernodal", Ordering2d::Amd, Some(true), false),
            ("amd_simplicial", Ordering2d::Amd, Some(false), false),
            ("natural_supernodal", Ordering2d::Natural, Some(true), false),
        ] {
            let mut solver = Film2dSolver::new(
                params(),
                Film2dSettings {
                    n_r,
                    n_phi,
                    grading: 1.0,
                    ordering,
                    supernodal,
                    split,
                },
            )
            .unwrap();
            eprintln!(
                "{n_r}x{n_phi} {name}: {} unknowns, factor nnz {}",
                solver.unknowns(),
                solver.factor_nnz()
            );
            let mut k = 0u32;
            g.bench_function(format!("{n_r}x{n_phi}_{name}"), |b| {
                b.iter(|| {
                    k += 1;
                    let t = 1e-3 * (k % 7) as f64 / 7.0;
                    let pose = Pose {
                        gap: 25.4e-6,
                        tilt_x: t,
                        tilt_y: 0.5 * t,
                        gap_rate: 1e-3,
                        tilt_rate_x: 0.1,
                        tilt_rate_y: 0.0,
                        p_suction: 2.2e5,
                        p_cylinder: 2e5,
                    };
                    black_box(solver.solve(&pose).unwrap().force)
                })
            });
        }
    }
    g.finish();
}

/// The `reynolds` cavitating film at 64 x 256, warm: each call moves the
/// pose a little (tilt 1.00 / 1.01 mrad, opening at 5 mm/s) and starts the
/// active set from the previous call's.
fn cavitating_solve(c: &mut Criterion) {
    let mut g = c.benchmark_group("film2d_cavitating_solve");
    g.sample_size(20);
    let mut solver = Film2dSolver::new(
        params(),
        Film2dSettings {
            n_r: 64,
            n_phi: 256,
            ..Default::default()
        },
    )
    .unwrap();
    let pose = |k: u32| Pose {
        gap: 25.4e-6,
        tilt_x: if k % 2 == 0 { 1e-3 } else { 1.01e-3 },
        tilt_y: 0.0,
        gap_rate: 5e-3,
        tilt_rate_x: 0.0,
        tilt_rate_y: 0.0,
        p_suction: 2e5,
        p_cylinder: 2e5,
    };
    let mut active = Vec::new();
    let mut k = 0u32;
    g.bench_function("64x256_warm_active_set", |b| {
        b.iter(|| {
            k += 1;
            let sol = solver
                .solve_reynolds(&pose(k), 30e3, QpMethod::ActiveSet, &mut active)
                .unwrap();
            black_box((sol.force, sol.qp_iterations))
        })
    });
    let sweeps = solver
        .solve_reynolds(&pose(k + 1), 30e3, QpMethod::ActiveSet, &mut active)
        .unwrap()
        .qp_iterations;
    eprintln!("64x256 warm active set: {sweeps} sweeps per call");
    g.sample_size(10);
    g.bench_function("64x256_clarabel", |b| {
        b.iter(|| {
            let mut fresh = Vec::new();
            let sol = solver
                .solve_reynolds(&pose(0), 30e3, QpMethod::Clarabel, &mut fresh)
                .unwrap();
            black_box((sol.force, sol.qp_iterations))
        })
    });
    // The jfo film along its trajectory: the tilted plate (1 mrad) opening
    // at 5 mm/s from a full film, a step of 1 us per call (committed, the
    // active set warm from the last step), after 20 steps (the cavity open).
    let mut jfo = Jfo2dFilm::new(
        params(),
        Film2dSettings {
            n_r: 64,
            n_phi: 256,
            ..Default::default()
        },
        30e3,
        QpMethod::ActiveSet,
        JfoScheme::Bdf2,
    )
    .unwrap();
    let dt = 1e-6;
    let at = |step: u32| Pose {
        gap: 25.4e-6 + 5e-3 * dt * f64::from(step),
        ..pose(0)
    };
    jfo.reset_full_film(&at(0)).unwrap();
    let mut step = 0u32;
    for _ in 0..20 {
        step += 1;
        jfo.step(&at(step), dt).unwrap();
        jfo.commit();
    }
    g.sample_size(20);
    g.bench_function("64x256_jfo_step", |b| {
        b.iter(|| {
            step += 1;
            let sol = jfo.step(&at(step), dt).unwrap();
            let out = (sol.force, sol.qp_iterations);
            jfo.commit();
            black_box(out)
        })
    });
    step += 1;
    let s = jfo.step(&at(step), dt).unwrap();
    eprintln!(
        "64x256 jfo step: {} sweeps, cavitated area {:.3} after {step} steps",
        s.qp_iterations, s.cavitated_area_fraction
    );
    g.finish();
}

criterion_group!(benches, repeated_solve, cavitating_solve);
criterion_main!(benches);
