//! The cavitation models (docs/model.md, cavitation) against the semi-analytic free
//! boundary, the full film, each other, and their conservation properties.

use proptest::prelude::*;
use stiction_solver::film::squeeze::{self, SqueezeRecord};
use stiction_solver::{
    CavitatingFilm, CavitationModel, ElementOrder, FilmParams, FilmSettings, FilmSolver, FilmState,
    JfoScheme, QpMethod, QpSettings, SolverError,
};
use stiction_validation::cavity::ReynoldsCavity;

fn params() -> FilmParams {
    FilmParams::new(7e-3, 8.4e-3, 0.38)
}

/// The valve opening at 5 mm/s with the cylinder 50 kPa below suction: the
/// full-film pressure would fall to about -3 bar, so the film cavitates.
fn opening() -> FilmState {
    FilmState {
        gap: 25.4e-6,
        gap_rate: 5e-3,
        p_suction: 2e5,
        p_cylinder: 1.5e5,
    }
}

const P_CAV: f64 = 3e4;

fn active_set() -> QpSettings {
    QpSettings {
        method: QpMethod::ActiveSet,
        ..Default::default()
    }
}

fn exact() -> ReynoldsCavity {
    ReynoldsCavity::opening_case()
}

#[test]
fn reynolds_converges_to_the_free_boundary_solution() {
    let ex = exact();
    let cav = ex.cavity().expect("the case cavitates");
    let f = ex.film_force(&cav);
    let land = 1.4e-3;
    let mut rows = Vec::new();
    for n in [16usize, 32, 64, 128, 256, 512, 1024] {
        let mut s = CavitatingFilm::new(
            params(),
            FilmSettings::default().elements(n),
            P_CAV,
            active_set(),
        )
        .unwrap();
        let sol = s.solve_reynolds(&opening()).unwrap();
        let ef = (sol.f_film / f - 1.0).abs();
        let ea = (sol.cavity_inner.unwrap() - cav.inner).abs() / land;
        let eb = (sol.cavity_outer.unwrap() - cav.outer).abs() / land;
        println!("N = {n:5}: force {ef:.3e}, inner edge {ea:.3e}, outer edge {eb:.3e} (of the land width)");
        rows.push((n as f64, ef, ea.max(eb)));
    }
    // The target: 1e-4 at N = 1024 (measured 2.4e-6).
    assert!(rows[6].1 <= 1e-4);
    // Least-squares orders over N = 16..1024. The error of a free boundary
    // problem oscillates with the edge's position inside its cell, so the
    // successive-ratio orders scatter (measured force 1.3 to 3.0); the
    // fitted ones are measured at 2.07 (force) and 2.5 (edges).
    let fit = |k: usize| {
        let xs: Vec<f64> = rows.iter().map(|r| r.0.ln()).collect();
        let ys: Vec<f64> = rows
            .iter()
            .map(|r| if k == 1 { r.1.ln() } else { r.2.ln() })
            .collect();
        let (mx, my) = (xs.iter().sum::<f64>() / 7.0, ys.iter().sum::<f64>() / 7.0);
        -xs.iter()
            .zip(&ys)
            .map(|(x, y)| (x - mx) * (y - my))
            .sum::<f64>()
            / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>()
    };
    let (pf, pe) = (fit(1), fit(2));
    println!("fitted orders: force {pf:.2}, edges {pe:.2}");
    assert!(pf > 1.8, "force order {pf}");
    assert!(pe > 1.8, "edge order {pe}");
    // Edges within a tenth of an element from N = 64 on.
    for r in &rows[2..] {
        assert!(r.2 < 0.1 / r.0, "edge error {} at N = {}", r.2, r.0);
    }
}

#[test]
fn with_p_cav_below_the_full_film_minimum_the_full_film_comes_back() {
    let st = FilmState {
        gap_rate: 1e-3,
        p_cylinder: 2e5,
        ..opening()
    };
    for n in [40usize, 200] {
        let full = FilmSolver::new(params(), FilmSettings::default().elements(n))
            .unwrap()
            .solve(&st)
            .unwrap();
        let p_cav = full.p_min - 1000.0;
        for (qp, tol) in [(active_set(), 1e-13), (QpSettings::default(), 1e-10)] {
            let mut c =
                CavitatingFilm::new(params(), FilmSettings::default().elements(n), p_cav, qp)
                    .unwrap();
            let sol = c.solve_reynolds(&st).unwrap();
            assert!(sol.cavity_inner.is_none() && sol.cavitated_nodes == 0);
            for (a, b) in sol.pressure.iter().zip(&full.pressure) {
                assert!(
                    (a - b).abs() <= tol * b.abs(),
                    "{:?}: {a} vs {b}",
                    qp.method
                );
            }
            assert!((sol.f_film / full.f_film - 1.0).abs() <= 10.0 * tol);
        }
    }
}

fn sine_run(
    model: CavitationModel,
    dt: f64,
    t_end: f64,
) -> (Vec<SqueezeRecord>, squeeze::SqueezeSummary) {
    sine_run_with(model, JfoScheme::Bdf2, dt, t_end)
}

fn sine_run_with(
    model: CavitationModel,
    scheme: JfoScheme,
    dt: f64,
    t_end: f64,
) -> (Vec<SqueezeRecord>, squeeze::SqueezeSummary) {
    let mut run = stiction_validation::suite::sine_squeeze(model, dt, t_end);
    run.scheme = scheme;
    let mut rows = Vec::new();
    let summary = squeeze::run(params(), FilmSettings::default().elements(100), &run, |r| {
        rows.push(*r);
        Ok(())
    })
    .unwrap();
    (rows, summary)
}

#[test]
fn jfo_conserves_oil_to_round_off_over_a_sinusoidal_run() {
    let (rows, summary) = sine_run(CavitationModel::Jfo, 2e-5, 0.02);
    assert!(
        rows.iter().any(|r| r.cavity_inner.is_some()),
        "the run must cavitate"
    );
    assert!(
        rows.last().unwrap().cavity_inner.is_none()
            || rows.iter().filter(|r| r.cavity_inner.is_some()).count() < rows.len()
    );
    println!(
        "max relative balance error per step: {:.3e}",
        summary.max_relative_balance_error
    );
    assert!(summary.max_relative_balance_error <= 1e-10);
    // Swift–Stieber does not conserve: its defect is visible.
    let (_, rs) = sine_run(CavitationModel::Reynolds, 2e-5, 0.02);
    println!(
        "reynolds: max relative balance error {:.3e}",
        rs.max_relative_balance_error
    );
    assert!(rs.max_relative_balance_error > 1e3 * summary.max_relative_balance_error);
}

#[test]
fn jfo_first_step_from_a_full_film_is_reynolds() {
    let st = opening();
    let dt = 1e-5;
    for qp in [active_set(), QpSettings::default()] {
        let mut j = CavitatingFilm::new(params(), FilmSettings::default().elements(120), P_CAV, qp)
            .unwrap();
        let h0 = st.gap - st.gap_rate * dt;
        j.reset_full_film(h0).unwrap();
        let js = j.step_jfo(&st, dt).unwrap();
        let mut r = CavitatingFilm::new(params(), FilmSettings::default().elements(120), P_CAV, qp)
            .unwrap();
        let rs = r.solve_reynolds(&st).unwrap();
        assert!(rs.cavitated_nodes > 0);
        // Identical QPs up to the rounding of (h - h0)/dt.
        for (a, b) in js.pressure.iter().zip(&rs.pressure) {
            assert!((a - b).abs() <= 1e-9 * 2e5, "{:?}: {a} vs {b}", qp.method);
        }
    }
}

#[test]
fn jfo_converges_at_second_order_with_bdf2_and_first_with_euler() {
    // At t = 2 ms the film is cavitated. The oil volume and the impulse
    // (the integral of the force) converge at the scheme's order; the force
    // itself jumps where a node refills and converges at first order only
    // (the validation suite's jfo-dt-force series), but its jumps integrate
    // away in the impulse.
    let t_end = 2e-3;
    for (scheme, volume_order) in [(JfoScheme::Bdf2, 2.0), (JfoScheme::Euler, 1.0)] {
        let measure = |dt: f64| {
            let (rows, _) = sine_run_with(CavitationModel::Jfo, scheme, dt, t_end);
            let last = *rows.last().unwrap();
            assert!(
                last.cavity_inner.is_some(),
                "the film must be cavitated at t_end"
            );
            let impulse: f64 = rows
                .windows(2)
                .map(|w| 0.5 * (w[0].f_film + w[1].f_film) * (w[1].t - w[0].t))
                .sum();
            (last.oil_volume, impulse)
        };
        let reference = measure(t_end / 12800.0);
        let errs: Vec<(f64, f64)> = [100.0, 200.0, 400.0, 800.0]
            .iter()
            .map(|k| {
                let m = measure(t_end / k);
                ((m.0 - reference.0).abs(), (m.1 - reference.1).abs())
            })
            .collect();
        for w in errs.windows(2) {
            let (ov, oi) = ((w[0].0 / w[1].0).log2(), (w[0].1 / w[1].1).log2());
            println!("jfo {scheme:?} orders: oil volume {ov:.3}, impulse {oi:.3}");
            // Measured: BDF2 oil volume 2.01, 2.01, 2.01, impulse 4.38 (the
            // coarsest pair, pre-asymptotic), 1.95, 1.96; Euler 1.01 to 1.05
            // for both (the reference's own error adds a little at the
            // finest step).
            assert!(
                (ov - volume_order).abs() < 0.1,
                "{scheme:?}: oil volume order {ov}"
            );
            assert!(oi > volume_order - 0.15, "{scheme:?}: impulse order {oi}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The active-set solver and clarabel agree on the pressures. Measured
    /// on the opening case: 4.4e-12 at N = 64, 5.9e-10 at 256, 1.5e-7 at
    /// 1024 (clarabel's accuracy falls with the conditioning, ~N^2); the
    /// property is tested at N = 128.
    #[test]
    fn active_set_agrees_with_clarabel(
        rate in 1e-4f64..2e-2,
        lh in -5.0f64..-4.0,
        pc in 0.5e5f64..2.5e5,
        p_cav in 1e3f64..1.5e5,
        x in 1.1f64..2.0,
    ) {
        let p = FilmParams::new(7e-3, x * 7e-3, 0.38);
        let st = FilmState { gap: 10f64.powf(lh), gap_rate: rate, p_suction: 2e5, p_cylinder: pc };
        let settings = FilmSettings::default().elements(128);
        let mut a = CavitatingFilm::new(p, settings, p_cav, active_set()).unwrap();
        let mut c = CavitatingFilm::new(p, settings, p_cav, QpSettings::default()).unwrap();
        let (sa, sc) = match (a.solve_reynolds(&st), c.solve_reynolds(&st)) {
            (Ok(sa), Ok(sc)) => (sa, sc),
            (Err(SolverError::Parameter { .. }), Err(SolverError::Parameter { .. })) => return Ok(()),
            (ra, rc) => panic!("{ra:?} / {rc:?}"),
        };
        let pmax = sa.pressure.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (x, y) in sa.pressure.iter().zip(&sc.pressure) {
            prop_assert!((x - y).abs() <= 1e-9 * pmax, "{} vs {}", x, y);
        }
    }
}

#[test]
fn bad_cavitation_input_is_an_error() {
    let s = FilmSettings::default().elements(32);
    let e = |r: Result<CavitatingFilm, SolverError>| r.unwrap_err().to_string();
    assert!(e(CavitatingFilm::new(params(), s, -1.0, active_set()))
        .contains("cavitation pressure p_cav (Pa) must be finite and >= 0 (absolute), got -1"));
    assert!(e(CavitatingFilm::new(params(), s, f64::NAN, active_set())).contains("got NaN"));
    assert!(e(CavitatingFilm::new(
        params(),
        s.order(ElementOrder::Quadratic),
        3e4,
        active_set()
    ))
    .contains("P1"));
    let mut c = CavitatingFilm::new(params(), s, 3e5, active_set()).unwrap();
    let err = c.solve_reynolds(&opening()).unwrap_err().to_string();
    assert!(
        err.contains("at most one of the film's boundary pressures") && err.contains("300000"),
        "{err}"
    );
    let mut c = CavitatingFilm::new(params(), s, 3e4, active_set()).unwrap();
    c.reset_full_film(25.4e-6).unwrap();
    for dt in [0.0, -1e-6, f64::NAN] {
        assert!(c
            .step_jfo(&opening(), dt)
            .unwrap_err()
            .to_string()
            .contains("time step dt (s) must be finite and > 0"));
    }
    // One boundary below p_cav is raised, and said so.
    let mut c = CavitatingFilm::new(params(), s, 1.6e5, active_set()).unwrap();
    let sol = c.solve_reynolds(&opening()).unwrap();
    assert!(sol.dirichlet_raised);
    assert_eq!(sol.pressure[32], 1.6e5);
}
