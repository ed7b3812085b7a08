//! The oil's viscosity from its data sheet, its temperature and the
//! refrigerant dissolved in it (docs/model.md, the oil's viscosity).

mod common;

use stiction_solver::case::Case;

fn cst(sets: &[&str]) -> Result<f64, String> {
    let mut c = Case::default();
    for s in sets {
        c.set(s).map_err(|e| e.to_string())?;
    }
    c.viscosity()
        .map(|mu| mu / c.film.oil_density_kg_m3 * 1e6)
        .map_err(|e| e.to_string())
}

#[test]
fn a_poe_32_at_the_suction_temperature_and_diluted() {
    // ASTM D341 through 32 and 5.4 cSt at 40 and 100 C, at 253 K; Yokozeki's
    // rule with R_g's molar mass of the perfect gas (8.314462618/85.2).
    let base = ["film.viscosity_model=astm-d341"];
    assert!((cst(&base).unwrap() / 2331.24 - 1.0).abs() < 1e-5);
    let mut diluted = base.to_vec();
    diluted.extend([
        "film.refrigerant_liquid_viscosity_pa_s=2.313e-4",
        "film.dilution=0.2",
    ]);
    assert!((cst(&diluted).unwrap() / 99.46 - 1.0).abs() < 1e-4);
    // "auto" is the suction temperature; a given one wins.
    let warm = cst(&[
        "film.viscosity_model=astm-d341",
        "film.oil_temperature_k=353.15",
    ])
    .unwrap();
    assert!((warm - 8.533).abs() < 5e-4, "{warm}");
    // The default model is the fixed viscosity, untouched by the oil's
    // keys; a case that sets one anyway is refused (naming both keys), so
    // that a study over the dilution cannot return identical samples.
    assert!((cst(&["film.dilution=0.5"]).unwrap() - 400.0).abs() < 1e-9);
    let mut c = Case::default();
    c.set("film.dilution=0.5").unwrap();
    let e = c.validate().unwrap_err().to_string();
    assert!(
        e.contains("film.dilution = 0.5 has no effect with film.viscosity_model = \"fixed\""),
        "{e}"
    );
}

#[test]
fn bad_oil_input_names_the_key() {
    let e = |sets: &[&str]| {
        let mut all = vec!["film.viscosity_model=astm-d341"];
        all.extend(sets);
        cst(&all).unwrap_err()
    };
    assert!(e(&["film.viscosity_100c_cst=40"]).contains(
        "film.viscosity_100c_cst = 40 must be > 0 and below film.viscosity_40c_cst = 32"
    ));
    assert!(e(&["film.dilution=1"]).contains("film.dilution must be in [0, 1), got 1"));
    assert!(e(&["film.dilution=-0.1"]).contains("film.dilution"));
    assert!(e(&["film.dilution=0.1"]).contains("needs film.refrigerant_liquid_viscosity_pa_s"));
    assert!(e(&["film.oil_temperature_k=-5"]).contains("film.oil_temperature_k"));
    let mut c = Case::default();
    c.set("film.viscosity_model=walther").unwrap();
    assert!(c
        .validate()
        .unwrap_err()
        .to_string()
        .contains("film.viscosity_model must be"));
    // From the command line, before anything is written.
    let out = std::env::temp_dir().join(format!("stiction-oil-bad-{}", std::process::id()));
    let (code, _, stderr) = common::stiction(&[
        "run",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "film.viscosity_model=astm-d341",
        "--set",
        "film.viscosity_100c_cst=50",
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("film.viscosity_100c_cst"), "{stderr}");
    assert!(!out.exists());
}

#[test]
fn the_summaries_report_the_viscosity_used() {
    let out = std::env::temp_dir().join(format!("stiction-oil-run-{}", std::process::id()));
    let (code, _, stderr) = common::stiction(&[
        "cycle",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "film.viscosity_model=astm-d341",
        "--set",
        "run.output=none",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let (suction, discharge) = (
        s["suction_viscosity_cst"].as_f64().unwrap(),
        s["discharge_viscosity_cst"].as_f64().unwrap(),
    );
    // The discharge valve's oil is at the discharge plenum's temperature.
    assert!((suction / 2331.24 - 1.0).abs() < 1e-5);
    assert!(discharge < suction / 10.0, "{discharge}");
    let _ = std::fs::remove_dir_all(&out);
}
