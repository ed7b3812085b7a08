//! Bad input gives an error that names the parameter and the value, from the
//! library and from the command line: never a panic, never a NaN.

mod common;

use stiction_solver::{FilmParams, FilmSettings, FilmSolver, FilmState, Seat, SolverError};

fn params() -> FilmParams {
    FilmParams::new(7e-3, 8.4e-3, 0.38)
}

fn state() -> FilmState {
    FilmState {
        gap: 25.4e-6,
        gap_rate: 1e-3,
        p_suction: 2e5,
        p_cylinder: 2e5,
    }
}

fn build_err(p: FilmParams, s: FilmSettings) -> String {
    FilmSolver::new(p, s)
        .expect_err("must be rejected")
        .to_string()
}

fn solve_err(st: FilmState) -> String {
    FilmSolver::new(params(), FilmSettings::default().elements(16))
        .unwrap()
        .solve(&st)
        .unwrap_err()
        .to_string()
}

#[test]
fn library_errors_name_parameter_and_value() {
    let d = FilmSettings::default();
    let e = build_err(FilmParams::new(7e-3, 0.9 * 7e-3, 0.38), d);
    assert!(
        e.contains("land ratio X = R_o/R_i must be > 1, got 0.9"),
        "{e}"
    );
    assert!(build_err(FilmParams::new(7e-3, 7e-3, 0.38), d).contains("got 1"));
    assert!(build_err(FilmParams::new(7e-3, 8.4e-3, -0.1), d)
        .contains("viscosity (Pa s) must be finite and > 0, got -0.1"));
    assert!(build_err(FilmParams::new(7e-3, 8.4e-3, 0.0), d).contains("viscosity"));
    assert!(build_err(FilmParams::new(f64::NAN, 8.4e-3, 0.38), d)
        .contains("port radius R_i (m) must be finite and > 0, got NaN"));
    assert!(build_err(FilmParams::new(7e-3, f64::INFINITY, 0.38), d)
        .contains("outer radius R_o (m) must be finite, got inf"));
    assert!(build_err(params().meniscus(-0.01, 0.0), d).contains("surface tension"));
    assert!(build_err(params().meniscus(0.01, 200.0), d)
        .contains("contact angle (deg) must be in [0, 180], got 200"));
    assert!(build_err(params(), d.elements(1))
        .contains("number of elements N must be at least 2, got 1"));
    assert!(build_err(params(), d.elements(0)).contains("got 0"));
    assert!(build_err(params(), d.grading(0.5)).contains("grading ratio G must be finite and >= 1"));
    assert!(build_err(params(), d.grading(f64::NAN)).contains("NaN"));

    let outside = Seat::Groove {
        r1: 6.5e-3,
        r2: 7.5e-3,
        depth: 1e-5,
    };
    let e = build_err(params().seat(outside), d);
    assert!(
        e.contains("groove radii must satisfy R_i < r1 < r2 < R_o") && e.contains("r1 = 6.5e-3"),
        "{e}"
    );
    let deep = Seat::Groove {
        r1: 7.5e-3,
        r2: 7.6e-3,
        depth: 2e-4,
    };
    let e = build_err(params().seat(deep), d);
    assert!(
        e.contains("groove depth must be in (0, 1.0000e-4] m") && e.contains("got 2e-4"),
        "{e}"
    );
    assert!(build_err(params().seat(Seat::Cone { angle_deg: 30.0 }), d)
        .contains("cone angle must be in [0, 10)"));
    // Too few elements to put a node on each groove edge.
    let g = Seat::Groove {
        r1: 7.5e-3,
        r2: 7.6e-3,
        depth: 1e-5,
    };
    assert!(matches!(
        FilmSolver::new(params().seat(g), d.elements(2)),
        Err(SolverError::Mesh(_))
    ));

    assert!(solve_err(FilmState {
        gap: 0.0,
        ..state()
    })
    .contains("film gap h (m) must be finite and > 0, got 0"));
    assert!(solve_err(FilmState {
        gap: -1e-6,
        ..state()
    })
    .contains("got -1e-6"));
    assert!(solve_err(FilmState {
        gap_rate: f64::INFINITY,
        ..state()
    })
    .contains("gap rate hdot (m/s) must be finite, got inf"));
    assert!(solve_err(FilmState {
        p_suction: f64::NAN,
        ..state()
    })
    .contains("suction pressure P_s (Pa)"));
    assert!(solve_err(FilmState {
        p_cylinder: -1.0,
        ..state()
    })
    .contains("cylinder pressure P_c (Pa)"));
}

fn cli(args: &[&str]) -> (i32, String, String) {
    common::stiction(args)
}

#[test]
fn command_line_errors_are_messages_not_panics() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["film", "--x", "0.9"],
            "land ratio X = R_o/R_i must be > 1, got 0.9",
        ),
        (&["film", "--ro", "0.006"], "land ratio"),
        (
            &["film", "--h", "0"],
            "film gap h (m) must be finite and > 0, got 0",
        ),
        (&["film", "--h", "-1e-6"], "film gap h"),
        (
            &["film", "--viscosity", "-0.38"],
            "viscosity (Pa s) must be finite and > 0, got -0.38",
        ),
        (
            &["film", "--hdot", "NaN"],
            "gap rate hdot (m/s) must be finite, got NaN",
        ),
        (
            &["film", "--ps", "inf"],
            "suction pressure P_s (Pa) must be finite",
        ),
        (&["film", "--ri", "nan"], "port radius R_i"),
        (
            &["film", "--nodes", "1"],
            "number of elements N must be at least 2, got 1",
        ),
        (&["film", "--grading", "0.5"], "grading ratio"),
        (
            &["film", "--seat", "groove:0.006:0.0075:1e-5"],
            "groove radii must satisfy",
        ),
        (
            &["film", "--seat", "groove:0.0075:0.0076:2e-4"],
            "groove depth must be in",
        ),
        (
            &["film", "--seat", "cone:abc"],
            "cone angle must be a number, got \"abc\"",
        ),
        (
            &["film", "--seat", "wedge"],
            "expected flat, cone:DEG or groove:R1:R2:DEPTH",
        ),
        (
            &["film", "--order", "p3"],
            "element order must be p1 or p2, got \"p3\"",
        ),
        (
            &["film", "--sigma", "0.03", "--beta", "190"],
            "contact angle (deg) must be in [0, 180], got 190",
        ),
    ];
    for (args, expect) in cases {
        let (code, stdout, stderr) = cli(args);
        assert_eq!(code, 2, "{args:?}: exit {code}, stderr {stderr}");
        assert!(
            stderr.contains(expect),
            "{args:?}: stderr {stderr:?} lacks {expect:?}"
        );
        assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
        assert!(
            stdout.is_empty(),
            "{args:?} printed output on error: {stdout}"
        );
    }
}

/// Case combinations and slips refused before any output exists, each with
/// a message naming the keys or flags (issue 21, items 4 and 5).
#[test]
fn case_slips_are_refused_before_anything_is_written() {
    let dir = std::env::temp_dir().join(format!("stiction-slips-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    let out = dir.join("out");
    let out_s = out.to_str().expect("utf-8 path");
    let a_file = dir.join("a_file");
    std::fs::write(&a_file, "").expect("a file");
    let file_s = a_file.to_str().expect("utf-8 path");
    let cases: &[(&[&str], &str)] = &[
        (
            &["--set", "film.model=closed-form", "--set", "film.cavitation=jfo"],
            "film.model = \"closed-form\" is the full film, without cavitation: it takes film.cavitation = \"none\", got \"jfo\"",
        ),
        (
            &["--set", "film.order=p2", "--set", "film.cavitation=reynolds"],
            "film.order = \"p2\" (P2) takes film.cavitation = \"none\", got \"reynolds\"",
        ),
        (
            &["--set", "valve.inertia_kg_m2=-1"],
            "valve.inertia_kg_m2 must be finite and > 0, got -1",
        ),
        (
            &["--set", "valve.tilt_stiffness_n_m_rad=-1"],
            "valve.tilt_stiffness_n_m_rad must be finite and >= 0, got -1",
        ),
        (
            &["--set", "film.viscosity_cst", "3"],
            "--set film.viscosity_cst has no '=': write --set film.viscosity_cst=VALUE (one argument); 3 was taken as the case file",
        ),
        (
            &["--set", "film.viscosty_cst=3"],
            "unknown key film.viscosty_cst in --set \"film.viscosty_cst=3\", did you mean film.viscosity_cst?",
        ),
        (
            &["--set", "flm.model=fem"],
            "unknown table [flm] in --set \"flm.model=fem\", did you mean film?",
        ),
        (
            &["--set", "film.elements=100.5"],
            "film.elements takes a whole number, got 100.5 in --set \"film.elements=100.5\"",
        ),
        (
            // Refused before timeseries.csv, profiles.csv and summary.json
            // are written (it was refused at the film's first step).
            &["--set", "film.jfo_scheme=bdf5"],
            "film.jfo_scheme",
        ),
        (
            // Ignored under the fixed viscosity: a study over it would
            // return identical samples.
            &["--set", "film.dilution=0.1"],
            "film.dilution = 0.1 has no effect with film.viscosity_model = \"fixed\"",
        ),
        (
            &["--set", "film.dilution=1.5"],
            "film.dilution = 1.5 has no effect with film.viscosity_model = \"fixed\"",
        ),
        (
            &["--set", "film.viscosity_40c_cst=46"],
            "film.viscosity_40c_cst = 46 has no effect with film.viscosity_model = \"fixed\"",
        ),
        (
            // The mesh's keys: refused before the outputs are opened (the
            // mesh is built with the film, after them).
            &["--set", "film.grading=-1"],
            "film.grading must be in [1, 1e6] (largest / smallest element), got -1",
        ),
        (
            &["--set", "film.grading=1e300"],
            "film.grading must be in [1, 1e6]",
        ),
        (
            &["--set", "film.elements=1"],
            "film.elements must be at least 2, got 1",
        ),
        (
            &["--set", "run.orifice_smoothing=-1e-4"],
            "run.orifice_smoothing must be in [0, 0.1) (a fraction of the upstream pressure), got -0.0001",
        ),
        (
            // Short numbers, not the 300 digits of -1e-300 written out.
            &["--set", "film.viscosity_cst=-1e-300"],
            "film.viscosity_cst must be finite and >= 0, got -1e-300\n",
        ),
    ];
    for command in ["run", "cycle"] {
        for (args, expect) in cases {
            let mut full = vec![command, "--out", out_s];
            full.extend_from_slice(args);
            let (code, _, stderr) = cli(&full);
            assert_eq!(code, 2, "{full:?}: exit {code}, stderr {stderr}");
            assert!(
                stderr.contains(expect),
                "{full:?}: {stderr:?} lacks {expect:?}"
            );
            assert!(!out.exists(), "{full:?} created {out_s}");
        }
        let (code, _, stderr) = cli(&[command, "--out", file_s]);
        assert_eq!(code, 2, "{command} --out a file: {stderr}");
        assert!(
            stderr.contains(&format!("--out {file_s} is a file; it names the folder")),
            "{stderr}"
        );
    }
    let squeeze_out = format!("{out_s}/squeeze.csv");
    for (args, expect) in [
        (
            // Refused by its checks: no folder, no table.
            &["squeeze", "--amplitude", "1.5", "--out", &squeeze_out][..],
            "sine amplitude a must be in [0, 1) (the gap must stay open), got 1.5",
        ),
        (
            // Refused by its first solve: the same.
            &["squeeze", "--pc", "-5", "--out", &squeeze_out][..],
            "cylinder pressure P_c (Pa) must be finite and > 0 (absolute), got -5",
        ),
        (
            &["film2d", "--nr", "0"][..],
            "--nr must be a whole number >= 2, got 0",
        ),
        (
            &["film2d", "--nphi", "4"][..],
            "--nphi must be a whole number >= 8, got 4",
        ),
        (
            &["stats", "no-such-table.csv"][..],
            "cannot read CSV no-such-table.csv",
        ),
        (
            &[
                "montecarlo",
                "--dist",
                "film.elements=uniform:100:200",
                "--out",
                out_s,
            ][..],
            "film.elements takes whole numbers and the distributions draw real ones; vary it \
             with stiction sweep --vary film.elements=V1,V2,... instead",
        ),
    ] {
        let (code, _, stderr) = cli(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(
            stderr.contains(expect),
            "{args:?}: {stderr:?} lacks {expect:?}"
        );
        assert!(!out.exists(), "{args:?} created {out_s}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
