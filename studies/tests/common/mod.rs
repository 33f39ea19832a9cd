//! Shared by the tests that run the `rotor-studies` program: a scratch directory per test
//! binary and process, and the program's run, success and refusal.
#![allow(dead_code)] // each test binary uses its own subset

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh scratch directory for `name`, unique to this test binary and process.
pub fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "rotor-studies-{}-{}-{name}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotor-studies"))
        .args(args)
        .output()
        .expect("rotor-studies runs")
}

/// The standard output of a run that must succeed.
pub fn studies(args: &[&str]) -> String {
    let out = run(args);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "rotor-studies {args:?} failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// The error message of a run that must fail.
pub fn refused(args: &[&str]) -> String {
    let out = run(args);
    assert!(
        !out.status.success(),
        "rotor-studies {args:?} should have failed:\n{}",
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The words of a command line, split at spaces (for [`studies`], [`refused`] and [`run`];
/// the paths in it are the scratch directory's, without spaces).
pub fn words(line: &str) -> Vec<&str> {
    line.split_whitespace().collect()
}

/// `line` with `--out <out>` appended.
pub fn with_out(line: &str, out: &Path) -> String {
    format!("{line} --out {}", out.display())
}

/// The words of `line` with `--out <out>` appended (kept for the test binary's life, so that
/// a test can extend them).
pub fn command(line: &str, out: &Path) -> Vec<&'static str> {
    words(Box::leak(with_out(line, out).into_boxed_str()))
}
