//! The whole default run (SPEC section 7, TDC to 240 deg): the FEM film on
//! 40 and 200 P1 elements, the closed-form film, and the FEM film on a
//! (barely) coned seat, which cannot use the flat seat's exact h^3 scaling
//! and refactors at every film evaluation.
//!
//! Run: `cargo bench --bench run`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use stiction_solver::case::Case;
use stiction_solver::film_model::{FemFilm, FilmForceModel};
use stiction_solver::simulation::Simulation;
use stiction_validation::closed_form_film::ClosedFormFilm;

fn run_case(case: &Case, closed_form: bool) -> f64 {
    let (params, settings) = case.film().unwrap();
    let mut model: Box<dyn FilmForceModel> = if closed_form {
        Box::new(ClosedFormFilm::new(params).unwrap())
    } else {
        let (cav, p_cav, qp) = case.cavitation().unwrap();
        Box::new(FemFilm::new(params, settings, cav, p_cav, qp).unwrap())
    };
    let mut sim = Simulation {
        compressor: case.compressor().unwrap(),
        valve: case.valve().unwrap(),
        initial_gap: case.film.initial_thickness_m,
        rupture: case.rupture().unwrap(),
        film: Some(model.as_mut()),
        end_deg: case.run.end_deg,
        profile_angles_deg: vec![],
        rtol: case.run.rtol,
        event_tolerance: case.run.event_tolerance_s,
        max_step_deg: case.run.max_step_deg,
        fixed_step: None,
    };
    sim.run(|_| Ok(()), |_, _| Ok(()))
        .unwrap()
        .rupture_deg
        .unwrap()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("default_run");
    g.sample_size(10);
    for n in [40usize, 200] {
        let mut case = Case::default();
        case.film.elements = n;
        g.bench_function(format!("fem_{n}"), |b| {
            b.iter(|| black_box(run_case(&case, false)))
        });
    }
    let case = Case::default();
    g.bench_function("closed_form", |b| {
        b.iter(|| black_box(run_case(&case, true)))
    });
    let mut cone = Case::default();
    cone.film.seat = "cone:0.01".into();
    g.bench_function("fem_200_cone_0.01deg", |b| {
        b.iter(|| black_box(run_case(&cone, false)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
