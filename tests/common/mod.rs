//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod bolts;
pub mod erection;
pub mod outputs;
pub mod saddles;
pub mod shop;
pub mod title;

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
/// repository. Panics when they are missing: the tests that read them are `#[ignore]`d (run by
/// `scripts/test.sh` with `--include-ignored`), and once run they must not pass unchecked.
pub fn webs_dir() -> PathBuf {
    let dir = std::env::var_os("LAMELLA_WEBS_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/webs"));
    assert!(
        dir.join("propagation-aag-42x36.obj").is_file(),
        "the real webs are missing from {} (set LAMELLA_WEBS_DIR)",
        dir.display()
    );
    dir
}

/// The malformed-input corpus.
pub fn malformed(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/malformed")
        .join(name)
}

/// A validator location from the environment variable `var` (set by `scripts/test.sh`).
/// Panics when it is not set: the tests that use validators are `#[ignore]`d and run by
/// `scripts/test.sh`, which installs them.
fn validator_env(var: &str) -> PathBuf {
    match std::env::var_os(var) {
        Some(p) => PathBuf::from(p),
        None => panic!("{var} is not set: run the validator tests through scripts/test.sh"),
    }
}

/// The Python of the validator venv (`LAMELLA_PYTHON`).
pub fn validator_python() -> PathBuf {
    validator_env("LAMELLA_PYTHON")
}

/// The `node_modules` folder holding `gltf-validator` (`LAMELLA_NODE_MODULES`).
pub fn validator_node_modules() -> PathBuf {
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

/// Planarity of the u/v stars and geodesic defect of the two diagonals at every interior
/// vertex, measured with the normal `(a − c) × (b − d)` of the star's diagonals, relative to
/// the mean edge: an independent check of the optimizer's own residual. Returns the number of
/// stars measured and the worst defect.
pub fn agag_defects(web: &lamella_core::Web) -> (usize, f64) {
    use lamella_core::Family;
    let l = web.mean_edge_length();
    let (mut stars, mut worst) = (0, 0.0f64);
    for (i, j, v) in web.vertices() {
        let n = |f: Family| (web.neighbour(i, j, f, 1), web.neighbour(i, j, f, -1));
        let ((Some(a), Some(c)), (Some(b), Some(d))) = (n(Family::U), n(Family::V)) else {
            continue;
        };
        let normal = (a - c).cross(&(b - d)).normalize();
        for p in [a, b, c, d] {
            worst = worst.max((normal.dot(&(p - v)) / l).abs());
        }
        for f in [Family::Diag, Family::Anti] {
            if let (Some(p), Some(q)) = n(f) {
                worst = worst.max((normal.dot(&(p - v).cross(&(q - v))) / (l * l)).abs());
            }
        }
        stars += 1;
    }
    (stars, worst)
}
