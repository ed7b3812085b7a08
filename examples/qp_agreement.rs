//! Pressure agreement of clarabel (raw and polished) with the exact
//! active-set solution of the `reynolds` cavitation QP, by mesh size and
//! interior-point tolerance: `cargo run --release --example qp_agreement`.
use stiction_solver::{CavitatingFilm, FilmSettings, QpMethod, QpSettings};
use stiction_validation::cavity::ReynoldsCavity;

fn main() {
    let (params, st) = ReynoldsCavity::opening_case().film();
    for polish in [false, true] {
        for tol in [1e-10, 1e-12] {
            for n in [64, 256, 1024] {
                let settings = FilmSettings::default().elements(n);
                let exact = QpSettings {
                    method: QpMethod::ActiveSet,
                    ..Default::default()
                };
                let mut a = CavitatingFilm::new(params, settings, 3e4, exact).unwrap();
                let qp = QpSettings {
                    tolerance: tol,
                    polish,
                    ..Default::default()
                };
                let mut c = CavitatingFilm::new(params, settings, 3e4, qp).unwrap();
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
                            "polish {polish:5} tol {tol:e} N {n:4}: max |dp|/max p = {:.3e}, dF/F = {:.3e}, {} IPM iterations",
                            d / pmax,
                            (pa.f_film - pc.f_film).abs() / pa.f_film.abs(),
                            pc.qp_iterations
                        );
                    }
                    Err(e) => println!("polish {polish} tol {tol:e} N {n}: {e}"),
                }
            }
        }
    }
}
