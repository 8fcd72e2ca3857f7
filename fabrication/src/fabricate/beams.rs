//! The facade's beam strips: each A beam cut at every node into two strips (one per twin)
//! stopping `JOINT_CLEARANCE_MM` short of the node, with two joint holes at each end where
//! the node joint's webs are, and spacer holes at the system's interval that both strips of a
//! beam share, so one spacer bolt passes both.

use std::collections::BTreeMap;

use super::pieces::{label, slat_part};
use super::{JOINT_CLEARANCE_MM, JOINT_HOLE_FROM_END_MM};
use crate::FabricationError;
use crate::parts::{Grain, Hole, Part, PartKind};
use crate::pipeline::StripSet;
use crate::slats::Slat;
use crate::template::Template;

/// What every beam strip of a build is cut from.
pub(super) struct Beams<'a> {
    t: &'a Template,
    set: &'a StripSet,
    hole_d: f64,
    label_h: f64,
    /// Joint holes placed on the node joints' web holes, by (strip slat, start end).
    placed: &'a BTreeMap<(String, bool), [[f64; 2]; 2]>,
    /// The first twin's strip of each beam segment, by (strip, level, first node).
    first: BTreeMap<(&'a str, &'a str, &'a str), &'a Slat>,
}

impl<'a> Beams<'a> {
    pub(super) fn new(
        t: &'a Template,
        set: &'a StripSet,
        hole_d: f64,
        label_h: f64,
        placed: &'a BTreeMap<(String, bool), [[f64; 2]; 2]>,
    ) -> Self {
        let first = set
            .slats
            .iter()
            .filter(|s| s.role.is_a() && s.role.twin == Some(0))
            .filter_map(|s| {
                let f = s.features.first()?;
                Some(((s.strip.as_str(), s.level.as_str(), f.node.as_str()), s))
            })
            .collect();
        Beams {
            t,
            set,
            hole_d,
            label_h,
            placed,
            first,
        }
    }

    /// The beam strip of `slat` and the number of spacers it counts (those of its beam, on
    /// the first twin; 0 on the second).
    pub(super) fn strip(
        &self,
        slat: &Slat,
        mat: &str,
        grain: Grain,
    ) -> Result<(Part, u32), FabricationError> {
        let mut spacers = 0;
        let len = slat.length_mm - 2.0 * JOINT_CLEARANCE_MM;
        if !(len > 2.0 * JOINT_HOLE_FROM_END_MM + self.hole_d) {
            return Err(FabricationError::Part {
                part: slat.id.clone(),
                message: format!(
                    "segment of {:.0} mm leaves no room between its joints",
                    slat.length_mm
                ),
            });
        }
        let mut p = slat_part(
            slat.id.clone(),
            slat,
            mat,
            0.0,
            len,
            [0.0, 0.0],
            PartKind::BeamStrip,
            grain,
        );
        p.datum_x_mm = -JOINT_CLEARANCE_MM;
        p.span_s_mm = Some([JOINT_CLEARANCE_MM, JOINT_CLEARANCE_MM + len]);
        let y = 0.5 * slat.width_mm;
        let mut xs = vec![JOINT_HOLE_FROM_END_MM, len - JOINT_HOLE_FROM_END_MM];
        if self.t.lamellas.a.spacer_interval_mm > 0.0 {
            // Laid out on the beam's first strip and carried over to the second at the
            // same place of the strip, so each spacer bolt (square to the strip) passes
            // both.
            let first = slat
                .features
                .first()
                .and_then(|f| {
                    self.first
                        .get(&(slat.strip.as_str(), slat.level.as_str(), f.node.as_str()))
                })
                .copied()
                .unwrap_or(slat);
            let strip = self.set.strips.iter().find(|s| s.id == slat.strip);
            let ref_part = first.length_mm - 2.0 * JOINT_CLEARANCE_MM;
            let mut x = JOINT_HOLE_FROM_END_MM + self.t.lamellas.a.spacer_interval_mm;
            while x < ref_part - JOINT_HOLE_FROM_END_MM - 0.5 * self.t.lamellas.a.spacer_interval_mm
            {
                let s0 = x + JOINT_CLEARANCE_MM;
                let s = match strip {
                    Some(st) if !std::ptr::eq(first, slat) => {
                        crate::slats::carry_over_mm(st, first, slat, s0)
                    }
                    _ => s0,
                };
                xs.push(s - JOINT_CLEARANCE_MM);
                x += self.t.lamellas.a.spacer_interval_mm;
            }
        }
        xs.sort_by(f64::total_cmp);
        // Spacers couple the two strips: count them once per pair (on side 1).
        if slat.role.counts_couplings() {
            spacers += xs.len().saturating_sub(2) as u32;
        }
        // A joint end has two holes, above and below mid-depth (one per web of the
        // first family's joint, both through the second family's web), where the node
        // joint's web holes are (part x = slat distance − the clearance).
        let mut k = 0;
        for (i, x) in xs.iter().enumerate() {
            let is_joint = i == 0 || i + 1 == xs.len();
            let placed = self.placed.get(&(slat.id.clone(), i == 0));
            let ys: Vec<[f64; 2]> = match placed {
                Some(pair) if is_joint => pair
                    .iter()
                    .map(|h| [h[0] - JOINT_CLEARANCE_MM, h[1]])
                    .collect(),
                None if is_joint && self.t.joint.is_some() => {
                    let dz = self.t.joint.as_ref().map_or(0.0, |j| j.hole_offset_mm);
                    vec![[*x, y - dz], [*x, y + dz]]
                }
                _ => vec![[*x, y]],
            };
            for [x, yy] in ys {
                k += 1;
                p.holes.push(Hole {
                    id: format!("{}-H{:02}", p.id, k),
                    x_mm: x,
                    y_mm: yy,
                    diameter_mm: self.hole_d,
                    feature: if is_joint { "joint" } else { "spacer" }.into(),
                });
            }
        }
        label(&mut p, self.label_h);
        Ok((p, spacers))
    }
}
