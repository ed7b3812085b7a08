//! The coupled stroke on the 2-D film (`film.model = "fem2d"`, issue 12):
//! the lift and two tilts of the valve on its film until rupture.

mod common;

use std::path::PathBuf;

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stiction-f2dc-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs `stiction run` with `sets`: (summary, timeseries rows as column ->
/// value maps).
fn run(name: &str, sets: &[&str]) -> (serde_json::Value, Vec<Vec<(String, f64)>>) {
    let dir = out_dir(name);
    let mut args = vec!["run", "--out", dir.to_str().unwrap()];
    for s in sets {
        args.extend(["--set", s]);
    }
    let (code, _, err) = common::stiction(&args);
    assert_eq!(code, 0, "{err}");
    let summary =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let rows = read_table(&dir.join("timeseries.csv"))
        .into_iter()
        .map(|r| {
            r.into_iter()
                .map(|(k, v)| (k, v.parse::<f64>().unwrap()))
                .collect()
        })
        .collect();
    (summary, rows)
}

/// The rows of a CSV file as (column, text) pairs.
fn read_table(path: &std::path::Path) -> Vec<Vec<(String, String)>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(str::to_string))
                .collect()
        })
        .collect()
}

fn num(v: &serde_json::Value, k: &str) -> f64 {
    v[k].as_f64()
        .unwrap_or_else(|| panic!("{k} missing in {v}"))
}

fn col(row: &[(String, f64)], k: &str) -> f64 {
    row.iter().find(|(c, _)| c == k).unwrap().1
}

#[test]
fn a_level_valve_on_the_2d_film_reproduces_the_axisymmetric_run() {
    // fem2d at 16 x 64 against P1 with the same 16 radial cells: the level
    // 2-D solve equals the 1-D one to round-off, so the runs differ only by
    // the integrator's steps on six components instead of two (measured:
    // rupture 1.5e-7 deg apart).
    let (d2, rows) = run("level2d", &["film.model=fem2d"]);
    let (d1, _) = run("level1d", &["film.elements=16"]);
    for k in [
        "rupture_deg",
        "delay_deg",
        "first_impact_deg",
        "closing_deg",
    ] {
        let (a, b) = (num(&d2, k), num(&d1, k));
        assert!((a - b).abs() < 1e-5, "{k}: fem2d {a} vs fem {b}");
    }
    let eta = (num(&d2, "volumetric_efficiency") - num(&d1, "volumetric_efficiency")).abs();
    assert!(eta < 1e-8, "{eta}");
    assert_eq!(d2["film_model"], "fem2d");
    // Symmetry keeps the tilts at zero (round-off only).
    assert!(num(&d2, "tilt_at_rupture_rad") < 1e-12);
    let worst = rows
        .iter()
        .map(|r| col(r, "tilt_x_rad").abs().max(col(r, "tilt_y_rad").abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn a_tilted_valve_opens_on_its_thick_side_and_ruptures_earlier() {
    let a0 = 1e-4;
    let (level, _) = run("level", &["film.model=fem2d"]);
    let (s, rows) = run(
        "tilted",
        &["film.model=fem2d", &format!("film.initial_tilt_rad={a0}")],
    );
    // The suction of the opening film is strongest where the gap is thin:
    // it holds the thin side down and the tilt grows, until the thick edge
    // reaches the gap at which a level valve ruptures (the rupture rule's
    // cap): measured 36 a_0 at rupture, 0.92 deg less delay than level.
    let at_rupture = num(&s, "tilt_at_rupture_rad");
    assert!(at_rupture > 20.0 * a0, "{at_rupture}");
    let extra = num(&s, "delay_deg") - num(&level, "delay_deg");
    assert!(extra < -0.5, "{extra}");
    let r_o = 8.4e-3;
    let h0 = 25.4e-6;
    let intact: Vec<_> = rows
        .iter()
        .filter(|r| col(r, "film_intact") == 1.0)
        .collect();
    // Just after lift-off the tilt spring levels the valve a little (by
    // 3.4e-6 a_0, measured) before the film's moment takes over; from then
    // on the tilt only grows.
    let mut prev = 0.0;
    for r in &intact {
        let a = col(r, "tilt_x_rad");
        assert!(a > a0 * (1.0 - 1e-4), "{a}");
        if a > 1.01 * a0 {
            assert!(a >= prev, "the tilt fell from {prev} to {a}");
        }
        assert!(col(r, "tilt_y_rad").abs() < 1e-12);
        prev = a;
    }
    let last = intact.last().unwrap();
    let (h, a) = (col(last, "film_gap_m"), col(last, "tilt_x_rad"));
    let (thick, thin) = (h + r_o * a - h0, h - r_o * a - h0);
    // Measured at rupture: the thick rim rose 97 um, the thin one 36 um.
    assert!(
        thick > 2.0 * thin.abs(),
        "thick side rose {thick}, thin {thin}"
    );
    // After rupture the plate is level.
    let after = rows.iter().find(|r| col(r, "film_intact") == 0.0).unwrap();
    assert_eq!(col(after, "tilt_x_rad"), 0.0);
}

#[test]
fn reynolds_cavitation_works_in_the_coupled_2d_run() {
    let cav = ["film.cavitation=reynolds", "film.qp=active-set"];
    let (d2, _) = run("rey2d", &[&cav[..], &["film.model=fem2d"]].concat());
    let (d1, _) = run("rey1d", &[&cav[..], &["film.elements=16"]].concat());
    // Measured: 9.6e-8 deg apart.
    let dr = (num(&d2, "rupture_deg") - num(&d1, "rupture_deg")).abs();
    assert!(dr < 1e-5, "{dr}");
    // A large tilt: with the suction bounded by p_cav the tilt grows less
    // (2.9x, measured at 16 x 64), and the thick edge reaches the level
    // valve's rupture gap first: the tilted plate ruptures earlier (0.40
    // deg, measured).
    let (t, rows) = run(
        "rey2d-tilted",
        &[
            &cav[..],
            &["film.model=fem2d", "film.initial_tilt_rad=1e-3"],
        ]
        .concat(),
    );
    let a = num(&t, "tilt_at_rupture_rad");
    assert!(a > 2e-3 && a < 5e-3, "{a}");
    assert!(rows.iter().any(|r| col(r, "cavity_fraction") > 0.0));
    assert!(num(&t, "rupture_deg") < num(&d2, "rupture_deg") - 0.2);
}

#[test]
fn bad_tilting_cases_are_errors_naming_the_key() {
    let err = |sets: &[&str]| {
        let dir = out_dir("bad");
        let mut args = vec!["run", "--out", dir.to_str().unwrap()];
        for s in sets {
            args.extend(["--set", s]);
        }
        let (code, _, err) = common::stiction(&args);
        assert_eq!(code, 2, "{sets:?}: {err}");
        err
    };
    // The rest pose must clear the seat's roughness at the thin edge:
    // h_0 - R_o a_0 > h_r (0.5 um by default).
    assert!(err(&["film.model=fem2d", "film.initial_tilt_rad=4e-3"])
        .contains("thin edge touches the seat at rest: film.initial_tilt_rad = 0.004"));
    let e = err(&["film.model=fem2d", "film.initial_tilt_rad=3e-3"]);
    assert!(
        e.contains("leaves film.initial_thickness_m - R_o |a_0| = 2e-7 m at the thin edge")
            && e.contains("must exceed film.roughness_m = 5e-7 m (|a_0| < 0.00296429 rad)"),
        "{e}"
    );
    assert!(err(&["film.initial_tilt_rad=1e-4"]).contains("needs film.model = \"fem2d\""));
    assert!(err(&["film.model=fem2d", "film.seat=cone:0.1"]).contains("needs a flat seat"));
    assert!(err(&["film.model=fem2d", "film.nphi=4"]).contains("film.nphi must be"));
    assert!(err(&["film.model=fem2d", "valve.inertia_kg_m2=-1"])
        .contains("valve.inertia_kg_m2 must be finite and > 0, got -1"));
    assert!(
        err(&["film.model=fem2d", "valve.tilt_stiffness_n_m_rad=soft"])
            .contains("expected a number or \"auto\"")
    );
}

#[test]
fn tilt_inertia_and_stiffness_default_to_the_thin_disc_and_can_be_set() {
    let (auto, _) = run("auto", &["film.model=fem2d", "film.initial_tilt_rad=1e-4"]);
    // m R_o^2 / 4 and k_1 R_o^2 / 2 of the default valve, written out.
    let r2 = 8.4e-3f64 * 8.4e-3;
    let (set, _) = run(
        "explicit",
        &[
            "film.model=fem2d",
            "film.initial_tilt_rad=1e-4",
            &format!("valve.inertia_kg_m2={:e}", 1.5e-3 * r2 / 4.0),
            &format!("valve.tilt_stiffness_n_m_rad={:e}", 5000.0 * r2 / 2.0),
        ],
    );
    assert!((num(&auto, "rupture_deg") - num(&set, "rupture_deg")).abs() < 1e-9);
    // A stiffer tilt spring keeps the valve closer to level.
    let (stiff, _) = run(
        "stiff",
        &[
            "film.model=fem2d",
            "film.initial_tilt_rad=1e-4",
            "valve.tilt_stiffness_n_m_rad=50",
        ],
    );
    assert!(num(&stiff, "tilt_at_rupture_rad") < num(&auto, "tilt_at_rupture_rad"));
}

/// The thin edge's gap above the contact gap `h_r = 0.5 um` in a row, m.
fn clearance(r: &[(String, f64)]) -> f64 {
    let r_o = 8.4e-3;
    col(r, "film_gap_m") - r_o * col(r, "tilt_x_rad").hypot(col(r, "tilt_y_rad")) - 5e-7
}

/// Crank degrees per second of the default case, from a run's rows.
fn deg_per_s(rows: &[Vec<(String, f64)>]) -> f64 {
    let (a, b) = (&rows[1], &rows[rows.len() - 1]);
    (col(b, "crank_deg") - col(a, "crank_deg")) / (col(b, "t_s") - col(a, "t_s"))
}

#[test]
fn a_full_film_pins_the_thin_edge_and_the_plate_pivots_until_rupture() {
    let (s, rows) = run(
        "pivot",
        &["film.model=fem2d", "film.initial_tilt_rad=2.8e-3"],
    );
    // Measured at 16 x 64: the thin edge lands at 43.94 deg, the plate
    // pivots on it until its thick edge reaches the rupture cap, 52.50 deg.
    let (contact, rupture) = (num(&s, "edge_contact_deg"), num(&s, "rupture_deg"));
    assert!(contact > 40.0 && contact < rupture, "{contact} {rupture}");
    assert_eq!(s["edge_contacts"].as_u64(), Some(1));
    assert!(s["pivot_release_deg"].is_null());
    let pivot = num(&s, "pivot_time_s") * deg_per_s(&rows);
    assert!((pivot - (rupture - contact)).abs() < 1e-6, "{pivot}");
    // Pivoting, the centre gap is h_r + R_o |a|, so the cap (the largest
    // gap 122.45 um, the level valve's rupture gap at 16 x 64) is reached
    // at |a| = (h_cap - h_r)/(2 R_o).
    let cap = 2.0 * 8.4e-3 * num(&s, "tilt_at_rupture_rad") + 5e-7;
    assert!((cap - 122.45e-6).abs() < 0.05e-6, "{cap}");
    let intact: Vec<_> = rows
        .iter()
        .filter(|r| col(r, "film_intact") == 1.0)
        .collect();
    let pinned: Vec<_> = intact
        .iter()
        .filter(|r| col(r, "contact_force_n") != 0.0)
        .collect();
    assert!(pinned.len() > 20);
    for r in &pinned {
        // The constraint holds to round-off, the seat only pushes.
        assert!(clearance(r).abs() < 1e-18, "{}", clearance(r));
        assert!(col(r, "contact_force_n") > 0.0);
    }
    for r in &intact {
        assert!(clearance(r) > -1e-13, "{}", clearance(r));
    }
    // The plate that still turns when it comes back to its rest lift is
    // held there until the film lets it go (it had hopped off and back
    // 388 times, measured, 809 events in all).
    assert!(num(&s, "events") < 100.0, "{}", num(&s, "events"));
}

#[test]
fn a_pivot_ends_when_the_contact_force_falls_through_zero() {
    // The validation's releasing case: measured, the thin edge lands at
    // 37.95 deg, the tilt spring lifts it off again at 44.25, rupture at
    // 45.02.
    let (s, rows) = run("release", stiction_validation::suite::RELEASE_CASE);
    let (contact, release) = (num(&s, "edge_contact_deg"), num(&s, "pivot_release_deg"));
    assert!(contact < release && release < num(&s, "rupture_deg"));
    assert_eq!(s["edge_contacts"].as_u64(), Some(1));
    let pivot = num(&s, "pivot_time_s") * deg_per_s(&rows);
    assert!((pivot - (release - contact)).abs() < 1e-6, "{pivot}");
    let force: Vec<f64> = rows.iter().map(|r| col(r, "contact_force_n")).collect();
    let peak = force.iter().cloned().fold(0.0, f64::max);
    // Measured: 36.1 N at the landing; -6.9e-14 N at the release (zero to
    // the event tolerance).
    assert!(peak > 10.0, "{peak}");
    let low = force.iter().cloned().fold(0.0, f64::min);
    assert!(low > -1e-9 * peak, "{low}");
    let at_release = rows
        .iter()
        .filter(|r| (col(r, "crank_deg") - release).abs() < 1e-6)
        .map(|r| col(r, "contact_force_n").abs())
        .fold(0.0, f64::max);
    assert!(at_release < 1e-9 * peak, "{at_release}");
}

#[test]
fn a_plate_clear_of_the_seat_reports_no_contact() {
    let (s, rows) = run(
        "no-contact",
        &["film.model=fem2d", "film.initial_tilt_rad=5e-4"],
    );
    assert!(s["edge_contact_deg"].is_null() && s["pivot_release_deg"].is_null());
    assert_eq!(s["edge_contacts"].as_u64(), Some(0));
    assert_eq!(num(&s, "pivot_time_s"), 0.0);
    assert!(rows.iter().all(|r| col(r, "contact_force_n") == 0.0));
    // Measured at 16 x 64: 48.71 deg (the level plate 51.86).
    assert!((num(&s, "rupture_deg") - 48.71).abs() < 0.01);
}

#[test]
fn the_mass_conserving_film_runs_in_the_coupled_2d_stroke() {
    // Level: the 2-D jfo film is the 1-D one on every ray, so the strokes
    // differ by the integrator's steps on six components (measured 5.0e-6
    // deg at 16 x 64 against 16 elements).
    let (d2, rows) = run("jfo2d", &["film.model=fem2d", "film.cavitation=jfo"]);
    let (d1, _) = run("jfo1d", &["film.cavitation=jfo", "film.elements=16"]);
    let dr = (num(&d2, "rupture_deg") - num(&d1, "rupture_deg")).abs();
    assert!(dr < 1e-4, "{dr}");
    assert!(rows.iter().any(|r| col(r, "cavity_fraction") > 0.0));
    assert!(rows.iter().all(|r| col(r, "tilt_x_rad").abs() < 1e-12));
}

fn field(row: &[(String, String)], k: &str) -> f64 {
    row.iter().find(|(c, _)| c == k).unwrap().1.parse().unwrap()
}

#[test]
fn the_2d_squeeze_opens_moves_and_reforms_its_cavity() {
    let dir = out_dir("squeeze2d");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("sq.csv");
    let (code, stdout, err) = common::stiction(&[
        "squeeze",
        "--film2d",
        "--tilt-amplitude",
        "1e-3",
        "--tilt-phase",
        "90",
        "--dt",
        "1e-4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("2-D film, 16 x 64 cells"), "{stdout}");
    let rows = read_table(&out);
    assert_eq!(rows.len(), 201);
    // Row 0 is the full film; the oil balances to round-off every step.
    assert_eq!(field(&rows[0], "cavitated_area_fraction"), 0.0);
    let worst = rows[1..]
        .iter()
        .map(|r| (field(r, "volume_balance_error_m3") / field(r, "oil_volume_m3")).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-12, "{worst:e}");
    // The cavity opens, and is gone again once the film has closed.
    let area: Vec<f64> = rows
        .iter()
        .map(|r| field(r, "cavitated_area_fraction"))
        .collect();
    let peak = area.iter().cloned().fold(0.0, f64::max);
    assert!(peak > 0.3, "{peak}");
    assert!(area.contains(&0.0) && area[1..].iter().any(|a| *a > 0.0));
    // The tilt turns the film's moment: both signs over a period.
    let m: Vec<f64> = rows.iter().map(|r| field(r, "moment_x_n_m")).collect();
    assert!(m.iter().any(|v| *v > 0.0) && m.iter().any(|v| *v < 0.0));
    // Tilt flags need the 2-D film.
    let (code, _, err) = common::stiction(&[
        "squeeze",
        "--tilt-phase",
        "10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--tilt-phase needs --film2d"), "{err}");
}
