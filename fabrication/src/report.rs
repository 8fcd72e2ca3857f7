//! Sorting what a build has to say for its readers: a warning is something to act on, a note
//! is what the construction system does by design. A standing (A) slat is meant to twist
//! along its asymptotic curve, so its twisted strip model is a note with its figures; a lying
//! (G) slat that twists, a ruling that is ill-defined, a cut that misses its plane are
//! warnings. The book shows warnings grouped by kind with counts and the worst case;
//! `warnings.txt` and `notes.txt` keep every line.

use std::collections::BTreeMap;

use lamella_core::Role;
use lamella_core::strips::WarningKind;

use crate::pipeline::StripSet;

/// The strips' messages sorted into warnings and notes, and the book's grouped lines.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StripMessages {
    /// One line per strip warning to act on (`strip <id>: <message>`).
    pub warnings: Vec<String>,
    /// One line per strip whose message is the system's design (twisted A slats).
    pub designed: Vec<String>,
    /// The note summing up `designed`, if any.
    pub note: Option<String>,
    /// The book's lines for `warnings`: one per kind and family role, with the count of strips
    /// and the worst case.
    pub grouped: Vec<String>,
}

/// The strips with warnings of one kind and role: their IDs, the worst value and where.
struct Group<'a> {
    strips: Vec<&'a str>,
    worst: f64,
    at: &'a str,
    kind: WarningKind,
}

/// Whether `a` exceeds `b` by more than rounding: symmetric strips (the edge lamellas of a
/// symmetric roof) reach the same worst value, and the first of them is named, whatever
/// the last digits say.
fn clearly_above(a: f64, b: f64) -> bool {
    a > b + 1e-6 * a.abs().max(b.abs())
}

/// Sorts the strip warnings of `set`.
pub fn strip_messages(set: &StripSet) -> StripMessages {
    let mut out = StripMessages::default();
    let mut groups: BTreeMap<(&str, &str), Group> = BTreeMap::new();
    let mut twist_worst: (f64, &str) = (0.0, "");
    let mut twisted: Vec<&str> = Vec::new();
    let a_strips = set.strips.iter().filter(|s| s.line.role == Role::A).count();
    for s in &set.strips {
        for w in &s.warnings {
            let line = format!("strip {}: {}", s.id, w.message);
            if s.line.role == Role::A && w.kind == WarningKind::Warping {
                out.designed.push(line);
                if !twisted.contains(&s.id.as_str()) {
                    twisted.push(&s.id);
                }
                if clearly_above(w.worst, twist_worst.0) {
                    twist_worst = (w.worst, &s.id);
                }
                continue;
            }
            out.warnings.push(line);
            let role = if s.line.role == Role::A { "A" } else { "G" };
            // The smallest curvature is the worst of the flat ones, the largest value else.
            let higher_is_worse = w.kind != WarningKind::Flat;
            let g = groups.entry((w.kind.name(), role)).or_insert(Group {
                strips: Vec::new(),
                worst: w.worst,
                at: &s.id,
                kind: w.kind,
            });
            if !g.strips.contains(&s.id.as_str()) {
                g.strips.push(&s.id);
            }
            let worse = if higher_is_worse {
                clearly_above(w.worst, g.worst)
            } else {
                clearly_above(g.worst, w.worst)
            };
            if worse {
                g.worst = w.worst;
                g.at = &s.id;
            }
        }
    }
    if !twisted.is_empty() {
        out.note = Some(format!(
            "the standing A slats twist along their asymptotic curves, as the system intends: \
             {} of {a_strips} A strips are modelled as twisted slats (rulings up to {:.0}° from \
             the binormal, on {}); their stresses are in schedules/slat_stresses.csv and each \
             strip's figures in notes.txt",
            twisted.len(),
            twist_worst.0,
            twist_worst.1
        ));
    }
    for ((_, role), g) in groups {
        let (worst, at) = (g.worst, g.at);
        let what = match g.kind {
            WarningKind::Warping => format!("twist: rulings up to {worst:.1}° from the binormal"),
            WarningKind::Flat => format!("ill-defined rulings: curvature down to {worst:.4} 1/m"),
            WarningKind::NearAsymptotic => format!("near an asymptotic direction: {worst:.1}°"),
            WarningKind::Tolerance => format!("boundary off its tolerance: {worst:.4} m"),
            WarningKind::InPlane => format!(
                "bowed in the slat's plane between nodes: up to {:.1} mm",
                worst * 1e3
            ),
            WarningKind::Between => format!(
                "off the web's in-between points: up to {:.2} mm",
                worst * 1e3
            ),
        };
        out.grouped.push(format!(
            "{} {role} strip(s), {what} (on {at}; each in warnings.txt)",
            g.strips.len()
        ));
    }
    out
}

/// The book's summary lines after the hardware: every note, then the warnings other than the
/// strips' (at most `max` of them, the rest counted), then the strips' grouped by kind.
pub fn book_lines(
    notes: &[String],
    others: &[String],
    strips: &StripMessages,
    max: usize,
) -> Vec<String> {
    let mut out: Vec<String> = notes.iter().map(|n| format!("Note: {n}")).collect();
    out.extend(others.iter().take(max).map(|w| format!("! {w}")));
    if others.len() > max {
        out.push(format!(
            "... and {} more: all in warnings.txt",
            others.len() - max
        ));
    }
    out.extend(strips.grouped.iter().map(|g| format!("! {g}")));
    out
}

/// `notes.txt`: the notes, then each strip's figures behind the design note, one per line.
pub fn notes_text(notes: &[String], strips: &StripMessages) -> String {
    let mut text: String = notes
        .iter()
        .chain(&strips.designed)
        .map(|n| format!("{n}\n"))
        .collect();
    if text.is_empty() {
        text.push_str("(no notes)\n");
    }
    text
}

/// Everything a build has to say, gathered once for every output that says it: the summary
/// page, `warnings.txt`, `notes.txt` and the manifest's counts.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Findings {
    /// Every warning: the fabrication's, the slat stresses', then the strips'.
    pub warnings: Vec<String>,
    /// How many of `warnings` come before the strips' (those are grouped by kind).
    pub others: usize,
    /// The system's notes (for `notes.txt`): the fabrication's and the strips' design note.
    pub system_notes: Vec<String>,
    /// How the web was read, then the system's notes (for the book).
    pub notes: Vec<String>,
    /// The strips' messages sorted.
    pub strips: StripMessages,
    /// Largest deviation of a strip boundary from its exact curve (mm).
    pub worst_boundary_mm: f64,
}

/// Gathers the findings of a build: `stress_warnings` are the slat stresses' warnings.
pub fn findings(
    set: &StripSet,
    fabrication_warnings: &[String],
    fabrication_notes: &[String],
    stress_warnings: Vec<String>,
) -> Findings {
    let mut warnings = fabrication_warnings.to_vec();
    warnings.extend(stress_warnings);
    let others = warnings.len();
    let strips = strip_messages(set);
    warnings.extend(strips.warnings.iter().cloned());
    // The system's notes go to notes.txt; how the web was read (naming its file) only to the
    // book, so that the same web in other units gives the same files.
    let system_notes: Vec<String> = (fabrication_notes.iter().cloned())
        .chain(strips.note.clone())
        .collect();
    let notes = (set.web_notes.iter().chain(&system_notes).cloned()).collect();
    let worst_boundary_mm = set
        .strips
        .iter()
        .flat_map(|s| s.boundaries.iter().map(|b| b.max_deviation_m * 1e3))
        .fold(0.0, f64::max);
    Findings {
        warnings,
        others,
        system_notes,
        notes,
        strips,
        worst_boundary_mm,
    }
}
