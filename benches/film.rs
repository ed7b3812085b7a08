//! One film solve at N = 64, 256, 1024, 4096 (P1, representative case):
//! the first solve (mesh, quadrature data, symbolic analysis and solve), the
//! repeated solve (numeric refactorisation with the symbolic analysis
//! reused: the gap changes between calls), and the same repeated solve with
//! the Thomas sweep in place of faer, which is the floor for a tridiagonal
//! system. The `kernel` group times the linear algebra alone: factor + one
//! right-hand side of the interior system.
//!
//! Run: `cargo bench --bench film`.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use stiction_solver::film::linalg::{thomas_solve, TridiagonalCholesky};
use stiction_solver::{
    FilmParams, FilmSettings, FilmSolution, FilmSolver, FilmState, LinearSolver,
};

const SIZES: [usize; 4] = [64, 256, 1024, 4096];

fn params() -> FilmParams {
    FilmParams::new(7e-3, 8.4e-3, 0.38)
}

fn state(gap: f64) -> FilmState {
    FilmState {
        gap,
        gap_rate: 1e-3,
        p_suction: 2e5,
        p_cylinder: 1.8e5,
    }
}

fn film(c: &mut Criterion) {
    let mut g = c.benchmark_group("film_solve");
    for n in SIZES {
        g.bench_with_input(BenchmarkId::new("first", n), &n, |b, &n| {
            b.iter(|| {
                let mut s = FilmSolver::new(params(), FilmSettings::default().elements(n)).unwrap();
                black_box(s.solve(&state(25.4e-6)).unwrap().f_film)
            })
        });
        for (name, kind) in [
            ("repeated", LinearSolver::Cholesky),
            ("repeated_thomas", LinearSolver::Thomas),
        ] {
            let mut s = FilmSolver::new(
                params(),
                FilmSettings::default().elements(n).linear_solver(kind),
            )
            .unwrap();
            let mut out = FilmSolution::default();
            let mut k = 0u64;
            g.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| {
                    // A new gap every call: assembly and numeric factorisation each time.
                    k += 1;
                    let gap = 25.4e-6 * (1.0 + 1e-3 * (k % 7) as f64);
                    s.solve_into(&state(gap), &mut out).unwrap();
                    black_box(out.f_film)
                })
            });
        }
    }
    g.finish();
}

fn kernel(c: &mut Criterion) {
    let mut g = c.benchmark_group("kernel_factor_solve");
    for n in SIZES {
        let m = n - 1;
        let diag: Vec<f64> = (0..m).map(|i| 2.0 + 1e-3 * i as f64).collect();
        let upper = vec![-1.0; m - 1];
        let rhs: Vec<f64> = (0..m).map(|i| (i as f64).sin()).collect();
        let mut chol = TridiagonalCholesky::new(m).unwrap();
        let mut x = rhs.clone();
        g.bench_with_input(BenchmarkId::new("faer_cholesky", n), &n, |b, _| {
            b.iter(|| {
                chol.factorize(&diag, &upper).unwrap();
                x.copy_from_slice(&rhs);
                chol.solve_in_place(&mut x, 1);
                black_box(x[0])
            })
        });
        let mut scratch = vec![0.0; 2 * m];
        g.bench_with_input(BenchmarkId::new("thomas", n), &n, |b, _| {
            b.iter(|| {
                x.copy_from_slice(&rhs);
                thomas_solve(&diag, &upper, &mut x, &mut scratch).unwrap();
                black_box(x[0])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, film, kernel);
criterion_main!(benches);
