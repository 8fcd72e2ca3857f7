//! Output safety: what `-o` may replace, and that a refused or failed command touches nothing.
//! Every case here lost or clobbered a user's file before the output rules existed.

mod common;

use std::path::Path;

use common::{code, lamella, stderr};

fn s(p: &Path) -> &str {
    p.to_str().expect("utf8 path")
}

/// A small exact web (the roof's rotational web, 97 nodes) written by `lamella web`.
fn roof_web(dir: &Path) -> std::path::PathBuf {
    let web = dir.join("roof-web.json");
    let o = lamella(&["web", "bamboo-roof", "-o", s(&web)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    web
}

/// Every file under `dir` with its bytes, for before/after comparisons.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("read_dir") {
            let p = e.expect("entry").path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).expect("prefix").display().to_string();
                out.push((rel, std::fs::read(&p).expect("read")));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn strips_and_build_refuse_a_folder_of_user_files() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = roof_web(dir.path());
    let user = dir.path().join("docs");
    std::fs::create_dir(&user).expect("mkdir");
    std::fs::write(user.join("contract.pdf"), b"the client's contract").expect("write");
    std::fs::create_dir(user.join("sub")).expect("mkdir");
    std::fs::write(user.join("sub/notes.txt"), b"notes").expect("write");
    let before = snapshot(&user);
    for args in [
        vec!["strips", s(&web), "-o", s(&user)],
        vec!["build", "bamboo-roof", "-o", s(&user), "--only", "json"],
    ] {
        let o = lamella(&args);
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains(s(&user)) && e.contains("--force"),
            "{args:?}: {e}"
        );
        assert_eq!(
            snapshot(&user),
            before,
            "{args:?} touched the user's folder"
        );
    }
    // Nothing was left beside it either.
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .expect("read_dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        names.iter().all(|n| !n.contains(".lamella-tmp-")),
        "{names:?}"
    );
}

#[test]
fn the_working_folder_is_refused() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = roof_web(dir.path());
    std::fs::write(dir.path().join("mine.txt"), b"keep me").expect("write");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_lamella"))
        .args(["strips", s(&web), "-o", "."])
        .current_dir(dir.path())
        .output()
        .expect("runs");
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert_eq!(
        std::fs::read(dir.path().join("mine.txt")).expect("kept"),
        b"keep me"
    );
    assert!(web.is_file());
}

#[test]
fn an_existing_file_is_not_turned_into_a_folder() {
    let dir = tempfile::tempdir().expect("tmp");
    let template = dir.path().join("roof.toml");
    let text = lamella_fabrication::scenario::template_text("bamboo-roof")
        .expect("built-in scenario")
        .0;
    std::fs::write(&template, &text).expect("write");
    // `-o` naming the template itself, and another plain file.
    let other = dir.path().join("report.txt");
    std::fs::write(&other, b"report").expect("write");
    for target in [&template, &other] {
        let o = lamella(&["build", s(&template), "-o", s(target), "--force"]);
        assert_eq!(code(&o), 2, "{}", stderr(&o));
        assert!(stderr(&o).contains("is an existing file"), "{}", stderr(&o));
    }
    assert_eq!(std::fs::read(&template).expect("kept"), text.as_bytes());
    assert_eq!(std::fs::read(&other).expect("kept"), b"report");
}

#[test]
fn a_folder_holding_the_input_is_never_replaced() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("o");
    std::fs::create_dir(&out).expect("mkdir");
    let web = roof_web(&out);
    for force in [false, true] {
        let mut args = vec!["strips", s(&web), "-o", s(&out)];
        if force {
            args.push("--force");
        }
        let o = lamella(&args);
        assert_eq!(code(&o), 2, "force {force}: {}", stderr(&o));
        assert!(stderr(&o).contains("contains the input"), "{}", stderr(&o));
        assert!(web.is_file(), "force {force}: the input is gone");
    }
}

#[test]
fn earlier_outputs_are_replaced_and_force_replaces_a_user_folder() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = roof_web(dir.path());
    let out = dir.path().join("strips");
    // A new folder, then an empty one, then the earlier output (its manifest marks it).
    let o = lamella(&["strips", s(&web), "-o", s(&out)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("manifest.json")).expect("manifest"))
            .expect("json");
    assert_eq!(manifest["format"], "lamella-manifest");
    assert_eq!(manifest["files"].as_array().map(Vec::len), Some(2));
    let first = snapshot(&out);
    let o = lamella(&["strips", s(&web), "-o", s(&out)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(snapshot(&out), first, "a rerun gives the same bytes");
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).expect("mkdir");
    assert_eq!(code(&lamella(&["strips", s(&web), "-o", s(&empty)])), 0);
    // A user folder goes only with --force, and then as a whole.
    let user = dir.path().join("user");
    std::fs::create_dir(&user).expect("mkdir");
    std::fs::write(user.join("old.txt"), b"x").expect("write");
    let o = lamella(&["strips", s(&web), "-o", s(&user), "--force"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(!user.join("old.txt").exists());
    assert_eq!(snapshot(&user), first);
}

#[test]
fn file_outputs_replace_only_lamella_webs() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = roof_web(dir.path());
    let notes = dir.path().join("notes.json");
    std::fs::write(&notes, b"{\"mine\": true}").expect("write");
    let folder = dir.path().join("folder");
    std::fs::create_dir(&folder).expect("mkdir");
    let commands: [Vec<&str>; 4] = [
        vec!["import", s(&web)],
        vec!["web", "bamboo-roof"],
        vec!["optimize", s(&web), "--iterations", "1"],
        vec!["refine", s(&web), "--through-nodes"],
    ];
    for cmd in &commands {
        // A user's file: refused without --force, untouched.
        let mut args = cmd.clone();
        args.extend(["-o", s(&notes)]);
        let o = lamella(&args);
        assert_eq!(code(&o), 2, "{cmd:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("--force"), "{cmd:?}: {}", stderr(&o));
        assert_eq!(std::fs::read(&notes).expect("kept"), b"{\"mine\": true}");
        // A folder: refused even with --force.
        let mut args = cmd.clone();
        args.extend(["-o", s(&folder), "--force"]);
        let o = lamella(&args);
        assert_eq!(code(&o), 2, "{cmd:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("is a folder"),
            "{cmd:?}: {}",
            stderr(&o)
        );
        assert!(folder.is_dir());
        // An earlier Lamella web is replaced.
        let target = dir.path().join("out.json");
        std::fs::copy(&web, &target).expect("copy");
        let mut args = cmd.clone();
        args.extend(["-o", s(&target)]);
        let o = lamella(&args);
        assert_eq!(code(&o), 0, "{cmd:?}: {}", stderr(&o));
    }
    // --force overwrites a user's regular file.
    let o = lamella(&["import", s(&web), "-o", s(&notes), "--force"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(&notes)
            .expect("read")
            .contains("lamella-web")
    );
    // Optimizing a web in place is allowed (it is a Lamella web).
    let o = lamella(&["optimize", s(&web), "--iterations", "1", "-o", s(&web)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
}

#[test]
fn an_obj_input_is_never_overwritten_even_with_force() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = roof_web(dir.path());
    let obj = dir.path().join("mesh.obj");
    // The same web as an OBJ, written from web.json by hand.
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&web).expect("read")).expect("json");
    let mut text = String::new();
    let mut index = std::collections::HashMap::new();
    for (k, vert) in v["vertices"]
        .as_array()
        .expect("vertices")
        .iter()
        .enumerate()
    {
        let p = &vert["p"];
        text.push_str(&format!("v {} {} {}\n", p[0], p[1], p[2]));
        index.insert((vert["i"].as_i64(), vert["j"].as_i64()), k + 1);
    }
    for (&(i, j), &a) in &index {
        let (Some(i), Some(j)) = (i, j) else { continue };
        let get = |di: i64, dj: i64| index.get(&(Some(i + di), Some(j + dj))).copied();
        if let (Some(b), Some(c), Some(d)) = (get(1, 0), get(1, 1), get(0, 1)) {
            text.push_str(&format!("f {a} {b} {c} {d}\n"));
        }
    }
    std::fs::write(&obj, &text).expect("write");
    let o = lamella(&["import", s(&obj), "-o", s(&obj), "--force"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("input"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&obj).expect("kept"), text);
}

#[test]
fn a_manifest_alone_does_not_make_a_user_folder_replaceable() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = roof_web(dir.path());
    let out = dir.path().join("strips");
    assert_eq!(code(&lamella(&["strips", s(&web), "-o", s(&out)])), 0);
    // A user's note in an earlier output, and a bare Lamella-format manifest in a user folder.
    std::fs::write(out.join("my-notes.txt"), b"call the engineer").expect("write");
    let bare = dir.path().join("bare");
    std::fs::create_dir(&bare).expect("mkdir");
    std::fs::write(
        bare.join("manifest.json"),
        br#"{"format": "lamella-manifest"}"#,
    )
    .expect("w");
    std::fs::write(bare.join("precious.doc"), b"p").expect("write");
    for target in [&out, &bare] {
        let o = lamella(&["strips", s(&web), "-o", s(target)]);
        assert_eq!(code(&o), 2, "{}", stderr(&o));
        assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    }
    assert!(out.join("my-notes.txt").is_file() && bare.join("precious.doc").is_file());
}

#[test]
fn user_files_that_look_like_leftovers_are_left_alone() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = roof_web(dir.path());
    // Named like a killed run's temporary output, of a process that is gone, but not ours.
    let folder = dir.path().join(".sk.lamella-tmp-99999");
    std::fs::create_dir(&folder).expect("mkdir");
    std::fs::write(folder.join("chapter1.tex"), b"thesis").expect("write");
    let file = dir.path().join(".w.json.lamella-tmp-88888");
    std::fs::write(&file, b"my own notes").expect("write");
    let o = lamella(&["strips", s(&web), "-o", s(&dir.path().join("sk"))]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = lamella(&["import", s(&web), "-o", s(&dir.path().join("w.json"))]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        folder.join("chapter1.tex").is_file(),
        "a user folder was removed"
    );
    assert_eq!(std::fs::read(&file).expect("kept"), b"my own notes");
    // A refused command removes nothing, not even a real leftover.
    let real = dir.path().join(".user.lamella-tmp-77777");
    std::fs::create_dir(&real).expect("mkdir");
    std::fs::write(real.join(".lamella-partial"), b"").expect("marker");
    let user = dir.path().join("user");
    std::fs::create_dir(&user).expect("mkdir");
    std::fs::write(user.join("x"), b"x").expect("write");
    assert_eq!(code(&lamella(&["strips", s(&web), "-o", s(&user)])), 2);
    assert!(real.is_dir(), "a refused command cleaned up");
}

#[test]
fn odd_output_paths_are_refused_or_work() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = roof_web(dir.path());
    // A trailing slash names a folder: not a file output.
    let slash = format!("{}/", s(&dir.path().join("newdir")));
    let o = lamella(&["import", s(&web), "-o", &slash]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(!dir.path().join("newdir").exists());
    // A name near the 255-byte limit still works (its temporary name is cut).
    let long = dir.path().join(format!("{}.json", "a".repeat(245)));
    let o = lamella(&["import", s(&web), "-o", s(&long)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(long.is_file());
    // --force never replaces the folder the user stands in, or one above it.
    let par = dir.path().join("par");
    std::fs::create_dir_all(par.join("child")).expect("mkdir");
    std::fs::write(par.join("thesis.tex"), b"t").expect("write");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_lamella"))
        .args(["strips", s(&web), "-o", "..", "--force"])
        .current_dir(par.join("child"))
        .output()
        .expect("runs");
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(par.join("thesis.tex").is_file());
}

#[test]
fn templates_with_lone_cr_line_ends_are_read() {
    let dir = tempfile::tempdir().expect("tmp");
    let text = lamella_fabrication::scenario::template_text("bamboo-roof")
        .expect("built-in scenario")
        .0;
    let cr = dir.path().join("cr.toml");
    std::fs::write(&cr, text.replace('\n', "\r")).expect("write");
    let o = lamella(&["web", s(&cr), "-o", s(&dir.path().join("w.json"))]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
}
