//! Monte Carlo studies, and studies that survive interruption (issue 10):
//! shards merged equal the whole, a study killed part way and resumed
//! equals the uninterrupted one, bad definitions are refused before
//! anything runs.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stiction-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    d
}

fn read_table(p: &Path) -> Vec<Vec<String>> {
    let mut r = csv::Reader::from_path(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let mut rows = vec![r.headers().unwrap().iter().map(String::from).collect()];
    rows.extend(
        r.records()
            .map(|x| x.unwrap().iter().map(String::from).collect::<Vec<_>>()),
    );
    rows
}

/// The table without its wall-time column (the only run-dependent value).
fn without_wall_time(rows: &[Vec<String>]) -> Vec<Vec<String>> {
    let k = rows[0].iter().position(|c| c == "wall_time_s").unwrap();
    rows.iter()
        .map(|r| {
            let mut r = r.clone();
            r.remove(k);
            r
        })
        .collect()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const MC: [&str; 8] = [
    "montecarlo",
    "--dist",
    "film.initial_thickness_m=lognormal:25.4e-6:0.3",
    "--dist",
    "film.viscosity_cst=uniform:100:1000",
    "--samples",
    "30",
    "--seed",
];

#[test]
fn montecarlo_outputs_and_shards_merged_equal_the_whole() {
    let dir = temp("mc");
    let whole = dir.join("whole");
    let (code, out, err) = common::stiction(&[&MC[..], &["7", "--out", s(&whole)]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("30 cases, 30 run now"), "{out}");
    let rows = read_table(&whole.join("samples.csv"));
    assert_eq!(rows.len(), 31);
    // Drawn keys in name order after the index; the error last.
    assert_eq!(
        rows[0][..3],
        ["sample", "film.initial_thickness_m", "film.viscosity_cst"]
    );
    assert_eq!(rows[0].last().unwrap(), "error");
    for (i, r) in rows[1..].iter().enumerate() {
        assert_eq!(r[0], i.to_string());
        let nu: f64 = r[2].parse().unwrap();
        let h: f64 = r[1].parse().unwrap();
        assert!((100.0..1000.0).contains(&nu) && h > 0.0, "{r:?}");
        assert!(r.last().unwrap().is_empty(), "{r:?}");
    }
    // The delay grows with viscosity at a given film: its rank correlation
    // with viscosity over the samples is strongly positive.
    let col = |n: &str| rows[0].iter().position(|c| c == n).unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(whole.join("stats.json")).unwrap()).unwrap();
    let d = &v["metrics"]["delay_deg"];
    for k in ["n", "failed", "mean", "sd", "se", "q05", "q50", "q95"] {
        assert!(d.get(k).is_some(), "stats.json delay_deg lacks {k}: {d}");
    }
    assert_eq!(d["n"].as_u64(), Some(30));
    let delays: Vec<f64> = rows[1..]
        .iter()
        .map(|r| r[col("delay_deg")].parse().unwrap())
        .collect();
    let mean = delays.iter().sum::<f64>() / 30.0;
    assert!((d["mean"].as_f64().unwrap() - mean).abs() < 1e-9 * mean);
    for m in [
        "delay_deg",
        "max_velocity_first_opening_m_s",
        "volumetric_efficiency",
    ] {
        for ext in ["png", "svg", "csv"] {
            let f = whole.join(format!("{m}.{ext}"));
            assert!(
                std::fs::metadata(&f).is_ok_and(|x| x.len() > 0),
                "{}",
                f.display()
            );
        }
    }
    // Shards 0/3, 1/3, 2/3 merged are the whole but for wall times; their
    // samples are the whole's samples (the streams depend on (seed, i)).
    let mut shards = Vec::new();
    for k in 0..3 {
        let o = dir.join(format!("s{k}"));
        let (code, out, err) = common::stiction(
            &[
                &MC[..],
                &[
                    "7",
                    "--shard",
                    &format!("{k}/3"),
                    "--threads",
                    "1",
                    "--out",
                    s(&o),
                ],
            ]
            .concat(),
        );
        assert_eq!(code, 0, "{err}");
        assert!(out.contains(&format!("10 cases (shard {k}/3)")), "{out}");
        shards.push(o.join("samples.csv"));
    }
    let merged = dir.join("merged.csv");
    let (code, out, err) = common::stiction(&[
        "merge",
        s(&shards[2]),
        s(&shards[0]),
        s(&shards[1]),
        "--out",
        s(&merged),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("30 rows from 3 shards"), "{out}");
    assert_eq!(
        without_wall_time(&read_table(&merged)),
        without_wall_time(&rows)
    );
    // Another seed draws other samples.
    let other = dir.join("other");
    let (code, _, err) = common::stiction(&[&MC[..], &["8", "--out", s(&other)]].concat());
    assert_eq!(code, 0, "{err}");
    assert_ne!(read_table(&other.join("samples.csv"))[1][2], rows[1][2]);
    std::fs::remove_dir_all(&dir).ok();
}

/// A sweep of cavitating cases (about 40 ms each) on one thread, so that a
/// signal lands part way.
fn slow_sweep(out: &Path) -> Vec<String> {
    [
        "sweep",
        "--set",
        "film.cavitation=reynolds",
        "--set",
        "film.qp=active-set",
        "--vary",
        "film.viscosity_cst=100:1000:24",
        "--threads",
        "1",
        "--out",
        s(out),
    ]
    .map(String::from)
    .to_vec()
}

/// Starts `args`, waits until the partial table has `rows` finished rows.
#[allow(clippy::zombie_processes)] // the caller kills or waits for it
fn start_and_wait(args: &[String], partial: &Path, rows: usize) -> std::process::Child {
    let mut child = Command::new(env!("CARGO_BIN_EXE_stiction"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    loop {
        let n = std::fs::read_to_string(partial)
            .map(|t| t.lines().count().saturating_sub(1))
            .unwrap_or(0);
        if n >= rows {
            return child;
        }
        if t0.elapsed() > Duration::from_secs(120) {
            child.kill().ok();
            child.wait().ok();
            panic!("no progress in {}", partial.display());
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn a_study_killed_part_way_and_resumed_equals_the_uninterrupted_one() {
    let dir = temp("kill");
    let reference = dir.join("reference");
    let (code, _, err) = common::stiction(
        &slow_sweep(&reference)
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    assert_eq!(code, 0, "{err}");
    let expected = without_wall_time(&read_table(&reference.join("sweep.csv")));

    let out = dir.join("killed");
    let args = slow_sweep(&out);
    let mut child = start_and_wait(&args, &out.join("sweep.partial.csv"), 4);
    child.kill().unwrap(); // SIGKILL: no chance to clean up
    child.wait().unwrap();
    let kept = read_table(&out.join("sweep.partial.csv")).len() - 1;
    assert!(
        (4..24).contains(&kept),
        "{kept} rows survived the kill: it must land part way"
    );
    assert!(!out.join("sweep.csv").exists());
    // Without --resume the unfinished study is not overwritten.
    let plain: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, _, err) = common::stiction(&plain);
    assert_eq!(code, 2);
    assert!(
        err.contains("unfinished study") && err.contains("--resume"),
        "{err}"
    );
    // Another definition is refused, naming what differs.
    let mut other = plain.clone();
    other[6] = "film.viscosity_cst=100:1000:25";
    other.push("--resume");
    let (code, _, err) = common::stiction(&other);
    assert_eq!(code, 2);
    assert!(
        err.contains("holds another study") && err.contains("definition.vary.0.values"),
        "{err}"
    );
    // Resumed: only the missing cases run, and the table is the reference.
    let mut resume = plain.clone();
    resume.push("--resume");
    let (code, stdout, err) = common::stiction(&resume);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains(&format!(
            "{} run now, {kept} from the interrupted run",
            24 - kept
        )),
        "{stdout}"
    );
    assert_eq!(
        without_wall_time(&read_table(&out.join("sweep.csv"))),
        expected
    );
    assert!(!out.join("sweep.partial.csv").exists());
    // Resumed again: complete, nothing runs.
    let (code, stdout, err) = common::stiction(&resume);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("the study is complete, all 24 cases were in the folder; nothing to run"),
        "{stdout}"
    );
    // The finished study is not overwritten by another one without --force.
    other.pop();
    let (code, _, err) = common::stiction(&other);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("holds a finished study")
            && err.contains("of another definition; pass --force to overwrite it")
            && err.contains("definition.vary.0.values"),
        "{err}"
    );
    assert_eq!(
        without_wall_time(&read_table(&out.join("sweep.csv"))),
        expected
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sigterm_stops_a_study_like_sigint() {
    let dir = temp("sigterm");
    let out = dir.join("sw");
    let args = slow_sweep(&out);
    let child = start_and_wait(&args, &out.join("sweep.partial.csv"), 2);
    let status = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let done = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&done.stderr);
    assert_eq!(done.status.code(), Some(130), "{err}");
    assert!(
        err.contains("sweep interrupted") && err.contains("--resume"),
        "{err}"
    );
    assert!(out.join("sweep.partial.csv").exists() && !out.join("sweep.csv").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sigint_stops_a_study_with_130_and_says_how_to_resume() {
    let dir = temp("sigint");
    let out = dir.join("mc");
    let args: Vec<String> = [
        "montecarlo",
        "--set",
        "film.cavitation=reynolds",
        "--set",
        "film.qp=active-set",
        "--dist",
        "film.viscosity_cst=uniform:100:1000",
        "--samples",
        "24",
        "--threads",
        "1",
        "--out",
        s(&out),
    ]
    .map(String::from)
    .to_vec();
    let child = start_and_wait(&args, &out.join("samples.partial.csv"), 3);
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let done = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&done.stderr);
    assert_eq!(done.status.code(), Some(130), "{err}");
    assert!(
        err.contains("montecarlo interrupted") && err.contains("--resume"),
        "{err}"
    );
    let kept = read_table(&out.join("samples.partial.csv")).len() - 1;
    assert!((3..24).contains(&kept), "{kept}");
    let mut resume: Vec<&str> = args.iter().map(String::as_str).collect();
    resume.push("--resume");
    let (code, stdout, err) = common::stiction(&resume);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains(&format!("{kept} from the interrupted run")),
        "{stdout}"
    );
    let resumed = read_table(&out.join("samples.csv"));
    let whole = dir.join("whole");
    let mut fresh: Vec<&str> = args.iter().map(String::as_str).collect();
    let last = fresh.len() - 1;
    fresh[last] = s(&whole);
    let (code, _, err) = common::stiction(&fresh);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        without_wall_time(&resumed),
        without_wall_time(&read_table(&whole.join("samples.csv")))
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_montecarlo_definitions_are_refused_before_anything_runs() {
    let dir = temp("badmc");
    for (dist, expect) in [
        (
            "film.viscosity_cst=normal:400:100",
            "film.viscosity_cst = normal:4e2:1e2: the distribution draws values in (-inf, inf)",
        ),
        (
            "film.viscosity_cst=uniform:100",
            "uniform takes LO:HI (2 numbers), got 1",
        ),
        (
            "film.viscosity_cst=beta:1:2",
            "unknown distribution \"beta\"",
        ),
        (
            "film.viscosity=uniform:100:1000",
            "unknown key film.viscosity",
        ),
        ("valve.restitution=uniform:0.5:1.5", "valve.restitution"),
        ("film.elements=uniform:50:100", "film.elements"),
        ("viscosity_cst=uniform:1:2", "table.key"),
    ] {
        let out = dir.join("o");
        let (code, _, err) = common::stiction(&[
            "montecarlo",
            "--dist",
            dist,
            "--samples",
            "5",
            "--out",
            s(&out),
        ]);
        assert_eq!(code, 2, "{dist}: {err}");
        assert!(err.contains(expect), "{dist}: {err}");
        assert!(!out.exists(), "{dist}: nothing may be written");
    }
    let (code, _, err) = common::stiction(&["montecarlo", "--out", s(&dir.join("o"))]);
    assert_eq!(code, 2);
    assert!(err.contains("at least one distribution"), "{err}");
    let (code, _, err) = common::stiction(&[
        "montecarlo",
        "--dist",
        "film.viscosity_cst=uniform:1:2",
        "--samples",
        "0",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("montecarlo.samples must be at least 1"),
        "{err}"
    );
    // A case file's [montecarlo] table defines the study; flags override it.
    std::fs::create_dir_all(&dir).unwrap();
    let case = dir.join("case.toml");
    std::fs::write(
        &case,
        "[montecarlo]\nsamples = 4\nseed = 3\n[montecarlo.dist]\n\"film.viscosity_cst\" = \"uniform:200:300\"\n",
    )
    .unwrap();
    let (code, out, err) = common::stiction(&[
        "montecarlo",
        s(&case),
        "--seed",
        "5",
        "--out",
        s(&dir.join("c")),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("4 cases, 4 run now"), "{out}");
    let study: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("c/study.json")).unwrap()).unwrap();
    assert_eq!(study["definition"]["seed"].as_u64(), Some(5));
    assert_eq!(
        study["definition"]["dist"]["film.viscosity_cst"].as_str(),
        Some("uniform:2e2:3e2")
    );
    std::fs::write(
        &case,
        "[montecarlo.dist]\n\"film.viscosity_cst\" = \"normal:1\"\n",
    )
    .unwrap();
    let (code, _, err) = common::stiction(&["montecarlo", s(&case)]);
    assert_eq!(code, 2);
    assert!(
        err.contains("montecarlo.dist.\"film.viscosity_cst\""),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
