//! The `[lamellas]` part of [`Template::validate`]: sections, levels, twin gaps, spacers,
//! blocks and the G profiles' sleeves and splices.

use super::TemplateIssue;
use super::validate::{issue, known, positive, range};
use super::{Level, Template};
use crate::pipeline::EDGE_PLANES;

impl Template {
    pub(super) fn validate_lamellas(&self) -> Result<(), TemplateIssue> {
        let section = |key: &str, name: &str| known(key, name, "section", &self.sections);
        let a = &self.lamellas.a;
        section("lamellas.a.section", &a.section)?;
        use Level::{Bottom, Centred, Top};
        if !matches!(a.levels, [Bottom, Top] | [Top, Bottom] | [Centred, Centred]) {
            return Err(issue(
                "lamellas.a.levels",
                format!(
                    "[{}] is not a layout: two levels are [\"bottom\", \"top\"] (or the \
                     reverse), one level is [\"centred\", \"centred\"]",
                    a.levels
                        .iter()
                        .map(|l| match l {
                            Bottom => "\"bottom\"",
                            Top => "\"top\"",
                            Centred => "\"centred\"",
                        })
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
        range("lamellas.a.twin_gap_mm", a.twin_gap_mm, 0.0, 500.0, " mm")?;
        if a.double {
            positive("lamellas.a.twin_gap_mm", a.twin_gap_mm, 500.0, " mm")?;
        }
        range(
            "lamellas.a.block_length_mm",
            a.block_length_mm,
            0.0,
            5000.0,
            " mm",
        )?;
        if a.double && !a.segment_at_nodes && a.block_section.is_some() {
            // The bolts run between the twins, between two blocks.
            let h = &self.hardware;
            let bolt_d = h
                .mid_bolt
                .iter()
                .chain([&h.node_bolt])
                .map(|b| b.diameter_mm())
                .fold(0.0, f64::max);
            let (need, fit) = match a.bolt_fit {
                super::BoltFit::Clearance => (
                    h.hole_diameter_mm,
                    "the bolts' clearance (`hardware.hole_diameter_mm`)",
                ),
                super::BoltFit::Tight => (bolt_d, "the bolt diameter (`bolt_fit = \"tight\"`)"),
            };
            if a.twin_gap_mm < need - 1e-9 {
                return Err(issue(
                    "lamellas.a.twin_gap_mm",
                    format!(
                        "{} mm between the twin slats is less than {fit}, {need} mm: the bolts \
                         run through that gap",
                        a.twin_gap_mm
                    ),
                ));
            }
        }
        range(
            "lamellas.a.block_clearance_mm",
            a.block_clearance_mm,
            0.0,
            50.0,
            " mm",
        )?;
        if let Some(b) = &a.block_section {
            section("lamellas.a.block_section", b)?;
            positive(
                "lamellas.a.block_length_mm",
                a.block_length_mm,
                5000.0,
                " mm",
            )?;
        }
        if let Some(s) = &a.level_spacer_section {
            section("lamellas.a.level_spacer_section", s)?;
        }
        let interval = a.spacer_interval_mm;
        let min = (4.0 * self.hardware.hole_diameter_mm).max(100.0);
        if interval != 0.0 && !(interval >= min && interval <= 10_000.0) {
            return Err(issue(
                "lamellas.a.spacer_interval_mm",
                format!(
                    "{interval} must be 0 (spacers at the joints only) or {min}–10000 mm \
                     (at least 100 mm and four hole diameters, so spacer holes stay apart)"
                ),
            ));
        }
        let g = &self.lamellas.g;
        section("lamellas.g.section", &g.section)?;
        if let Some(wall) = self.sections.get(&g.section).and_then(|s| s.wall_mm) {
            let sec = &self.sections[&g.section];
            let half = 0.5 * sec.width_mm.min(sec.thickness_mm);
            if !(wall > 0.0 && wall < half) {
                return Err(issue(
                    &format!("sections.{}.wall_mm", g.section),
                    format!("{wall} must be positive and less than half the section ({half} mm)"),
                ));
            }
            if let Some(cs) = g
                .crush_sleeve
                .as_ref()
                .filter(|cs| cs.profile_wall_mm != wall)
            {
                return Err(issue(
                    "lamellas.g.crush_sleeve.profile_wall_mm",
                    format!(
                        "{} mm differs from the profile's wall (sections.{}.wall_mm = {wall})",
                        cs.profile_wall_mm, g.section
                    ),
                ));
            }
        }
        if let Some(sp) = &g.splice {
            range("lamellas.g.splice.gap_mm", sp.gap_mm, 0.0, 20.0, " mm")?;
            positive(
                "lamellas.g.splice.spigot_length_mm",
                sp.spigot_length_mm,
                1000.0,
                " mm",
            )?;
            range(
                "lamellas.g.splice.rivets",
                f64::from(sp.rivets),
                1.0,
                8.0,
                "",
            )?;
            range(
                "lamellas.g.splice.at_fraction",
                sp.at_fraction,
                0.1,
                0.9,
                "",
            )?;
        }
        if let Some(s) = &g.press_strip_section {
            section("lamellas.g.press_strip_section", s)?;
        }
        if g.edge_lamellas as usize > EDGE_PLANES.len() {
            return Err(issue(
                "lamellas.g.edge_lamellas",
                format!(
                    "{} is more than the {} edges a web has ({})",
                    g.edge_lamellas,
                    EDGE_PLANES.len(),
                    EDGE_PLANES.join(" and ")
                ),
            ));
        }
        if g.on_outer_face && a.levels != [Centred; 2] {
            return Err(issue(
                "lamellas.g.on_outer_face",
                "needs the A families in one centred level (lamellas.a.levels)".into(),
            ));
        }
        if a.segment_at_nodes && self.joint.is_none() {
            return Err(issue(
                "joint",
                "beams segmented at the nodes need a [joint] table (how they are joined)".into(),
            ));
        }
        Ok(())
    }
}
