//! Real signals at exact points of an output write. The binary stops at a named pause point
//! (`LAMELLA_TEST_PAUSE`) and says so on stderr; the test then sends SIGINT, SIGTERM or SIGKILL.
//! No delay is guessed: the signal always lands where the point says.

mod common;

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

use common::{code, lamella, stderr};

fn s(p: &Path) -> &str {
    p.to_str().expect("utf8 path")
}

/// Starts `lamella args` paused at `point` and returns once it has stopped there.
fn start_paused(args: &[&str], point: &str) -> Child {
    let mut child = Command::new(env!("CARGO_BIN_EXE_lamella"))
        .args(args)
        .env("LAMELLA_TEST_PAUSE", point)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("lamella starts");
    let err = child.stderr.take().expect("stderr");
    let mut lines = BufReader::new(err).lines();
    let want = format!("lamella: paused at {point}");
    loop {
        match lines.next() {
            Some(Ok(line)) if line == want => break,
            Some(Ok(_)) => {}
            _ => {
                let status = child.wait().expect("wait");
                panic!("{args:?} never reached {point} (exit {status:?})");
            }
        }
    }
    // Keep reading stderr on a thread so the child can never block on a full pipe.
    std::thread::spawn(move || for _ in lines {});
    child
}

fn send(child: &mut Child, signal: &str) -> i32 {
    if signal == "KILL" {
        child.kill().expect("kill");
    } else {
        let ok = Command::new("kill")
            .args(["-s", signal, &child.id().to_string()])
            .status()
            .expect("kill runs");
        assert!(ok.success());
    }
    child.wait().expect("wait").code().unwrap_or(-1)
}

/// Names in `dir` that look like temporary or moved-aside outputs.
fn leftovers(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("read_dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".lamella-tmp-") || n.contains(".lamella-old-"))
        .collect();
    v.sort();
    v
}

struct Case {
    dir: tempfile::TempDir,
    web: PathBuf,
    out: PathBuf,
}

/// A web and a previous `strips` output folder made from a copy of it under another name, so
/// that the folder found afterwards is known by its manifest's `source`: the previous one
/// (`old.json`) or the new one (`web.json`).
fn previous_output() -> Case {
    let dir = tempfile::tempdir().expect("tmp");
    let web = dir.path().join("web.json");
    let o = lamella(&["web", "bamboo-roof", "-o", s(&web)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let old = dir.path().join("old.json");
    std::fs::copy(&web, &old).expect("copy");
    let out = dir.path().join("strips");
    let o = lamella(&["strips", s(&old), "-o", s(&out)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    Case { dir, web, out }
}

/// Whether the folder is the previous output (made from `old.json`).
fn is_previous(out: &Path) -> bool {
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("manifest.json")).expect("manifest"))
            .expect("manifest json");
    m["source"].as_str().expect("source").ends_with("old.json")
}

/// The folder is complete: the manifest lists exactly the files there, with their sizes.
fn assert_complete(out: &Path, what: &str) {
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("manifest.json")).expect("manifest"))
            .expect("manifest json");
    let files = m["files"].as_array().expect("files");
    assert_eq!(files.len(), 2, "{what}");
    for f in files {
        let p = out.join(f["path"].as_str().expect("path"));
        let len = std::fs::metadata(&p).expect("listed file").len();
        assert_eq!(Some(len), f["bytes"].as_u64(), "{what}: {}", p.display());
    }
}

#[test]
fn sigint_and_sigterm_leave_the_previous_folder_and_nothing_else() {
    let mut cases = 0;
    for point in ["folder-half-written", "folder-written", "folder-swapped"] {
        for (signal, expect) in [("INT", 130), ("TERM", 143)] {
            let c = previous_output();
            let mut child = start_paused(&["strips", s(&c.web), "-o", s(&c.out)], point);
            let rc = send(&mut child, signal);
            let what = format!("SIG{signal} at {point}");
            assert_eq!(rc, expect, "{what}");
            assert_eq!(leftovers(c.dir.path()), Vec::<String>::new(), "{what}");
            assert_complete(&c.out, &what);
            // Even after the swap the previous folder is put back: an interrupted command
            // leaves the previous output.
            assert!(is_previous(&c.out), "{what}: the previous output is gone");
            cases += 1;
        }
    }
    assert_eq!(cases, 6);
}

#[test]
fn sigkill_leftovers_are_removed_by_the_next_run() {
    let mut cases = 0;
    for point in ["folder-half-written", "folder-written", "folder-swapped"] {
        let c = previous_output();
        let mut child = start_paused(&["strips", s(&c.web), "-o", s(&c.out)], point);
        send(&mut child, "KILL");
        let what = format!("SIGKILL at {point}");
        // The target is always a complete folder, the previous or the new one.
        assert_complete(&c.out, &what);
        assert_eq!(is_previous(&c.out), point != "folder-swapped", "{what}");
        let left = leftovers(c.dir.path());
        assert_eq!(left.len(), 1, "{what}: {left:?}");
        // The next run into the same folder removes them and says so.
        let o = lamella(&["strips", s(&c.web), "-o", s(&c.out)]);
        assert_eq!(code(&o), 0, "{what}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("left by an interrupted run") && stderr(&o).contains(&left[0]),
            "{what}: {}",
            stderr(&o)
        );
        assert_eq!(leftovers(c.dir.path()), Vec::<String>::new(), "{what}");
        assert_complete(&c.out, &what);
        cases += 1;
    }
    assert_eq!(cases, 3);
}

#[test]
fn a_signalled_file_write_leaves_the_previous_file() {
    let c = previous_output();
    let target = c.dir.path().join("copy.json");
    std::fs::copy(&c.web, &target).expect("copy");
    let before = std::fs::read(&target).expect("read");
    for (signal, expect) in [("INT", 130), ("TERM", 143), ("KILL", -1)] {
        let mut child = start_paused(
            &["optimize", s(&c.web), "--iterations", "1", "-o", s(&target)],
            "file-written",
        );
        let rc = send(&mut child, signal);
        assert_eq!(rc, expect, "SIG{signal}");
        assert_eq!(std::fs::read(&target).expect("read"), before, "SIG{signal}");
        let left = leftovers(c.dir.path());
        assert_eq!(
            left.len(),
            usize::from(signal == "KILL"),
            "SIG{signal}: {left:?}"
        );
    }
    let o = lamella(&["import", s(&c.web), "-o", s(&target)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("left by an interrupted run"),
        "{}",
        stderr(&o)
    );
    assert_eq!(leftovers(c.dir.path()), Vec::<String>::new());
}

#[test]
fn an_interrupted_build_keeps_the_previous_build() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("roof");
    let o = lamella(&[
        "build",
        "bamboo-roof",
        "--only",
        "json",
        "-o",
        s(&out),
        "--quiet",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    // The previous build lists 3 files; a complete new one lists them all.
    let manifest = std::fs::read(out.join("manifest.json")).expect("manifest");
    let mut cases = 0;
    for (point, signal, expect) in [
        ("folder-half-written", "INT", 130),
        ("folder-written", "TERM", 143),
        ("folder-swapped", "INT", 130),
    ] {
        let mut child = start_paused(&["build", "bamboo-roof", "-o", s(&out), "--quiet"], point);
        assert_eq!(send(&mut child, signal), expect, "SIG{signal} at {point}");
        assert_eq!(leftovers(dir.path()), Vec::<String>::new(), "{point}");
        assert_eq!(
            std::fs::read(out.join("manifest.json")).expect("kept"),
            manifest,
            "SIG{signal} at {point}: the previous build is not in place"
        );
        cases += 1;
    }
    assert_eq!(cases, 3);
}
