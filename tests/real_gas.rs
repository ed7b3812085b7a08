//! The cylinder's gas as a real fluid from CoolProp (docs/model.md, real
//! refrigerants): the perfect gas recovered by nitrogen at low pressure,
//! the balances of an R404A cycle, the isentrope of the closed phases, the
//! refrigerant's liquid in the oil's dilution, and bad fluids and states
//! refused with their names.

mod common;

use stiction_solver::case::Case;
use stiction_solver::gas::real::RealGas;
use stiction_solver::stroke::{Record, Simulation, Summary};
use stiction_validation::closed_form_film::film_for_case;
use stiction_validation::cycle_run::{quiet_case, run_cycle};

fn stroke(c: &Case) -> (Summary, Vec<Record>) {
    let mut film = film_for_case(c).expect("film").expect("a film");
    let mut rows = Vec::new();
    let s = Simulation::from_case(c, Some(film.as_mut()))
        .expect("simulation")
        .run(
            |r| {
                rows.push(*r);
                Ok(())
            },
            |_, _| Ok(()),
        )
        .expect("the stroke runs");
    (s, rows)
}

fn case(sets: &[&str]) -> Case {
    let mut c = Case::default();
    c.run.profile_angles_deg.clear();
    for s in sets {
        c.set(s).expect("a valid override");
    }
    c
}

/// Nitrogen between 1 and 5 bar at 300 K against the perfect gas with
/// `R_g = 296.8` and `n = kappa(P_s, T_s) = 1.4012`: relative differences
/// below 1e-3 in pressures, masses, velocities and forces; angles within
/// 0.03 deg (measured 0.0155 at the ideal opening, 0.025 at rupture and
/// 0.028 at the first impact: kappa falls from 1.4012 to 1.3957 between
/// 300 and 474 K, and Z departs from 1 by up to 2e-3).
#[test]
fn nitrogen_at_low_pressure_is_the_perfect_gas() {
    let common = [
        "compressor.suction_pressure_pa=1e5",
        "compressor.discharge_pressure_pa=5e5",
        "compressor.suction_temperature_k=300",
        "run.output=none",
    ];
    let with = |more: &[&str]| {
        let mut s = common.to_vec();
        s.extend_from_slice(more);
        stroke(&case(&s)).0
    };
    let real = with(&["gas.model=coolprop", "gas.fluid=Nitrogen"]);
    let perfect = with(&[
        "compressor.gas_constant_j_kg_k=296.8",
        "compressor.polytropic_exponent=1.4012",
    ]);
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    for (name, a, b) in [
        (
            "min pressure",
            real.min_cylinder_pressure,
            perfect.min_cylinder_pressure,
        ),
        (
            "pressure at BDC",
            real.cylinder_pressure_at_bdc.expect("BDC"),
            perfect.cylinder_pressure_at_bdc.expect("BDC"),
        ),
        (
            "clearance mass",
            real.clearance_mass,
            perfect.clearance_mass,
        ),
        ("trapped mass", real.trapped_mass, perfect.trapped_mass),
        ("inducted mass", real.inducted_mass, perfect.inducted_mass),
        (
            "peak velocity",
            real.max_velocity_first_opening,
            perfect.max_velocity_first_opening,
        ),
        (
            "peak spring force",
            real.max_spring_force,
            perfect.max_spring_force,
        ),
        ("suction loss", real.suction_loss, perfect.suction_loss),
    ] {
        assert!(rel(a, b) < 1e-3, "{name}: {a} against {b}");
    }
    for (name, a, b) in [
        (
            "ideal opening",
            Some(real.ideal_opening_deg),
            Some(perfect.ideal_opening_deg),
        ),
        ("lift-off", real.lift_off_deg, perfect.lift_off_deg),
        ("rupture", real.rupture_deg, perfect.rupture_deg),
        (
            "first impact",
            real.first_impact_deg,
            perfect.first_impact_deg,
        ),
        ("closing", real.closing_deg, perfect.closing_deg),
    ] {
        let (a, b) = (a.expect(name), b.expect(name));
        assert!((a - b).abs() < 0.03, "{name}: {a} against {b} deg");
    }
    assert_eq!(real.impacts, perfect.impacts);
}

/// The closed phases of an R404A stroke follow the isentrope of the
/// discharge plenum's state `(P_d, s_s)`: every row with the film intact
/// (the cylinder sealed) has that entropy to round-off.
#[test]
fn closed_phases_keep_their_entropy() {
    let c = case(&["gas.model=coolprop"]);
    let (s, rows) = stroke(&c);
    let comp = c.compressor().expect("compressor");
    let mut gas = RealGas::new("R404A", "HEOS").expect("R404A");
    let suction = gas.at_p_t(comp.p_suction, comp.t_suction).expect("suction");
    let mut worst: f64 = 0.0;
    let mut sealed = 0;
    for r in rows.iter().filter(|r| r.film_intact) {
        let v = comp.volume(r.crank_deg.to_radians());
        let g = gas.at_rho_t(r.m_cyl / v, r.t_cyl).expect("gas");
        worst = worst.max((g.s / suction.s - 1.0).abs());
        assert!(
            (g.p / r.p_cyl - 1.0).abs() < 1e-12,
            "{} vs {}",
            g.p,
            r.p_cyl
        );
        sealed += 1;
    }
    assert!(sealed > 100, "{sealed} sealed rows");
    // Measured 2e-16: the isentrope is followed exactly, not integrated.
    assert!(worst < 1e-13, "entropy off by {worst:e}");
    assert!(s.rupture_deg.expect("rupture") > s.ideal_opening_deg);
}

/// The R404A cycle settles with its energy balance at the integration
/// tolerance and mass conserved to round-off, every cycle.
#[test]
fn an_r404a_cycle_closes_its_balances() {
    let c = quiet_case(&["gas.model=coolprop"]).expect("case");
    let o = run_cycle(&c, &mut |_, _| {}).expect("a cycle");
    assert!(o.error.is_none(), "{:?}", o.error);
    assert!(o.run.periodic);
    assert_eq!(o.gas_fluid.as_deref(), Some("R404A"));
    for m in &o.run.cycles {
        // Measured 7.5e-8 at the default run.rtol = 1e-6.
        assert!(
            m.energy_balance_error < 1e-6,
            "{}: {}",
            m.cycle,
            m.energy_balance_error
        );
        assert!(
            m.mass_balance_error < 1e-12,
            "{}: {}",
            m.cycle,
            m.mass_balance_error
        );
    }
    let last = o.run.cycles.last().expect("cycles");
    assert!(last.volumetric_efficiency < o.run.ideal_volumetric_efficiency);
    assert!(last.isentropic_efficiency > 0.3 && last.isentropic_efficiency < 1.0);
}

/// With `gas.model = "coolprop"` the oil's dilution takes the fluid's own
/// saturated liquid at the oil temperature (and its molar mass): the same
/// viscosity as the perfect gas given CoolProp's numbers by hand.
#[test]
fn dilution_takes_the_refrigerants_liquid_from_coolprop() {
    let oil = [
        "film.viscosity_model=astm-d341",
        "film.dilution=0.2",
        "film.oil_temperature_k=253",
    ];
    let mut real = case(&oil);
    real.set("gas.model=coolprop").expect("key");
    let mut gas = RealGas::new("R404A", "HEOS").expect("R404A");
    let mu_r = gas
        .saturated_liquid_viscosity(253.0, "t")
        .expect("liquid at -20 C");
    let mut by_hand = case(&oil);
    by_hand
        .set(&format!("film.refrigerant_liquid_viscosity_pa_s={mu_r:e}"))
        .expect("key");
    let r_g = 8.314462618 / gas.molar_mass();
    by_hand
        .set(&format!("compressor.gas_constant_j_kg_k={r_g:e}"))
        .expect("key");
    let (a, b) = (
        real.viscosity().expect("viscosity"),
        by_hand.viscosity().expect("viscosity"),
    );
    assert!((a / b - 1.0).abs() < 1e-14, "{a} vs {b}");
    // 99.47 cSt at 253 K and 20 % R404A (the dilution vector of docs/model.md,
    // liquid's viscosity CoolProp gives there).
    let cst = a / real.film.oil_density_kg_m3 * 1e6;
    assert!((cst - 99.47).abs() < 0.05, "{cst}");
}

/// Bad fluids, backends and states: an error naming the key, the fluid
/// and the state, before any output exists; a cylinder state in the dome
/// ends the run naming the crank angle, `P` and `T`.
#[test]
fn bad_fluids_and_states_are_refused_with_their_names() {
    let dir = std::env::temp_dir().join(format!("stiction-real-gas-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("out");
    let out_s = out.to_str().expect("utf-8");
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["--set", "gas.model=coolprop", "--set", "gas.fluid=R9999"],
            &["gas.fluid", "R9999", "HEOS"],
        ),
        (
            &["--set", "gas.model=coolprop", "--set", "gas.backend=NOPE"],
            &["gas.fluid", "R404A", "NOPE"],
        ),
        (
            &[
                "--set",
                "gas.model=coolprop",
                "--set",
                "compressor.suction_temperature_k=100",
            ],
            // Below the dew point (and the triple point): refused by the
            // plenum's check, naming the key and the dew temperature.
            &[
                "compressor.suction_temperature_k = 100 K",
                "R404A",
                "dew point",
                "200000 Pa (242.882 K)",
            ],
        ),
        (
            // 240 K at 2 bar: a wet suction state (the dew point is 242.88 K).
            &[
                "--set",
                "gas.model=coolprop",
                "--set",
                "compressor.suction_temperature_k=240",
            ],
            &["compressor.suction_temperature_k = 240 K", "242.882 K"],
        ),
        (
            // A dry fluid compressed from near its dew point: the isentropic
            // discharge state is inside the dome.
            &[
                "--set",
                "gas.model=coolprop",
                "--set",
                "gas.fluid=R245fa",
                "--set",
                "compressor.suction_pressure_pa=1e5",
                "--set",
                "compressor.suction_temperature_k=290",
            ],
            &[
                "the discharge plenum",
                "inside the dome of R245fa",
                "compressor.suction_temperature_k = 290 K",
            ],
        ),
        (
            &[
                "--set",
                "gas.model=coolprop",
                "--set",
                "film.viscosity_model=astm-d341",
                "--set",
                "film.dilution=0.1",
                "--set",
                "film.oil_temperature_k=400",
            ],
            &["film.oil_temperature_k = 400 K", "R404A", "critical point"],
        ),
        (&["--set", "gas.model=ideal"], &["gas.model must be"]),
    ];
    for command in ["run", "cycle"] {
        for (args, expect) in cases {
            let mut full = vec![command, "--out", out_s];
            full.extend_from_slice(args);
            let (code, _, err) = common::stiction(&full);
            assert_eq!(code, 2, "{full:?}: {err}");
            for e in *expect {
                assert!(err.contains(e), "{full:?}: {err:?} lacks {e:?}");
            }
            assert!(!out.exists(), "{full:?} wrote {out_s}");
        }
    }
    // R134a from 1.5 bar and 263 K: the closed re-expansion enters the
    // dome before the film lets go (62.18 deg, 0.578 bar, 235.5 K with
    // the default film) and the run follows the mixture through it.
    let summary = |sets: &[&str]| -> (i32, serde_json::Value, String) {
        let mut args = vec!["run", "--out", out_s, "--set", "gas.model=coolprop"];
        for s in sets {
            args.extend(["--set", s]);
        }
        let (code, _, err) = common::stiction(&args);
        let text = std::fs::read_to_string(out.join("summary.json")).unwrap_or_default();
        (code, serde_json::from_str(&text).unwrap_or_default(), err)
    };
    let (code, s, err) = summary(&[
        "gas.fluid=R134a",
        "compressor.suction_pressure_pa=1.5e5",
        "compressor.suction_temperature_k=263",
    ]);
    assert_eq!(code, 0, "{err}");
    let entry = s["dome_entry_deg"].as_f64().expect("entered the dome");
    assert!((entry - 62.18).abs() < 0.01, "{entry}");
    let x = s["min_quality"].as_f64().expect("a quality");
    assert!(x > 0.9 && x < 1.0, "{x}");
    assert!(s["rupture_deg"].as_f64().is_some(), "{s}");
    // R404A held shut by a cold, undiluted oil: the sealed isentrope
    // crosses the dew line at 64.96 deg (0.5307 bar, 215.15 K by an
    // independent scan) and reaches the saturated liquid's 200 K, the
    // lower end of CoolProp's equation of state, at 119.31 deg: the run
    // stops there, naming the limit.
    let (code, s, err) = summary(&[
        "film.viscosity_model=astm-d341",
        "film.oil_temperature_k=233.15",
    ]);
    assert_eq!(code, 2, "{err}");
    for e in [
        "at crank 119.31",
        "below R404A's 200 K limit",
        "P = 22649",
        "quality 0.97",
    ] {
        assert!(err.contains(e), "{err:?} lacks {e:?}");
    }
    assert!(!err.contains("NaN"), "{err}");
    let entry = s["dome_entry_deg"].as_f64().expect("the partial summary");
    assert!((entry - 64.96).abs() < 0.01, "{entry}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The cold-oil R404A Monte Carlo loses no sample at the dew line: the
/// samples whose valve stays shut into the dome run through it; those
/// whose sealed isentrope reaches the 200 K limit of CoolProp's equation
/// of state fail with that reason, and the study says so in its figures'
/// titles and stats, beside the delay without the dome's samples.
#[test]
fn a_cold_oil_study_runs_through_the_dome_and_names_its_limit() {
    let dir = std::env::temp_dir().join(format!("stiction-dome-mc-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (code, stdout, err) = common::stiction(&[
        "montecarlo",
        "--set",
        "gas.model=coolprop",
        "--set",
        "film.viscosity_model=astm-d341",
        "--dist",
        "film.oil_temperature_k=uniform:228:273",
        "--dist",
        "film.dilution=uniform:0:0.3",
        "--samples",
        "24",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    // Measured with seed 0: 2 failed, 2 ran through the dome.
    assert!(
        stdout.contains("24 rows, 2 failed (2 of them: below R404A's 200 K limit)"),
        "{stdout}"
    );
    let table = std::fs::read_to_string(dir.join("samples.csv")).unwrap();
    let mut lines = table.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (entry, quality, error) = (col("dome_entry_deg"), col("min_quality"), col("error"));
    let mut through = 0;
    for line in lines {
        // The error is the last column (it may hold commas).
        let f: Vec<&str> = line.splitn(header.len(), ',').collect();
        if !f[error].is_empty() {
            assert!(f[error].contains("below R404A's 200 K limit"), "{line}");
            continue;
        }
        let x: f64 = f[quality].parse().unwrap();
        if !f[entry].is_empty() {
            through += 1;
            let deg: f64 = f[entry].parse().unwrap();
            assert!((deg - 64.96).abs() < 0.01, "{deg}");
            assert!(x < 1.0 && x > 0.97, "{x}");
        } else {
            assert_eq!(x, 1.0, "{line}");
        }
    }
    assert_eq!(through, 2);
    let svg = std::fs::read_to_string(dir.join("delay_deg.svg")).unwrap();
    assert!(svg.contains("22 of 24 samples"), "title");
    assert!(
        svg.contains("2 failed (2 of them: below R404A&apos;s 200 K limit)")
            || svg.contains("2 failed (2 of them: below R404A's 200 K limit)"),
        "subtitle"
    );
    let svg = std::fs::read_to_string(dir.join("delay_deg_outside_dome.svg")).unwrap();
    assert!(
        svg.contains("without the dome&apos;s 2: 20 of 24 samples")
            || svg.contains("without the dome's 2: 20 of 24 samples"),
        "the dome's samples left out"
    );
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("stats.json")).unwrap()).unwrap();
    assert_eq!(stats["failed"].as_u64(), Some(2), "{stats}");
    assert_eq!(
        stats["commonest_failure"].as_str(),
        Some("below R404A's 200 K limit"),
        "{stats}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
