//! Issue 16 item 8 (in part): the engineering specification. Every built-in system states
//! what its parts need (grades, execution class, coating, welding, bolts, products), a
//! template that leaves one out is refused naming the key, a project writes its own entries
//! over its system's, and the package carries them as a schedule and a book page.

mod common;

use common::*;
use lamella_fabrication::scenario::{BUILTIN, SCENARIO_FILES, load_template, parse_template};

/// The items each system must state, written out here from what each one builds (not from
/// the validation's own list).
const NEEDED: [(&str, &[&str]); 3] = [
    (
        "bamboo-double-lamella",
        &[
            "bamboo.product",
            "bamboo.moisture_content",
            "bolts.assembly",
            "bolts.tightening",
        ],
    ),
    (
        "steel-glass-beams",
        &[
            "steel.grade",
            "steel.execution_class",
            "steel.corrosion_protection",
            "steel.welding",
            "bolts.assembly",
            "bolts.tightening",
            "aluminium.alloy",
            "aluminium.finish",
            "glass.product",
        ],
    ),
    (
        "single-lamella",
        &[
            "bamboo.product",
            "bamboo.moisture_content",
            "steel.grade",
            "steel.execution_class",
            "steel.corrosion_protection",
            "steel.welding",
            "bolts.assembly",
            "bolts.tightening",
        ],
    ),
];

/// The roof's project file with its construction system swapped for `system`.
fn roof_project(system: &str) -> String {
    SCENARIO_FILES[0].1.replace(
        "name = \"bamboo-double-lamella\"",
        &format!("name = \"{system}\""),
    )
}

#[test]
fn every_built_in_system_states_what_its_parts_need() {
    let mut judged = 0;
    for (system, items) in NEEDED {
        let t = parse_template(&roof_project(system), system).expect("template");
        assert_eq!(t.system.name, system);
        for key in items {
            let (subject, item) = key.split_once('.').expect("subject.item");
            let text = t
                .specification
                .get(subject)
                .and_then(|m| m.get(item))
                .unwrap_or_else(|| panic!("{system}: `specification.{key}` missing"));
            assert!(text.len() >= 10, "{system}: {key} = {text:?}");
            judged += 1;
        }
    }
    assert_eq!(judged, 4 + 9 + 8);
}

#[test]
fn a_template_that_leaves_an_item_out_is_refused_naming_its_key() {
    let facade = &BUILTIN
        .iter()
        .find(|(n, _)| *n == "steel-glass-facade")
        .expect("facade")
        .1;
    let mut refused = 0;
    for (line, key) in [
        (
            "execution_class = \"EXC2 to EN 1090-2\"\n",
            "specification.steel.execution_class",
        ),
        ("alloy = \"EN AW-6060 T66", "specification.aluminium.alloy"),
        (
            "tightening = \"Snug-tight to EN 1090-2",
            "specification.bolts.tightening",
        ),
    ] {
        let at = facade
            .find(line)
            .unwrap_or_else(|| panic!("`{line}` not in the facade"));
        let end = at + facade[at..].find('\n').expect("line end") + 1;
        let text = format!("{}{}", &facade[..at], &facade[end..]);
        let dir = tempfile::tempdir().expect("tmp");
        let file = dir.path().join("facade.toml");
        std::fs::write(&file, text).expect("write");
        let out = dir.path().join("o");
        let o = lamella(&[
            "build",
            file.to_str().expect("utf8"),
            "-o",
            out.to_str().expect("utf8"),
        ]);
        assert_eq!(code(&o), 2, "{}", stderr(&o));
        assert!(stderr(&o).contains(key), "`{key}` not in: {}", stderr(&o));
        assert!(!out.exists(), "nothing written");
        refused += 1;
    }
    assert_eq!(refused, 3);
    // Text that would break a CSV row or a book line.
    let text = facade.replacen(
        "execution_class = \"EXC2 to EN 1090-2\"",
        "execution_class = \"EXC2\\nEXC3\"",
        1,
    );
    let err = parse_template(&text, "facade").expect_err("refused");
    assert!(
        err.to_string()
            .contains("specification.steel.execution_class"),
        "{err}"
    );
}

#[test]
fn a_project_writes_its_own_entries_over_its_systems() {
    let text = format!(
        "{}\n[specification.bolts]\ntightening = \"Hand-tight, then a quarter turn\"\n\n\
         [specification.general]\ntolerances = \"EN 1090-2 class 1\"\n",
        roof_project("bamboo-double-lamella")
    );
    let t = parse_template(&text, "project").expect("template");
    let bolts = &t.specification["bolts"];
    assert_eq!(bolts["tightening"], "Hand-tight, then a quarter turn");
    assert!(
        bolts["assembly"].contains("ISO 4014"),
        "the system's entry stays"
    );
    assert_eq!(
        t.specification["general"]["tolerances"],
        "EN 1090-2 class 1"
    );
}

#[test]
#[ignore = "needs pdftotext (poppler-utils), which scripts/test.sh installs"]
fn the_package_carries_the_specification_as_a_schedule_and_a_book_page() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("o");
    outputs::build_with("steel-glass-facade", &out, &["--only", "csv,pdf"]);
    let t = load_template("steel-glass-facade").expect("template");
    let mut seen = 0;
    for r in outputs::csv(&out, "specification.csv") {
        assert_eq!(
            t.specification[&r["subject"]][&r["item"]], r["text"],
            "{r:?}"
        );
        seen += 1;
    }
    let items: usize = t.specification.values().map(|m| m.len()).sum();
    assert_eq!(seen, items, "every item one row");
    let pages = outputs::pdf_pages(&out.join("book.pdf"), false);
    let page = pages
        .iter()
        .find(|p| p.trim_start().starts_with("Specification"))
        .expect("a Specification page");
    let flat = page.split_whitespace().collect::<Vec<_>>().join(" ");
    for text in t.specification.values().flat_map(|m| m.values()) {
        let want = text.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(flat.contains(&want), "`{want}` not on the page");
    }
}
