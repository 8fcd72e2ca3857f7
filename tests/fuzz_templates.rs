//! Property-driven fuzzing of the TOML readers (issue 13): scenario templates and edit files.
//! Templates start from the two built-in ones; a value is swapped for an extreme one, a line
//! repeated or dropped, a byte changed. Edit files are generated from their tables with any
//! numbers. A reader must never panic: it accepts (and then the generator and optimizer run
//! without panicking, and any error is a sentence) or refuses with a message.
//!
//! Reduced failures are kept as files in `tests/data/fuzz/` (replayed below) and proptest's
//! seeds in `fuzz_templates.regressions`. `PROPTEST_CASES` raises the case count.

use std::path::Path;
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};

use lamella_core::edit::EditSpec;
use lamella_core::optimize::{OptimizeOptions, optimize};
use lamella_fabrication::scenario::{BUILTIN, parse_template, web_from_template};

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

const EXTREME: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "1e-9",
    "4000000000",
    "-4000000000",
    "0.5",
    "\"x\"",
    "[]",
    "[1, 2, 3]",
    "{}",
    "1e6",
    "99999",
    "true",
];

/// Errors must be sentences, not solver or serde internals.
fn assert_sentence(message: &str) {
    assert!(!message.is_empty());
    for internal in ["NonPositivePivot", "{ index", "generator: normal equations"] {
        assert!(!message.contains(internal), "internal detail: {message}");
    }
}

/// Parses template text; an accepted template without a design edit also generates its web
/// (the edit's optimization is left to the build tests: it takes seconds).
fn read_template(text: &str) {
    let t0 = Instant::now();
    match parse_template(text, "fuzz") {
        Ok(t) if t.web.rotational().is_some_and(|r| r.edit.is_none()) => {
            if let Err(e) = web_from_template(&t) {
                assert_sentence(&e.to_string());
            }
        }
        Ok(_) => {}
        Err(e) => assert_sentence(&e.to_string()),
    }
    assert!(t0.elapsed() < Duration::from_secs(10), "{:?}", t0.elapsed());
}

/// `key = value` lines of `text` (byte offsets of the value).
fn value_spans(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut off = 0;
    for line in text.split_inclusive('\n') {
        if let Some(eq) = line.find(" = ") {
            if !line.trim_start().starts_with('#') {
                let end = line.trim_end().len();
                out.push((off + eq + 3, off + end));
            }
        }
        off += line.len();
    }
    out
}

#[derive(Debug, Clone)]
enum Damage {
    Value(f64, usize),
    Repeat(f64),
    Drop(f64),
    Byte(f64, u8),
}

fn damage() -> impl Strategy<Value = Damage> {
    prop_oneof![
        4 => (0.0..1.0f64, 0..EXTREME.len()).prop_map(|(a, k)| Damage::Value(a, k)),
        1 => (0.0..1.0f64).prop_map(Damage::Repeat),
        1 => (0.0..1.0f64).prop_map(Damage::Drop),
        1 => (0.0..1.0f64, any::<u8>()).prop_map(|(a, b)| Damage::Byte(a, b)),
    ]
}

fn apply(text: String, d: &Damage) -> String {
    let pick = |a: f64, n: usize| ((a * n as f64) as usize).min(n.saturating_sub(1));
    if text.is_empty() {
        return text;
    }
    match *d {
        Damage::Value(a, k) => {
            let spans = value_spans(&text);
            let Some(&(s, e)) = spans.get(pick(a, spans.len())) else {
                return text;
            };
            format!("{}{}{}", &text[..s], EXTREME[k], &text[e..])
        }
        Damage::Repeat(a) | Damage::Drop(a) => {
            let mut lines: Vec<&str> = text.lines().collect();
            let p = pick(a, lines.len());
            if matches!(d, Damage::Repeat(_)) {
                lines.insert(p, lines[p]);
            } else {
                lines.remove(p);
            }
            lines.join("\n")
        }
        Damage::Byte(a, b) => {
            let mut bytes = text.into_bytes();
            let p = pick(a, bytes.len());
            bytes[p] = b;
            String::from_utf8_lossy(&bytes).into_owned()
        }
    }
}

/// A small AAG web (the roof's), built once, to resolve edits against.
fn roof_web() -> &'static lamella_core::Web {
    static WEB: std::sync::OnceLock<lamella_core::Web> = std::sync::OnceLock::new();
    WEB.get_or_init(|| {
        let t = lamella_fabrication::scenario::load_template("bamboo-roof").expect("roof");
        web_from_template(&t).expect("roof web").web
    })
}

/// Parses an edit file, resolves it on the roof web and runs a short optimization.
fn read_edit(text: &str) {
    let t0 = Instant::now();
    let spec = match EditSpec::from_toml(text, "fuzz") {
        Ok(s) => s,
        Err(e) => return assert_sentence(&e.to_string()),
    };
    let edits = match spec.resolve(roof_web(), Path::new(".")) {
        Ok(e) => e,
        Err(e) => return assert_sentence(&e.to_string()),
    };
    let mut opts = OptimizeOptions::default();
    opts.max_iterations = 4;
    if let Err(e) = optimize(roof_web(), &edits, &opts) {
        assert_sentence(&e.to_string());
    }
    assert!(t0.elapsed() < Duration::from_secs(10), "{:?}", t0.elapsed());
}

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        (-10.0..10.0f64).prop_map(|x| format!("{x:?}")),
        (0..EXTREME.len()).prop_map(|k| EXTREME[k].to_string()),
    ]
}

fn triple() -> impl Strategy<Value = String> {
    prop::collection::vec(number(), 0..5).prop_map(|v| format!("[{}]", v.join(", ")))
}

fn node() -> impl Strategy<Value = String> {
    prop_oneof![
        (0usize..14, 0usize..14).prop_map(|(i, j)| format!("\"N{i:03}-{j:03}\"")),
        Just("\"X\"".to_string()),
        Just("\"N-1-2\"".to_string()),
    ]
}

/// One table of an edit file.
fn edit_table() -> impl Strategy<Value = String> {
    prop_oneof![
        (node(), triple(), number()).prop_map(|(n, o, w)| {
            format!("[[handle]]\nnode = {n}\noffset_m = {o}\nweight = {w}\n")
        }),
        (triple(), triple(), number()).prop_map(|(p, t, w)| {
            format!("[[handle]]\nnear_m = {p}\ntarget_m = {t}\nweight = {w}\n")
        }),
        (triple(), any::<bool>()).prop_map(|(n, outer)| {
            let select = if outer { "outermost" } else { "on_plane" };
            format!("[[plane]]\nnormal = {n}\nselect = \"{select}\"\n")
        }),
        (triple(), triple(), node()).prop_map(|(p, n, k)| {
            format!("[[plane]]\npoint_m = {p}\nnormal = {n}\nnodes = [{k}]\n")
        }),
        (node(), triple(), triple(), number()).prop_map(|(n, a, b, w)| {
            format!("[[curve]]\nnodes = [{n}]\npoints_m = [{a}, {b}]\nweight = {w}\n")
        }),
        (node(), number()).prop_map(|(n, w)| {
            format!("[[keep_length]]\nfamily = \"u\"\nnode = {n}\nweight = {w}\n")
        }),
        (number(), number())
            .prop_map(|(d, w)| format!("[node_angle]\ndegrees = {d}\nweight = {w}\n")),
    ]
}

proptest! {
    #![proptest_config(config(512))]

    #[test]
    fn template_reader_never_panics(
        which in 0..BUILTIN.len(),
        damages in prop::collection::vec(damage(), 1..4),
    ) {
        let mut text = BUILTIN[which].1.to_string();
        for d in &damages {
            text = apply(text, d);
        }
        read_template(&text);
    }

    #[test]
    fn edit_reader_never_panics(
        tables in prop::collection::vec(edit_table(), 0..4),
        damages in prop::collection::vec(damage(), 0..2),
    ) {
        let mut text = tables.concat();
        for d in &damages {
            text = apply(text, d);
        }
        read_edit(&text);
    }
}

#[test]
fn the_regression_corpus_is_read_cleanly() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("fuzz corpus") {
        let path = entry.expect("entry").path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let text = String::from_utf8_lossy(&std::fs::read(&path).expect("read")).into_owned();
        if name.ends_with(".template.toml") {
            read_template(&text);
        } else if name.ends_with(".edit.toml") {
            read_edit(&text);
        } else {
            continue;
        }
        n += 1;
    }
    assert!(n > 0, "no template or edit file in {}", dir.display());
}
