//! The malformed-input corpus: every file gives exit code 2, a message naming the place, no
//! panic, and nothing written.

mod common;
use common::*;

/// File, and a fragment the message must contain (the line, vertex, face or key at fault).
const CORPUS: &[(&str, &str)] = &[
    ("empty.obj", "no faces"),
    ("no-faces.obj", "no faces"),
    ("triangle.obj", "line 12: triangle"),
    ("pentagon.obj", "line 12: 5-gon"),
    ("nan.obj", "vertex 5 (line 5)"),
    ("inf.obj", "vertex 3 (line 3)"),
    ("bad-number.obj", "line 2: `0,5` is not a number"),
    ("index-zero.obj", "line 10: vertex reference 0"),
    (
        "index-out-of-range.obj",
        "line 11: face refers to vertex 12",
    ),
    (
        "relative-before-first.obj",
        "line 10: relative reference -10",
    ),
    ("two-coordinates.obj", "line 1: vertex has 2 numbers"),
    (
        "nonmanifold-edge.obj",
        "non-manifold edge between vertex 2 (line 2) and vertex 5",
    ),
    (
        "valence-3.obj",
        "vertex 1 (line 2) is surrounded by 3 faces",
    ),
    (
        "valence-5.obj",
        "vertex 1 (line 2) is surrounded by 5 faces",
    ),
    ("moebius-twist.obj", "closes with a twist at vertex"),
    ("disconnected.obj", "disconnected pieces: face at line 10"),
    (
        "degenerate-repeated-vertex.obj",
        "face at line 11 uses vertex 6 (line 6) twice",
    ),
    ("degenerate-zero-area.obj", "face at line 5 has zero area"),
    ("unknown-keyword.obj", "line 11: unknown OBJ keyword `foo`"),
    (
        "polyline-element.obj",
        "line 11: `l` elements are not supported",
    ),
    ("not-utf8.obj", "invalid utf-8"),
    ("wrong-extension.txt", "unknown file kind"),
    ("json-wrong-format.json", "`format` is `other-web`"),
    ("json-wrong-version.json", "`version` 9 is not supported"),
    ("json-units-mm.json", "`units` is `mm`"),
    (
        "json-duplicate-vertex.json",
        "vertex N001-001 is given twice",
    ),
    (
        "json-negative-index.json",
        "vertices[4] has negative grid index",
    ),
    (
        "json-isolated-vertex.json",
        "vertex N005-005 belongs to no quad",
    ),
    ("json-overflow-number.json", "number out of range at line 1"),
    ("json-unknown-role.json", "unknown variant `X`"),
    ("json-not-a-web-type.json", "u=A is not a known web type"),
    ("json-truncated.json", "EOF while parsing"),
    (
        "json-coincident-vertices.json",
        "vertices N001-000 and N001-001 coincide",
    ),
    ("json-huge-grid.json", "larger than the supported"),
];

#[test]
fn every_malformed_input_is_refused_cleanly() {
    assert!(CORPUS.len() >= 15);
    let listed = std::fs::read_dir(malformed(""))
        .expect("corpus folder")
        .count();
    assert_eq!(listed, CORPUS.len(), "every corpus file has an expectation");
    for (name, fragment) in CORPUS {
        let path = malformed(name);
        let path = path.to_str().expect("utf-8 path");
        let dir = tempfile::tempdir().expect("temp dir");
        let out = dir.path().join("out/web.json");
        let o = lamella(&["import", path, "-o", out.to_str().expect("utf-8")]);
        let err = stderr(&o);
        assert_eq!(code(&o), 2, "{name}: exit code, stderr: {err}");
        assert!(err.contains(fragment), "{name}: `{fragment}` not in: {err}");
        assert!(!err.contains("panicked"), "{name}: panic: {err}");
        assert!(
            !dir.path().join("out").exists(),
            "{name}: something was written"
        );
        let o = lamella(&["check", path, "--json"]);
        assert_eq!(code(&o), 2, "{name}: check exit code");
        assert!(stdout(&o).is_empty(), "{name}: check printed a report");
        assert!(stderr(&o).contains(fragment), "{name}: check message");
    }
}
