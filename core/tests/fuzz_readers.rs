//! Property-driven fuzzing of the web readers (issue 13): OBJ and web.json text, generated as
//! valid grids and then damaged (bytes replaced, inserted or cut, lines repeated or dropped,
//! numbers swapped for extreme ones). A reader must never panic: it reads the web or returns
//! an error with a message, and a web it accepts measures to finite residuals or an error.
//!
//! Cases are few enough to run in a few seconds each (`PROPTEST_CASES` raises them for a longer
//! run); reduced failures are kept as files in `tests/data/fuzz/` (replayed by
//! `the_regression_corpus_is_read_cleanly`) and proptest's seeds in `fuzz_readers.regressions`.

use std::path::Path;
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};

use lamella_core::gridify::grid_from_mesh;
use lamella_core::obj::parse_obj_bytes;
use lamella_core::residual::residuals;
use lamella_core::webjson::from_json;

/// Slowest a single case may be: every generated web is tiny.
const CASE_BUDGET: Duration = Duration::from_secs(2);

fn config(cases: u32) -> Config {
    Config {
        cases: std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|c| c.parse().ok())
            .unwrap_or(cases),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("regressions"))),
        ..Config::default()
    }
}

/// Numbers a damaged file may carry instead of a coordinate.
const EXTREME: &[&str] = &[
    "0",
    "-0",
    "1e155",
    "-1e300",
    "1e308",
    "1e309",
    "nan",
    "inf",
    "-inf",
    "1e-320",
    "0x10",
    "1e6",
    "1000000.0001",
    "+",
    "-",
    ".",
    "1..2",
    "9999999999999999999999",
    "",
];

/// A rows × cols grid as OBJ text with coordinates perturbed by `wobble`.
fn obj_grid(rows: usize, cols: usize, wobble: &[f64]) -> String {
    let mut s = String::from("# fuzz grid\n");
    for i in 0..rows {
        for j in 0..cols {
            let w = wobble[(i * cols + j) % wobble.len()];
            s.push_str(&format!("v {} {} {}\n", i as f64 + w, j as f64, 0.1 * w));
        }
    }
    for i in 0..rows - 1 {
        for j in 0..cols - 1 {
            let a = i * cols + j + 1;
            s.push_str(&format!("f {a} {} {} {}\n", a + cols, a + cols + 1, a + 1));
        }
    }
    s
}

/// One way of damaging a file.
#[derive(Debug, Clone)]
enum Damage {
    /// Byte at (position share) replaced by a byte.
    Replace(f64, u8),
    Insert(f64, u8),
    /// Cut from one share to another.
    Cut(f64, f64),
    /// A whitespace-separated token swapped for an extreme number.
    Token(f64, usize),
    /// A line repeated or dropped.
    Repeat(f64),
    Drop(f64),
}

fn damage() -> impl Strategy<Value = Damage> {
    let at = 0.0..1.0f64;
    prop_oneof![
        (at.clone(), any::<u8>()).prop_map(|(a, b)| Damage::Replace(a, b)),
        (at.clone(), any::<u8>()).prop_map(|(a, b)| Damage::Insert(a, b)),
        (at.clone(), 0.0..0.2f64).prop_map(|(a, l)| Damage::Cut(a, l)),
        (at.clone(), 0..EXTREME.len()).prop_map(|(a, k)| Damage::Token(a, k)),
        at.clone().prop_map(Damage::Repeat),
        at.prop_map(Damage::Drop),
    ]
}

fn apply(mut bytes: Vec<u8>, d: &Damage) -> Vec<u8> {
    let pos = |share: f64, len: usize| ((share * len as f64) as usize).min(len.saturating_sub(1));
    if bytes.is_empty() {
        return bytes;
    }
    match *d {
        Damage::Replace(a, b) => {
            let p = pos(a, bytes.len());
            bytes[p] = b;
        }
        Damage::Insert(a, b) => {
            let p = pos(a, bytes.len());
            bytes.insert(p, b);
        }
        Damage::Cut(a, l) => {
            let p = pos(a, bytes.len());
            let q = (p + (l * bytes.len() as f64) as usize).min(bytes.len());
            bytes.drain(p..q);
        }
        Damage::Token(a, k) => {
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let spans: Vec<(usize, usize)> = token_spans(&text);
            if let Some(&(s, e)) = spans.get(pos(a, spans.len())) {
                let mut t = text[..s].to_string();
                t.push_str(EXTREME[k]);
                t.push_str(&text[e..]);
                bytes = t.into_bytes();
            }
        }
        Damage::Repeat(a) | Damage::Drop(a) => {
            let mut lines: Vec<Vec<u8>> =
                bytes.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect();
            let p = pos(a, lines.len());
            if matches!(d, Damage::Repeat(_)) {
                let l = lines[p].clone();
                lines.insert(p, l);
            } else {
                lines.remove(p);
            }
            bytes = lines.join(&b'\n');
        }
    }
    bytes
}

/// Byte ranges of the numbers in `text` (runs of digits, signs, dots and exponents).
fn token_spans(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (k, c) in text.char_indices() {
        let num = c.is_ascii_digit() || matches!(c, '-' | '+' | '.' | 'e');
        match (num, start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                out.push((s, k));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, text.len()));
    }
    out
}

/// Reads `bytes` as OBJ the way `check` does; panics only on a broken promise.
fn read_obj(bytes: &[u8]) {
    let t0 = Instant::now();
    if let Ok(mesh) = parse_obj_bytes(bytes) {
        if let Ok(g) = grid_from_mesh(&mesh) {
            measure(&g.web);
        }
    }
    assert!(
        t0.elapsed() < CASE_BUDGET,
        "OBJ case took {:?}",
        t0.elapsed()
    );
}

/// A web that was accepted measures to finite values or an error (never NaN as a pass).
fn measure(web: &lamella_core::Web) {
    let fams = lamella_core::Families::from_pairs(&[
        (lamella_core::Family::U, lamella_core::Role::A),
        (lamella_core::Family::V, lamella_core::Role::A),
        (lamella_core::Family::Anti, lamella_core::Role::G),
    ]);
    if let Ok(r) = residuals(web, &fams) {
        assert!(r.mean_edge_m.is_finite() && r.mean_edge_m > 0.0);
        for f in &r.residuals {
            assert!(f.stat.max.is_finite() && f.stat.rms.is_finite(), "{f:?}");
        }
    }
}

fn web_json(rows: usize, cols: usize, wobble: &[f64]) -> String {
    let mut v = Vec::new();
    for i in 0..rows {
        for j in 0..cols {
            let w = wobble[(i * cols + j) % wobble.len()];
            v.push(format!(
                "{{\"i\":{i},\"j\":{j},\"p\":[{},{},{}]}}",
                i as f64 + w,
                j as f64,
                0.1 * w
            ));
        }
    }
    format!(
        "{{\"format\":\"lamella-web\",\"version\":1,\"units\":\"m\",\"families\":\
         {{\"u\":\"A\",\"v\":\"A\",\"anti\":\"G\"}},\"grid\":{{\"rows\":{rows},\"cols\":{cols},\
         \"closure\":\"none\"}},\"crop\":{{\"planes\":[{{\"point\":[0,0,0],\"normal\":[0,0,1]}}],\
         \"polygon_xy\":[[0,0],[9,0],[9,9]]}},\"vertices\":[{}]}}",
        v.join(",")
    )
}

fn read_json(bytes: &[u8]) {
    let t0 = Instant::now();
    if let Ok(text) = std::str::from_utf8(bytes) {
        if let Ok(web) = from_json(text) {
            measure(&web);
        }
    }
    assert!(
        t0.elapsed() < CASE_BUDGET,
        "JSON case took {:?}",
        t0.elapsed()
    );
}

proptest! {
    #![proptest_config(config(2048))]

    #[test]
    fn obj_reader_never_panics(
        rows in 2usize..6,
        cols in 2usize..6,
        wobble in prop::collection::vec(-0.3..0.3f64, 1..8),
        damages in prop::collection::vec(damage(), 0..4),
        crlf in any::<bool>(),
        bom in any::<bool>(),
    ) {
        let mut text = obj_grid(rows, cols, &wobble);
        if crlf {
            text = text.replace('\n', "\r\n");
        }
        let mut bytes = text.into_bytes();
        if bom {
            bytes.splice(0..0, [0xef, 0xbb, 0xbf]);
        }
        for d in &damages {
            bytes = apply(bytes, d);
        }
        read_obj(&bytes);
    }

    #[test]
    fn web_json_reader_never_panics(
        rows in 2usize..6,
        cols in 2usize..6,
        wobble in prop::collection::vec(-0.3..0.3f64, 1..8),
        damages in prop::collection::vec(damage(), 0..4),
    ) {
        let mut bytes = web_json(rows, cols, &wobble).into_bytes();
        for d in &damages {
            bytes = apply(bytes, d);
        }
        read_json(&bytes);
    }
}

#[test]
fn the_regression_corpus_is_read_cleanly() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/fuzz");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("fuzz corpus") {
        let path = entry.expect("entry").path();
        let bytes = std::fs::read(&path).expect("read");
        match path.extension().and_then(|e| e.to_str()) {
            Some("obj") => read_obj(&bytes),
            Some("json") => read_json(&bytes),
            _ => continue,
        }
        n += 1;
    }
    assert!(n > 0, "no OBJ or JSON file in {}", dir.display());
}
