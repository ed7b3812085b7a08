//! The compressor cycle of the default case (docs/model.md, the compressor
//! cycle), the simulation alone (films built once outside the timing, no
//! rows, no profiles), from TDC to periodic steady state:
//!
//! * `cycle_to_pss/fixed`: both valves on FEM films (200 P1), fixed film
//!   memory (the default);
//! * `cycle_to_pss/ideal_discharge`: the suction valve on its film, the
//!   ideal discharge;
//! * `cycle_to_pss/squeeze_reynolds`: squeezed films with `reynolds`
//!   cavitation (active set);
//! * `real_gas_cycle`: the default cycle, perfect gas against R404A
//!   (CoolProp's `HEOS`, every state exact and interpolated, the default).
//!
//! The time per cycle is the figure over the cycles run (reported by the
//! bench as `cycles`); `stiction cycle` as a whole process and PDSim side
//! by side are in BENCHMARKS.md.
//!
//! Run: `cargo bench --bench cycle`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use stiction_solver::case::Case;
use stiction_solver::cycle::{Cycle, CycleRun};
use stiction_validation::cycle_run::{as_dyn, cycle_films};

/// The default case without rows and profiles, with overrides.
fn case(sets: &[&str]) -> Case {
    stiction_validation::cycle_run::quiet_case(sets).unwrap()
}

fn bench_cycle(
    g: &mut criterion::BenchmarkGroup<criterion::measurement::WallTime>,
    name: &str,
    c: &Case,
) {
    let (mut suction, mut discharge) = cycle_films(c).unwrap();
    let mut once = || -> CycleRun {
        let mut cycle = Cycle::from_case(c, as_dyn(&mut suction), as_dyn(&mut discharge)).unwrap();
        cycle.run(|_, _| {}).unwrap()
    };
    let t0 = std::time::Instant::now();
    let r = once();
    println!(
        "{name}: {} cycles, periodic {}, {} steps; the process's first run {:.1} ms",
        r.cycles.len(),
        r.periodic,
        r.stats.steps,
        t0.elapsed().as_secs_f64() * 1e3
    );
    g.bench_function(name, |b| b.iter(|| black_box(once())));
}

fn cycle_to_pss(c: &mut Criterion) {
    let mut g = c.benchmark_group("cycle_to_pss");
    g.sample_size(20);
    bench_cycle(&mut g, "fixed", &case(&[]));
    bench_cycle(
        &mut g,
        "ideal_discharge",
        &case(&["discharge_valve.kind=ideal"]),
    );
    bench_cycle(
        &mut g,
        "squeeze_reynolds",
        &case(&[
            "cycle.film_reform=squeeze",
            "film.cavitation=reynolds",
            "film.qp=active-set",
        ]),
    );
    g.finish();
}

/// The default cycle to periodic steady state, perfect gas against R404A
/// (CoolProp, `HEOS`), side by side.
fn real_gas_cycle(c: &mut Criterion) {
    let mut g = c.benchmark_group("real_gas_cycle");
    g.sample_size(10);
    bench_cycle(&mut g, "perfect", &case(&[]));
    bench_cycle(
        &mut g,
        "r404a_heos_exact",
        &case(&["gas.model=coolprop", "gas.interpolate=false"]),
    );
    bench_cycle(&mut g, "r404a_heos", &case(&["gas.model=coolprop"]));
    g.finish();
}

criterion_group!(benches, cycle_to_pss, real_gas_cycle);
criterion_main!(benches);
