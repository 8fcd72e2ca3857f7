//! The book's summary page as lines of text: what was built, the hardware, the node joint,
//! then the notes and warnings.

use lamella_fabrication::fabricate::{Fabrication, JointReport};
use lamella_fabrication::nest::Sheet;
use lamella_fabrication::pipeline::StripSet;
use lamella_fabrication::report::{Findings, book_lines};
use lamella_fabrication::template::Template;

use crate::fmt_fixed;

/// Warnings other than the strips' listed on the summary page (all of them go to
/// `warnings.txt`; the strips' are grouped by kind).
pub const BOOK_WARNINGS: usize = 40;

/// The summary lines; `nesting` is the sheets' utilization and how near their count comes
/// to its lower bound (both as shares).
pub fn summary_lines(
    t: &Template,
    set: &StripSet,
    fab: &Fabrication,
    sheets: &[Sheet],
    f: &Findings,
    nesting: (f64, f64),
) -> Vec<String> {
    let (utilization, lower_bound_ratio) = nesting;
    let parts: u32 = fab.parts.iter().map(|p| p.quantity).sum();
    vec![
        format!("Scenario: {} ({})", t.scenario.title, t.scenario.name),
        format!(
            "Construction system: {} ({})",
            t.system.title, t.system.name
        ),
        format!("Web: {}", web_line(t, set)),
        format!("Strips: {}, slats: {}", set.strips.len(), set.slats.len()),
        format!(
            "Nodes: {}, mid-grid connections: {}",
            fab.node_count, fab.mid_count
        ),
        format!("Parts: {} types, {} pieces", fab.parts.len(), parts),
        format!(
            "Sheets: {}, utilization {} % (sheet-count lower bound reached to {} %)",
            sheets.len(),
            fmt_fixed(100.0 * utilization, 1),
            fmt_fixed(100.0 * lower_bound_ratio, 1)
        ),
        format!(
            "Worst strip boundary deviation: {} mm",
            fmt_fixed(f.worst_boundary_mm, 4)
        ),
        format!("Warnings: {}", f.warnings.len()),
        String::new(),
        "Hardware:".into(),
    ]
    .into_iter()
    .chain(fab.hardware.iter().map(|h| {
        format!(
            "  {} x {}  (+{} spare)  {}",
            h.count, h.item, h.spare, h.designation
        )
    }))
    .chain(fab.joint.iter().flat_map(joint_summary))
    .chain(fab.single.iter().flat_map(|r| r.summary_lines()))
    .chain(std::iter::once(String::new()))
    .chain(book_lines(
        &f.notes,
        &f.warnings[..f.others],
        &f.strips,
        BOOK_WARNINGS,
    ))
    .collect::<Vec<_>>()
}

/// The summary's description of the web: where it came from and its size.
fn web_line(t: &Template, set: &StripSet) -> String {
    let n = set.web.vertex_count();
    match t.web.file() {
        Some(f) => format!(
            "{} from {} ({n} vertices in the strip web{})",
            set.web
                .web_type()
                .map_or("untyped", lamella_core::WebType::name),
            f.file,
            if set.web.refinement().is_some() {
                ", refined 2 × 2"
            } else {
                ""
            }
        ),
        None => format!("{n} vertices"),
    }
}

/// The node joint's summary lines for the book: what it is made of, how the beams meet it.
fn joint_summary(j: &JointReport) -> Vec<String> {
    let (l, f) = (&j.layout, &j.fit);
    let mm = |v: f64| fmt_fixed(v, 2);
    vec![
        String::new(),
        "Node joint (the same at every node; for the engineer's review):".into(),
        format!(
            "  3 ears {} x {} mm on the node bolt; webs {} mm thick from {} to {} mm off the \
             axis; packers {} mm",
            mm(l.ear_length_mm),
            mm(l.ear_width_mm),
            mm(l.web_thickness_mm),
            mm(l.web_inner_mm),
            mm(l.web_reach_mm),
            mm(l.packer_mm)
        ),
        format!(
            "  joint holes {} mm from the node, {} mm above and below mid-depth; smallest \
             intersection angle {} deg",
            mm(l.hole_from_axis_mm),
            mm(l.hole_offset_mm),
            fmt_fixed(l.smallest_angle_deg, 1)
        ),
        format!(
            "  {} beam holes placed on their web holes' axes (within {} mm), moved up to {} mm \
             from nominal ({})",
            f.holes_placed,
            fmt_fixed(f.max_misfit_mm, 4),
            mm(f.max_hole_move_mm),
            f.worst_hole_move
        ),
        format!(
            "  beam strips sprung into line up to {} mm at their joint holes ({})",
            mm(f.max_side_shift_mm),
            f.worst_side_shift
        ),
    ]
}
