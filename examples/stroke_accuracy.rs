//! Accuracy and work of the stroke's integrators against the converged run
//! (the default integrators at rtol 1e-11, events to 1e-13 s): rupture,
//! first impact and closing angles (deg), first-opening peak velocity and
//! spring force (relative), impacts, steps, rejected steps, right-hand-side
//! and Jacobian evaluations, for the FEM (200 P1) and closed-form films over
//! a range of rtol and each method.
//!
//! Run: `cargo run --release --example stroke_accuracy`

use std::time::Instant;

use stiction_solver::case::Case;
use stiction_solver::stroke::{Simulation, Summary};
use stiction_validation::closed_form_film::film_for_case;

fn run(base: &Case, sets: &[String]) -> (Summary, f64) {
    let mut case = base.clone();
    for s in sets {
        case.set(s).expect("a valid override");
    }
    let t0 = Instant::now();
    let mut model = film_for_case(&case).expect("a valid case").expect("a film");
    let mut sim = Simulation::from_case(&case, Some(model.as_mut())).expect("a valid case");
    let s = sim
        .run(|_| Ok(()), |_, _| Ok(()))
        .expect("the run succeeds");
    (s, t0.elapsed().as_secs_f64())
}

fn main() {
    for film in ["fem", "closed-form"] {
        let mut base = Case::default();
        base.run.output = "none".into();
        base.run.profile_angles_deg.clear();
        base.film.model = film.into();
        let (r, _) = run(
            &base,
            &[
                "run.rtol=1e-11".into(),
                "run.event_tolerance_s=1e-13".into(),
            ],
        );
        println!(
            "\n{film} film, reference: rupture {:.9} deg, first impact {:.9} deg, closing {:.9} deg, \
             peak velocity {:.10} m/s, spring force {:.9} N, {} impacts, {} steps",
            r.rupture_deg.unwrap_or(f64::NAN),
            r.first_impact_deg.unwrap_or(f64::NAN),
            r.closing_deg.unwrap_or(f64::NAN),
            r.max_velocity_first_opening,
            r.max_spring_force_first_opening,
            r.impacts,
            r.steps
        );
        println!("| method | rtol | rupture (deg) | first impact (deg) | closing (deg) | peak velocity (rel) | peak spring force (rel) | impacts | steps | rejected | rhs | Jacobians | time (ms) |");
        println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
        for (method, rtols) in [
            ("radau5-dopri5", &[1e-4, 1e-5, 1e-6, 1e-7, 1e-8][..]),
            ("radau5", &[1e-6][..]),
            ("sdirk2", &[1e-6][..]),
        ] {
            for &rtol in rtols {
                let (s, wall) = run(
                    &base,
                    &[format!("run.method={method}"), format!("run.rtol={rtol}")],
                );
                let d = |a: Option<f64>, b: Option<f64>| match (a, b) {
                    (Some(a), Some(b)) => format!("{:.1e}", (a - b).abs()),
                    _ => "-".into(),
                };
                println!(
                    "| {method} | {rtol:e} | {} | {} | {} | {:.1e} | {:.1e} | {} | {} | {} | {} | {} | {:.2} |",
                    d(s.rupture_deg, r.rupture_deg),
                    d(s.first_impact_deg, r.first_impact_deg),
                    d(s.closing_deg, r.closing_deg),
                    (s.max_velocity_first_opening / r.max_velocity_first_opening - 1.0).abs(),
                    (s.max_spring_force_first_opening / r.max_spring_force_first_opening - 1.0)
                        .abs(),
                    s.impacts,
                    s.steps,
                    s.rejected_steps,
                    s.rhs_evaluations,
                    s.jacobian_evaluations,
                    wall * 1e3
                );
            }
        }
    }
}
