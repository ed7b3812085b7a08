//! The reed valve on the level film (docs/model.md, the reed valve): one
//! mode is the equivalent plate, the default reed's stroke and cycle, and
//! bad reed input refused before anything is written.

mod common;

use std::path::PathBuf;

use stiction_solver::valve::reed::{Reed, ReedKeys};

fn out_dir(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("stiction-reed-{name}-{}", std::process::id()))
}

/// Runs `stiction <command>` with overrides and returns its summary.json.
fn summary(command: &str, name: &str, sets: &[&str]) -> serde_json::Value {
    common::summary(command, &out_dir(name), sets)
}

fn num(v: &serde_json::Value, k: &str) -> f64 {
    v[k].as_f64()
        .unwrap_or_else(|| panic!("{k} missing in {v}"))
}

/// Runs `stiction cycle` with the overrides `sets` into a fresh folder
/// named `name`: its stdout, stderr and summary.json (it must succeed).
fn cycle(name: &str, sets: &[&str]) -> (PathBuf, String, String, serde_json::Value) {
    let dir = out_dir(name);
    let mut args = vec!["cycle", "--out", dir.to_str().unwrap()];
    for s in sets {
        args.extend(["--set", s]);
    }
    let (code, out, err) = common::stiction(&args);
    assert_eq!(code, 0, "{out}\n{err}");
    let s =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    (dir, out, err, s)
}

#[test]
fn one_mode_on_the_level_film_is_the_equivalent_plate() {
    // N = 1, no structural damping, no stop: the plate of mass m_r /
    // phi_1(x_p)^2 and stiffness m_r omega_1^2 / phi_1(x_p)^2, one stage.
    let keys = ReedKeys {
        modes: 1,
        ..ReedKeys::representative()
    };
    let (m, k) = Reed::new("reed", &keys, 8.4e-3).unwrap().equivalent_plate();
    let (m, k) = (format!("valve.mass_kg={m:e}"), k);
    let (k1, k2) = (format!("valve.k1_n_m={k:e}"), format!("valve.k2_n_m={k:e}"));
    // At run.rtol = 1e-10 the two integrations agree to the event
    // tolerance (1e-10 s = 1.05e-6 deg); measured: rupture 5.1e-7 deg,
    // first impact 2.8e-7, closing 1.8e-7, eta_v 5.1e-9, the suction loss
    // 8.1e-9 relative. (At the default 1e-6 they agree to 1e-7 deg up to
    // the first impact; the chatter at the closing is sensitive to the
    // integration's error.)
    let tight = "run.rtol=1e-10";
    let reed = summary(
        "run",
        "eq-reed",
        &[
            tight,
            "valve.kind=reed",
            "reed.modes=1",
            "reed.damping_ratio=0",
            "reed.stop_height_m=0",
            "run.output=none",
        ],
    );
    let plate = summary(
        "run",
        "eq-plate",
        &[
            tight,
            &m,
            &k1,
            &k2,
            "valve.stop_height_m=1",
            "run.output=none",
        ],
    );
    for key in [
        "rupture_deg",
        "lift_off_deg",
        "first_impact_deg",
        "closing_deg",
    ] {
        let (a, b) = (num(&reed, key), num(&plate, key));
        assert!((a - b).abs() < 2.1e-6, "{key}: reed {a}, plate {b}");
    }
    assert_eq!(reed["impacts"], plate["impacts"]);
    let eta = |s: &serde_json::Value| num(s, "volumetric_efficiency");
    assert!((eta(&reed) - eta(&plate)).abs() < 5e-8);
    let loss = |s: &serde_json::Value| num(s, "suction_loss_j");
    assert!((loss(&reed) / loss(&plate) - 1.0).abs() < 5e-8);
    let v = |s: &serde_json::Value| num(s, "max_velocity_first_opening_m_s");
    assert!((v(&reed) / v(&plate) - 1.0).abs() < 1e-7);
    // The reed reports its own keys; the plate does not have them.
    let f1 = reed["reed_frequencies_hz"][0].as_f64().unwrap();
    assert!((f1 - 276.509).abs() < 1e-3, "{f1}");
    assert!(plate.get("reed_frequencies_hz").is_none());
}

#[test]
fn the_default_reed_stroke_ruptures_where_the_level_film_says_and_reports_its_shape() {
    let s = summary("run", "default", &["valve.kind=reed", "run.output=none"]);
    // Three modes on the level film: 51.94 deg (docs/model.md).
    let rupture = num(&s, "rupture_deg");
    assert!((rupture - 51.94).abs() < 0.005, "{rupture}");
    let f = s["reed_frequencies_hz"].as_array().unwrap();
    assert_eq!(f.len(), 3);
    assert!((f[0].as_f64().unwrap() - 276.509).abs() < 1e-3);
    // The reed at rupture: its port lifted, its tip further, the slope
    // w'(x_p) as the tilt.
    let (port, tip) = (
        num(&s, "port_lift_at_rupture_m"),
        num(&s, "tip_deflection_at_rupture_m"),
    );
    assert!(port > 25.4e-6 && tip > port, "port {port}, tip {tip}");
    assert!(num(&s, "tilt_at_rupture_rad") > 0.0);
    // The stop at the tip (2 mm) is reached: the tip passes it a little
    // (its stage is stiff, not rigid) and the reed bears on it a while.
    let max_tip = num(&s, "max_tip_deflection_m");
    assert!(max_tip > 2e-3 && max_tip < 3e-3, "{max_tip}");
    assert!(num(&s, "stop_contact_s") > 0.0);
    assert!(num(&s, "mass_balance_error") < 1e-12);
    assert!(s["closing_deg"].as_f64().is_some());
}

#[test]
fn on_the_2d_film_the_linear_gap_converges_to_the_rupture_of_docs_model() {
    // The tilting plate's 2-D film at the pose (w(x_p), w'(x_p)): 51.40,
    // 51.60, 51.65, 51.66 deg at 8 x 32 to 64 x 256 (measured); docs/model.md
    // gives 51.66 deg, against 51.94 deg on the level film.
    let at = |nr: &str, nphi: &str| {
        let s = summary(
            "run",
            &format!("fem2d-{nr}"),
            &[
                "valve.kind=reed",
                "film.model=fem2d",
                "reed.gap=linear",
                &format!("film.nr={nr}"),
                &format!("film.nphi={nphi}"),
                "run.output=none",
            ],
        );
        num(&s, "rupture_deg")
    };
    let (coarse, fine) = (at("16", "64"), at("32", "128"));
    // 32 x 128 is 0.014 deg short of 51.66 (its mesh error; measured).
    assert!((fine - 51.66).abs() < 0.02, "{fine}");
    assert!(
        (coarse - 51.66).abs() > (fine - 51.66).abs(),
        "{coarse} {fine}"
    );
}

#[test]
fn on_the_2d_film_the_full_gap_bulges_over_the_port_and_its_curvature_converges() {
    // The gap h_0 + w(x) under the bending reed: rupture at 49.657, 49.837,
    // 49.882, 49.893 deg from 8 x 32 to 64 x 256 (order 2.0; docs/model.md:
    // 49.90), the tip 28.3 um below the seat plane then.
    let at = |nr: &str, nphi: &str, gap: &str| {
        summary(
            "run",
            &format!("full-{nr}-{gap}"),
            &[
                "valve.kind=reed",
                "film.model=fem2d",
                &format!("reed.gap={gap}"),
                &format!("film.nr={nr}"),
                &format!("film.nphi={nphi}"),
                "run.output=none",
            ],
        )
    };
    let (coarse, fine) = (at("16", "64", "full"), at("32", "128", "full"));
    let r = num(&fine, "rupture_deg");
    // 0.018 deg short of the 64 x 256 value (measured).
    assert!((r - 49.90).abs() < 0.03, "{r}");
    let tip = num(&fine, "tip_deflection_at_rupture_m");
    assert!((-29e-6..-27.5e-6).contains(&tip), "{tip}");
    // The full gap against the linear one: the difference is the
    // curvature's, not the mesh's (1.7604 and 1.7640 deg, measured).
    let lin = (at("16", "64", "linear"), at("32", "128", "linear"));
    let d = |a: &serde_json::Value, b: &serde_json::Value| {
        num(a, "rupture_deg") - num(b, "rupture_deg")
    };
    let (d16, d32) = (d(&lin.0, &coarse), d(&lin.1, &fine));
    assert!(d16 > 1.7 && (d32 - d16).abs() < 0.01, "{d16} {d32}");
}

#[test]
fn the_cavitating_film_under_the_bending_reed_ruptures_before_the_linear_gaps() {
    // At 8 x 32 (measured): reynolds 34.196 deg with the full gap, 34.377
    // with the linear one; the mass-conserving jfo 34.218 and 34.389 (16 x
    // 64: 34.37, 34.61; jfo 34.39, 34.62). The cavity makes the film
    // rupture 17 deg before the full film's 51.6.
    let at = |gap: &str, cavitation: &str| {
        let s = summary(
            "run",
            &format!("{cavitation}-{gap}"),
            &[
                "valve.kind=reed",
                "film.model=fem2d",
                &format!("film.cavitation={cavitation}"),
                "film.qp=active-set",
                &format!("reed.gap={gap}"),
                "film.nr=8",
                "film.nphi=32",
                "run.output=none",
            ],
        );
        (num(&s, "rupture_deg"), num(&s, "mass_balance_error"))
    };
    let (full, linear) = (at("full", "reynolds"), at("linear", "reynolds"));
    assert!((full.0 - 34.196).abs() < 0.01, "{full:?}");
    assert!(linear.0 - full.0 > 0.15, "{full:?} {linear:?}");
    assert!(full.1 < 1e-12);
    // The jfo film keeps the oil the reynolds film loses and ruptures
    // 0.01-0.02 deg later; the gaps differ by the curvature's 0.171 deg
    // with jfo and 0.181 with reynolds (measured).
    let (jfo_full, jfo_linear) = (at("full", "jfo"), at("linear", "jfo"));
    assert!((jfo_full.0 - 34.218).abs() < 0.01, "{jfo_full:?}");
    assert!(
        (jfo_full.0 - full.0 - 0.022).abs() < 0.01,
        "{jfo_full:?} {full:?}"
    );
    let (d_jfo, d_reynolds) = (jfo_linear.0 - jfo_full.0, linear.0 - full.0);
    assert!(
        (d_jfo - 0.171).abs() < 0.005 && (d_reynolds - 0.181).abs() < 0.005,
        "{d_jfo} {d_reynolds}"
    );
    assert!(jfo_full.1 < 1e-12);
}

#[test]
fn a_land_end_that_reaches_the_roughness_pivots_until_the_film_lets_go() {
    // The full gap at 8 x 32 dips the tip-side land end 2.53 um by 46 deg
    // (measured); with the roughness 1.4 um under h_0 = 25.4 um it
    // touches at 40.51 deg, pivots 0.48 ms and is released at 45.59 deg,
    // before rupture (49.66 deg).
    let dir = out_dir("land-end");
    let s = common::summary(
        "run",
        &dir,
        &[
            "valve.kind=reed",
            "film.model=fem2d",
            "film.nr=8",
            "film.nphi=32",
            "film.roughness_m=24e-6",
        ],
    );
    let (contact, release, rupture) = (
        num(&s, "edge_contact_deg"),
        num(&s, "pivot_release_deg"),
        num(&s, "rupture_deg"),
    );
    assert!((contact - 40.511).abs() < 0.01, "{contact}");
    assert!(
        contact < release && release < rupture,
        "{contact} {release} {rupture}"
    );
    assert_eq!(num(&s, "edge_contacts"), 1.0);
    assert!(num(&s, "pivot_time_s") > 4e-4, "{s}");
    // While the seat pushes, the tip-side end is held at the roughness
    // (its gap from the rows' q_n and the reed's own modes).
    let reed = Reed::new("reed", &ReedKeys::representative(), 8.4e-3).unwrap();
    let x_c = 0.02 + 8.4e-3;
    let text = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let (force, q1) = (col("contact_force_n"), col("q_1_m"));
    let mut held = 0;
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap_or(0.0)).collect();
        assert!(v[force] >= -1e-9, "{line}");
        if v[force] > 0.0 {
            let w: f64 = (0..3).map(|k| v[q1 + k] * reed.shape(k, x_c).0).sum();
            assert!((25.4e-6 + w - 24e-6).abs() < 1e-12, "{w} at {line}");
            held += 1;
        }
    }
    assert!(held > 50, "{held} rows pivoting");
}

#[test]
fn the_cycle_with_two_reeds_reaches_its_periodic_state_with_its_energy_balanced() {
    let (_, _, _, s) = cycle(
        "cycle",
        &[
            "valve.kind=reed",
            "discharge_valve.kind=reed",
            "run.output=none",
        ],
    );
    assert_eq!(s["periodic"], true, "{s}");
    // Measured 5.4e-10 (the plate cycle's 4.6e-8).
    assert!(num(&s, "energy_balance_error").abs() < 1e-8, "{s}");
    let lift_off = num(&s, "discharge_lift_off_deg");
    assert!((288.0..289.0).contains(&lift_off), "{lift_off}");
}

#[test]
fn two_reeds_landing_on_squeezed_2d_films_settle_into_alternating_cycles() {
    // Measured: from cycle 3 on the machine alternates between a cycle of
    // 13 + 13 impacts (eta_v 0.83931) and one of 11 + 8 (eta_v 0.83493):
    // consecutive TDC states differ by 9.67e-3 while every second one
    // repeats; the run stops at cycle 6 and says so (50 cycles otherwise).
    let (dir, out, err, s) = cycle(
        "period-2",
        &[
            "valve.kind=reed",
            "discharge_valve.kind=reed",
            "film.model=fem2d",
            "film.nr=8",
            "film.nphi=32",
            "film.cavitation=reynolds",
            "cycle.film_reform=squeeze",
            "run.rtol=1e-5",
            "cycle.tolerance=1e-4",
            "run.output=none",
        ],
    );
    assert!(err.contains("period-2 steady state"), "{err}");
    assert!(out.contains("it alternates (period 2)"), "{out}");
    assert_eq!(s["periodic"], false, "{s}");
    assert_eq!(s["period_cycles"], 2, "{s}");
    assert!(num(&s, "cycles") < 10.0, "{s}");
    assert!(num(&s, "residual") > 1e-3, "{s}");
    // The last three cycles: the first and the last alike, the middle not.
    let text = std::fs::read_to_string(dir.join("cycles.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = head
        .iter()
        .position(|h| *h == "volumetric_efficiency")
        .unwrap();
    let eta: Vec<f64> = lines
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    let n = eta.len();
    assert!((eta[n - 1] - eta[n - 3]).abs() < 1e-5, "{eta:?}");
    assert!((eta[n - 1] - eta[n - 2]).abs() > 1e-3, "{eta:?}");
}

#[test]
fn bad_reed_input_is_refused_before_anything_is_written() {
    for (set, message) in [
        (
            "reed.width_m=0.01",
            "reed.width_m = 0.01 is narrower than the land",
        ),
        (
            "reed.port_position_m=0.025",
            "the land runs past the reed's tip",
        ),
        (
            "reed.length_m=-1",
            "reed.length_m must be finite and > 0, got -1",
        ),
        (
            "reed.thickness_m=0",
            "reed.thickness_m must be finite and > 0",
        ),
        (
            "reed.youngs_modulus_pa=nan",
            "reed.youngs_modulus_pa must be finite",
        ),
        (
            "reed.density_kg_m3=0",
            "reed.density_kg_m3 must be finite and > 0",
        ),
        (
            "reed.modes=0",
            "reed.modes must be a whole number in [1, 12], got 0",
        ),
        (
            "reed.modes=13",
            "reed.modes must be a whole number in [1, 12], got 13",
        ),
        (
            "reed.damping_ratio=1",
            "reed.damping_ratio must be in [0, 1)",
        ),
        (
            "reed.stop_position_m=0.031",
            "reed.stop_position_m must be in (0, length_m]",
        ),
        (
            "valve.mass_kg=0.002",
            "valve.mass_kg = 0.002 is the plate's",
        ),
        ("valve.k1_n_m=1", "valve.k1_n_m = 1 is the plate's"),
        (
            "valve.preload_n=0.5",
            "valve.preload_n = 0.5 is the plate's",
        ),
        (
            "valve.inertia_kg_m2=1e-7",
            "valve.inertia_kg_m2 = 1e-7 is the plate's",
        ),
        ("reed.gap=curved", "reed.gap must be \"full\" or \"linear\""),
        (
            "reed.gap=linear",
            "reed.gap = \"linear\" is the gap of the 2-D film",
        ),
    ] {
        let dir = out_dir("bad");
        let mut args = vec![
            "run",
            "--out",
            dir.to_str().unwrap(),
            "--set",
            "valve.kind=reed",
        ];
        for s in set.split(' ') {
            args.extend(["--set", s]);
        }
        let (code, _, err) = common::stiction(&args);
        assert_ne!(code, 0, "{set} accepted");
        assert!(err.contains(message), "{set}: {err}");
        assert!(!dir.exists(), "{set}: outputs written before the refusal");
    }
    // A reed's keys beside a plate, and a discharge reed's beside the
    // discharge plate, are refused as well (a study over them would
    // return identical samples).
    for (cmd, set, message) in [
        (
            "run",
            "reed.modes=2",
            "reed.modes = 2 has no effect on a plate valve",
        ),
        (
            "cycle",
            "discharge_reed.modes=2",
            "discharge_reed.modes = 2 has no effect on a plate valve",
        ),
        (
            "run",
            "valve.kind=disc",
            "valve.kind must be \"plate\" or \"reed\"",
        ),
    ] {
        let dir = out_dir("bad-plate");
        let (code, _, err) = common::stiction(&[cmd, "--out", dir.to_str().unwrap(), "--set", set]);
        assert_ne!(code, 0, "{set} accepted");
        assert!(err.contains(message), "{set}: {err}");
        assert!(!dir.exists());
    }
}

#[test]
fn a_sweep_over_reed_keys_and_over_the_valve_kind_has_one_table() {
    // The reed's columns are in every study row (empty for a plate), so
    // a sweep may vary reed.* keys or valve.kind itself.
    let dir = out_dir("sweep");
    let (code, out, err) = common::stiction(&[
        "sweep",
        "--set",
        "valve.kind=reed",
        "--vary",
        "reed.thickness_m=2.5e-4,3.5e-4",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}\n{err}");
    let text = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let mut rows = text.lines().map(|l| l.split(',').collect::<Vec<_>>());
    let header = rows.next().unwrap();
    let col = |k: &str| header.iter().position(|h| *h == k).unwrap();
    let rows: Vec<Vec<&str>> = rows.collect();
    let lift = |r: &Vec<&str>| r[col("port_lift_at_rupture_m")].parse::<f64>().unwrap();
    // A thinner reed is softer: it lifts further on the film before it
    // ruptures (measured 127 um against 96 um).
    assert!(lift(&rows[0]) > lift(&rows[1]), "{text}");
    let dir = out_dir("sweep-kind");
    let (code, out, err) = common::stiction(&[
        "sweep",
        "--vary",
        "valve.kind=plate,reed",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}\n{err}");
    let text = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let widths: Vec<usize> = text.lines().map(|l| l.split(',').count()).collect();
    assert!(widths.iter().all(|w| *w == widths[0]), "{text}");
    assert!(text.lines().nth(1).unwrap().contains("plate"));
}
