//! One cavitating `reynolds` solve at N = 64, 256, 1024 (the opening case
//! of the validation suite: P_s = 0.2 MPa, P_c = 0.15 MPa, hdot = 5 mm/s,
//! p_cav = 30 kPa; 35 % of the land cavitates), next to the full-film solve
//! of the same state. Each call changes the gap slightly, as a time step
//! would, so assembly and factorisations run every time; the active-set
//! solver is warm-started from the previous call's cavity, clarabel's data
//! are updated in place.
//!
//! Run: `cargo bench --bench cavitation`.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use stiction_solver::{
    CavitatingFilm, FilmParams, FilmSettings, FilmSolution, FilmSolver, FilmState, QpMethod,
    QpSettings,
};

fn state(k: u64) -> FilmState {
    let gap = 25.4e-6 * (1.0 + 1e-4 * (k % 7) as f64);
    FilmState {
        gap,
        gap_rate: 5e-3,
        p_suction: 2e5,
        p_cylinder: 1.5e5,
    }
}

fn bench(c: &mut Criterion) {
    let params = FilmParams::new(7e-3, 8.4e-3, 0.38);
    let mut g = c.benchmark_group("cavitating_solve");
    for n in [64usize, 256, 1024] {
        let settings = FilmSettings::default().elements(n);
        let mut full = FilmSolver::new(params, settings).unwrap();
        let mut out = FilmSolution::default();
        let mut k = 0u64;
        g.bench_with_input(BenchmarkId::new("full_film", n), &n, |b, _| {
            b.iter(|| {
                k += 1;
                full.solve_into(&state(k), &mut out).unwrap();
                black_box(out.f_film)
            })
        });
        for method in [QpMethod::ActiveSet, QpMethod::Clarabel] {
            let qp = QpSettings {
                method,
                ..Default::default()
            };
            let mut s = CavitatingFilm::new(params, settings, 3e4, qp).unwrap();
            s.solve_reynolds(&state(0)).unwrap(); // warm start / clarabel setup
            let mut k = 0u64;
            g.bench_with_input(
                BenchmarkId::new(format!("reynolds_{}", method.name()), n),
                &n,
                |b, _| {
                    b.iter(|| {
                        k += 1;
                        black_box(s.solve_reynolds(&state(k)).unwrap().f_film)
                    })
                },
            );
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
