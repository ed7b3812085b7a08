//! Mesh convergence of the `reynolds` cavitation model against the
//! semi-analytic free boundary (docs/model.md, cavitation):
//! `cargo run --release --example cavity_convergence`.
use stiction_solver::{CavitatingFilm, FilmSettings, QpMethod, QpSettings};
use stiction_validation::cavity::ReynoldsCavity;

fn main() {
    let c = ReynoldsCavity::opening_case();
    let cav = c.cavity().unwrap();
    let f = c.film_force(&cav);
    println!(
        "exact: a = {:.12e} b = {:.12e} F = {:.12e}",
        cav.inner, cav.outer, f
    );
    let (params, st) = c.film();
    for method in [QpMethod::ActiveSet, QpMethod::Clarabel] {
        let mut prev: Option<(f64, f64, f64)> = None;
        for n in [16, 32, 64, 128, 256, 512, 1024, 2048] {
            let mut s = CavitatingFilm::new(
                params,
                FilmSettings::default().elements(n),
                3e4,
                QpSettings {
                    method,
                    ..Default::default()
                },
            )
            .unwrap();
            let t = std::time::Instant::now();
            let sol = s.solve_reynolds(&st).unwrap();
            let dt = t.elapsed();
            let ea = (sol.cavity_inner.unwrap() - cav.inner).abs() / (c.r_outer - c.r_inner);
            let eb = (sol.cavity_outer.unwrap() - cav.outer).abs() / (c.r_outer - c.r_inner);
            let ef = (sol.f_film / f - 1.0).abs();
            let ord = |e: f64, p: f64| format!("{:.2}", (p / e).log2());
            let (oa, ob, of) = prev
                .map(|(pa, pb, pf)| (ord(ea, pa), ord(eb, pb), ord(ef, pf)))
                .unwrap_or(("-".into(), "-".into(), "-".into()));
            println!("{:>10} N={n:5}: edge a {ea:.3e} ({oa}) edge b {eb:.3e} ({ob}) F {ef:.3e} ({of}) qp it {} [{dt:?}]", method.name(), sol.qp_iterations);
            prev = Some((ea, eb, ef));
        }
    }
}
