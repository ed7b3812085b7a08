//! Pressure agreement of clarabel and the active-set solver on the
//! `reynolds` cavitation QP: `cargo run --release --example qp_agreement`.
use stiction_solver::{CavitatingFilm, FilmParams, FilmSettings, FilmState, QpMethod, QpSettings};
fn main() {
    let params = FilmParams::new(7e-3, 8.4e-3, 0.38);
    let st = FilmState {
        gap: 25.4e-6,
        gap_rate: 5e-3,
        p_suction: 2e5,
        p_cylinder: 1.5e5,
    };
    for tol in [1e-10, 1e-12, 1e-14] {
        for n in [64, 256, 1024] {
            let mut a = CavitatingFilm::new(
                params,
                FilmSettings::default().elements(n),
                3e4,
                QpSettings {
                    method: QpMethod::ActiveSet,
                    ..Default::default()
                },
            )
            .unwrap();
            let mut c = CavitatingFilm::new(
                params,
                FilmSettings::default().elements(n),
                3e4,
                QpSettings {
                    tolerance: tol,
                    ..Default::default()
                },
            )
            .unwrap();
            let pa = a.solve_reynolds(&st).unwrap();
            match c.solve_reynolds(&st) {
                Ok(pc) => {
                    let pmax = pa.pressure.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    let d = pa
                        .pressure
                        .iter()
                        .zip(&pc.pressure)
                        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                    println!(
                        "tol {tol:e} N {n}: max |dp|/max p = {:.3e}, dF/F = {:.3e}, iters {}",
                        d / pmax,
                        (pa.f_film - pc.f_film).abs() / pa.f_film.abs(),
                        pc.qp_iterations
                    );
                }
                Err(e) => println!("tol {tol:e} N {n}: {e}"),
            }
        }
    }
}
