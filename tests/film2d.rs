//! `stiction film2d`: the 2-D film under a tilting valve from the command
//! line (issue 12, full film).

mod common;

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = common::stiction(&[&["film2d", "--json"][..], args].concat());
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

#[test]
fn level_valve_matches_the_closed_forms_and_reports_its_factorisation() {
    let v = json(&[
        "--nr", "64", "--nphi", "64", "--axdot", "0.5", "--sigma", "0.03",
    ]);
    let cf = &v["closed_form"];
    let rel = |a: &serde_json::Value, b: &serde_json::Value| {
        (a.as_f64().unwrap() / b.as_f64().unwrap() - 1.0).abs()
    };
    // Second order in the radial mesh: 2.5e-4 at 64 cells (see the solver's tests).
    assert!(rel(&v["damping_matrix"][0][0], &cf["c_lift_n_s_m"]) < 3e-4);
    assert!(rel(&v["damping_matrix"][1][1], &cf["c_tilt_n_m_s"]) < 5e-4);
    assert!(rel(&v["f_film_n"], &cf["f_film_n"]) < 1e-3);
    // The tilt rate gives M_x = -C_22 adot_x.
    let m = v["moment_x_n_m"].as_f64().unwrap();
    let c22 = v["damping_matrix"][1][1].as_f64().unwrap();
    assert!((m / (-0.5 * c22) - 1.0).abs() < 1e-9, "{m} {c22}");
    assert_eq!(v["unknowns"].as_u64(), Some(63 * 64));
    assert!(v["factor_nnz"].as_u64().unwrap() > 63 * 64);
    assert_eq!(v["ordering"], "nested-dissection");
    assert!(v["cavitated_area_fraction"].is_null());
    assert_eq!(v["cavitation"], "none");
}

#[test]
fn a_tilted_valve_has_no_closed_form_and_a_symmetric_damping_matrix() {
    let v = json(&[
        "--ax", "1e-3", "--ay", "-5e-4", "--nr", "16", "--nphi", "64",
    ]);
    assert!(v["closed_form"].is_null());
    let c = &v["damping_matrix"];
    for i in 0..3 {
        for k in 0..3 {
            let (a, b) = (c[i][k].as_f64().unwrap(), c[k][i].as_f64().unwrap());
            assert!(
                (a - b).abs() <= 1e-9 * c[1][1].as_f64().unwrap(),
                "C_{i}{k}"
            );
        }
    }
    // Opening (hdot > 0): the suction is strongest where the gap is thin
    // (-x for a_x > 0, +y for a_y < 0) and holds that side down, so the
    // moments raise the thick side further: M_x > 0, M_y < 0. The film
    // makes the tilt grow while the valve opens.
    assert!(v["moment_x_n_m"].as_f64().unwrap() > 0.0);
    assert!(v["moment_y_n_m"].as_f64().unwrap() < 0.0);
}

#[test]
fn bad_poses_and_flags_are_errors_naming_them() {
    for (args, expect) in [
        (vec!["--ax", "-4e-3"], "the valve touches the seat"),
        (vec!["--h", "0"], "the valve touches the seat"),
        (
            vec!["--nphi", "4"],
            "--nphi must be a whole number >= 8, got 4",
        ),
        (vec!["--nr", "1"], "--nr must be a whole number >= 2, got 1"),
        (
            vec!["--viscosity", "-1"],
            "viscosity mu (Pa s) must be finite and > 0, got -1",
        ),
        (
            vec!["--x", "0.9"],
            "rim radius R_o (m) must be finite and > R_i",
        ),
        (
            vec!["--cavitation", "jfo"],
            "--cavitation must be none or reynolds",
        ),
        (
            vec!["--cavitation", "reynolds", "--qp", "simplex"],
            "simplex",
        ),
        (
            vec!["--cavitation", "reynolds", "--p-cav", "-1"],
            "cavitation pressure p_cav (Pa) must be finite and >= 0",
        ),
        (
            vec!["--hdot", "nan"],
            "gap rate hdot_v (m/s) must be finite",
        ),
    ] {
        let (code, _, err) = common::stiction(&[&["film2d"][..], &args].concat());
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
    }
}

#[test]
fn a_cavitating_tilted_film_agrees_between_the_two_qp_solvers() {
    let args = [
        "--cavitation",
        "reynolds",
        "--hdot",
        "5e-3",
        "--ax",
        "1e-3",
        "--nr",
        "16",
        "--nphi",
        "64",
    ];
    let c = json(&[&args[..], &["--qp", "clarabel"]].concat());
    let a = json(&[&args[..], &["--qp", "active-set"]].concat());
    assert!(c["damping_matrix"].is_null() && c["closed_form"].is_null());
    assert_eq!(c["p_min_pa"].as_f64(), Some(30e3));
    let fraction = c["cavitated_area_fraction"].as_f64().unwrap();
    assert!(fraction > 0.0 && fraction < 0.5, "{fraction}");
    assert_eq!(c["cavitated_area_fraction"], a["cavitated_area_fraction"]);
    let (fc, fa) = (
        c["f_film_n"].as_f64().unwrap(),
        a["f_film_n"].as_f64().unwrap(),
    );
    assert!((fc - fa).abs() < 1e-9 * fa.abs(), "{fc} vs {fa}");
    assert!(c["qp_iterations"].as_u64().unwrap() > 0);
}

#[test]
fn the_profile_holds_every_node() {
    let dir = std::env::temp_dir().join(format!("stiction-film2d-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("p.csv");
    let (code, _, err) = common::stiction(&[
        "film2d",
        "--nr",
        "4",
        "--nphi",
        "16",
        "--ax",
        "1e-3",
        "--profile",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x_m,y_m,r_m,phi_rad,p_pa"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 5 * 16);
    // The port edge at P_s, the rim at P_c (no meniscus).
    for r in &rows {
        if (r[2] - 7e-3).abs() < 1e-12 || (r[2] - 8.4e-3).abs() < 1e-12 {
            assert_eq!(r[4], 2e5);
        }
        assert!((r[0].hypot(r[1]) - r[2]).abs() < 1e-15);
    }
    std::fs::remove_dir_all(&dir).ok();
}
