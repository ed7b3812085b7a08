//! The compressor cycle (docs/model.md, the compressor cycle): the
//! validation series (balances, settling, cycle 0 against the stroke, the
//! ideal limits, the squeeze closed form), `stiction cycle` end to end,
//! and its bad input.

mod common;

use stiction_solver::case::Case;
use stiction_validation::cycle_run::run_cycle;
use stiction_validation::suite::cycle_series;

#[test]
fn the_cycle_validation_series_pass() {
    let series = cycle_series().unwrap();
    for s in &series {
        for r in &s.rows {
            println!("{} {} {:e}", s.case, r.elements, r.error);
        }
        assert!(s.passed, "{}: {}", s.case, s.detail);
    }
    assert_eq!(series.len(), 9);
}

fn run(args: &[&str]) -> (i32, String, String) {
    common::stiction(args)
}

/// A fresh output folder under the system's temporary directory.
fn out_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("stiction-cycle-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn stiction_cycle_writes_the_summary_the_cycles_and_the_last_cycle() {
    let out = out_dir("default");
    let o = out.to_str().unwrap();
    let (code, stdout, stderr) = run(&["cycle", "--out", o, "--plot"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("periodic yes"), "{stdout}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["periodic"], true);
    let cycles = s["cycles"].as_u64().unwrap();
    assert!((2..=10).contains(&cycles), "{cycles} cycles");
    assert!(s["residual"].as_f64().unwrap() <= 1e-5);
    for k in [
        "volumetric_efficiency",
        "inducted_mass_kg",
        "delivered_mass_kg",
        "indicated_work_j",
        "indicated_power_w",
        "isentropic_efficiency",
        "energy_balance_error",
        "suction_loss_j",
        "discharge_loss_j",
    ] {
        assert!(s[k].as_f64().is_some_and(f64::is_finite), "{k}: {}", s[k]);
    }
    for side in ["suction", "discharge"] {
        for k in [
            "lift_off_deg",
            "rupture_deg",
            "delay_deg",
            "closing_deg",
            "max_velocity_first_opening_m_s",
            "max_spring_force_first_opening_n",
            "film_thickness_at_lift_off_m",
        ] {
            let key = format!("{side}_{k}");
            assert!(s[&key].as_f64().is_some_and(f64::is_finite), "{key}");
        }
        assert!(s[&format!("{side}_impacts")].as_u64().unwrap() > 0);
    }
    // The discharge valve closes after the next TDC.
    assert!(s["discharge_closing_deg"].as_f64().unwrap() > 360.0);
    // A row per cycle, the metrics and the residual; the residual falls.
    let table = std::fs::read_to_string(out.join("cycles.csv")).unwrap();
    let mut lines = table.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "cycle");
    assert_eq!(*header.last().unwrap(), "residual");
    let residuals: Vec<f64> = lines
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(residuals.len() as u64, cycles);
    assert!(residuals.windows(2).all(|w| w[1] < w[0]), "{residuals:?}");
    // The last cycle's rows from its TDC to the next.
    let ts = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let head = ts.lines().next().unwrap();
    for c in [
        "crank_deg",
        "p_cyl_pa",
        "suction_lift_m",
        "discharge_lift_m",
        "discharge_mdot_kg_s",
    ] {
        assert!(head.split(',').any(|h| h == c), "{c} in {head}");
    }
    let last = ts.lines().last().unwrap();
    assert!(
        last.split(',').nth(1).unwrap().starts_with("360.0"),
        "{last}"
    );
    let profiles = std::fs::read_to_string(out.join("profiles.csv")).unwrap();
    assert!(profiles.starts_with("valve,crank_deg,r_m"));
    for f in ["pv.png", "pv.svg", "cycle.png", "cycle.svg"] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 1000, "{f}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_cycle_that_does_not_settle_warns_and_exits_0() {
    let out = out_dir("unsettled");
    let (code, _, stderr) = run(&[
        "cycle",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "cycle.max_cycles=2",
        "--set",
        "run.output=none",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("cycle.max_cycles = 2"), "{stderr}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["periodic"], false);
    assert_eq!(s["cycles"], 2);
    assert!(s["residual"].as_f64().unwrap() > 1e-5);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_cycle_input_names_the_key_and_writes_nothing() {
    let cases: [(&[&str], &str); 10] = [
        (
            &["compressor.discharge_pressure_pa=2e5"],
            "discharge_pressure_pa",
        ),
        (&["cycle.max_cycles=0"], "cycle.max_cycles"),
        (
            &["cycle.tolerance=2e-3"],
            "cycle.tolerance must be in (0, 1e-3]",
        ),
        (&["cycle.tolerance=0"], "cycle.tolerance"),
        (&["cycle.tolerance=5e-6"], "at least 10 run.rtol"),
        (&["cycle.film_reform=squeeze"], "needs film.cavitation"),
        (&["discharge_valve.kind=magic"], "discharge_valve.kind"),
        (&["cycle.film_reform=loose"], "cycle.film_reform"),
        (&["film.roughness_m=-1e-6"], "film.roughness_m"),
        (
            &[
                "discharge_valve.film_thickness_m=4e-7",
                "cycle.film_reform=squeeze",
                "film.cavitation=reynolds",
            ],
            "film.roughness_m",
        ),
    ];
    for (sets, expect) in cases {
        let out = out_dir("bad");
        let mut args = vec!["cycle", "--out", out.to_str().unwrap()];
        for s in sets {
            args.extend(["--set", s]);
        }
        let (code, _, stderr) = run(&args);
        assert_eq!(code, 2, "{sets:?}: {stderr}");
        assert!(stderr.contains(expect), "{sets:?}: {stderr}");
        assert!(!out.exists(), "{sets:?} wrote {}", out.display());
    }
    // The discharge valve's keys are named as such.
    let (_, _, stderr) = run(&["cycle", "--set", "discharge_valve.land_ratio=0.9"]);
    assert!(
        stderr.contains("discharge_valve.land_ratio must be finite and > 1, got 0.9"),
        "{stderr}"
    );
}

#[test]
fn the_default_cycle_meets_its_accuracy_targets_against_the_converged_cycle() {
    let summary = |sets: &[&str]| {
        let mut c = Case::default();
        c.run.output = "none".into();
        c.run.profile_angles_deg.clear();
        for s in sets {
            c.set(s).unwrap();
        }
        let o = run_cycle(&c, &mut |_, _| {}).unwrap();
        assert!(o.error.is_none() && o.run.periodic);
        *o.run.cycles.last().unwrap()
    };
    let s = summary(&[]);
    let r = summary(&[
        "run.rtol=1e-11",
        "run.event_tolerance_s=1e-13",
        "cycle.tolerance=1e-10",
    ]);
    let deg = |a: Option<f64>, b: Option<f64>| (a.unwrap() - b.unwrap()).abs();
    let angles = [
        deg(s.suction.lift_off_deg, r.suction.lift_off_deg),
        deg(s.suction.rupture_deg, r.suction.rupture_deg),
        deg(s.suction.closing_deg, r.suction.closing_deg),
        deg(s.discharge.lift_off_deg, r.discharge.lift_off_deg),
        deg(s.discharge.rupture_deg, r.discharge.rupture_deg),
        deg(s.discharge.closing_deg, r.discharge.closing_deg),
    ];
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    let masses = [
        rel(s.inducted_mass, r.inducted_mass),
        rel(s.delivered_mass, r.delivered_mass),
        rel(s.indicated_work, r.indicated_work),
        rel(s.suction.loss_j, r.suction.loss_j),
        rel(s.discharge.loss_j, r.discharge.loss_j),
    ];
    println!("angles {angles:?} deg, masses and works {masses:?}");
    // Measured: angles up to 7.4e-4 deg; masses 2.6e-6 and 3.5e-6, work
    // 4.9e-6, losses 6.7e-6 and 9.7e-6 (BENCHMARKS.md).
    assert!(angles.iter().all(|e| *e <= 1e-3), "{angles:?}");
    assert!(masses.iter().all(|e| *e <= 2e-5), "{masses:?}");
    assert_eq!(s.suction.impacts, r.suction.impacts);
    assert_eq!(s.discharge.impacts, r.discharge.impacts);
}

#[test]
fn the_rows_do_not_change_the_cycles() {
    // The last cycle runs again from its snapshot to give its rows: its
    // results must be those of the run without rows, bit for bit.
    for extra in [&[][..], &["discharge_valve.kind=ideal"][..]] {
        let mut files = Vec::new();
        for output in ["grid", "none"] {
            let out = out_dir(&format!("rows-{output}-{}", extra.len()));
            let mut args = vec!["cycle", "--out", out.to_str().unwrap()];
            let set = format!("run.output={output}");
            args.extend(["--set", set.as_str()]);
            for e in extra {
                args.extend(["--set", e]);
            }
            let (code, _, stderr) = run(&args);
            assert_eq!(code, 0, "{stderr}");
            let mut s: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                    .unwrap();
            s.as_object_mut().unwrap().remove("wall_time_s");
            files.push((s, std::fs::read_to_string(out.join("cycles.csv")).unwrap()));
            let _ = std::fs::remove_dir_all(&out);
        }
        assert_eq!(files[0], files[1], "{extra:?}");
    }
}

#[test]
fn a_sweep_of_cycles_has_a_row_per_case_with_the_periodic_cycles_keys() {
    let out = out_dir("sweep");
    let (code, _, stderr) = run(&[
        "sweep",
        "--command",
        "cycle",
        "--vary",
        "film.viscosity_cst=100,1000",
        "--vary",
        "discharge_valve.kind=dynamic,ideal",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        assert_eq!(r[col("periodic")], "true");
        assert_eq!(r[col("error")], "");
    }
    // The ideal discharge has no rupture; the thicker oil opens later.
    assert_eq!(rows[1][col("discharge_rupture_deg")], "");
    let delay = |r: &Vec<&str>| r[col("suction_delay_deg")].parse::<f64>().unwrap();
    assert!(delay(&rows[2]) > delay(&rows[0]));
    // The study's definition records the command: a resume of a stroke
    // sweep in this folder is refused.
    let (code, _, stderr) = run(&[
        "sweep",
        "--vary",
        "film.viscosity_cst=100,1000",
        "--vary",
        "discharge_valve.kind=dynamic,ideal",
        "--resume",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(stderr.contains("command"), "{stderr}");
    let _ = std::fs::remove_dir_all(&out);
}
