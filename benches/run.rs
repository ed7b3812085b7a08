//! The whole default stroke (docs/model.md, the representative case, TDC to 240 deg), the
//! simulation alone (no output rows, no profiles):
//!
//! * `default_run`: the closed-form film, the FEM film on 40 and 200 P1
//!   elements, and a (barely) coned seat, which cannot use the flat seat's
//!   exact h^3 scaling and solves at every film evaluation; the default
//!   integrators (Radau IIA(5) on the film, Dopri5 after rupture) and, for
//!   comparison, the former SDIRK2.
//! * `cavitating_run`: `reynolds` and `jfo` with the active-set QP, `jfo`
//!   with clarabel.
//! * `tilting_run`: the 2-D film (`film.model = "fem2d"`, 16 x 64): the
//!   level valve, a rest tilt of 1e-4 rad, `reynolds` (active set) with
//!   a rest tilt of 1e-3 rad, and the mass-conserving `jfo` film level
//!   and at 1e-3 rad.
//!
//! * `real_gas_run`: the default stroke, perfect gas against R404A
//!   (CoolProp, `HEOS` interpolated, the default, and exact, and
//!   `BICUBIC&HEOS`).
//!
//! Run: `cargo bench --bench run`. Steps, evaluations and errors against
//! the converged run: `cargo run --release --example stroke_accuracy`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use stiction_solver::case::Case;
use stiction_solver::stroke::{Simulation, Summary};

use stiction_validation::closed_form_film::film_for_case;

fn run_case(case: &Case) -> Summary {
    let mut model = film_for_case(case).unwrap().unwrap();
    let mut sim = Simulation::from_case(case, Some(model.as_mut())).unwrap();
    sim.run(|_| Ok(()), |_, _| Ok(())).unwrap()
}

/// The default case without rows and profiles, with overrides.
fn case(sets: &[&str]) -> Case {
    stiction_validation::cycle_run::quiet_case(sets).unwrap()
}

fn bench_case(
    g: &mut criterion::BenchmarkGroup<criterion::measurement::WallTime>,
    name: &str,
    c: &Case,
) {
    g.bench_function(name, |b| b.iter(|| black_box(run_case(c))));
}

fn default_run(c: &mut Criterion) {
    let mut g = c.benchmark_group("default_run");
    g.sample_size(20);
    bench_case(&mut g, "closed_form", &case(&["film.model=closed-form"]));
    for n in [40usize, 200] {
        bench_case(
            &mut g,
            &format!("fem_{n}"),
            &case(&[&format!("film.elements={n}")]),
        );
    }
    bench_case(
        &mut g,
        "fem_200_cone_0.01deg",
        &case(&["film.seat=cone:0.01"]),
    );
    g.sample_size(10);
    bench_case(
        &mut g,
        "closed_form_sdirk2",
        &case(&[
            "film.model=closed-form",
            "run.method=sdirk2",
            "run.max_step_deg=0.25",
        ]),
    );
    g.finish();
}

/// The default stroke with the perfect gas and with R404A from CoolProp
/// (Helmholtz and bicubic backends) side by side. The process's first
/// CoolProp state loads the fluid library (about 1.5 s), outside the
/// measured iterations.
fn real_gas_run(c: &mut Criterion) {
    let mut g = c.benchmark_group("real_gas_run");
    g.sample_size(10);
    bench_case(&mut g, "perfect", &case(&[]));
    // Every state from CoolProp, then interpolated (the default): the
    // first stroke builds the patches it enters, the later ones find them.
    let exact = case(&["gas.model=coolprop", "gas.interpolate=false"]);
    let heos = case(&["gas.model=coolprop"]);
    for (name, c) in [("r404a_heos_exact", &exact), ("r404a_heos", &heos)] {
        for pass in ["first", "second"] {
            let (u0, o0) = stiction_fluid::call_counts();
            let t0 = std::time::Instant::now();
            run_case(c);
            let (u1, o1) = stiction_fluid::call_counts();
            println!(
                "{name}, {pass} stroke of the process: {:.2} ms, {} CoolProp updates and {} outputs",
                t0.elapsed().as_secs_f64() * 1e3,
                u1 - u0,
                o1 - o0
            );
        }
    }
    bench_case(&mut g, "r404a_heos_exact", &exact);
    bench_case(&mut g, "r404a_heos", &heos);
    bench_case(
        &mut g,
        "r404a_bicubic",
        &case(&["gas.model=coolprop", "gas.backend=BICUBIC&HEOS"]),
    );
    g.finish();
}

fn cavitating_run(c: &mut Criterion) {
    let mut g = c.benchmark_group("cavitating_run");
    g.sample_size(10);
    bench_case(
        &mut g,
        "reynolds_active_set",
        &case(&["film.cavitation=reynolds", "film.qp=active-set"]),
    );
    bench_case(
        &mut g,
        "jfo_active_set",
        &case(&["film.cavitation=jfo", "film.qp=active-set"]),
    );
    bench_case(
        &mut g,
        "jfo_euler_active_set",
        &case(&["film.cavitation=jfo", "film.jfo_scheme=euler"]),
    );
    bench_case(
        &mut g,
        "jfo_clarabel",
        &case(&["film.cavitation=jfo", "film.qp=clarabel"]),
    );
    g.finish();
}

fn tilting_run(c: &mut Criterion) {
    let mut g = c.benchmark_group("tilting_run");
    g.sample_size(10);
    let fem2d = ["film.model=fem2d", "film.nr=16", "film.nphi=64"];
    let with = |extra: &[&str]| case(&[&fem2d[..], extra].concat());
    bench_case(&mut g, "fem2d_16x64_level", &with(&[]));
    bench_case(
        &mut g,
        "fem2d_16x64_tilt_1e-4",
        &with(&["film.initial_tilt_rad=1e-4"]),
    );
    bench_case(
        &mut g,
        "fem2d_16x64_reynolds_tilt_1e-3",
        &with(&[
            "film.initial_tilt_rad=1e-3",
            "film.cavitation=reynolds",
            "film.qp=active-set",
        ]),
    );
    bench_case(
        &mut g,
        "fem2d_16x64_jfo_level",
        &with(&["film.cavitation=jfo"]),
    );
    bench_case(
        &mut g,
        "fem2d_16x64_jfo_tilt_1e-3",
        &with(&["film.cavitation=jfo", "film.initial_tilt_rad=1e-3"]),
    );
    g.finish();
}

/// The default case as `stiction run` and `stiction.run()` compute it:
/// the 0.05-degree output grid and the four film profiles, kept in memory
/// (no files): the reference of the Python package's 1.1x target.
fn default_run_with_outputs(c: &mut Criterion) {
    let mut g = c.benchmark_group("default_run_with_outputs");
    g.sample_size(50);
    let case = Case::default();
    g.bench_function("fem_200_grid_profiles", |b| {
        b.iter(|| {
            let mut model = film_for_case(&case).unwrap().unwrap();
            let mut sim = Simulation::from_case(&case, Some(model.as_mut())).unwrap();
            let mut rows = Vec::new();
            let mut profiles = Vec::new();
            let s = sim
                .run(
                    |r| {
                        rows.push(*r);
                        Ok(())
                    },
                    |deg, p| {
                        profiles.push((deg, p.clone()));
                        Ok(())
                    },
                )
                .unwrap();
            black_box((s, rows, profiles))
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    default_run,
    cavitating_run,
    tilting_run,
    default_run_with_outputs,
    real_gas_run
);
criterion_main!(benches);
