//! Issue 15: a user's own web becomes the whole package (`[web] file = ...` projects and
//! `build --web FILE --system NAME`), and bad user webs are refused before anything is cut.

mod common;

use std::path::{Path, PathBuf};

use common::{assert_refused, code, lamella, stderr, stdout};
use lamella_core::cylinder::{CylinderAggOptions, cylinder_agg};
use lamella_core::webjson::{from_json, to_json};

/// The exact roof web, written by `lamella web` into `dir` as a user would get it.
fn roof_web(dir: &Path) -> PathBuf {
    let p = dir.join("roof-web.json");
    let o = lamella(&["web", "bamboo-roof", "-o", p.to_str().expect("utf8")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    p
}

/// `web` as an OBJ in `unit_per_m` units per metre (1 = metres, 1000 = millimetres), with
/// `y_up` writing (x, z, −y) as Rhino's "map Z to Y" does.
fn write_obj(web: &lamella_core::Web, path: &Path, unit_per_m: f64, y_up: bool) {
    let mut index = std::collections::BTreeMap::new();
    let mut text = String::from("# test export\n");
    for (k, (i, j, p)) in web.vertices().enumerate() {
        index.insert((i, j), k + 1);
        let q = if y_up {
            [p.x, p.z, -p.y]
        } else {
            [p.x, p.y, p.z]
        };
        text.push_str(&format!(
            "v {} {} {}\n",
            q[0] * unit_per_m,
            q[1] * unit_per_m,
            q[2] * unit_per_m
        ));
    }
    for (i, j, _) in web.vertices() {
        if let Some(c) = web.quad_corners(i, j) {
            let ids: Vec<String> = c.iter().map(|v| index[v].to_string()).collect();
            text.push_str(&format!("f {}\n", ids.join(" ")));
        }
    }
    std::fs::write(path, text).expect("write obj");
}

fn manifest(out: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(out.join("manifest.json")).expect("manifest"))
        .expect("json")
}

fn slats(out: &Path) -> Vec<serde_json::Value> {
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("slats.json")).expect("slats"))
            .expect("json");
    v["slats"].as_array().expect("slats array").clone()
}

#[test]
fn a_web_file_builds_with_a_named_system() {
    let dir = tempfile::tempdir().expect("tmp");
    // The roof web without its crop: a web nobody cropped, as a user's would be.
    let mut json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(roof_web(dir.path())).expect("read")).expect("j");
    json.as_object_mut().expect("object").remove("crop");
    let web = dir.path().join("uncropped.json");
    std::fs::write(&web, serde_json::to_string(&json).expect("json")).expect("write");
    let out = dir.path().join("o");
    let o = lamella(&[
        "build",
        "--web",
        web.to_str().expect("utf8"),
        "--system",
        "bamboo-double-lamella",
        "-o",
        out.to_str().expect("utf8"),
        "--only",
        "json,csv",
        "--quiet",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let m = manifest(&out);
    assert_eq!(m["system"], "bamboo-double-lamella");
    // The manifest records the web file it was built from.
    use sha2::Digest;
    let sha: String = sha2::Sha256::digest(std::fs::read(&web).expect("web"))
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert_eq!(m["web_file"]["sha256"], sha.as_str());
    // One node per A–A crossing of the web: every vertex of the exact roof web is one.
    let w = from_json(&std::fs::read_to_string(&web).expect("read")).expect("web");
    assert_eq!(m["counts"]["nodes"], w.vertex_count() as u64);
    // Every slat end is cut on the plane of the web's boundary there, never left square.
    let s = slats(&out);
    let ends: Vec<&serde_json::Value> = s
        .iter()
        .flat_map(|s| s["end_cuts"].as_array().expect("cuts"))
        .collect();
    assert_eq!(ends.len(), 2 * s.len());
    let off: Vec<&&serde_json::Value> = ends
        .iter()
        .filter(|c| {
            !c["along"]
                .as_str()
                .unwrap_or("")
                .starts_with("web boundary at N")
        })
        .collect();
    assert!(
        off.is_empty(),
        "{} ends off the boundary: {:?}",
        off.len(),
        off.first()
    );
}

#[test]
fn a_project_reads_its_web_relative_to_the_project_file() {
    let dir = tempfile::tempdir().expect("tmp");
    let sub = dir.path().join("design");
    std::fs::create_dir(&sub).expect("mkdir");
    let web = roof_web(&sub);
    assert!(web.is_file());
    let project = sub.join("project.toml");
    std::fs::write(
        &project,
        "[project]\nname = \"mine\"\ntitle = \"My roof\"\nid_prefix = \"M\"\n\n[web]\n\
         file = \"roof-web.json\"\n\n[system]\nname = \"bamboo-double-lamella\"\n",
    )
    .expect("write");
    let out = dir.path().join("o");
    // Run from a folder that is not the project's.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_lamella"))
        .current_dir(dir.path())
        .args(["build", "design/project.toml", "-o", "o", "--only", "csv"])
        .args(["--quiet"])
        .output()
        .expect("runs");
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let parts = std::fs::read_to_string(out.join("schedules/parts.csv")).expect("parts");
    assert!(
        parts.lines().skip(1).all(|l| l.starts_with("M-")),
        "{parts}"
    );
    // The output may not replace the folder holding the project's web.
    let again = lamella(&[
        "build",
        project.to_str().expect("utf8"),
        "-o",
        sub.to_str().expect("utf8"),
        "--force",
    ]);
    assert_eq!(code(&again), 2, "{}", stderr(&again));
    assert!(web.is_file() && project.is_file());
}

#[test]
fn a_web_in_millimetres_with_y_up_builds_the_same_package_as_in_metres() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = from_json(&std::fs::read_to_string(roof_web(dir.path())).expect("read")).expect("w");
    // One file name in two folders: the `--web` project is titled by the file's stem, and the
    // title block on every sheet would differ by name alone.
    for sub in ["m", "mm"] {
        std::fs::create_dir(dir.path().join(sub)).expect("mkdir");
    }
    let (m, mm) = (dir.path().join("m/web.obj"), dir.path().join("mm/web.obj"));
    write_obj(&web, &m, 1.0, false);
    write_obj(&web, &mm, 1000.0, true);
    let build = |obj: &Path, units: &str, up: &str, out: &str| {
        let o = lamella(&[
            "build",
            "--web",
            obj.to_str().expect("utf8"),
            "--units",
            units,
            "--up",
            up,
            "--families",
            "u=A,v=A,anti=G",
            "--system",
            "bamboo-double-lamella",
            "--max-residual",
            "1e-4",
            "-o",
            dir.path().join(out).to_str().expect("utf8"),
            "--only",
            "json,csv,dxf,svg",
            "--quiet",
        ]);
        assert_eq!(code(&o), 0, "{units}: {}", stderr(&o));
        dir.path().join(out)
    };
    let a = build(&m, "m", "z", "a");
    let b = build(&mm, "mm", "y", "b");
    let ma = manifest(&a);
    let mb = manifest(&b);
    let compared = common::outputs::assert_same_packages(&ma, &mb);
    assert!(compared > 20, "{compared} files compared");
}

#[test]
fn systems_lists_the_built_in_systems_with_their_web_types() {
    let o = lamella(&["systems", "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
    let list = v.as_array().expect("array");
    let names: Vec<&str> = list.iter().filter_map(|s| s["name"].as_str()).collect();
    for want in ["bamboo-double-lamella", "steel-glass-beams"] {
        assert!(names.contains(&want), "{names:?}");
    }
    for s in list {
        let types = s["web_types"].as_array().expect("web_types");
        assert!(!types.is_empty(), "{s}");
        assert!(
            types
                .iter()
                .all(|t| ["AAG", "AGG", "AGAG"].contains(&t.as_str().unwrap_or(""))),
            "{s}"
        );
        assert!(s["title"].as_str().is_some_and(|t| !t.is_empty()), "{s}");
    }
    let plain = lamella(&["systems"]);
    assert_eq!(code(&plain), 0);
    assert!(stdout(&plain).contains("bamboo-double-lamella"));
}

/// `build --web FILE --system bamboo-double-lamella` with `extra` flags, output `dir/o`.
fn web_args<'a>(file: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec!["build", "--web", file, "-o", out, "--quiet"];
    if !extra.contains(&"--system") {
        v.extend(["--system", "bamboo-double-lamella"]);
    }
    v.extend(extra);
    v
}

#[test]
fn bad_user_webs_are_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = roof_web(dir.path());
    let exact = from_json(&std::fs::read_to_string(&web).expect("read")).expect("web");
    let out = dir.path().join("o");
    let o = out.to_str().expect("utf8");
    let f = web.to_str().expect("utf8");
    assert_refused(
        &web_args(f, o, &["--system", "plywood"]),
        dir.path(),
        "unknown construction system `plywood`",
    );
    // An AGG web: the bamboo system builds AAG only.
    let agg = cylinder_agg(&CylinderAggOptions {
        radius_m: 5.0,
        arc_step_m: 0.4,
        height_step_m: 0.4,
        rows: 8,
        cols: 8,
    })
    .expect("cylinder");
    let agg_path = dir.path().join("agg.json");
    std::fs::write(&agg_path, to_json(&agg)).expect("write");
    assert_refused(
        &web_args(agg_path.to_str().expect("utf8"), o, &[]),
        dir.path(),
        "`bamboo-double-lamella` does not build AGG webs (it builds AAG)",
    );
    // A web moved off exact by 5 mm at one node: above the gate, the advice names optimize.
    let mut pos: Vec<lamella_core::Vec3> = exact.vertices().map(|v| v.2).collect();
    pos[40].z += 0.005;
    let rough = dir.path().join("rough.json");
    std::fs::write(
        &rough,
        to_json(&exact.with_vertex_positions(&pos).expect("moved")),
    )
    .expect("write");
    let rough_s = rough.to_str().expect("utf8");
    assert_refused(
        &web_args(rough_s, o, &[]),
        dir.path(),
        "is above `web.max_residual` = 1e-6",
    );
    assert_refused(&web_args(rough_s, o, &[]), dir.path(), "lamella optimize");
    // A folded web: one node pulled through its neighbours.
    let mut pos: Vec<lamella_core::Vec3> = exact.vertices().map(|v| v.2).collect();
    let (a, b) = (pos[40], pos[41]);
    pos[40] = b + (b - a) * 1.5;
    let folded = dir.path().join("folded.json");
    std::fs::write(
        &folded,
        to_json(&exact.with_vertex_positions(&pos).expect("moved")),
    )
    .expect("write");
    assert_refused(
        &web_args(folded.to_str().expect("utf8"), o, &[]),
        dir.path(),
        "is folded",
    );
    // An OBJ has no unit: refused without `--units`, and an implausible mean edge with one.
    let obj = dir.path().join("web.obj");
    write_obj(&exact, &obj, 1000.0, false);
    let obj_s = obj.to_str().expect("utf8");
    assert_refused(
        &web_args(obj_s, o, &[]),
        dir.path(),
        "`web.units`: an OBJ file has no unit",
    );
    assert_refused(
        &web_args(obj_s, o, &["--units", "m"]),
        dir.path(),
        "outside the 0.01–50 m a gridshell has",
    );
    // A boundary plane far from every strip end.
    let project = dir.path().join("p.toml");
    std::fs::write(
        &project,
        format!(
            "[project]\nname = \"p\"\ntitle = \"p\"\nid_prefix = \"P\"\n\n[web]\nfile = {f:?}\n\n\
             [[web.boundary]]\npoint_m = [0.0, 0.0, 50.0]\nnormal = [0.0, 0.0, 1.0]\n\
             label = \"roof slab\"\n\n[system]\nname = \"bamboo-double-lamella\"\n"
        ),
    )
    .expect("write");
    assert_refused(
        &["build", project.to_str().expect("utf8"), "-o", o],
        dir.path(),
        "`web.boundary[0]` (`roof slab`) ends no strip",
    );
    // A project naming a system that is not built in, and a key a file web does not take.
    std::fs::write(
        &project,
        format!("[project]\nname = \"p\"\ntitle = \"p\"\nid_prefix = \"P\"\n\n[web]\nfile = {f:?}\nangle_step_deg = 5.0\n\n[system]\nname = \"bamboo-double-lamella\"\n"),
    )
    .expect("write");
    assert_refused(
        &["build", project.to_str().expect("utf8"), "-o", o],
        dir.path(),
        "`web.angle_step_deg` belong to the rotational generator",
    );
}
