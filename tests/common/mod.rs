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
