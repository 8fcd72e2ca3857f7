//! Every exit code of the table in the README, and write errors on standard output and
//! standard error that must not change a command's outcome.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};

use common::{code, lamella, stderr};

fn s(p: &Path) -> &str {
    p.to_str().expect("utf8 path")
}

fn roof_web(dir: &Path) -> std::path::PathBuf {
    let web = dir.join("web.json");
    let o = lamella(&["web", "bamboo-roof", "-o", s(&web)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    web
}

/// Runs lamella with standard output (and optionally standard error) sent to `/dev/full`.
fn to_dev_full(args: &[&str], stderr_too: bool) -> (i32, String) {
    let full = || std::fs::OpenOptions::new().write(true).open("/dev/full");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_lamella"));
    cmd.args(args).stdout(full().expect("/dev/full"));
    if stderr_too {
        cmd.stderr(full().expect("/dev/full"));
    }
    let o = cmd.output().expect("runs");
    (code(&o), stderr(&o))
}

/// Runs lamella with standard output a pipe that is closed before anything is read.
fn to_closed_pipe(args: &[&str]) -> (i32, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_lamella"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    drop(child.stdout.take());
    let o = child.wait_with_output().expect("wait");
    (code(&o), stderr(&o))
}

#[test]
fn each_exit_code_of_the_table() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = roof_web(dir.path());
    // 0: ok.
    assert_eq!(code(&lamella(&["check", s(&web)])), 0);
    // 1: a check failed.
    assert_eq!(
        code(&lamella(&["check", s(&web), "--max-residual", "1e-30"])),
        1
    );
    // 2: bad input, and bad usage.
    assert_eq!(
        code(&lamella(&["check", s(&dir.path().join("none.obj"))])),
        2
    );
    assert_eq!(code(&lamella(&["check", s(&web), "--no-such-flag"])), 2);
    assert_eq!(code(&lamella(&["frobnicate"])), 2);
    // 3: I/O: help and version cannot be written either.
    assert_eq!(to_dev_full(&["--help"], false).0, 3);
    assert_eq!(to_dev_full(&["--version"], false).0, 3);
    assert_eq!(code(&lamella(&["--version"])), 0);
    // 3: I/O: standard output cannot be written.
    let (rc, err) = to_dev_full(&["check", s(&web)], false);
    assert_eq!(rc, 3, "{err}");
    assert!(err.contains("standard output"), "{err}");
    // 3: I/O: the output folder cannot be created (its parent is a file).
    let blocker = dir.path().join("blocker");
    std::fs::write(&blocker, b"x").expect("write");
    let o = lamella(&["strips", s(&web), "-o", s(&blocker.join("out"))]);
    assert_eq!(code(&o), 3, "{}", stderr(&o));
    assert_eq!(std::fs::read(&blocker).expect("kept"), b"x");
}

#[test]
fn a_failure_stays_a_failure_whatever_happens_to_stdout() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = roof_web(dir.path());
    let failing = ["check", s(&web), "--max-residual", "1e-30"];
    let (rc, err) = to_dev_full(&failing, false);
    assert_eq!(rc, 1, "{err}");
    assert!(err.contains("cannot write to standard output"), "{err}");
    let (rc, err) = to_closed_pipe(&failing);
    assert_eq!(rc, 1, "{err}");
    assert!(
        !err.contains("standard output"),
        "a closed pipe is quiet: {err}"
    );
    let json = ["check", s(&web), "--json", "--max-residual", "1e-30"];
    assert_eq!(to_closed_pipe(&json).0, 1);
    // A successful command into a closed pipe stays 0.
    assert_eq!(to_closed_pipe(&["check", s(&web)]).0, 0);
}

#[test]
fn denied_warnings_stay_exit_1_into_a_closed_pipe() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("o");
    let (rc, err) = to_closed_pipe(&[
        "build",
        "bamboo-roof",
        "--only",
        "json",
        "--deny-warnings",
        "--quiet",
        "-o",
        s(&out),
    ]);
    assert_eq!(rc, 1, "{err}");
    assert!(err.contains("--deny-warnings"), "{err}");
    assert!(out.join("manifest.json").is_file());
}

#[test]
fn bad_input_exits_2_with_stderr_unwritable() {
    let dir = tempfile::tempdir().expect("tmp");
    let missing = dir.path().join("none.obj");
    let (rc, _) = to_dev_full(&["check", s(&missing)], true);
    assert_eq!(rc, 2);
    let (rc, _) = to_dev_full(
        &["build", "no-such-scenario", "-o", s(&dir.path().join("o"))],
        true,
    );
    assert_eq!(rc, 2);
    let (rc, _) = to_dev_full(&["check", "--bogus"], true);
    assert_eq!(rc, 2);
    let web = roof_web(dir.path());
    let (rc, _) = to_dev_full(&["check", s(&web), "--max-residual", "1e-30"], true);
    assert_eq!(rc, 1);
}

/// Mounts a tmpfs of `kib` KiB at `dir` (needs root), unmounted on drop.
struct SmallDisk(std::path::PathBuf);

impl SmallDisk {
    fn mount(dir: &Path, kib: u32) -> SmallDisk {
        std::fs::create_dir_all(dir).expect("mkdir");
        let ok = Command::new("mount")
            .args([
                "-t",
                "tmpfs",
                "-o",
                &format!("size={kib}k"),
                "tmpfs",
                s(dir),
            ])
            .status()
            .expect("mount runs");
        assert!(
            ok.success(),
            "mount of a tmpfs failed (this test needs root)"
        );
        SmallDisk(dir.to_path_buf())
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
#[ignore = "needs root to mount a small tmpfs; scripts/test.sh runs it (--include-ignored)"]
fn a_full_disk_is_an_io_failure_that_leaves_nothing() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = roof_web(dir.path());
    let disk = SmallDisk::mount(&dir.path().join("disk"), 256);
    // strips.json of the roof is ~750 KB: it cannot fit.
    let out = disk.0.join("strips");
    let o = lamella(&["strips", s(&web), "-o", s(&out)]);
    assert_eq!(code(&o), 3, "{}", stderr(&o));
    assert!(stderr(&o).contains("No space left"), "{}", stderr(&o));
    let left: Vec<_> = std::fs::read_dir(&disk.0).expect("read_dir").collect();
    assert!(left.is_empty(), "{left:?}");
    // A file output: fill the disk first, so the web cannot be written.
    std::fs::write(disk.0.join("filler"), vec![0u8; 250 * 1024]).ok();
    let target = disk.0.join("web.json");
    let o = lamella(&["import", s(&web), "-o", s(&target)]);
    assert_eq!(code(&o), 3, "{}", stderr(&o));
    assert!(!target.exists());
    let names: Vec<String> = std::fs::read_dir(&disk.0)
        .expect("read_dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["filler"]);
}

/// An input with no end (a device, a pipe) is read up to the input limit and refused, not
/// read until memory runs out.
#[test]
fn an_endless_input_is_refused_at_the_limit() {
    let dir = tempfile::tempdir().expect("tmp");
    let endless = dir.path().join("zero.obj");
    std::os::unix::fs::symlink("/dev/zero", &endless).expect("symlink");
    let o = lamella(&["check", s(&endless)]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("bytes an input file may have"),
        "{}",
        stderr(&o)
    );
}
