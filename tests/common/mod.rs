//! Helpers shared by the integration tests.

use std::process::Command;

/// Runs the `stiction` binary: (exit code, stdout, stderr).
pub fn stiction(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_stiction"))
        .args(args)
        .output()
        .expect("run stiction");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs `stiction <command> --out <dir>` with `--set` overrides and returns
/// its summary.json (the run must succeed).
#[allow(dead_code)] // not every test crate reads a summary
pub fn summary(command: &str, dir: &std::path::Path, sets: &[&str]) -> serde_json::Value {
    let mut args = vec![command, "--out", dir.to_str().unwrap()];
    for s in sets {
        args.extend(["--set", s]);
    }
    let (code, out, err) = stiction(&args);
    assert_eq!(code, 0, "{out}\n{err}");
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}
