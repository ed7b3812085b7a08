//! The command-line program end to end.

mod common;

fn run(args: &[&str]) -> (i32, String, String) {
    common::stiction(args)
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, stdout, stderr) = run(args);
    assert_eq!(code, 0, "{stderr}");
    serde_json::from_str(&stdout).unwrap()
}

const FORCE_KEYS: [&str; 5] = [
    "f_gas_n",
    "f_surface_n",
    "f_viscous_n",
    "f_film_n",
    "damping_n_s_m",
];

#[test]
fn film_json_has_the_forces_and_the_closed_form_for_a_flat_seat() {
    let v = json(&[
        "film", "--json", "--pc", "1.5e5", "--sigma", "0.03", "--beta", "20", "--nodes", "512",
        "--order", "p2",
    ]);
    for k in FORCE_KEYS.iter().chain(&["p_min_pa", "elements"]) {
        assert!(v[k].is_number(), "missing {k}");
    }
    assert_eq!(v["elements"], 512);
    let cf = &v["closed_form"];
    for k in FORCE_KEYS {
        let (fem, exact) = (v[k].as_f64().unwrap(), cf[k].as_f64().unwrap());
        // P2 at 512 elements is at round-off (suite: 1e-12).
        assert!(
            ((fem - exact) / exact).abs() < 1e-10,
            "{k}: {fem} vs {exact}"
        );
    }
    // Gas force Eq. 13 by hand: pi R_i^2 (P_s - P_c)(X^2 - 1)/(2 ln X).
    let x: f64 = 1.2;
    let fg = std::f64::consts::PI * 49e-6 * 5e4 * (x * x - 1.0) / (2.0 * x.ln());
    assert!((v["f_gas_n"].as_f64().unwrap() / fg - 1.0).abs() < 1e-10);
}

#[test]
fn non_flat_seat_has_no_closed_form() {
    let v = json(&["film", "--json", "--seat", "cone:1"]);
    assert!(v["closed_form"].is_null());
    let g = json(&["film", "--json", "--seat", "groove:0.0074:0.0078:2e-5"]);
    let f = json(&["film", "--json"]);
    assert!(g["damping_n_s_m"].as_f64().unwrap() < f["damping_n_s_m"].as_f64().unwrap());
}

#[test]
fn profile_csv_holds_the_plotted_pressure() {
    let dir = std::env::temp_dir().join(format!("stiction-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let flat = dir.join("flat.csv");
    let (code, _, err) = run(&["film", "--nodes", "40", "--profile", flat.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&flat).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("r_m,xi,p_pa,theta_f,p_closed_form_pa"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|t| t.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 41);
    assert_eq!(rows[0][0], 7e-3);
    assert_eq!(rows[0][2], 2e5);
    for r in &rows {
        // P1 nodal error on 40 elements: about 1.8e-6 of the 68 kPa squeeze
        // drop (suite: 2.7e-6 at N = 32, order 2), i.e. 0.12 Pa; allow 1 Pa.
        assert!((r[2] - r[4]).abs() < 1.0, "{r:?}");
        assert_eq!(r[3], 1.0);
        assert!((r[1] - r[0] / 7e-3).abs() < 1e-15);
    }
    let p2 = dir.join("p2.csv");
    let (code, _, _) = run(&[
        "film",
        "--nodes",
        "10",
        "--order",
        "p2",
        "--seat",
        "cone:1",
        "--profile",
        p2.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    let text = std::fs::read_to_string(&p2).unwrap();
    assert!(text.starts_with("r_m,xi,p_pa,theta_f\n"));
    assert_eq!(text.lines().count(), 1 + 21); // vertices and midpoints
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn human_output_reports_the_closed_form_difference() {
    let (code, out, _) = run(&["film"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("F_viscous") && out.contains("closed form") && out.contains("rel. diff"),
        "{out}"
    );
}

#[test]
fn validate_passes_and_reports_every_case() {
    let (code, out, err) = run(&["validate"]);
    assert_eq!(code, 0, "validation failed:\n{out}\n{err}");
    for case in [
        "eq15-viscous [p1]",
        "eq13-gas [p2]",
        "eq14-inner-meniscus",
        "groove [p1]",
        "cone-1deg [p2]",
        "stefan",
        "narrow-land",
    ] {
        assert!(out.contains(case), "table lacks {case}");
    }
    assert!(out.contains("0 failed"));
    let v = json(&["validate", "--json"]);
    assert_eq!(v["passed"], true);
    let series = v["series"].as_array().unwrap();
    assert!(series.len() >= 40);
    // Every P1 smooth case converges at order 2 and every P2 one at order 4
    // (fitted over the rows above the round-off floor).
    for s in series {
        let case = s["case"].as_str().unwrap();
        if let Some(p) = s["criteria"]["expected_order"].as_f64() {
            let fit = s["fitted_order"].as_f64().unwrap();
            assert!(
                fit > p - 0.3,
                "{case} {}: fitted order {fit}",
                s["quantity"]
            );
        }
    }
}

#[test]
fn film_with_cavitation_reports_the_cavity_and_no_split() {
    let args = [
        "film",
        "--json",
        "--cavitation",
        "reynolds",
        "--hdot",
        "5e-3",
        "--pc",
        "1.5e5",
        "--nodes",
        "256",
    ];
    let v = json(&args);
    assert!(v["f_gas_n"].is_null() && v["damping_n_s_m"].is_null() && v["closed_form"].is_null());
    let (a, b) = (
        v["cavity_inner_m"].as_f64().unwrap(),
        v["cavity_outer_m"].as_f64().unwrap(),
    );
    // The free boundary of validation::cavity: 7.488777e-3 and 7.981134e-3 m.
    assert!(
        (a - 7.488777e-3).abs() < 1e-7 && (b - 7.981134e-3).abs() < 1e-7,
        "{a} {b}"
    );
    assert!(v["qp_iterations"].as_u64().unwrap() > 0);
    assert_eq!(v["p_min_pa"], 3e4);
    let fast = json(&[&args[..], &["--qp", "active-set"]].concat());
    let (x, y) = (
        v["f_film_n"].as_f64().unwrap(),
        fast["f_film_n"].as_f64().unwrap(),
    );
    assert!(((x - y) / y).abs() < 1e-12, "{x} vs {y}");
    // Without cavitation the keys are there and null.
    let full = json(&["film", "--json"]);
    assert!(full["cavity_inner_m"].is_null() && full["qp_iterations"] == 0);
    let (code, _, err) = run(&["film", "--cavitation", "jfo"]);
    assert_eq!(code, 2);
    assert!(err.contains("stiction squeeze"), "{err}");
    let (code, _, err) = run(&["film", "--cavitation", "reynolds", "--p-cav", "3e5"]);
    assert_eq!(code, 2);
    assert!(err.contains("boundary pressures"), "{err}");
}

#[test]
fn squeeze_writes_the_time_series_and_conserves_oil_with_jfo() {
    let dir = std::env::temp_dir().join(format!("stiction-squeeze-{}", std::process::id()));
    let out = dir.join("s.csv");
    let (code, stdout, err) = run(&[
        "squeeze",
        "--t-end",
        "0.01",
        "--dt",
        "2e-5",
        "--qp",
        "active-set",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("round-off"), "{stdout}");
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,h_m,f_film_n,cavity_inner_m,cavity_outer_m,oil_volume_m3,volume_balance_error_m3,p_min_pa,qp_iterations,moment_x_n_m,cavitated_area_fraction")
    );
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 501);
    let cavitated = rows.iter().filter(|r| !r[3].is_empty()).count();
    assert!(
        cavitated > 0 && cavitated < rows.len(),
        "the film cavitates and reforms: {cavitated}"
    );
    for r in &rows[1..] {
        let (v, e): (f64, f64) = (r[5].parse().unwrap(), r[6].parse().unwrap());
        assert!((e / v).abs() <= 1e-10, "balance {e} of {v}");
        assert!(r[7].parse::<f64>().unwrap() >= 3e4 - 1e-6);
        // The 1-D film: no moment; its cavitated area is the annulus
        // between the cavity's edges (0 without one).
        assert_eq!(r[9], "0e0");
        let area: f64 = r[10].parse().unwrap();
        assert_eq!(area > 0.0, !r[3].is_empty());
        assert!((0.0..1.0).contains(&area));
    }
    std::fs::remove_dir_all(&dir).ok();
    for (args, expect) in [
        (
            vec!["squeeze", "--motion", "wave"],
            "motion must be ramp or sine",
        ),
        (
            vec!["squeeze", "--amplitude", "1"],
            "sine amplitude a must be in [0, 1)",
        ),
        (
            vec!["squeeze", "--dt", "-1"],
            "time step dt (s) must be finite and > 0",
        ),
        (
            vec!["squeeze", "--cavitation", "jfo", "--p-cav", "nan"],
            "cavitation pressure p_cav",
        ),
        (
            vec!["squeeze", "--cavitation", "elrod"],
            "cavitation model must be none, reynolds or jfo",
        ),
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains(expect), "{args:?}: {err}");
    }
}

#[test]
fn hbc_writes_the_table_the_plots_and_the_summary() {
    let dir = std::env::temp_dir().join(format!("stiction-hbc-{}", std::process::id()));
    let (code, out, err) = run(&["hbc", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("2.4999 without V2")
            && out.contains("2.2867 with V2")
            && out.contains("under-compression"),
        "{out}"
    );
    for f in [
        "hbc.csv",
        "hbc_p_theta.png",
        "hbc_p_theta.svg",
        "hbc_p_v.png",
        "hbc_p_v.svg",
        "hbc_summary.json",
    ] {
        let len = std::fs::metadata(dir.join(f)).map(|m| m.len()).unwrap_or(0);
        assert!(
            len > 1000 || (f.ends_with(".json") && len > 100),
            "{f}: {len} bytes"
        );
    }
    let png = std::fs::read(dir.join("hbc_p_theta.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let svg = std::fs::read_to_string(dir.join("hbc_p_v.svg")).unwrap();
    assert!(
        svg.contains("chamber volume (cm^3)") && svg.contains("(B) V1 + V2 (groove)"),
        "axis label and legend"
    );
    let csv = std::fs::read_to_string(dir.join("hbc.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("theta_deg,v1_m3,v2_m3,p_without_v2_pa,p_with_v2_pa")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|t| t.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 361);
    assert_eq!(rows[0][3], 2e5);
    assert!((rows[360][0] - 1080.0).abs() < 1e-9);
    for w in rows.windows(2) {
        assert!(w[1][1] < w[0][1] && w[1][4] > w[0][4] && w[1][4] <= w[1][3]);
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("hbc_summary.json")).unwrap())
            .unwrap();
    assert_eq!(s["under_compression"], true);
    for (args, expect) in [
        (
            vec!["hbc", "--set", "hbc.rotor_radius_m=0.031"],
            "hbc.cylinder_radius_m must be finite and > hbc.rotor_radius_m",
        ),
        (
            vec!["hbc", "--set", "hbc.suction_pitch_m=0"],
            "hbc.suction_pitch_m must be finite and > 0, got 0",
        ),
        (
            vec!["hbc", "--set", "hbc.turns=2"],
            "hbc.turns must be finite and >= 3",
        ),
        (
            vec!["hbc", "--set", "hbc.groove_clearance_area_m2=-1e-6"],
            "hbc.groove_clearance_area_m2 must be finite and >= 0",
        ),
        (
            vec!["hbc", "--set", "hbc.colour=1"],
            "unknown key hbc.colour",
        ),
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains(expect), "{args:?}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn case_prints_the_step_budget_as_a_whole_number_and_reads_it_back_from_a_float() {
    let (code, out, err) = run(&["case"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("max_steps = 1000000\n"), "{out}");
    let dir = std::env::temp_dir().join(format!("stiction-case-steps-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("c.toml");
    // The form earlier versions printed, and an exponent.
    for (text, expect) in [("1000000.0", "1000000"), ("2e5", "200000")] {
        std::fs::write(&file, format!("[run]\nmax_steps = {text}\n")).unwrap();
        let (code, out, err) = run(&["case", file.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains(&format!("max_steps = {expect}\n")), "{out}");
    }
    let (code, out, _) = run(&["case", "--set", "run.max_steps=3e4"]);
    assert_eq!(code, 0);
    assert!(out.contains("max_steps = 30000\n"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The oil volume covers the whole land, the rims' half cells included: a
/// full film at t = 0 holds `h_0` times the land's area on both films (the
/// 2-D film's interior control volumes alone held `1 - 1/n_r` of it).
#[test]
fn squeeze_oil_volume_is_the_whole_lands_at_t_0() {
    let dir = std::env::temp_dir().join(format!("stiction-squeeze-oil-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let area = std::f64::consts::PI * (8.4e-3f64.powi(2) - 7e-3f64.powi(2));
    for (name, extra) in [
        ("one.csv", &[][..]),
        (
            "two.csv",
            &[
                "--film2d",
                "--nr",
                "8",
                "--nphi",
                "32",
                "--tilt-amplitude",
                "1e-3",
            ][..],
        ),
    ] {
        let out = dir.join(name);
        let mut args = vec![
            "squeeze",
            "--cavitation",
            "jfo",
            "--t-end",
            "2e-4",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let (code, _, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        let text = std::fs::read_to_string(&out).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let row: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |c: &str| -> f64 {
            row[header.iter().position(|h| *h == c).unwrap()]
                .parse()
                .unwrap()
        };
        let rel = col("oil_volume_m3") / (col("h_m") * area) - 1.0;
        assert!(rel.abs() < 1e-13, "{name}: {rel:e}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
