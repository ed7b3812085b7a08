//! The whole default run (SPEC section 7, TDC to 240 deg): the FEM film on
//! 40 and 200 P1 elements, the closed-form film, and the FEM film on a
//! (barely) coned seat, which cannot use the flat seat's exact h^3 scaling
//! and refactors at every film evaluation.
//!
//! Run: `cargo bench --bench run`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use stiction_solver::case::Case;
use stiction_solver::stroke::simulation::Simulation;
use stiction_validation::closed_form_film::film_for_case;

fn run_case(case: &Case) -> f64 {
    let mut model = film_for_case(case).unwrap().unwrap();
    let mut sim = Simulation::from_case(case, Some(model.as_mut())).unwrap();
    sim.run(|_| Ok(()), |_, _| Ok(()))
        .unwrap()
        .rupture_deg
        .unwrap()
}

/// The default case without profile output.
fn default_case() -> Case {
    let mut c = Case::default();
    c.run.profile_angles_deg.clear();
    c
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("default_run");
    g.sample_size(10);
    for n in [40usize, 200] {
        let mut case = default_case();
        case.film.elements = n;
        g.bench_function(format!("fem_{n}"), |b| {
            b.iter(|| black_box(run_case(&case)))
        });
    }
    let mut case = default_case();
    case.film.model = "closed-form".into();
    g.bench_function("closed_form", |b| b.iter(|| black_box(run_case(&case))));
    let mut cone = default_case();
    cone.film.seat = "cone:0.01".into();
    g.bench_function("fem_200_cone_0.01deg", |b| {
        b.iter(|| black_box(run_case(&cone)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
