//! The cost of a CoolProp state update for the input pairs the cylinder
//! uses (R404A near suction), with the Helmholtz backend and a tabular one,
//! and a parallel batch on 1 and 2 threads (each thread its own state).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rayon::prelude::*;
use stiction_fluid::{Input, Output, State};

fn updates(c: &mut Criterion) {
    let mut g = c.benchmark_group("r404a");
    for backend in ["HEOS", "BICUBIC&HEOS"] {
        let mut s = State::new("R404A", backend).expect("R404A");
        s.update(Input::PT, 2e5, 253.0).expect("suction state");
        let (rho, u, h, entropy) = (
            s.get(Output::Dmass).unwrap(),
            s.get(Output::Umass).unwrap(),
            s.get(Output::Hmass).unwrap(),
            s.get(Output::Smass).unwrap(),
        );
        let _ = h;
        let name = backend.replace('&', "+");
        let mut k = 0u64;
        // A slightly different state each time: no cached answer.
        let mut wobble = move || {
            k += 1;
            1.0 + 1e-6 * (k % 97) as f64
        };
        g.bench_function(format!("{name}/DmassT"), |b| {
            b.iter(|| {
                s.update(Input::DmassT, black_box(rho * wobble()), 253.0)
                    .unwrap()
            })
        });
        g.bench_function(format!("{name}/DmassT+P,u,h,cv,dPdT"), |b| {
            b.iter(|| {
                s.update(Input::DmassT, black_box(rho * wobble()), 253.0)
                    .unwrap();
                let p = s.get(Output::P).unwrap();
                let u = s.get(Output::Umass).unwrap();
                let h = s.get(Output::Hmass).unwrap();
                let cv = s.get(Output::Cvmass).unwrap();
                let d = s.partial(Output::P, Output::T, Output::Dmass).unwrap();
                black_box(p + u + h + cv + d)
            })
        });
        g.bench_function(format!("{name}/PT"), |b| {
            b.iter(|| {
                s.update(Input::PT, black_box(2e5 * wobble()), 253.0)
                    .unwrap()
            })
        });
        if backend != "HEOS" {
            // Tabular backends take neither (rho, s) nor (rho, u).
            continue;
        }
        g.bench_function(format!("{name}/DmassSmass"), |b| {
            b.iter(|| {
                s.update(Input::DmassSmass, black_box(rho * wobble()), entropy)
                    .unwrap()
            })
        });
        g.bench_function(format!("{name}/DmassUmass"), |b| {
            b.iter(|| {
                s.update(Input::DmassUmass, black_box(rho * wobble()), u)
                    .unwrap()
            })
        });
    }
    g.bench_function("HEOS/new_state", |b| {
        b.iter(|| State::new("R404A", "HEOS").unwrap())
    });
    g.finish();

    // 20,000 independent (rho, T) updates split over the pool's threads.
    let mut g = c.benchmark_group("r404a_parallel");
    g.sample_size(10);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        g.bench_function(format!("20000_DmassT/{threads}_threads"), |b| {
            b.iter(|| {
                pool.install(|| {
                    (0..threads)
                        .into_par_iter()
                        .map(|part| {
                            let mut s = State::new("R404A", "HEOS").unwrap();
                            let mut sum = 0.0;
                            for i in (part..20_000).step_by(threads) {
                                s.update(Input::DmassT, 9.0 + 1e-4 * i as f64, 253.0)
                                    .unwrap();
                                sum += s.get(Output::P).unwrap();
                            }
                            sum
                        })
                        .sum::<f64>()
                })
            })
        });
    }
    g.finish();
}

criterion_group!(benches, updates);
criterion_main!(benches);
