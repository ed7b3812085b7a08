//! A Monte Carlo study of the default case, the computation alone: 1000
//! samples (film thickness lognormal, median 25.4 um, s = 0.3; viscosity
//! uniform on 100-1000 cSt; seed 1), each sample's case built from its
//! (seed, i) stream and run to its summary, on 1 and 2 threads (one sample
//! per task, as `stiction montecarlo` runs them).
//!
//! Run: `cargo bench --bench studies`. The whole command, with its durable
//! partial table, is timed in BENCHMARKS.md against these figures.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rayon::prelude::*;
use stiction_solver::case::Case;
use stiction_solver::stroke::{Simulation, Summary};
use stiction_solver::study::montecarlo::MonteCarlo;
use stiction_validation::closed_form_film::film_for_case;

fn run_case(case: &Case) -> Summary {
    let mut model = film_for_case(case).unwrap().unwrap();
    let mut sim = Simulation::from_case(case, Some(model.as_mut())).unwrap();
    sim.run(|_| Ok(()), |_, _| Ok(())).unwrap()
}

fn study() -> (MonteCarlo, Case) {
    let dists = [
        ("film.initial_thickness_m", "lognormal:25.4e-6:0.3"),
        ("film.viscosity_cst", "uniform:100:1000"),
    ]
    .iter()
    .map(|(k, d)| (k.to_string(), d.parse().unwrap()))
    .collect();
    let mut base = Case::default();
    base.run.output = "none".into();
    base.run.profile_angles_deg.clear();
    (MonteCarlo::new(1000, 1, dists).unwrap(), base)
}

fn montecarlo(c: &mut Criterion) {
    let (mc, base) = study();
    let mut g = c.benchmark_group("montecarlo_1000");
    g.sample_size(10);
    g.measurement_time(std::time::Duration::from_secs(25));
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        g.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| {
                pool.install(|| {
                    (0..mc.samples())
                        .into_par_iter()
                        .with_max_len(1)
                        .map(|i| run_case(&mc.case(&base, i).unwrap().1).delay_deg)
                        .collect::<Vec<_>>()
                })
            });
            black_box(());
        });
    }
    g.finish();
}

criterion_group!(benches, montecarlo);
criterion_main!(benches);
