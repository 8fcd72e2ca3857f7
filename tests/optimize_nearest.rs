//! Issue 17, section 1: `lamella optimize` returns the exact web nearest its input unless an
//! edit asks otherwise, and says how far it moved.
//!
//! Every move is measured here from the input and output files (vertex by vertex, by grid
//! index), every residual by `residuals` on the written web: nothing is taken from the
//! optimizer's own report except where the report itself is under test. The inputs use only
//! the flags older versions had, so `LAMELLA_TEST_BIN=<old binary>` runs the same checks on
//! an older build (they fail there: see the numbers at each test).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use lamella_core::cylinder::{CylinderAggOptions, cylinder_agg};
use lamella_core::residual::residuals;
use lamella_core::webjson::{from_json, to_json};
use lamella_core::{Families, Family, Role, Vec3, Web};

/// The binary under test (`LAMELLA_TEST_BIN` to check an older build).
fn lamella(args: &[&str]) -> Output {
    let bin = std::env::var_os("LAMELLA_TEST_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_lamella")));
    Command::new(bin).args(args).output().expect("lamella runs")
}

fn ok(o: &Output) {
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Seeded noise: every vertex moves by a vector of length ≤ `fraction` of the mean edge.
fn noisy(web: &Web, fraction: f64, seed: u64) -> Web {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let amp = fraction * web.mean_edge_length() / 3f64.sqrt();
    let moved: Vec<Vec3> = web
        .vertices()
        .map(|(_, _, p)| p + Vec3::new(next(), next(), next()) * amp)
        .collect();
    web.with_vertex_positions(&moved).expect("noisy web")
}

fn read(path: &Path) -> Web {
    from_json(&std::fs::read_to_string(path).expect("read")).expect("web.json")
}

fn write(dir: &Path, name: &str, web: &Web) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, to_json(web)).expect("write");
    p
}

/// Largest distance between the vertices of `a` and `b` with the same grid index (metres),
/// and how many vertices were compared.
fn max_move(a: &Web, b: &Web) -> (f64, usize) {
    let mut worst = 0.0f64;
    let mut n = 0;
    for (i, j, p) in a.vertices() {
        let q = b.position(i, j).expect("same grid");
        worst = worst.max((q - p).norm());
        n += 1;
    }
    assert_eq!(n, b.vertex_count(), "both webs have the same vertices");
    (worst, n)
}

/// Optimizes `input` with `extra` arguments; returns the written web.
fn optimize(dir: &Path, input: &Path, extra: &[&str]) -> Web {
    let out = dir.join("out.json");
    let mut args = vec!["optimize", input.to_str().expect("utf-8"), "-o"];
    args.push(out.to_str().expect("utf-8"));
    args.extend_from_slice(extra);
    ok(&lamella(&args));
    read(&out)
}

fn exact_residual(web: &Web) -> f64 {
    residuals(web, &web.families())
        .expect("residuals")
        .max_residual()
}

/// A cylindrical G-net: the cylinder AGG web without its asymptotic diagonals.
fn g_net() -> Web {
    let agg = cylinder_agg(&CylinderAggOptions {
        radius_m: 5.0,
        arc_step_m: 0.4,
        height_step_m: 0.4,
        rows: 15,
        cols: 15,
    })
    .expect("cylinder");
    agg.with_families(Families::from_pairs(&[
        (Family::U, Role::G),
        (Family::V, Role::G),
    ]))
}

/// Before: a noisy G-net drifted along its (large) constraint manifold — 1.2–1.9 m at 1–10 %
/// noise on the published cylinder. Now every vertex stays within three times the noise.
#[test]
fn a_noisy_g_net_stays_within_three_times_its_noise() {
    let dir = tempfile::tempdir().expect("temp");
    let exact = g_net();
    let edge = exact.mean_edge_length();
    let mut runs = 0;
    for (seed, fraction) in [(1, 0.01), (2, 0.01), (3, 0.03)] {
        let start = noisy(&exact, fraction, seed);
        let input = write(dir.path(), "g.json", &start);
        let out = optimize(dir.path(), &input, &["--type", "G-net"]);
        let res = exact_residual(&out);
        let (moved, n) = max_move(&start, &out);
        eprintln!(
            "G-net {n} vertices, noise {fraction}: residual {res:.2e}, max move {:.4} m = {:.3} \
             of the noise",
            moved,
            moved / (fraction * edge)
        );
        assert!(res <= 1e-10, "residual {res:e}");
        assert!(
            moved <= 3.0 * fraction * edge,
            "noise {fraction}: moved {moved} m, {:.2} mean edges",
            moved / edge
        );
        runs += 1;
    }
    assert_eq!(runs, 3);
}

/// The roof web (exact AAG) as `lamella web` writes it.
fn roof(dir: &Path) -> PathBuf {
    let p = dir.join("roof.json");
    ok(&lamella(&[
        "web",
        "bamboo-roof",
        "-o",
        p.to_str().expect("utf-8"),
    ]));
    p
}

/// Before: a zero-offset handle (or one of weight 1e-300) on the exact roof web moved nodes
/// up to 0.71 m and lifted the base off z = 0. Now nothing moves by more than 1e-9 m.
#[test]
fn a_no_op_edit_moves_nothing() {
    let dir = tempfile::tempdir().expect("temp");
    let input = roof(dir.path());
    let start = read(&input);
    let base: Vec<(usize, usize)> = start
        .vertices()
        .filter(|(_, _, p)| p.z.abs() <= 1e-12)
        .map(|(i, j, _)| (i, j))
        .collect();
    assert!(base.len() >= 3, "the roof stands on z = 0: {}", base.len());
    let edits = [
        "[[handle]]\nnode = \"N006-006\"\noffset_m = [0.0, 0.0, 0.0]\nweight = 1.0\n",
        "[[handle]]\nnode = \"N006-006\"\noffset_m = [0.5, 0.0, 0.5]\nweight = 1e-300\n",
        "[[handle]]\nnear_m = [0.0, 0.0, 0.0]\noffset_m = [0.0, 0.0, 0.0]\nweight = 1.0\n",
    ];
    for (k, text) in edits.iter().enumerate() {
        let edit = dir.path().join(format!("edit{k}.toml"));
        std::fs::write(&edit, text).expect("edit");
        let out = optimize(
            dir.path(),
            &input,
            &["--edit", edit.to_str().expect("utf-8")],
        );
        let (moved, n) = max_move(&start, &out);
        eprintln!("no-op edit {k}: {n} vertices, max move {moved:.3e} m");
        assert!(moved <= 1e-9, "edit {k}: moved {moved} m");
        for &(i, j) in &base {
            let z = out.position(i, j).expect("node").z;
            assert!(z.abs() <= 1e-9, "edit {k}: base node ({i},{j}) at z = {z}");
        }
        assert!(exact_residual(&out) <= 1e-12);
    }
}

/// Before: the roof web with 0.1 % noise moved 0.129 m (a third of a mean edge) to a web
/// 1e-15 exact. Now at most three times the noise, and the base stays on z = 0 where the input
/// had it.
#[test]
fn a_slightly_noisy_aag_web_moves_within_its_noise() {
    let dir = tempfile::tempdir().expect("temp");
    let exact = read(&roof(dir.path()));
    let edge = exact.mean_edge_length();
    let start = noisy(&exact, 0.001, 7);
    let input = write(dir.path(), "noisy.json", &start);
    let out = optimize(dir.path(), &input, &[]);
    let (moved, _) = max_move(&start, &out);
    let res = exact_residual(&out);
    eprintln!(
        "roof 0.1 % noise: residual {res:.2e}, moved {moved:.3e} m = {:.2} of the noise",
        moved / (0.001 * edge)
    );
    assert!(res <= 1e-12, "residual {res:e}");
    assert!(moved <= 3.0 * 0.001 * edge, "moved {moved} m");
}

/// The report: the new fields agree with moves measured from the files, the old ones are
/// still there, and `--max-move` turns a larger move into exit 1 with the web written.
#[test]
fn the_report_tells_the_moves_and_max_move_fails_a_run() {
    let dir = tempfile::tempdir().expect("temp");
    let exact = g_net();
    let start = noisy(&exact, 0.01, 11);
    let input = write(dir.path(), "g.json", &start);
    let out_path = dir.path().join("out.json");
    let o = lamella(&[
        "optimize",
        input.to_str().expect("utf-8"),
        "-o",
        out_path.to_str().expect("utf-8"),
        "--json",
    ]);
    ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    for key in [
        "iterations",
        "residual_initial",
        "residual_final",
        "seconds_per_iteration",
        "variables",
        "nonzeros",
        "max_turning_angle_deg",
        "max_move_m",
        "history",
        "rms_move_m",
        "max_move_edges",
        "rms_move_edges",
        "max_move_bbox",
        "rms_move_bbox",
        "max_turning_angle_initial_deg",
        "max_turning_angle_change_deg",
        "near_input",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    let out = read(&out_path);
    let (moved, n) = max_move(&start, &out);
    let edge = start.mean_edge_length();
    let f = |k: &str| v[k].as_f64().unwrap_or(f64::NAN);
    assert!(
        (f("max_move_m") - moved).abs() <= 1e-12,
        "{} vs {moved}",
        f("max_move_m")
    );
    assert!((f("max_move_edges") - moved / edge).abs() <= 1e-9);
    let mut sq = 0.0;
    for (i, j, p) in start.vertices() {
        sq += (out.position(i, j).expect("node") - p).norm_squared();
    }
    let rms = (sq / n as f64).sqrt();
    assert!(
        (f("rms_move_m") - rms).abs() <= 1e-12,
        "{} vs {rms}",
        f("rms_move_m")
    );
    let before = residuals(&start, &start.families())
        .expect("r")
        .max_turning_deg();
    let after = residuals(&out, &out.families())
        .expect("r")
        .max_turning_deg();
    assert!((f("max_turning_angle_change_deg") - (after - before)).abs() <= 1e-9);

    // The same run with a limit below its move: exit 1, the web still written.
    std::fs::remove_file(&out_path).expect("rm");
    let limit = format!("{}", 0.5 * moved / edge);
    let o = lamella(&[
        "optimize",
        input.to_str().expect("utf-8"),
        "-o",
        out_path.to_str().expect("utf-8"),
        "--max-move",
        &limit,
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("--max-move"));
    assert!(
        out_path.is_file(),
        "the web is written when --max-move fails"
    );
    // And above it: exit 0.
    let limit = format!("{}", 2.0 * moved / edge);
    let o = lamella(&[
        "optimize",
        input.to_str().expect("utf-8"),
        "-o",
        out_path.to_str().expect("utf-8"),
        "--max-move",
        &limit,
    ]);
    ok(&o);
    let o = lamella(&[
        "optimize",
        input.to_str().expect("utf-8"),
        "-o",
        out_path.to_str().expect("utf-8"),
        "--max-move",
        "-1",
    ]);
    assert_eq!(o.status.code(), Some(2), "a negative limit is bad usage");
}

/// The real webs folder (`LAMELLA_WEBS_DIR`, default `../shared/webs`); these tests are run
/// on purpose (ignored by default), so a missing folder fails them.
fn real_web(name: &str) -> PathBuf {
    let dir = std::env::var_os("LAMELLA_WEBS_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/webs"));
    let p = dir.join(name);
    assert!(p.is_file(), "{} is missing", p.display());
    p
}

/// Before: the published G-net cylinder with 1 % noise moved nodes by ~0.12 m (a tenth of a
/// mean edge, 12 times the noise) and raised the largest turning angle from 19.5° to 30°.
#[test]
#[ignore = "needs the real webs of ../shared/webs (LAMELLA_WEBS_DIR)"]
fn the_published_g_net_with_noise_stays_within_its_noise() {
    let dir = tempfile::tempdir().expect("temp");
    let imported = dir.path().join("gnet.json");
    let src = real_web("dos-gnet-21x80-cylinder.obj");
    ok(&lamella(&[
        "import",
        src.to_str().expect("utf-8"),
        "--type",
        "G-net",
        "-o",
        imported.to_str().expect("utf-8"),
    ]));
    let exact = read(&imported);
    let edge = exact.mean_edge_length();
    let start = noisy(&exact, 0.01, 5);
    let input = write(dir.path(), "g.json", &start);
    let out = optimize(dir.path(), &input, &["--type", "G-net"]);
    let (moved, n) = max_move(&start, &out);
    let turn = |w: &Web| residuals(w, &w.families()).expect("r").max_turning_deg();
    eprintln!(
        "published G-net, {n} vertices: moved {moved:.4} m = {:.2} of the noise, turning {:.1} \
         -> {:.1} deg",
        moved / (0.01 * edge),
        turn(&start),
        turn(&out)
    );
    assert!(exact_residual(&out) <= 1e-10);
    assert!(moved <= 3.0 * 0.01 * edge, "moved {moved} m");
    assert!(turn(&out) <= turn(&start) + 1.0);
}

/// Before: the published AAG web with 0.1 % noise moved one node 25.7 mm (0.45 of a mean
/// edge), while the same file without noise moves 7.2 mm. Now the noisy and the clean file
/// project to webs within three times the noise of each other.
#[test]
#[ignore = "needs the real webs of ../shared/webs (LAMELLA_WEBS_DIR)"]
fn the_published_aag_web_with_noise_lands_where_the_clean_one_does() {
    let dir = tempfile::tempdir().expect("temp");
    let imported = dir.path().join("aag.json");
    let src = real_web("propagation-aag-42x36.obj");
    ok(&lamella(&[
        "import",
        src.to_str().expect("utf-8"),
        "-o",
        imported.to_str().expect("utf-8"),
    ]));
    let clean = read(&imported);
    let edge = clean.mean_edge_length();
    let clean_out = optimize(dir.path(), &imported, &[]);
    let start = noisy(&clean, 0.001, 3);
    let input = write(dir.path(), "noisy.json", &start);
    let out = optimize(dir.path(), &input, &[]);
    let (apart, _) = max_move(&clean_out, &out);
    let (moved, _) = max_move(&start, &out);
    eprintln!(
        "published AAG: moved {moved:.4e} m ({:.3} edges); noisy and clean results {apart:.3e} m \
         apart = {:.2} of the noise",
        moved / edge,
        apart / (0.001 * edge)
    );
    assert!(exact_residual(&out) <= 1e-12);
    assert!(apart <= 3.0 * 0.001 * edge, "{apart} m apart");
}

/// Issue 17, section 2. Before: `--type AAG` on the exact 21 × 21 A-net took u = A, v = G,
/// diag = A (lowest residual RMS) and stopped with "every step folds the web". Now every AAG
/// assignment is tried and one keeping the A-net (u = A, v = A) converges; the output says so.
#[test]
#[ignore = "needs the real webs of ../shared/webs (LAMELLA_WEBS_DIR)"]
fn type_aag_on_the_a_net_keeps_the_a_net_and_converges() {
    let dir = tempfile::tempdir().expect("temp");
    let src = real_web("dos-anet-21x21.obj");
    let out = dir.path().join("out.json");
    let o = lamella(&[
        "optimize",
        src.to_str().expect("utf-8"),
        "--type",
        "AAG",
        "-o",
        out.to_str().expect("utf-8"),
        "--json",
    ]);
    ok(&o);
    let web = read(&out);
    let f = web.families();
    assert_eq!(f.get(Family::U), Some(Role::A), "{}", f.describe());
    assert_eq!(f.get(Family::V), Some(Role::A), "{}", f.describe());
    assert_eq!(f.with_role(Role::G).len(), 1);
    let res = exact_residual(&web);
    assert!(res <= 1e-10, "residual {res:e}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let why = v["family_choice"].as_str().unwrap_or("");
    assert!(why.contains("trial reached"), "{why}");
    eprintln!("A-net as AAG: {why}");
}

/// Issue 17, section 2, the G-net cylinder as AGG. Every assignment is tried; none reaches an
/// AGG web near the input (the diagonals of the published G-net are far from asymptotic): with
/// the bisector-normal rows two trials no longer fold but wander 8.8 and 13.6 mean edges at
/// 1.9e-3 and 6.9e-3, the others fold. The run is refused, naming every assignment tried and
/// how it fared, and writes nothing; it neither fails silently on one arbitrary pick nor hands
/// back a web that wandered away.
#[test]
#[ignore = "needs the real webs of ../shared/webs (LAMELLA_WEBS_DIR)"]
fn type_agg_on_the_g_net_cylinder_says_what_it_tried() {
    let dir = tempfile::tempdir().expect("temp");
    let src = real_web("dos-gnet-21x80-cylinder.obj");
    let out = dir.path().join("out.json");
    let o = lamella(&[
        "optimize",
        src.to_str().expect("utf-8"),
        "--type",
        "AGG",
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    eprintln!("G-net as AGG: {text}");
    assert_eq!(o.status.code(), Some(2), "{text}");
    assert!(
        text.contains("no AGG family assignment reaches an exact web near the input"),
        "{text}"
    );
    // All twelve AGG assignments were tried and are named with their outcome.
    assert_eq!(text.matches("(trial ").count(), 12, "{text}");
    assert!(text.contains("u=G v=G diag=A (trial"), "{text}");
    assert!(!out.exists(), "a refused run writes nothing");
}
