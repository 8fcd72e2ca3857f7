//! Validation of the descriptive values of a template: the title-block fields, the names of
//! the fillers' fixings and of the glass order, and the engineering specification.

use super::validate::{issue, range};
use super::{MaterialKind, Panels, ScenarioInfo, Template, TemplateIssue};
use crate::fixings::Fixings;

/// `scenario.revision`, `status` (printable, 1–40 characters) and `date` (a calendar date).
pub(super) fn scenario(s: &ScenarioInfo) -> Result<(), TemplateIssue> {
    let printable = |v: &str| {
        !v.is_empty() && v.len() <= 40 && v.chars().all(|c| c == ' ' || c.is_ascii_graphic())
    };
    if !printable(&s.revision) {
        return Err(issue(
            "scenario.revision",
            "must be 1 to 40 printable ASCII characters".into(),
        ));
    }
    if !printable(&s.status) {
        return Err(issue(
            "scenario.status",
            "must be 1 to 40 printable ASCII characters".into(),
        ));
    }
    if let Some(d) = &s.date {
        if !is_iso_date(d) {
            return Err(issue(
                "scenario.date",
                format!("`{d}` is not a date written YYYY-MM-DD"),
            ));
        }
    }
    Ok(())
}

/// `hardware.fixings`: product names, screw length, screws per filler, glue per m².
pub(super) fn fixings(fx: &Fixings) -> Result<(), TemplateIssue> {
    let key = |f: &str| format!("hardware.fixings.{f}");
    for (k, v) in [
        ("screw", &fx.screw),
        ("splice_screw", &fx.splice_screw),
        ("glue", &fx.glue),
    ] {
        if v.trim().is_empty() || v.len() > 120 {
            return Err(issue(
                &key(k),
                "must name the product in 1 to 120 characters".into(),
            ));
        }
    }
    for (k, l) in [
        ("screw_length_mm", fx.screw_length_mm),
        ("splice_screw_length_mm", fx.splice_screw_length_mm),
    ] {
        range(&key(k), l, 5.0, 500.0, " mm")?;
    }
    for (k, n) in [
        ("screws_per_block", fx.screws_per_block),
        ("screws_per_splice_plate", fx.screws_per_splice_plate),
    ] {
        if !(1..=64).contains(&n) {
            return Err(issue(&key(k), format!("{n} must lie within 1–64")));
        }
    }
    range(
        &key("glue_g_per_m2"),
        fx.glue_g_per_m2,
        0.0,
        2000.0,
        " g/m²",
    )?;
    Ok(())
}

/// The glass order's words: heat treatment, interlayer, edge work (1–120 characters); the
/// glazing's gasket and setting block, 1–8 setting blocks a panel.
pub(super) fn panel_words(p: &Panels) -> Result<(), TemplateIssue> {
    if let Some(g) = &p.glazing {
        for (key, v) in [
            ("panels.glazing.gasket", &g.gasket),
            ("panels.glazing.setting_block", &g.setting_block),
        ] {
            if v.trim().is_empty() || v.len() > 120 {
                return Err(issue(
                    key,
                    "must name the product in 1 to 120 characters".into(),
                ));
            }
        }
        if !(0.0..=30.0).contains(&g.gasket_thickness_mm) {
            return Err(issue(
                "panels.glazing.gasket_thickness_mm",
                format!("{} mm must lie within 0–30 mm", g.gasket_thickness_mm),
            ));
        }
        if !(1..=8).contains(&g.setting_blocks_per_panel) {
            return Err(issue(
                "panels.glazing.setting_blocks_per_panel",
                format!("{} must lie within 1–8", g.setting_blocks_per_panel),
            ));
        }
        if let Some(c) = &g.carriers {
            carriers(c, g.setting_blocks_per_panel)?;
        }
    }
    let words = [
        ("panels.heat_treatment", Some(&p.heat_treatment)),
        ("panels.interlayer", p.interlayer.as_ref()),
        ("panels.edge_work", Some(&p.edge_work)),
    ];
    for (key, v) in words {
        if v.is_some_and(|v| v.trim().is_empty() || v.len() > 120) {
            return Err(issue(key, "must say it in 1 to 120 characters".into()));
        }
    }
    Ok(())
}

/// Whether `d` is a calendar date `YYYY-MM-DD` (Gregorian, years 1900–2999).
fn is_iso_date(d: &str) -> bool {
    let b = d.as_bytes();
    if b.len() != 10 || b[4] != b'-' || b[7] != b'-' {
        return false;
    }
    let num = |r: std::ops::Range<usize>| d.get(r).and_then(|x| x.parse::<u32>().ok());
    let (Some(y), Some(m), Some(day)) = (num(0..4), num(5..7), num(8..10)) else {
        return false;
    };
    if !d
        .chars()
        .enumerate()
        .all(|(i, c)| i == 4 || i == 7 || c.is_ascii_digit())
    {
        return false;
    }
    let leap = y % 4 == 0 && (y % 100 != 0 || y % 400 == 0);
    let days = match m {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        2 => 28,
        _ => return false,
    };
    (1900..3000).contains(&y) && (1..=days).contains(&day)
}

/// The name a material kind's entries go under in `specification`.
fn subject_of(kind: MaterialKind) -> &'static str {
    match kind {
        MaterialKind::LaminatedBamboo => "bamboo",
        MaterialKind::Timber => "timber",
        MaterialKind::Steel => "steel",
        MaterialKind::Aluminium => "aluminium",
        MaterialKind::Glass => "glass",
    }
}

/// The specification items a template must state, from what it builds: `(subject, item,
/// why)`. Every system is bolted; each material its parts are made of needs its grade or
/// product; steel its execution class and coating, welded steel (joints, saddles) its weld
/// quality; glass panels their product standard.
pub fn required_specification(t: &Template) -> Vec<(&'static str, &'static str, &'static str)> {
    let mut used: Vec<&str> = t.sections.values().map(|s| s.material.as_str()).collect();
    used.extend(t.panels.iter().map(|p| p.material.as_str()));
    used.extend(t.joint.iter().map(|j| j.material.as_str()));
    used.extend(t.saddle.iter().map(|s| s.material.as_str()));
    let mut kinds: Vec<MaterialKind> = used
        .iter()
        .filter_map(|m| t.materials.get(*m).map(|m| m.kind))
        .collect();
    kinds.sort_by_key(|k| subject_of(*k));
    kinds.dedup();
    let mut out = vec![
        ("bolts", "assembly", "every joint of the system is bolted"),
        ("bolts", "tightening", "every joint of the system is bolted"),
    ];
    for kind in kinds {
        let why = "parts of the system are made of it";
        let items: &[&str] = match kind {
            MaterialKind::Steel => &["grade", "execution_class", "corrosion_protection"],
            MaterialKind::Aluminium => &["alloy", "finish"],
            MaterialKind::Glass => &["product"],
            MaterialKind::LaminatedBamboo | MaterialKind::Timber => {
                &["product", "moisture_content"]
            }
        };
        out.extend(items.iter().map(|i| (subject_of(kind), *i, why)));
    }
    if t.joint.is_some() || t.saddle.is_some() {
        out.push(("steel", "welding", "the system's joints are welded"));
    }
    out
}

/// `specification`: every entry one line of text, and every item the template's parts need.
pub(super) fn specification(t: &Template) -> Result<(), TemplateIssue> {
    for (subject, items) in &t.specification {
        for (item, text) in items {
            if text.trim().is_empty() || text.len() > 300 || text.chars().any(char::is_control) {
                return Err(issue(
                    &format!("specification.{subject}.{item}"),
                    "must be 1 to 300 characters of text on one line".into(),
                ));
            }
        }
    }
    for (subject, item, why) in required_specification(t) {
        let given = t
            .specification
            .get(subject)
            .is_some_and(|items| items.contains_key(item));
        if !given {
            return Err(issue(
                &format!("specification.{subject}.{item}"),
                format!("is missing: {why}, and the shop needs it stated"),
            ));
        }
    }
    Ok(())
}

/// `[panels.glazing.carriers]`: named parts, sizes in range, and three blocks a panel (the
/// carriers' statics seat each panel on exactly three).
fn carriers(
    c: &crate::panels::seats::CarrierSpec,
    blocks_per_panel: u32,
) -> Result<(), TemplateIssue> {
    let key = |k: &str| format!("panels.glazing.carriers.{k}");
    for (k, v) in [("carrier", &c.carrier), ("screw", &c.screw)] {
        if v.trim().is_empty() || v.len() > 160 {
            return Err(issue(
                &key(k),
                "must name the product in 1 to 160 characters".into(),
            ));
        }
    }
    if !(1..=6).contains(&c.screws_per_carrier) {
        return Err(issue(
            &key("screws_per_carrier"),
            format!("{} must lie within 1–6", c.screws_per_carrier),
        ));
    }
    for (k, v, lo, hi) in [
        ("block_length_mm", c.block_length_mm, 10.0, 200.0),
        ("block_from_corner_mm", c.block_from_corner_mm, 0.0, 500.0),
        (
            "max_block_pressure_mpa",
            c.max_block_pressure_mpa,
            0.1,
            20.0,
        ),
    ] {
        if !(lo..=hi).contains(&v) {
            return Err(issue(&key(k), format!("{v} must lie within {lo}–{hi}")));
        }
    }
    if blocks_per_panel != crate::panels::seats::BLOCKS_PER_PANEL {
        return Err(issue(
            "panels.glazing.setting_blocks_per_panel",
            format!(
                "{blocks_per_panel}: on carriers a panel stands on {} blocks",
                crate::panels::seats::BLOCKS_PER_PANEL
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::is_iso_date;

    #[test]
    fn dates_are_calendar_dates() {
        for ok in ["2026-12-23", "2024-02-29", "2000-02-29", "1999-12-31"] {
            assert!(is_iso_date(ok), "{ok}");
        }
        for bad in [
            "2026-13-01",
            "2025-02-29",
            "1900-02-29",
            "2026-04-31",
            "26-12-23",
            "2026/12/23",
            "2026-1-023",
            "2026-12-2x",
            "",
            "+026-12-23",
        ] {
            assert!(!is_iso_date(bad), "{bad}");
        }
    }

    /// A template whose date, revision, fixings or glass words cannot go on a drawing or an
    /// order is refused naming the key.
    #[test]
    fn a_bad_title_or_order_value_names_its_key() {
        let (roof, _) = crate::scenario::template_text("bamboo-roof").expect("roof");
        let (facade, _) = crate::scenario::template_text("steel-glass-facade").expect("facade");
        for (text, from, to, key) in [
            (
                &roof,
                "date = \"2026-12-23\"",
                "date = \"2026-02-30\"",
                "scenario.date",
            ),
            (
                &roof,
                "revision = \"A\"",
                "revision = \"\"",
                "scenario.revision",
            ),
            (
                &roof,
                "screw_length_mm = 20.0",
                "screw_length_mm = 900.0",
                "hardware.fixings.screw_length_mm",
            ),
            (
                &roof,
                "screws_per_block = 4",
                "screws_per_block = 0",
                "hardware.fixings.screws_per_block",
            ),
            (
                &facade,
                "edge_work = \"ground arrissed edges\"",
                "edge_work = \" \"",
                "panels.edge_work",
            ),
        ] {
            let bad = text.replace(from, to);
            assert_ne!(&bad, text, "the template has `{from}`");
            let e = crate::scenario::parse_template(&bad, "t.toml").expect_err("refused");
            let crate::FabricationError::In { source, .. } = &e else {
                panic!("{e:?}");
            };
            assert!(
                matches!(source.as_ref(), crate::FabricationError::Key { key: k, .. } if k == key),
                "{key}: {e}"
            );
        }
    }
}
