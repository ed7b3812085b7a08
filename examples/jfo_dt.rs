//! Time-step convergence of the mass-conserving JFO model on the sinusoidal
//! squeeze of the validation suite: `cargo run --release --example jfo_dt`.
use stiction_solver::film::squeeze;
use stiction_solver::{CavitationModel, FilmParams, FilmSettings};
use stiction_validation::suite::sine_squeeze;

fn main() {
    let params = FilmParams::new(7e-3, 8.4e-3, 0.38);
    for t_end in [2e-3, 4e-3, 6e-3, 1e-2] {
        let run = |dt: f64| {
            let r = sine_squeeze(CavitationModel::Jfo, dt, t_end);
            let mut last = None;
            let mut impulse = 0.0;
            squeeze::run(params, FilmSettings::default().elements(100), &r, |rec| {
                impulse += rec.f_film * dt;
                last = Some(*rec);
                Ok(())
            })
            .unwrap();
            let l = last.unwrap();
            (l.f_film, l.oil_volume, impulse, l.cavity_inner.is_some())
        };
        let reference = run(t_end / 25600.0);
        let mut prev: Option<(f64, f64, f64)> = None;
        for k in [50.0, 100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0] {
            let r = run(t_end / k);
            let e = (
                (r.0 - reference.0).abs(),
                (r.1 - reference.1).abs() / reference.1,
                (r.2 - reference.2).abs(),
            );
            let o = prev
                .map(|p| {
                    format!(
                        "{:.2} {:.2} {:.2}",
                        (p.0 / e.0).log2(),
                        (p.1 / e.1).log2(),
                        (p.2 / e.2).log2()
                    )
                })
                .unwrap_or_default();
            println!("t_end {t_end:e} dt=t/{k}: F err {:.3e} vol err {:.3e} impulse err {:.3e} cavitated {} | orders {o}", e.0, e.1, e.2, r.3);
            prev = Some(e);
        }
    }
}
