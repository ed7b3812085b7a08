//! Parameter sweeps, shards and the figures (issue 5).

mod common;

use std::path::Path;

fn read_csv(p: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

/// The table without its wall-time column (the only run-dependent value).
fn without_wall_time(rows: &[Vec<String>]) -> Vec<Vec<String>> {
    let k = rows[0].iter().position(|c| c == "wall_time_s").unwrap();
    rows.iter()
        .map(|r| {
            r.iter()
                .enumerate()
                .filter(|(i, _)| *i != k)
                .map(|(_, v)| v.clone())
                .collect()
        })
        .collect()
}

#[test]
fn sweep_of_viscosity_and_land_ratio_shards_and_merge() {
    let dir = std::env::temp_dir().join(format!("stiction-sweep-{}", std::process::id()));
    let d = |s: &str| dir.join(s).to_str().unwrap().to_string();
    let vary = [
        "--vary",
        "film.viscosity_cst=100,400,1000",
        "--vary",
        "valve.land_ratio=1.1:1.3:5",
    ];
    let full = d("full");
    let (code, out, err) = common::stiction(&[&["sweep"][..], &vary, &["--out", &full]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("15 cases, 15 run now") && out.contains("0 failed"),
        "{out}"
    );
    let rows = read_csv(&Path::new(&full).join("sweep.csv"));
    assert_eq!(rows.len(), 16, "header + 15 rows");
    assert_eq!(
        &rows[0][..3],
        ["case", "film.viscosity_cst", "valve.land_ratio"]
    );
    assert_eq!(rows[0].last().map(String::as_str), Some("error"));
    let col = |name: &str| rows[0].iter().position(|c| c == name).unwrap();
    let delay: Vec<f64> = rows[1..]
        .iter()
        .map(|r| r[col("delay_deg")].parse().unwrap())
        .collect();
    // Case order: viscosity slow, land ratio fast; delay grows along both.
    for v in 0..3 {
        for x in 0..5 {
            let k = 5 * v + x;
            if x > 0 {
                assert!(
                    delay[k] > delay[k - 1],
                    "land ratio axis at case {k}: {delay:?}"
                );
            }
            if v > 0 {
                assert!(
                    delay[k] > delay[k - 5],
                    "viscosity axis at case {k}: {delay:?}"
                );
            }
        }
    }
    // Shards 0/2 and 1/2, merged, are the unsharded table but for wall times.
    for k in 0..2 {
        let (code, out, err) = common::stiction(
            &[
                &["sweep"][..],
                &vary,
                &[
                    "--shard",
                    &format!("{k}/2"),
                    "--threads",
                    "1",
                    "--out",
                    &d(&format!("s{k}")),
                ],
            ]
            .concat(),
        );
        assert_eq!(code, 0, "{err}");
        assert!(out.contains(&format!("(shard {k}/2)")), "{out}");
    }
    let merged = d("merged.csv");
    let (code, _, err) = common::stiction(&[
        "merge",
        &d("s1/sweep.csv"),
        &d("s0/sweep.csv"),
        "--out",
        &merged,
    ]);
    assert_eq!(code, 0, "{err}");
    let m = read_csv(Path::new(&merged));
    assert_eq!(without_wall_time(&m), without_wall_time(&rows));
    // A case that fails while it runs (over its step budget) records its
    // error and the sweep goes on; a case the checks refuse (cavitation
    // with P2) stops the sweep before anything runs.
    let (code, _, err) = common::stiction(&[
        "sweep",
        "--vary",
        "run.max_steps=5,100000",
        "--out",
        &d("err"),
    ]);
    assert_eq!(code, 0, "{err}");
    let e = read_csv(&dir.join("err/sweep.csv"));
    let ecol = e[0].len() - 1;
    assert!(
        e[1][ecol].contains("step"),
        "a run over its step budget must fail with the reason: {:?}",
        e[1]
    );
    assert!(e[2][ecol].is_empty());
    let (code, _, err) = common::stiction(&[
        "sweep",
        "--vary",
        "film.cavitation=none,reynolds",
        "--vary",
        "film.order=p1,p2",
        "--out",
        &d("refused"),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("film.order = \"p2\" (P2) takes film.cavitation = \"none\""),
        "{err}"
    );
    assert!(!dir.join("refused").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_sweeps_are_refused_before_anything_runs() {
    let out = std::env::temp_dir().join(format!("stiction-badsweep-{}", std::process::id()));
    for (args, expect) in [
        (vec!["--vary", "film.viscosity_cst"], "no '='"),
        (vec!["--vary", "viscosity=1,2"], "the key must be table.key"),
        (
            vec!["--vary", "film.viscosity=1,2"],
            "unknown key film.viscosity",
        ),
        (
            vec!["--vary", "valve.land_ratio=1:2"],
            "a range has three parts",
        ),
        (
            vec!["--vary", "valve.land_ratio=0.9,1.2"],
            "valve.land_ratio must be finite and > 1, got 0.9",
        ),
        (
            vec!["--vary", "film.viscosity_cst=1", "--shard", "3/2"],
            "--shard must be K/N with 0 <= K < N, got \"3/2\"",
        ),
        (
            vec!["--vary", "film.viscosity_cst=1", "--shard", "1"],
            "--shard must be K/N",
        ),
    ] {
        let full: Vec<&str> = [&["sweep"][..], &args, &["--out", out.to_str().unwrap()]].concat();
        let (code, stdout, err) = common::stiction(&full);
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains(expect), "{args:?}: {err}");
        assert!(stdout.is_empty());
        assert!(!out.join("sweep.csv").exists(), "{args:?} ran");
    }
}

#[test]
fn figures_are_written_with_their_data() {
    let dir = std::env::temp_dir().join(format!("stiction-figures-{}", std::process::id()));
    let (code, out, err) =
        common::stiction(&["figures", "--quick", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("25 figures"), "{out}");
    let names = [
        "fig2_lift_vs_viscosity",
        "fig3_lift_velocity",
        "fig4_film_pressure",
        "fig5_cylinder_pressure",
        "fig5_spring_force",
        "fig6_spring_force_first_opening",
        "fig7_peak_spring_force_vs_area_ratio",
        "fig8_delay_vs_cavitation_pressure",
        "fig9_mesh_convergence",
        "fig10_work_precision",
        "fig20_reed_shape",
        "fig22_delay_reed_and_plate",
    ];
    // The reed's 2-D pressure maps: a row per node and angle.
    for n in [
        "fig21_reed_film_pressure_2d",
        "fig23_reed_film_pressure_full_gap",
    ] {
        let png = std::fs::read(dir.join(format!("{n}.png"))).unwrap();
        assert!(png.len() > 10_000 && &png[1..4] == b"PNG", "{n}.png");
        let rows = read_csv(&dir.join(format!("{n}.csv")));
        assert_eq!(rows[0][..4], ["crank_deg", "r_m", "phi_rad", "p_pa"], "{n}");
        assert!(rows.len() > 3 * 8 * 32, "{n}: three maps of 9 x 32 nodes");
    }
    for n in names {
        let png = std::fs::read(dir.join(format!("{n}.png"))).unwrap();
        assert!(png.len() > 10_000 && &png[1..4] == b"PNG", "{n}.png");
        let svg = std::fs::read_to_string(dir.join(format!("{n}.svg"))).unwrap();
        let rows = read_csv(&dir.join(format!("{n}.csv")));
        assert_eq!(rows[0][0], "series");
        // The axis labels of the chart are the CSV's column names, and every
        // series in the CSV is in the legend (Fig. 3 stacks three y-axes,
        // lift, the lift on the film and velocity: its series are named by
        // their axes, under one column "value").
        let stacked = n == "fig3_lift_velocity";
        assert!(
            svg.contains(&rows[0][1]) && (svg.contains(&rows[0][2]) || stacked),
            "{n}: axis labels"
        );
        let series: std::collections::BTreeSet<&str> =
            rows[1..].iter().map(|r| r[0].as_str()).collect();
        assert!(!series.is_empty() && rows.len() > 2, "{n}: data");
        for s in series {
            assert!(svg.contains(s), "{n}: legend lacks {s}");
        }
        for r in &rows[1..] {
            assert!(
                r[1].parse::<f64>().unwrap().is_finite()
                    && r[2].parse::<f64>().unwrap().is_finite()
            );
        }
    }
    // The delay distribution: counts that add up to the samples, an
    // empirical distribution function rising to 1.
    let rows = read_csv(&dir.join("fig11_delay_distribution.csv"));
    let (mut count, mut last_f) = (0.0, 0.0);
    for r in &rows[1..] {
        let y: f64 = r[2].parse().unwrap();
        match r[0].as_str() {
            "count" => count += y,
            "ecdf" => {
                assert!(y > last_f);
                last_f = y;
            }
            other => panic!("fig11: series {other}"),
        }
    }
    assert_eq!((count, last_f), (40.0, 1.0));
    assert!(std::fs::metadata(dir.join("fig11_delay_distribution.png")).is_ok());
    // The cost of stiction: below the no-film efficiency and above its
    // suction loss, and worse with viscosity.
    let rows = read_csv(&dir.join("fig12_cost_of_stiction.csv"));
    let series = |name: &str| -> Vec<f64> {
        rows[1..]
            .iter()
            .filter(|r| r[0] == name)
            .map(|r| r[2].parse().unwrap())
            .collect()
    };
    let (eta, eta0) = (
        series("volumetric_efficiency"),
        series("volumetric_efficiency (no film)"),
    );
    let (loss, loss0) = (series("suction_loss_j"), series("suction_loss_j (no film)"));
    assert_eq!(eta.len(), 3);
    assert!(
        eta.windows(2).all(|w| w[1] < w[0]) && eta[0] < eta0[0],
        "{eta:?} {eta0:?}"
    );
    assert!(
        loss.windows(2).all(|w| w[1] > w[0]) && loss[0] > loss0[0],
        "{loss:?} {loss0:?}"
    );
    assert!(std::fs::metadata(dir.join("fig12_cost_of_stiction.svg")).is_ok());
    // The 2-D pressure maps: every node of the 8 x 32 mesh at four angles,
    // pressures at or above p_cav, a cavity at every angle.
    let rows = read_csv(&dir.join("fig13_film_pressure_2d.csv"));
    assert_eq!(rows[0][5], "p_pa");
    assert_eq!(rows.len() - 1, 4 * 9 * 32);
    for deg in ["29.5", "30.5", "32", "34"] {
        let at: Vec<_> = rows[1..].iter().filter(|r| r[0] == deg).collect();
        assert_eq!(at.len(), 9 * 32, "{deg}");
        assert!(at.iter().any(|r| r[6] == "1"), "no cavity at {deg}");
        assert!(at
            .iter()
            .all(|r| r[5].parse::<f64>().unwrap() >= 30e3 * (1.0 - 1e-12)));
    }
    let svg = std::fs::read_to_string(dir.join("fig13_film_pressure_2d.svg")).unwrap();
    assert!(svg.contains("cavity outlined") && svg.contains("p (kPa)"));
    // The delay against the rest tilt: earlier with more tilt, in both
    // films (the rupture rule's gap cap: the thick edge reaches the level
    // valve's rupture gap first).
    let rows = read_csv(&dir.join("fig14_delay_vs_initial_tilt.csv"));
    assert_eq!(rows[0][2], "initial_tilt_rad");
    for (film, rest) in [
        ("full film", "2.54e-5"),
        ("reynolds", "2.54e-5"),
        ("full film", "1.27e-5"),
    ] {
        let family: Vec<&Vec<String>> = rows[1..]
            .iter()
            .filter(|r| r[0] == film && r[1] == rest)
            .collect();
        // Before the thin edge lands the delay falls with the tilt; a
        // landing plate pivots (and is held down) until rupture.
        let free: Vec<f64> = family
            .iter()
            .filter(|r| r[6].is_empty())
            .map(|r| r[3].parse().unwrap())
            .collect();
        assert!(free.len() >= 2, "{film} {rest}");
        assert!(
            free.windows(2).all(|w| w[1] < w[0]),
            "{film} {rest}: {free:?}"
        );
        for r in family.iter().filter(|r| !r[6].is_empty()) {
            assert!(r[7].parse::<f64>().unwrap() > 0.0, "{r:?}");
        }
    }
    // The full film's thin edge lands from the largest quick tilt.
    assert!(rows[1..]
        .iter()
        .any(|r| r[0] == "full film" && r[1] == "2.54e-5" && !r[6].is_empty()));
    assert!(std::fs::metadata(dir.join("fig14_delay_vs_initial_tilt.png")).is_ok());
    // The 2-D jfo cavity: four instants of every node, the film fraction in
    // [0, 1] and below 1 somewhere at each.
    let rows = read_csv(&dir.join("fig19_jfo_cavity_2d.csv"));
    assert_eq!(rows[0], ["t_s", "r_m", "phi_rad", "p_pa", "theta_f"]);
    let instants: std::collections::BTreeSet<&str> =
        rows[1..].iter().map(|r| r[0].as_str()).collect();
    assert_eq!(instants.len(), 4);
    for t in instants {
        let theta: Vec<f64> = rows[1..]
            .iter()
            .filter(|r| r[0] == t)
            .map(|r| r[4].parse().unwrap())
            .collect();
        assert!(
            theta.iter().all(|v| (-1e-12..=1.0 + 1e-12).contains(v)),
            "{t}"
        );
        assert!(theta.iter().any(|v| *v < 0.99), "{t}: no cavity");
    }
    for n in ["fig19_jfo_cavity_pressure", "fig19_jfo_cavity_fraction"] {
        assert!(
            std::fs::metadata(dir.join(format!("{n}.png"))).is_ok(),
            "{n}"
        );
    }
    // The oil's temperature with R404A: at 0 C every dilution has a point,
    // the delay falling with the dilution; at -40 C the undiluted and 10 %
    // oils hold the valve until the gas, through its dome, reaches the 200
    // K limit of CoolProp's equation of state, said on the console.
    let rows = read_csv(&dir.join("fig17_oil_temperature.csv"));
    let at = |series: &str, t: f64| -> Option<f64> {
        rows[1..]
            .iter()
            .find(|r| r[0] == series && r[1].parse::<f64>().unwrap() == t)
            .map(|r| r[2].parse().unwrap())
    };
    let delay = |w: &str, t: f64| {
        at(
            &format!("opening delay (crank deg): {w} % R404A in the oil"),
            t,
        )
    };
    let warm: Vec<f64> = ["0", "10", "20", "30"]
        .iter()
        .map(|w| delay(w, 0.0).expect("a point at 0 C"))
        .collect();
    assert!(warm.windows(2).all(|w| w[1] < w[0]), "{warm:?}");
    assert!(delay("0", -40.0).is_none() && delay("30", -40.0).is_some());
    assert!(out.contains(
        "fig17: no point at -40 C, dilution 0: the gas left its model's range at \
                      crank 119.313 deg: below R404A's 200 K limit"
    ));
    // The stroke with R404A and with the perfect gas: the same start at P_d.
    let rows = read_csv(&dir.join("fig18_real_gas_stroke.csv"));
    for gas in ["R404A (CoolProp)", "perfect gas (n = 1.16)"] {
        let first = rows[1..]
            .iter()
            .find(|r| r[0] == format!("cylinder pressure (bar): {gas}"))
            .expect(gas);
        let (deg, bar): (f64, f64) = (first[1].parse().unwrap(), first[2].parse().unwrap());
        // The real gas's closed phase is its interpolated isentrope (4e-15
        // off at TDC).
        assert!(
            deg == 0.0 && (bar - 5.0).abs() < 1e-12,
            "{gas}: {deg} {bar}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn run_plot_draws_the_stroke() {
    let dir = std::env::temp_dir().join(format!("stiction-runplot-{}", std::process::id()));
    let (code, _, err) = common::stiction(&["run", "--plot", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for f in ["run.png", "run.svg", "timeseries.csv"] {
        assert!(
            std::fs::metadata(dir.join(f)).map(|m| m.len()).unwrap_or(0) > 1000,
            "{f}"
        );
    }
    let svg = std::fs::read_to_string(dir.join("run.svg")).unwrap();
    assert!(svg.contains("crank angle (deg)") && svg.contains("velocity (m/s)"));
    // The rupture marked (at summary.json's angle) and the lift on the
    // film on its own axis; no tilt panel for a level valve.
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let rupture: f64 = serde_json::from_str::<serde_json::Value>(&summary).unwrap()["rupture_deg"]
        .as_f64()
        .unwrap();
    assert!(
        svg.contains(&format!("rupture {rupture:.2} deg")),
        "{rupture}"
    );
    assert!(svg.contains("lift on the film (um)") && !svg.contains("tilt (mrad)"));
    // Nominal size, drawn on a finer canvas.
    assert!(svg.starts_with("<svg width=\"1000\" height=\"1100\" viewBox=\"0 0 4000 4400\""));
    // The curves are anti-aliased along their paths: of the pixels of the
    // first curve's colour (over white), a share is partly covered.
    // Measured 0.29; drawn on whole nominal pixels it was 0.049.
    let share = partly_covered_share(&dir.join("run.png"), [230, 25, 75]);
    assert!(share > 0.2, "{share}");
    std::fs::remove_dir_all(&dir).ok();
    // A valve that can tilt gets a fifth panel, its tilt.
    let (code, _, err) = common::stiction(&[
        "run",
        "--plot",
        "--set",
        "film.model=fem2d",
        "--set",
        "film.initial_tilt_rad=2e-4",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(dir.join("run.svg")).unwrap();
    assert!(svg.contains("tilt (mrad)") && svg.contains("tilt a_x"));
    assert!(svg.starts_with("<svg width=\"1000\" height=\"1360\""));
    std::fs::remove_dir_all(&dir).ok();
}

/// Of the pixels of an RGB PNG that lie between white and `colour` (a
/// curve's pixels over the white background), the share strictly between
/// the two: covered in part.
fn partly_covered_share(path: &std::path::Path, colour: [u8; 3]) -> f64 {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    let d: Vec<f64> = colour.iter().map(|&c| 255.0 - f64::from(c)).collect();
    let dd: f64 = d.iter().map(|x| x * x).sum();
    let (mut full, mut partial) = (0usize, 0usize);
    for p in buf[..info.buffer_size()].chunks_exact(3) {
        // The coverage t of the nearest point on the segment white -> colour.
        let t = p
            .iter()
            .zip(&d)
            .map(|(&v, dk)| (255.0 - f64::from(v)) * dk)
            .sum::<f64>()
            / dd;
        let off = p
            .iter()
            .zip(&d)
            .map(|(&v, dk)| (f64::from(v) - (255.0 - t * dk)).abs())
            .fold(0.0, f64::max);
        if off <= 2.0 {
            if t > 0.97 {
                full += 1;
            } else if t > 0.03 {
                partial += 1;
            }
        }
    }
    partial as f64 / (full + partial) as f64
}

#[test]
fn stats_of_a_study_table_skip_failed_rows_and_text_columns() {
    let dir = std::env::temp_dir().join(format!("stiction-stats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let table = dir.join("t.csv");
    // A failed row (its value must not count), a text column, an index.
    std::fs::write(
        &table,
        "case,film_model,delay_deg,closing_deg,error\n0,fem,3.5,200,\n1,fem,-1.25,,\n2,fem,99,1,QP failed\n3,fem,10.0,210,\n4,fem,7.75,220,\n",
    )
    .unwrap();
    let out = dir.join("stats.json");
    let (code, stdout, err) = common::stiction(&[
        "stats",
        table.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("5 rows, 1 failed (1 of them: QP failed)"),
        "{stdout}"
    );
    // The table in plain decimals, seven significant digits, as the study
    // tables write numbers (no exponent form such as 4.962358e0).
    let delay = stdout
        .lines()
        .find(|l| l.starts_with("delay_deg"))
        .unwrap_or_default();
    assert!(
        delay.split_whitespace().collect::<Vec<_>>()
            == [
                "delay_deg",
                "4",
                "5",
                "4.962358",
                "2.481179",
                "-0.5375",
                "5.625",
                "9.6625"
            ],
        "{stdout}"
    );
    // One row that succeeded has no closing: the count is explained.
    assert!(
        stdout.contains("of the 4 rows that succeeded, these have none")
            && stdout.contains(": closing_deg 1"),
        "{stdout}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let m = &v["metrics"];
    assert!(m.get("case").is_none() && m.get("film_model").is_none() && m.get("error").is_none());
    let d = &m["delay_deg"];
    // numpy on [3.5, -1.25, 10.0, 7.75]: mean 5.0, std(ddof=1)
    // 4.962358310319802, quantile [0.05, 0.5, 0.95] = [-0.5375, 5.625, 9.6625].
    let close = |k: &str, x: f64| {
        let got = d[k].as_f64().unwrap();
        assert!((got - x).abs() < 1e-12, "{k}: {got} vs {x}");
    };
    close("mean", 5.0);
    close("sd", 4.962358310319802);
    close("se", 4.962358310319802 / 2.0);
    close("q05", -0.5375);
    close("q50", 5.625);
    close("q95", 9.6625);
    assert_eq!((d["n"].as_u64(), d["failed"].as_u64()), (Some(4), Some(1)));
    let (code, _, err) = common::stiction(&["stats", dir.join("missing.csv").to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("missing.csv"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A Monte Carlo that loses samples says so where a reader looks: the
/// figures' titles (how many of how many, the commonest reason), the
/// console's and stats.json's counts; its figure CSVs are in plain
/// decimals, as the study tables.
#[test]
fn a_monte_carlo_with_failed_samples_says_what_it_lost() {
    let dir = std::env::temp_dir().join(format!("stiction-mc-lost-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    // A step budget that the stiffest films (the most viscous) overrun.
    let (code, stdout, err) = common::stiction(&[
        "montecarlo",
        "--set",
        "run.max_steps=380",
        "--dist",
        "film.viscosity_cst=uniform:100:1000",
        "--samples",
        "20",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("stats.json")).unwrap()).unwrap();
    let failed = stats["failed"].as_u64().unwrap();
    assert!((1..20).contains(&failed), "{stats}");
    let reason = stats["commonest_failure"].as_str().unwrap();
    assert!(
        reason.starts_with("the run took more than run.max_steps = 380"),
        "{reason}"
    );
    assert!(
        stdout.contains(&format!("20 rows, {failed} failed (")),
        "{stdout}"
    );
    let svg = std::fs::read_to_string(dir.join("delay_deg.svg")).unwrap();
    assert!(
        svg.contains(&format!("{} of 20 samples", 20 - failed)),
        "title"
    );
    assert!(svg.contains(&format!("{failed} failed (")), "subtitle");
    let csv = std::fs::read_to_string(dir.join("delay_deg.csv")).unwrap();
    for line in csv.lines().skip(1) {
        for field in line.split(',').skip(1) {
            assert!(!field.contains('e'), "exponent form: {line}");
            assert!(field.parse::<f64>().is_ok(), "{line}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
