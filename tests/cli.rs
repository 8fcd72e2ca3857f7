//! The command line: scenario webs, the `check --json` contract, thresholds, exit codes and
//! template errors.

mod common;
use common::*;

use serde_json::Value;

use lamella_fabrication::scenario::BUILTIN;

fn path_str(p: &std::path::Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// Generates a scenario web into a temp folder and returns (folder, web.json path).
fn scenario_web(name: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().expect("temp");
    let out = dir.path().join("out/web.json");
    let o = lamella(&["web", name, "-o", path_str(&out)]);
    assert_eq!(code(&o), 0, "{name}: {}", stderr(&o));
    assert!(out.is_file());
    (dir, out)
}

fn check_json(path: &std::path::Path, extra: &[&str]) -> (i32, Value, String) {
    let mut args = vec!["check", path_str(path), "--json"];
    args.extend_from_slice(extra);
    let o = lamella(&args);
    let v = serde_json::from_str(&stdout(&o)).unwrap_or(Value::Null);
    (code(&o), v, stderr(&o))
}

fn positions(web_json: &std::path::Path) -> Vec<[f64; 3]> {
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(web_json).expect("read")).expect("json");
    v["vertices"]
        .as_array()
        .expect("vertices")
        .iter()
        .map(|x| {
            let p = &x["p"];
            [0, 1, 2].map(|k| p[k].as_f64().expect("number"))
        })
        .collect()
}

#[test]
fn roof_web_is_exact_and_follows_the_check_contract() {
    let (_dir, web) = scenario_web("bamboo-roof");
    let (c, j, err) = check_json(&web, &["--max-residual", "1e-12"]);
    assert_eq!(c, 0, "{err}");
    assert_eq!(j["web_type"], "AAG");
    assert_eq!(
        j["families"],
        serde_json::json!({"u": "A", "v": "A", "anti": "G"})
    );
    assert!(j["vertices"].as_u64().expect("count") > 50);
    assert!(j["grid"]["rows"].as_u64().is_some() && j["grid"]["cols"].as_u64().is_some());
    for key in ["planar_star", "geodesic"] {
        let r = &j["residuals"][key];
        assert!(r["max"].as_f64().expect("max") <= 1e-12, "{key}: {r}");
        assert!(r["rms"].as_f64().is_some());
    }
    // Only the residuals of an AAG web.
    let keys: Vec<&String> = j["residuals"].as_object().expect("map").keys().collect();
    assert_eq!(keys, vec!["geodesic", "planar_star"]);
    assert!(j["max_turning_angle_deg"].as_f64().expect("turning") < 30.0);
    assert!(j["mean_edge_m"].as_f64().expect("edge") > 0.2);
}

#[test]
fn roof_web_matches_the_scenario() {
    let (_dir, web) = scenario_web("bamboo-roof");
    let p = positions(&web);
    // Cropped by the 4 x 4 m square in plan, with the axis at its corner.
    for q in &p {
        assert!(q[0] >= -1e-9 && q[0] <= 4.0 + 1e-9 && q[1] >= -1e-9 && q[1] <= 4.0 + 1e-9);
    }
    let zmax = p.iter().map(|q| q[2]).fold(f64::MIN, f64::max);
    let zmin = p.iter().map(|q| q[2]).fold(f64::MAX, f64::min);
    assert!(
        zmin.abs() < 1e-12 && zmax > 2.2 && zmax <= 2.6,
        "z {zmin}..{zmax}"
    );
    // Circular bottom: every node of the lowest level on one radius.
    let radii: Vec<f64> = p
        .iter()
        .filter(|q| q[2].abs() < 1e-12)
        .map(|q| q[0].hypot(q[1]))
        .collect();
    assert!(radii.len() >= 5);
    assert!(radii.iter().all(|r| (r - radii[0]).abs() < 1e-12));
    // Realistic lamella counts: 10–20 per family.
    let o = lamella(&["web", "bamboo-roof", "-o", path_str(&web)]);
    let summary = stdout(&o);
    for fam in ["u", "v", "anti"] {
        let n: usize = summary
            .split(&format!(" {fam} "))
            .nth(1)
            .and_then(|s| s.split(|c: char| !c.is_ascii_digit()).next())
            .and_then(|s| s.parse().ok())
            .unwrap_or(0);
        assert!((10..=20).contains(&n), "{fam}: {n} lamellas in `{summary}`");
    }
}

#[test]
fn facade_web_is_a_three_storey_horseshoe() {
    let (_dir, web) = scenario_web("steel-glass-facade");
    let (c, j, err) = check_json(&web, &["--max-residual", "1e-12"]);
    assert_eq!(c, 0, "{err}");
    let edge = j["mean_edge_m"].as_f64().expect("edge");
    assert!((1.2..=1.6).contains(&edge), "mean edge {edge}");
    let p = positions(&web);
    let zmax = p.iter().map(|q| q[2]).fold(f64::MIN, f64::max);
    assert!((10.0..=12.0).contains(&zmax), "height {zmax}");
    let (mut amin, mut amax) = (f64::MAX, f64::MIN);
    for q in &p {
        let r = q[0].hypot(q[1]);
        assert!((6.0..=10.0).contains(&r), "plan radius {r}");
        let a = q[1].atan2(q[0]).to_degrees();
        amin = amin.min(a);
        amax = amax.max(a);
    }
    assert!(
        amax - amin > 220.0 && amax - amin <= 240.0 + 1e-9,
        "span {}",
        amax - amin
    );
}

#[test]
fn scenario_webs_are_byte_identical_across_runs() {
    for (name, _) in BUILTIN.iter() {
        let (_a, first) = scenario_web(name);
        let (_b, second) = scenario_web(name);
        assert_eq!(
            std::fs::read(&first).expect("read"),
            std::fs::read(&second).expect("read"),
            "{name}"
        );
    }
}

#[test]
fn thresholds_give_exit_code_one() {
    let (dir, web) = scenario_web("bamboo-roof");
    let (c, j, err) = check_json(&web, &["--max-residual", "1e-30"]);
    assert_eq!(c, 1, "{err}");
    assert!(err.contains("exceeds --max-residual"), "{err}");
    assert_eq!(j["web_type"], "AAG", "the report is printed all the same");
    // Forcing the wrong type: no AGG assignment fits the rotational AAG web.
    let (c, j, err) = check_json(&web, &["--type", "AGG"]);
    assert_eq!(c, 1, "{err}");
    assert_eq!(j["detection"]["confident"], false);
    // A folded u-line: the third vertex of a row folds back next to the first.
    let folded = dir.path().join("folded.json");
    let mut verts = Vec::new();
    for i in 0..3 {
        for j in 0..3 {
            let x = if i == 2 { 0.1 } else { i as f64 };
            verts.push(format!(
                "{{\"i\":{i},\"j\":{j},\"p\":[{x},{j},{}]}}",
                0.01 * (i * j) as f64
            ));
        }
    }
    std::fs::write(
        &folded,
        format!(
            "{{\"format\":\"lamella-web\",\"version\":1,\"units\":\"m\",\
             \"families\":{{\"u\":\"A\",\"v\":\"A\",\"anti\":\"G\"}},\"vertices\":[{}]}}",
            verts.join(",")
        ),
    )
    .expect("write");
    let (c, j, err) = check_json(&folded, &[]);
    assert_eq!(c, 1, "{err}");
    assert!(err.contains("folded"), "{err}");
    assert!(j["max_turning_angle_deg"].as_f64().expect("turning") > 170.0);
}

#[test]
fn usage_errors_give_exit_code_two_and_write_nothing() {
    let (dir, web) = scenario_web("bamboo-roof");
    for args in [
        vec!["check", path_str(&web), "--type", "XYZ"],
        vec![
            "check",
            path_str(&web),
            "--families",
            "u=A,v=A,anti=G",
            "--type",
            "AGG",
        ],
        vec!["check", path_str(&web), "--families", "u=Q"],
        vec!["check", path_str(&web), "--max-residual", "-1"],
        vec!["check", "/no/such/file.obj"],
        vec!["check"],
        vec!["frobnicate"],
    ] {
        let o = lamella(&args);
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
    let out = dir.path().join("nothing/web.json");
    let o = lamella(&["web", "no-such-scenario", "-o", path_str(&out)]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("bamboo-roof"), "lists the scenarios");
    assert!(!dir.path().join("nothing").exists());
}

#[test]
fn explicit_families_are_used_as_given() {
    let (_dir, web) = scenario_web("bamboo-roof");
    let (c, j, err) = check_json(&web, &["--families", "u=A,v=A,anti=G"]);
    assert_eq!(c, 0, "{err}");
    assert!(
        j["detection"].is_null(),
        "no detection when roles are given"
    );
    let (_, j, _) = check_json(&web, &["--families", "u=A,v=A,diag=G"]);
    assert!(j["residuals"]["geodesic"]["max"].as_f64().expect("max") > 1e-3);
}

#[test]
fn bad_templates_are_refused_with_the_key() {
    let roof = &BUILTIN[0].1;
    let cases = [
        (
            roof.replace("[lamellas.g]\n", "[lamellas.g]\ncolour = \"red\"\n"),
            "colour",
        ),
        (
            roof.replace("width_mm = 80.0", "width_mm = -80.0"),
            "sections.block.width_mm",
        ),
        (
            roof.replace(
                "material = \"bamboo\"\nwidth_mm",
                "material = \"oak\"\nwidth_mm",
            ),
            "unknown material `oak`",
        ),
        (
            roof.replace("angle_step_deg = 7.5", "angle_step_deg = \"wide\""),
            "angle_step_deg",
        ),
        (roof.replace("exponent = 3.0", "exponent = 0.5"), "exponent"),
    ];
    for (text, fragment) in cases {
        let dir = tempfile::tempdir().expect("temp");
        let t = dir.path().join("t.toml");
        std::fs::write(&t, text).expect("write");
        let out = dir.path().join("o/web.json");
        assert_refused(
            &["web", path_str(&t), "-o", path_str(&out)],
            dir.path(),
            fragment,
        );
    }
}

#[test]
fn every_subcommand_has_help() {
    let top = stdout(&lamella(&["--help"]));
    assert!(top.contains("Exit codes"));
    let subs = [
        "check", "import", "web", "optimize", "refine", "strips", "build", "systems", "bench",
    ];
    for sub in subs {
        assert!(
            top.contains(&format!("  {sub} ")),
            "{sub} missing from --help"
        );
        let o = lamella(&[sub, "--help"]);
        assert_eq!(code(&o), 0);
        assert!(stdout(&o).contains("Usage"), "{sub}");
        // Every command that writes an output offers --force.
        if !matches!(sub, "check" | "systems" | "bench") {
            assert!(stdout(&o).contains("--force"), "{sub} has no --force");
        }
    }
}
