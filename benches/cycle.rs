//! The compressor cycle of the default case (docs/model.md, the compressor
//! cycle), the simulation alone (films built once outside the timing, no
//! rows, no profiles), from TDC to periodic steady state:
//!
//! * `cycle_to_pss/fixed`: both valves on FEM films (200 P1), fixed film
//!   memory (the default);
//! * `cycle_to_pss/ideal_discharge`: the suction valve on its film, the
//!   ideal discharge;
//! * `cycle_to_pss/squeeze_reynolds`: squeezed films with `reynolds`
//!   cavitation (active set).
//!
//! The time per cycle is the figure over the cycles run (reported by the
//! bench as `cycles`); `stiction cycle` as a whole process and PDSim side
//! by side are in BENCHMARKS.md.
//!
//! Run: `cargo bench --bench cycle`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use stiction_solver::case::{Case, DischargeKind};
use stiction_solver::cycle::{Cycle, CycleRun};
use stiction_solver::stroke::film_model::FilmForceModel;
use stiction_validation::closed_form_film::film_for_case;

/// The default case without rows and profiles, with overrides.
fn case(sets: &[&str]) -> Case {
    let mut c = Case::default();
    c.run.profile_angles_deg.clear();
    c.run.output = "none".into();
    for s in sets {
        c.set(s).unwrap();
    }
    c
}

fn bench_cycle(
    g: &mut criterion::BenchmarkGroup<criterion::measurement::WallTime>,
    name: &str,
    c: &Case,
) {
    let mut suction = film_for_case(c).unwrap();
    let mut discharge = match c.discharge_kind().unwrap() {
        DischargeKind::Dynamic => film_for_case(&c.discharge_view().unwrap()).unwrap(),
        DischargeKind::Ideal => None,
    };
    let mut once = |s: &mut Option<Box<dyn FilmForceModel>>,
                    d: &mut Option<Box<dyn FilmForceModel>>|
     -> CycleRun {
        let mut cycle = Cycle::from_case(
            c,
            s.as_deref_mut().map(|f| f as &mut dyn FilmForceModel),
            d.as_deref_mut().map(|f| f as &mut dyn FilmForceModel),
        )
        .unwrap();
        cycle.run(|_, _| {}).unwrap()
    };
    let r = once(&mut suction, &mut discharge);
    println!(
        "{name}: {} cycles, periodic {}, {} steps",
        r.cycles.len(),
        r.periodic,
        r.stats.steps
    );
    g.bench_function(name, |b| {
        b.iter(|| black_box(once(&mut suction, &mut discharge)))
    });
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

criterion_group!(benches, cycle_to_pss);
criterion_main!(benches);
