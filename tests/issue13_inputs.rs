//! Issue 13, items 6–9: inputs that must be refused naming the key, line or vertex (exit 2,
//! nothing written), reader encodings that must be accepted, and size limits stated up front.
//! Every reproducer of the issue is kept here; the files are in `tests/data/issue13`.

mod common;
use common::*;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/issue13")
        .join(name)
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// `check` and `import` of `file` both exit 2 with every fragment in the message, no panic,
/// no report on stdout, and `import` writes nothing.
fn refuse_web(file: &Path, fragments: &[&str]) {
    let name = file.display();
    let o = lamella(&["check", s(file), "--json"]);
    let err = stderr(&o);
    assert_eq!(code(&o), 2, "{name}: check exit code, stderr: {err}");
    assert!(stdout(&o).is_empty(), "{name}: check printed a report");
    for f in fragments {
        assert!(err.contains(f), "{name}: `{f}` not in: {err}");
    }
    assert!(!err.contains("panicked"), "{name}: panic: {err}");
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("o/web.json");
    let o = lamella(&["import", s(file), "-o", s(&out)]);
    assert_eq!(code(&o), 2, "{name}: import exit code: {}", stderr(&o));
    assert!(!dir.path().join("o").exists(), "{name}: something written");
}

#[test]
fn overflowing_coordinates_are_refused_naming_the_vertex() {
    // z = 1e155 squares to infinity: check passed with residuals 0 and mean edge `null`.
    refuse_web(&data("web-z-1e155.json"), &["N001-002", "1e6"]);
    // Every coordinate ×1e300: NaN residuals and `fabricable: true`, exit 0.
    refuse_web(&data("web-times-1e300.json"), &["N000-001", "1e6"]);
    // The OBJ reader said "zero area (degenerate face)" about the same files.
    refuse_web(&data("obj-z-1e155.obj"), &["vertex 7 (line 7)", "1e6"]);
    refuse_web(&data("obj-times-1e300.obj"), &["vertex 2 (line 2)", "1e6"]);
}

/// `import` of `file` with explicit families: exit 0, and the web.json it writes.
fn import_ok(file: &Path) -> String {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("web.json");
    let o = lamella(&[
        "import",
        s(file),
        "--families",
        "u=A,v=A,anti=G",
        "-o",
        s(&out),
    ]);
    assert_eq!(code(&o), 0, "{}: {}", file.display(), stderr(&o));
    std::fs::read_to_string(&out).expect("web.json written")
}

#[test]
fn bom_cr_line_ends_and_latin1_comments_are_read() {
    let plain = import_ok(&data("obj-plain.obj"));
    for name in ["obj-bom.obj", "obj-cr-only.obj", "obj-latin1-comment.obj"] {
        assert_eq!(
            import_ok(&data(name)),
            plain,
            "{name} reads as the plain file"
        );
    }
    let o = lamella(&["check", s(&data("web-bom.json")), "--json"]);
    assert_ne!(
        code(&o),
        2,
        "a BOM before web.json is skipped: {}",
        stderr(&o)
    );
    assert!(stdout(&o).contains("\"vertices\":16"), "{}", stdout(&o));
}

#[test]
fn a_latin1_byte_outside_a_comment_is_refused_with_its_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("bad.obj");
    let mut bytes = std::fs::read(data("obj-plain.obj")).expect("plain");
    bytes.extend_from_slice(b"g gr\xfcn\n");
    std::fs::write(&file, bytes).expect("write");
    refuse_web(&file, &["line 26", "UTF-8"]);
}

#[test]
fn a_vertex_with_a_stray_token_is_refused() {
    // `v 1.0 1.0 0.1 garbage` was read as (1, 1, 0.1).
    refuse_web(&data("obj-vertex-garbage.obj"), &["line 6", "`garbage`"]);
}

/// `optimize` of the roof web with edit file text `edit`: exit 2, `fragment` in the message,
/// and neither the "generator:" prefix nor solver internals.
fn refuse_edit(edit: &str, fragment: &str) {
    let dir = tempfile::tempdir().expect("temp dir");
    let web = dir.path().join("roof.json");
    let o = lamella(&["web", "bamboo-roof", "-o", s(&web)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let file = dir.path().join("edit.toml");
    std::fs::write(&file, edit).expect("write");
    let out = dir.path().join("o/web.json");
    let args = ["optimize", s(&web), "--edit", s(&file), "-o", s(&out)];
    assert_refused(&args, dir.path(), fragment);
    let err = stderr(&lamella(&args));
    for internal in ["generator:", "NonPositivePivot", "{ index", "Debug"] {
        assert!(
            !err.contains(internal),
            "`{internal}` reaches the user: {err}"
        );
    }
}

#[test]
fn optimizer_errors_are_sentences() {
    refuse_edit(
        "[[curve]]\nnodes = [\"N003-003\"]\npoints_m = [[0, 0, 0], [1, 0, 0]]\nweight = -1\n",
        "curve[0].weight",
    );
    // Both ended in `normal equations not positive: NonPositivePivot { index: .. }`.
    refuse_edit(
        "[[handle]]\nnode = \"N003-003\"\noffset_m = [0, 0, 1e200]\n",
        "handle[0]",
    );
    refuse_edit(
        "[[keep_length]]\nfamily = \"u\"\nnode = \"N003-003\"\nweight = 1e300\n",
        "keep_length[0].weight",
    );
}

fn roof() -> String {
    lamella_fabrication::scenario::template_text("bamboo-roof")
        .expect("built-in scenario")
        .0
}

/// The roof template with `from` replaced by `to` (which must occur).
fn roof_with(from: &str, to: &str) -> String {
    let t = roof();
    assert!(t.contains(from), "`{from}` not in the roof template");
    t.replacen(from, to, 1)
}

#[test]
fn template_values_that_build_nonsense_are_refused_by_key() {
    for (from, to, fragment) in [
        // Negative masses: the hole is wider than the slat.
        (
            "hole_diameter_mm = 9.0",
            "hole_diameter_mm = 80.0",
            "hardware.hole_diameter_mm",
        ),
        (
            "width_mm = 80.0\nthickness_mm = 8.0\n\n[sections.block]",
            "width_mm = 0.001\nthickness_mm = 8.0\n\n[sections.block]",
            "sections.slat.width_mm",
        ),
        (
            "level_spacer_section = \"block\"",
            "level_spacer_section = \"block\"\nspacer_interval_mm = 1.0",
            "lamellas.a.spacer_interval_mm",
        ),
        // u32 wrap: 553 washers spare when 554 were needed.
        (
            "spare_percent = 5.0",
            "spare_percent = 1e9",
            "hardware.spare_percent",
        ),
        (
            "levels = [\"bottom\", \"top\"]",
            "levels = [\"top\", \"top\"]",
            "lamellas.a.levels",
        ),
        // A third item was dropped: a 45° module was built.
        (
            "angle_range_deg = [0.0, 90.0]",
            "angle_range_deg = [0.0, 45.0, 90.0]",
            "angle_range_deg",
        ),
        (
            "thread = \"M8\", length_mm = 180.0",
            "thread = \"Mx\", length_mm = 180.0",
            "hardware.node_bolt.thread",
        ),
        (
            "edge_lamellas = 2",
            "edge_lamellas = 100",
            "lamellas.g.edge_lamellas",
        ),
        (
            "density_kg_m3 = 700.0",
            "density_kg_m3 = 1e308",
            "materials.bamboo.density_kg_m3",
        ),
        (
            "washers_per_bolt = 2",
            "washers_per_bolt = 4000000000",
            "hardware.washers_per_bolt",
        ),
        (
            "label_height_mm = 5.0",
            "label_height_mm = 1e9",
            "output.label_height_mm",
        ),
        ("kerf_mm = 0.0", "kerf_mm = 1e300", "nesting.kerf_mm"),
        (
            "z_range_m = [0.0, 2.8]",
            "z_range_m = [0.0, 1e300]",
            "web.z_range_m",
        ),
    ] {
        refuse_template(&roof_with(from, to), fragment);
    }
}

#[test]
fn the_ignored_nesting_time_limit_is_refused() {
    // The limit was parsed and validated but nothing read it: it is removed, and an old
    // template naming it is told so instead of silently building without a limit.
    refuse_template(
        &roof_with("kerf_mm = 0.0", "kerf_mm = 0.0\ntime_limit_s = 1e-9"),
        "nesting.time_limit_s`: was removed",
    );
}

/// Runs `args`, asserting exit 2 within `limit`, every fragment in the message.
fn refused_quickly(args: &[&str], limit: Duration, fragments: &[&str]) {
    let t0 = Instant::now();
    let o = lamella(args);
    let took = t0.elapsed();
    let err = stderr(&o);
    assert_eq!(code(&o), 2, "{args:?}: {err}");
    for f in fragments {
        assert!(err.contains(f), "`{f}` not in: {err}");
    }
    assert!(took < limit, "{args:?} took {took:?} to refuse");
}

#[test]
fn a_template_above_the_node_budget_is_refused_up_front() {
    // A 0.5° roof grid (20,534 nodes) ran for minutes.
    let dir = tempfile::tempdir().expect("tmp");
    let file = dir.path().join("fine.toml");
    let text = roof_with("angle_step_deg = 7.5", "angle_step_deg = 0.5");
    std::fs::write(&file, text).expect("write");
    let out = dir.path().join("o");
    refused_quickly(
        &["build", s(&file), "-o", s(&out)],
        Duration::from_secs(20),
        &["nodes", "limit"],
    );
    assert!(!out.exists(), "nothing written");
}

#[test]
fn a_web_above_the_vertex_limit_is_refused_up_front() {
    // OBJ `check` of a 2000 x 2000 grid took 403 s and 2.6 GB.
    let dir = tempfile::tempdir().expect("tmp");
    let n = 710usize;
    let mut text = String::with_capacity(n * n * 40);
    for i in 0..n {
        for j in 0..n {
            text.push_str(&format!("v {} {} 0\n", i as f64 * 0.1, j as f64 * 0.1));
        }
    }
    for i in 0..n - 1 {
        for j in 0..n - 1 {
            let a = i * n + j + 1;
            text.push_str(&format!("f {a} {} {} {}\n", a + n, a + n + 1, a + 1));
        }
    }
    let obj = dir.path().join("big.obj");
    std::fs::write(&obj, &text).expect("write");
    refused_quickly(
        &["check", s(&obj)],
        Duration::from_secs(10),
        &["504100 vertices", "limit"],
    );
    let mut json = String::from(
        "{\"format\":\"lamella-web\",\"version\":1,\"units\":\"m\",\"families\":{},\"vertices\":[",
    );
    for i in 0..n {
        for j in 0..n {
            if i + j > 0 {
                json.push(',');
            }
            json.push_str(&format!("{{\"i\":{i},\"j\":{j},\"p\":[{i},{j},0]}}"));
        }
    }
    json.push_str("]}");
    let web = dir.path().join("big.json");
    std::fs::write(&web, &json).expect("write");
    refused_quickly(
        &["check", s(&web)],
        Duration::from_secs(10),
        &["504100 vertices", "limit"],
    );
}

/// Refusals read as sentences: no Rust type names from the readers, no 309-digit numbers, no
/// Debug output of enums.
#[test]
fn refusals_do_not_speak_rust() {
    let mut judged = 0;
    for (from, to, want) in [
        ("edge_lamellas = 2", "edge_lamellas = -1", "whole number"),
        (
            "density_kg_m3 = 700.0",
            "density_kg_m3 = 1e308",
            "1e308 is outside",
        ),
        (
            "levels = [\"bottom\", \"top\"]",
            "levels = [\"top\", \"top\"]",
            "[\"top\", \"top\"]",
        ),
    ] {
        let dir = tempfile::tempdir().expect("tmp");
        let file = dir.path().join("t.toml");
        std::fs::write(&file, roof_with(from, to)).expect("write");
        let o = lamella(&["web", s(&file), "-o", s(&dir.path().join("w.json"))]);
        let e = stderr(&o);
        assert_eq!(code(&o), 2, "{to}: {e}");
        assert!(e.contains(want), "{to}: {e}");
        for rust in ["u32", "i128", "f64", "Top", "000000000"] {
            assert!(!e.contains(rust), "{to}: `{rust}` in {e}");
        }
        judged += 1;
    }
    assert_eq!(judged, 3);
}

/// An edit inside a template is named by its full key path.
#[test]
fn a_bad_edit_in_a_template_names_its_key_path() {
    let facade = lamella_fabrication::scenario::template_text("steel-glass-facade")
        .expect("built-in scenario")
        .0;
    let handle = facade.find("[[web.edit.handle]]").expect("a handle");
    let weight = handle + facade[handle..].find("weight = 1.0").expect("its weight");
    let bad = format!(
        "{}weight = 0.0{}",
        &facade[..weight],
        &facade[weight + 12..]
    );
    refuse_template(&bad, "web.edit.handle[0].weight");
}
