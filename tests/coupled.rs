//! The coupled suction stroke (docs/model.md, valve dynamics to the representative case).

mod common;

use std::path::PathBuf;

use stiction_solver::film::cavitation::CavitationModel;
use stiction_solver::integrator::{self, Method, OdeSystem, StepSettings, Tolerances};
use stiction_solver::valve::coupling::{FemFilm, FilmForce, FilmForceModel, Profile};
use stiction_solver::{ElementOrder, FilmParams, FilmSettings, QpSettings, SolverError};
use stiction_validation::closed_form::phi_v;

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stiction-run-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `stiction run` with overrides and returns summary.json.
fn run(name: &str, sets: &[&str]) -> serde_json::Value {
    common::summary("run", &out_dir(name), sets)
}

fn num(v: &serde_json::Value, k: &str) -> f64 {
    v[k].as_f64()
        .unwrap_or_else(|| panic!("{k} missing in {v}"))
}

#[test]
fn without_a_film_the_valve_opens_at_the_ideal_angle() {
    // Zero viscosity, and a film that counts as ruptured from the start.
    for sets in [
        vec!["film.viscosity_cst=0"],
        vec!["rupture.damping_ratio=1e12"],
    ] {
        let s = run("ideal", &sets);
        let (ideal, lift) = (num(&s, "ideal_opening_deg"), num(&s, "lift_off_deg"));
        // Event tolerance 1e-10 s = 1.05e-6 degree at 1750 rpm.
        assert!(
            (lift - ideal).abs() < 1.1e-6,
            "{sets:?}: lift-off {lift} vs ideal {ideal}"
        );
        assert_eq!(num(&s, "rupture_deg"), 0.0);
        assert!(num(&s, "delay_deg").abs() < 1.1e-6);
    }
}

#[test]
fn default_case_reproduces_spec_section_7_and_fem_agrees_with_the_closed_form() {
    let fem = run("fem", &[]);
    let cf = run("cf", &["film.model=closed-form"]);
    // docs/model.md, the representative case: delay 26.5 deg, peak velocity 5.7 m/s, about 0.9 P_s at
    // BDC, closes about 40 deg after BDC, several bounces.
    assert!((num(&fem, "delay_deg") - 26.5).abs() < 0.1, "{fem}");
    assert!((num(&fem, "max_velocity_first_opening_m_s") - 5.7).abs() < 0.05);
    assert!((num(&fem, "cylinder_pressure_at_bdc_pa") / 2e5 - 0.9).abs() < 0.03);
    assert!((num(&fem, "closing_deg") - 220.0).abs() < 5.0);
    assert!(num(&fem, "impacts") >= 3.0);
    // The issue's agreement targets: 0.05 deg and 0.5 %.
    let dr = (num(&fem, "rupture_deg") - num(&cf, "rupture_deg")).abs();
    let dv = (num(&fem, "max_velocity_first_opening_m_s")
        / num(&cf, "max_velocity_first_opening_m_s")
        - 1.0)
        .abs();
    println!("fem vs closed form: rupture {dr:.2e} deg, peak velocity {dv:.2e}");
    assert!(dr < 0.05 && dv < 5e-3);
    // Cylinder mass balance: M - M_rupture against the integrated valve flow.
    assert!(num(&fem, "mass_balance_error") < 1e-8);
    assert!(
        num(&fem, "steps") > 0.0
            && fem["rejected_steps"].is_number()
            && fem["wall_time_s"].is_number()
    );
}

/// Runs `key` over `values` and checks that the delay and the
/// first-opening peak spring force both grow.
fn assert_both_grow(key: &str, values: &[&str]) {
    let mut prev = (0.0, 0.0);
    for v in values {
        let s = run(&format!("{key}{v}"), &[&format!("{key}={v}")]);
        let now = (
            num(&s, "delay_deg"),
            num(&s, "max_spring_force_first_opening_n"),
        );
        println!(
            "{key} = {v}: delay {:.2} deg, first-opening spring force {:.2} N",
            now.0, now.1
        );
        assert!(
            now.0 > prev.0 && now.1 > prev.1,
            "{key} = {v}: {now:?} after {prev:?}"
        );
        prev = now;
    }
}

#[test]
fn delay_and_peak_spring_force_grow_with_viscosity_and_land_ratio() {
    assert_both_grow("film.viscosity_cst", &["100", "400", "1000"]);
    assert_both_grow("valve.land_ratio", &["1.1", "1.2", "1.4"]);
}

#[test]
fn outputs_have_the_documented_columns() {
    let dir = out_dir("files");
    let (code, stdout, err) = common::stiction(&["run", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("delay") && stdout.contains("impacts"));
    let ts = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let header = ts.lines().next().unwrap();
    for col in [
        "t_s",
        "crank_deg",
        "lift_m",
        "velocity_m_s",
        "film_gap_m",
        "p_cyl_pa",
        "f_gas_n",
        "f_surface_n",
        "f_viscous_n",
        "f_spring_n",
        "mdot_kg_s",
        "film_intact",
        "cavity_fraction",
        "tilt_x_rad",
        "tilt_y_rad",
    ] {
        assert!(
            header.split(',').any(|c| c == col),
            "timeseries.csv lacks {col}"
        );
    }
    let pr = std::fs::read_to_string(dir.join("profiles.csv")).unwrap();
    assert!(pr.starts_with("crank_deg,r_m,xi,p_pa,theta_f,phi_rad\n"));
    let angles: std::collections::BTreeSet<String> = pr
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().to_string())
        .collect();
    assert_eq!(angles.len(), 4, "{angles:?}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    // A 1-D film keeps the valve level.
    assert_eq!(summary["tilt_at_rupture_rad"].as_f64(), Some(0.0));
    for k in [
        "rupture_deg",
        "ideal_opening_deg",
        "delay_deg",
        "first_impact_deg",
        "max_velocity_first_opening_m_s",
        "max_spring_force_first_opening_n",
        "max_spring_force_n",
        "min_cylinder_pressure_pa",
        "impacts",
        "steps",
        "rejected_steps",
        "wall_time_s",
    ] {
        assert!(!summary[k].is_null(), "summary.json lacks {k}");
    }
}

#[test]
fn bad_case_files_name_the_key_and_the_value() {
    let dir = out_dir("bad");
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let cases = [
        (
            write("a.toml", "[valve]\nland_ratio = 0.9\n"),
            "valve.land_ratio must be finite and > 1, got 0.9",
        ),
        (
            write("b.toml", "[compressor]\nclearance_ratio = 0\n"),
            "compressor.clearance_ratio must be finite and > 0, got 0",
        ),
        (
            write("c.toml", "[compressor]\nspeed_rpm = -1750.0\n"),
            "compressor.speed_rpm must be finite and > 0, got -1750",
        ),
        (
            write("d.toml", "[compressor]\ndischarge_pressure_pa = 1.5e5\n"),
            "compressor.discharge_pressure_pa must be finite and > suction_pressure_pa, got 150000",
        ),
        (
            write("e.toml", "[valve]\nport_radius = 7e-3\n"),
            "unknown field `port_radius`",
        ),
        (write("f.toml", "[film]\nelements = \"many\"\n"), "elements"),
        (
            write("g.toml", "[film]\ncavitation = \"elrod\"\n"),
            "film.cavitation: cavitation model must be none, reynolds or jfo",
        ),
        (
            write("h.toml", "[valve]\nrestitution = 1.5\n"),
            "valve.restitution must be in [0, 1], got 1.5",
        ),
        (
            write("i.toml", "[run]\nrtol = 1e-1\n"),
            "run.rtol must be in [1e-12, 1e-3], got 0.1",
        ),
        (
            write("j.toml", "[run]\noutput_step_deg = 0\n"),
            "run.output_step_deg must be finite and > 0, got 0",
        ),
        (
            write("k.toml", "[run]\noutput = \"rows\"\n"),
            "run.output must be \"grid\", \"steps\" or \"none\", got \"rows\"",
        ),
        (
            write("l.toml", "[run]\nmax_steps = 2.5\n"),
            "run.max_steps must be a whole number in [1, 1e12], got 2.5",
        ),
        (
            write("m.toml", "[run]\nmethod = \"rk4\"\n"),
            "run.method must be \"radau5-dopri5\", \"radau5\" or \"sdirk2\", got \"rk4\"",
        ),
        (
            write("n.toml", "[run]\njfo_rtol = 1e-4\n"),
            "run.jfo_rtol was removed: the jfo film's time error is now under the integrator's control at run.rtol",
        ),
        (
            write("o.toml", "[film]\njfo_scheme = \"rk4\"\n"),
            "film.jfo_scheme: jfo scheme must be bdf2 or euler, got \"rk4\"",
        ),
    ];
    for (path, expect) in &cases {
        let (code, _, err) = common::stiction(&["run", path, "--out", dir.to_str().unwrap()]);
        assert_eq!(code, 2, "{path}: {err}");
        assert!(err.contains(expect), "{path}: {err:?} lacks {expect:?}");
    }
    let (code, _, err) = common::stiction(&["run", "--set", "valve.mass=1"]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown key valve.mass"), "{err}");
    let (code, out, _) = common::stiction(&["case", "--set", "film.viscosity_cst=100"]);
    assert_eq!(code, 0);
    assert!(out.contains("viscosity_cst = 100.0") && out.contains("[compressor]"));
}

/// Quasi-static squeeze: negligible mass, no spring, fixed pressures, so
/// `c(h) hdot = F` with `c = C/h^3`: `h(t) = h0 / sqrt(1 - 2 F h0^2 t / C)`.
struct QuasiStatic {
    film: FemFilm,
    mass: f64,
    h0: f64,
}

impl OdeSystem for QuasiStatic {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SolverError> {
        let f = self.film.force(self.h0 + y[0], y[1], 2e5, 1.9e5)?;
        out[0] = y[1];
        out[1] = f.f_film / self.mass;
        Ok(())
    }
}

fn quasi_static(method: Method, dt: Option<f64>, t_end: f64) -> (f64, f64) {
    let h0 = 25.4e-6;
    let params = FilmParams::new(7e-3, 8.4e-3, 0.38);
    let settings = FilmSettings::default()
        .elements(64)
        .order(ElementOrder::Quadratic);
    let film = FemFilm::new(
        params,
        settings,
        CavitationModel::None,
        3e4,
        QpSettings::default(),
    )
    .unwrap();
    let mut sys = QuasiStatic {
        film,
        mass: 1e-9,
        h0,
    };
    let f = sys.film.force(h0, 0.0, 2e5, 1.9e5).unwrap().f_gas;
    let c_const = phi_v(1.2) * 3.0 * std::f64::consts::PI * 0.38 * 7e-3f64.powi(4) / 2.0;
    let exact = h0 / (1.0 - 2.0 * f * h0 * h0 * t_end / c_const).sqrt();
    let settings = StepSettings {
        tolerances: Tolerances {
            rtol: 1e-9,
            atol: vec![1e-15, 1e-12],
        },
        h_max: 1e-3,
        h_min: 1e-16,
        fixed_step: dt,
    };
    let mut s = integrator::stepper(method, 2, settings);
    // Start on the quasi-static branch: v = F h0^3 / C.
    let y = integrator::problems::solve_to(
        s.as_mut(),
        &mut sys,
        0.0,
        &[0.0, f * h0.powi(3) / c_const],
        t_end,
        |_| {},
    )
    .unwrap();
    (h0 + y[0], exact)
}

#[test]
fn quasi_static_film_follows_the_exact_squeeze_solution() {
    // Until the gap has doubled: 2 F h0^2 t / C = 3/4 at t = 15.8 ms
    // (F = 1.86 N from P_s - P_c = 10 kPa, C = 5.05e-11 N s m^2).
    let t_end = 15.8e-3;
    for method in [Method::Radau5, Method::Sdirk2] {
        let (h, exact) = quasi_static(method, None, t_end);
        println!(
            "adaptive {method:?}: h = {h:.12e}, exact {exact:.12e}, rel {:.2e}",
            (h / exact - 1.0).abs()
        );
        assert!(
            exact > 1.5 * 25.4e-6,
            "the gap must open substantially: {exact}"
        );
        // P2 on 64 elements: c is exact to ~1e-11; the inertia m/c ~ 3e-13 s.
        assert!((h / exact - 1.0).abs() < 1e-6);
    }
    // Fixed steps: the SDIRK2 order.
    let errs: Vec<f64> = [40.0, 80.0, 160.0]
        .iter()
        .map(|k| {
            let (h, ex) = quasi_static(Method::Sdirk2, Some(t_end / k), t_end);
            (h / ex - 1.0).abs()
        })
        .collect();
    let orders: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("fixed-step errors {errs:?}, orders {orders:?}");
    for o in orders {
        assert!((o - 2.0).abs() < 0.15, "order {o}");
    }
}

/// A film model that fails after a while: the run must stop with the error
/// and keep every record written so far.
struct FailingFilm {
    calls: usize,
}

impl FilmForceModel for FailingFilm {
    fn force(&mut self, gap: f64, rate: f64, p_s: f64, p_c: f64) -> Result<FilmForce, SolverError> {
        self.calls += 1;
        // The resting phase takes about 540 calls; fail inside the film phase.
        if self.calls > 700 {
            return Err(SolverError::Qp("injected failure".into()));
        }
        let c = 2.5e3 * (25.4e-6 / gap).powi(3);
        let g = 0.16 * (p_s - p_c);
        Ok(FilmForce {
            f_gas: g,
            f_surface: 0.0,
            f_viscous: -c * rate,
            f_film: g - c * rate,
            cavity_fraction: 0.0,
        })
    }
    fn damping(&mut self, gap: f64) -> Result<f64, SolverError> {
        Ok(2.5e3 * (25.4e-6 / gap).powi(3))
    }
    fn profile(&mut self, _: f64, _: f64, _: f64, _: f64) -> Result<Option<Profile>, SolverError> {
        Ok(None)
    }
    fn name(&self) -> &'static str {
        "failing"
    }
}

#[test]
fn a_failing_run_stops_with_the_error_and_keeps_its_records() {
    let case = stiction_solver::case::Case::default();
    let mut film = FailingFilm { calls: 0 };
    let mut sim = stiction_solver::stroke::Simulation::from_case(&case, Some(&mut film)).unwrap();
    let mut rows = 0;
    let err = sim
        .run(
            |_| {
                rows += 1;
                Ok(())
            },
            |_, _| Ok(()),
        )
        .unwrap_err();
    assert!(err.to_string().contains("injected failure"), "{err}");
    assert!(rows > 100, "{rows} rows before the failure");
}

#[test]
fn cavitation_shortens_the_delay_and_jfo_follows_reynolds_while_the_film_dilates() {
    // Before rupture the film only dilates: no cavity collapses, so the
    // mass-conserving film matches Swift-Stieber to the jfo step's first
    // order in time. Measured: reynolds 35.27 deg, jfo 35.28 deg; 26.46 deg
    // of delay without cavitation fall to 9.81.
    let r = run("cav-r", &["film.cavitation=reynolds", "film.qp=active-set"]);
    let j = run("cav-j", &["film.cavitation=jfo", "film.qp=active-set"]);
    let (dr, dj) = (num(&r, "delay_deg"), num(&j, "delay_deg"));
    println!("delay: reynolds {dr:.3} deg, jfo {dj:.3} deg");
    assert!(
        dr < 20.0,
        "cavitation must shorten the 26.5 deg delay: {dr}"
    );
    assert!((dr - dj).abs() < 0.05, "{dr} vs {dj}");
    assert!(num(&j, "mass_balance_error") < 1e-8);
}

#[test]
fn a_run_over_its_step_budget_stops_with_a_clear_error_and_keeps_its_outputs() {
    // A 1e-9 kg valve on the 60 kN/m stop spring rings at 8e6 rad/s: without
    // a budget the run would take minutes of tiny steps.
    let dir = out_dir("budget");
    let (code, _, err) = common::stiction(&[
        "run",
        "--set",
        "valve.mass_kg=1e-9",
        "--set",
        "run.max_steps=20000",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("run.max_steps = 20000")
            && err.contains("crank")
            && err.contains("phase: ruptured"),
        "{err}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert!(summary["error"].as_str().unwrap().contains("run.max_steps"));
    // The summary holds what the run did before the budget ran out.
    assert!(num(&summary, "rupture_deg") > 50.0, "{summary}");
    assert!(num(&summary, "steps") + num(&summary, "rejected_steps") >= 20000.0 - 1.0);
    let rows = std::fs::read_to_string(dir.join("timeseries.csv"))
        .unwrap()
        .lines()
        .count();
    assert!(rows > 1000, "{rows} rows");
}

#[test]
fn grid_and_step_outputs_hold_the_same_stroke() {
    // The grid rows come from the dense output: every 0.05 deg plus two rows
    // per event; the step rows are the accepted steps. Both end at 240 deg
    // and agree at the events.
    let grid = out_dir("grid");
    let steps = out_dir("steps");
    for (d, mode) in [(&grid, "grid"), (&steps, "steps")] {
        let (code, _, err) = common::stiction(&[
            "run",
            "--set",
            &format!("run.output={mode}"),
            "--out",
            d.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
    }
    let crank = |d: &PathBuf| -> Vec<f64> {
        std::fs::read_to_string(d.join("timeseries.csv"))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
            .collect()
    };
    let (g, s) = (crank(&grid), crank(&steps));
    // 240 / 0.05 + 1 grid rows, and 2 per event (32 events) at most.
    assert!(g.len() >= 4801 && g.len() <= 4801 + 64, "{}", g.len());
    assert!(g.windows(2).all(|w| w[1] >= w[0]), "grid rows in order");
    assert_eq!(g.last(), s.last());
    assert_eq!(*g.last().unwrap(), 240.0);
}

#[test]
fn the_default_settings_meet_the_accuracy_targets_against_the_converged_run() {
    use stiction_solver::stroke::{Simulation, Summary};
    let summary = |sets: &[&str]| -> Summary {
        let mut case = stiction_solver::case::Case::default();
        case.run.output = "none".into();
        for s in sets {
            case.set(s).unwrap();
        }
        let mut film = stiction_validation::closed_form_film::film_for_case(&case)
            .unwrap()
            .unwrap();
        Simulation::from_case(&case, Some(film.as_mut()))
            .unwrap()
            .run(|_| Ok(()), |_, _| Ok(()))
            .unwrap()
    };
    let s = summary(&[]);
    let r = summary(&["run.rtol=1e-11", "run.event_tolerance_s=1e-13"]);
    let d = |a: Option<f64>, b: Option<f64>| (a.unwrap() - b.unwrap()).abs();
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    let errors = [
        d(s.rupture_deg, r.rupture_deg),
        d(s.first_impact_deg, r.first_impact_deg),
        d(s.closing_deg, r.closing_deg),
        rel(s.max_velocity_first_opening, r.max_velocity_first_opening),
        rel(
            s.max_spring_force_first_opening,
            r.max_spring_force_first_opening,
        ),
    ];
    println!("errors {errors:?}, {} steps", s.steps);
    // Measured: 1.7e-7, 2.6e-6, 6.1e-6 deg; 2.7e-7, 5.3e-7 (BENCHMARKS.md).
    for (e, target) in errors.iter().zip([1e-4, 2e-4, 1e-3, 1e-5, 1e-5]) {
        assert!(*e <= target, "{errors:?}");
    }
    assert_eq!((s.impacts, r.impacts), (15, 15));
    // 41,273 steps with the first integrator; the issue asks for 20x fewer.
    assert!(s.steps < 41_273 / 20, "{} steps", s.steps);
}

/// The default case's summary with overrides, by the library.
fn library_summary(sets: &[&str]) -> stiction_solver::stroke::Summary {
    let mut case = stiction_solver::case::Case::default();
    case.run.output = "none".into();
    for s in sets {
        case.set(s).unwrap();
    }
    let mut film = stiction_validation::closed_form_film::film_for_case(&case).unwrap();
    stiction_solver::stroke::Simulation::from_case(
        &case,
        film.as_deref_mut().map(|f| f as &mut dyn FilmForceModel),
    )
    .unwrap()
    .run(|_| Ok(()), |_, _| Ok(()))
    .unwrap()
}

#[test]
fn capacity_metrics_match_hand_calculations() {
    let case = stiction_solver::case::Case::default();
    let c = case.compressor().unwrap();
    let (p_s, p_d, n): (f64, f64, f64) = (2e5, 5e5, 1.16);
    // M_cl = P_d V_c / (R_g T_d), T_d = T_s (P_d/P_s)^((n-1)/n).
    let a_c = std::f64::consts::PI * 0.04f64.powi(2) / 4.0;
    let v_c = 0.05 * a_c * 0.032;
    let t_d = 253.0 * (p_d / p_s).powf((n - 1.0) / n);
    let m_cl = p_d * v_c / (85.2 * t_d);
    let ideal = 1.0 - 0.05 * ((p_d / p_s).powf(1.0 / n) - 1.0);
    let s = library_summary(&[]);
    assert!(
        (s.clearance_mass / m_cl - 1.0).abs() < 1e-14,
        "{}",
        s.clearance_mass
    );
    assert!((s.ideal_volumetric_efficiency / ideal - 1.0).abs() < 1e-14);
    assert!((ideal - 0.93984).abs() < 1e-5, "{ideal}");
    let swept = p_s / (85.2 * 253.0) * a_c * 0.032;
    assert!((s.volumetric_efficiency - (s.trapped_mass - m_cl) / swept).abs() < 1e-14);
    assert_eq!(s.inducted_mass, s.trapped_mass - s.clearance_mass);

    // Sealed throughout (the film never ruptures): from lift-off at the
    // ideal angle to 120 deg, W = P_s (V1 - V0) - P_d V_c^n (V1^(1-n) - V0^(1-n))/(1-n).
    let s = library_summary(&["rupture.criterion=never", "run.end_deg=120"]);
    let v = |deg: f64| c.volume(deg.to_radians());
    let (v0, v1) = (v(s.lift_off_deg.unwrap()), v(120.0));
    let w = p_s * (v1 - v0) - p_d * v_c.powf(n) * (v1.powf(1.0 - n) - v0.powf(1.0 - n)) / (1.0 - n);
    println!("sealed suction loss {} J, exact {w} J", s.suction_loss);
    assert!(
        (s.suction_loss / w - 1.0).abs() < 1e-9,
        "{} vs {w}",
        s.suction_loss
    );
    assert_eq!(s.trapped_mass, m_cl);
}

#[test]
fn stiction_costs_capacity_and_work() {
    // Measured: volumetric efficiency 0.876 / 0.874 / 0.861 / 0.830 and
    // suction loss 1.72 / 1.90 / 2.64 / 3.93 J at 0 (no film) / 100 / 400 /
    // 1000 cSt; the ideal is 0.940 (no film and no throttling).
    let mut prev = (f64::INFINITY, 0.0);
    for nu in ["0", "100", "400", "1000"] {
        let s = library_summary(&[&format!("film.viscosity_cst={nu}")]);
        println!(
            "{nu} cSt: eta_v {:.4}, suction loss {:.4} J",
            s.volumetric_efficiency, s.suction_loss
        );
        assert!(s.volumetric_efficiency < s.ideal_volumetric_efficiency);
        assert!(
            s.volumetric_efficiency < prev.0 && s.suction_loss > prev.1,
            "{nu} cSt"
        );
        if nu == "0" {
            // Throttling alone: within 10 % of the ideal.
            assert!(s.volumetric_efficiency > 0.9 * s.ideal_volumetric_efficiency);
        }
        prev = (s.volumetric_efficiency, s.suction_loss);
    }
}
