//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod outputs;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `lamella` binary built for this test run.
pub fn lamella(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lamella"))
        .args(args)
        .output()
        .expect("lamella runs")
}

pub fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or(-1)
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The folder of the real webs: `LAMELLA_WEBS_DIR`, default `../shared/webs` beside the
/// repository. `None` (with a note on stderr) when it is missing, unless
/// `LAMELLA_REQUIRE_WEBS=1`, as CI sets, turns that into a failure.
pub fn webs_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("LAMELLA_WEBS_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/webs"));
    if dir.join("propagation-aag-42x36.obj").is_file() {
        return Some(dir);
    }
    if std::env::var("LAMELLA_REQUIRE_WEBS").as_deref() == Ok("1") {
        panic!(
            "LAMELLA_REQUIRE_WEBS=1 but the real webs are missing from {}",
            dir.display()
        );
    }
    eprintln!(
        "note: real webs not found in {} (set LAMELLA_WEBS_DIR); this test checks nothing",
        dir.display()
    );
    None
}

/// The malformed-input corpus.
pub fn malformed(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/malformed")
        .join(name)
}

/// A validator location from the environment variable `var` (set by `scripts/test.sh`).
/// `None` with a note when it is not set, unless `LAMELLA_REQUIRE_VALIDATORS=1` makes that a
/// failure.
fn validator_env(var: &str) -> Option<PathBuf> {
    if let Some(p) = std::env::var_os(var) {
        return Some(PathBuf::from(p));
    }
    if std::env::var("LAMELLA_REQUIRE_VALIDATORS").as_deref() == Ok("1") {
        panic!("LAMELLA_REQUIRE_VALIDATORS=1 but {var} is not set");
    }
    eprintln!("note: {var} not set (run scripts/test.sh); this test checks nothing");
    None
}

/// The Python of the validator venv (`LAMELLA_PYTHON`).
pub fn validator_python() -> Option<PathBuf> {
    validator_env("LAMELLA_PYTHON")
}

/// The `node_modules` folder holding `gltf-validator` (`LAMELLA_NODE_MODULES`).
pub fn validator_node_modules() -> Option<PathBuf> {
    validator_env("LAMELLA_NODE_MODULES")
}

/// Runs `lamella` with `args` (whose output goes under `dir/o/`) and asserts a clean refusal:
/// exit code 2, `fragment` in the message, and no `dir/o` folder written.
pub fn assert_refused(args: &[&str], dir: &Path, fragment: &str) {
    let o = lamella(args);
    assert_eq!(code(&o), 2, "{fragment}: {}", stderr(&o));
    assert!(
        stderr(&o).contains(fragment),
        "{fragment} not in {}",
        stderr(&o)
    );
    assert!(
        !stderr(&o).contains("panicked"),
        "{fragment}: panic: {}",
        stderr(&o)
    );
    assert!(!dir.join("o").exists(), "{fragment}: something was written");
}

/// `build` of template text `text` exits 2 with `fragment` in its message and writes nothing.
pub fn refuse_template(text: &str, fragment: &str) {
    let dir = tempfile::tempdir().expect("tmp");
    let file = dir.path().join("bad.toml");
    std::fs::write(&file, text).expect("write");
    let out = dir.path().join("o");
    assert_refused(
        &[
            "build",
            file.to_str().expect("utf8"),
            "-o",
            out.to_str().expect("utf8"),
        ],
        dir.path(),
        fragment,
    );
}
