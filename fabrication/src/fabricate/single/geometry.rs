//! Saddle and slot geometry of the single-lamella system, in millimetres, in the carrier's frame
//! at the node: x along the carrier A slat, z across it (the normal of its plane), the node
//! axis up.

use lamella_core::Vec3;
use lamella_core::strips::SideFrame;

use crate::FabricationError;
use crate::hardware::nut_and_washer;
use crate::parts::{Grain, Hole, Mark, Part, PartKind, Vertex, rectangle};
use crate::slats::Slat;
use crate::template::{SaddleSpec, Section, Template};

use super::super::pieces::label;
use super::{ANGLE_STEP_DEG, SingleReport};

/// Edge distance of a cross-bolt hole along the plate, in hole diameters (EN 1993-1-8
/// table 3.3 asks at least 1.2).
const END_DISTANCE_D0: f64 = 1.5;

/// One saddle type: the cap, the flanges or their tabs, the cross bolts.
#[derive(Debug, Clone, PartialEq)]
pub struct SaddleType {
    /// `<prefix>-SAD-P` for a node with one A slat, `<prefix>-SAD-55` for crossings of 55–60°.
    pub id: String,
    /// The crossing angles it is made for (degrees); `None` without a crossing A slat.
    pub crossing_deg: Option<[f64; 2]>,
    /// Cap length along the carrier and width across it (mm).
    pub length_mm: f64,
    pub cap_width_mm: f64,
    /// Cross bolts at ± this distance from the node along the carrier (mm).
    pub bolt_x_mm: f64,
    /// The flange on the carrier's positive side: its tabs as x ranges from the node (mm).
    /// The negative side's flange is the same turned half round the node axis (x → −x).
    pub tabs: Vec<[f64; 2]>,
}

/// How two A slats cross at a node.
pub(super) struct Crossing {
    /// Acute angle between their centre lines (degrees).
    pub angle_deg: f64,
}

impl Crossing {
    pub fn new(p: &SideFrame, q: &SideFrame, n: Vec3) -> Crossing {
        let flat = |v: Vec3| (v - n * v.dot(&n)).normalize();
        let c = flat(p.t).dot(&flat(q.t)).abs().min(1.0);
        Crossing {
            angle_deg: c.acos().to_degrees(),
        }
    }
}

/// The numbers a saddle and a slot are made from (mm).
pub(super) struct Geometry {
    a_thick: f64,
    a_width: f64,
    plate: f64,
    clearance: f64,
    flange_depth: f64,
    below_edge: f64,
    slot_play: f64,
    hole: f64,
    min_length: f64,
    /// Washer radius plus clearance, and how far the washer and nut or head reach past a
    /// flange.
    washer_r: f64,
    washer_reach: f64,
    material: String,
}

impl Geometry {
    pub fn new(
        t: &Template,
        sd: &SaddleSpec,
        a: &Section,
        _g: &Section,
    ) -> Result<Geometry, FabricationError> {
        let nw = nut_and_washer(sd.cross_bolt.diameter_mm()).ok_or_else(|| {
            FabricationError::from(crate::BoltError::NoNutTable {
                key: "saddle.cross_bolt.thread".into(),
                thread: sd.cross_bolt.thread.clone(),
            })
        })?;
        Ok(Geometry {
            a_thick: a.thickness_mm,
            a_width: a.width_mm,
            plate: sd.plate_thickness_mm,
            clearance: sd.clearance_mm,
            flange_depth: sd.flange_depth_mm,
            below_edge: sd.cross_bolt_below_edge_mm,
            slot_play: sd.slot_clearance_mm,
            hole: t.hardware.hole_diameter_mm,
            min_length: sd.length_mm,
            washer_r: 0.5 * nw.washer_outer_mm + sd.clearance_mm,
            washer_reach: nw.washer_thickness_mm + nw.nut_height_mm.max(nw.head_height_mm),
            material: sd.material.clone(),
        })
    }

    /// Width along slat `me` of its half-lap slot for the slat `other` (frames at the node,
    /// web normal `n`): the other slat's thickness across the crossing, this slat's own
    /// thickness swept at the crossing angle, the play either side, and the lean of either
    /// slat's ruling from the node axis over half the width.
    pub fn slot_width_mm(&self, c: &Crossing, me: &SideFrame, other: &SideFrame, n: Vec3) -> f64 {
        let th = c.angle_deg.to_radians();
        let lean = |f: &SideFrame| {
            let r = f.ruling.normalize();
            let cos = r.dot(&n).abs().min(1.0);
            cos.acos().tan()
        };
        let half = 0.5 * self.a_width;
        self.a_thick / th.sin()
            + self.a_thick / th.tan()
            + 2.0 * self.slot_play
            + 2.0 * half * (lean(me) + lean(other) / th.sin())
    }

    /// The x range a crossing A slat (half thickness and clearance `h`) takes at lateral
    /// distances `z` in `[za, zb]` on the carrier's positive side, for every angle of the
    /// range `[a0, a1]` (degrees).
    fn occupied(&self, za: f64, zb: f64, a0: f64, a1: f64) -> [f64; 2] {
        let h = 0.5 * self.a_thick + self.clearance;
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for deg in [a0, a1] {
            let th = deg.to_radians();
            for z in [za, zb] {
                lo = lo.min((z * th.cos() - h) / th.sin());
                hi = hi.max((z * th.cos() + h) / th.sin());
            }
        }
        [lo, hi]
    }

    /// The saddle type for crossing-angle step `bucket` (`None`: no crossing A slat).
    pub fn saddle_type(
        &self,
        prefix: &str,
        bucket: Option<u32>,
    ) -> Result<SaddleType, FabricationError> {
        let z0 = 0.5 * self.a_thick + self.clearance;
        let z1 = z0 + self.plate;
        let edge = END_DISTANCE_D0 * self.hole;
        let cap_width_mm = 2.0 * z1;
        let Some(b) = bucket else {
            let length_mm = self.min_length;
            let bolt_x_mm = 0.5 * length_mm - edge;
            if bolt_x_mm < 0.5 * (self.hole + edge) {
                return Err(FabricationError::key(
                    "saddle.length_mm",
                    format!(
                        "{length_mm} mm leaves no room for two cross bolts \
                     {edge} mm from the saddle's ends"
                    ),
                ));
            }
            return Ok(SaddleType {
                id: format!("{prefix}-SAD-P"),
                crossing_deg: None,
                length_mm,
                cap_width_mm,
                bolt_x_mm,
                tabs: vec![[-0.5 * length_mm, 0.5 * length_mm]],
            });
        };
        let a0 = b as f64 * ANGLE_STEP_DEG;
        let a1 = (a0 + ANGLE_STEP_DEG).min(90.0);
        let notch = self.occupied(z0, z1, a0.max(1.0), a1);
        let keep = self.occupied(z0, z1 + self.washer_reach, a0.max(1.0), a1);
        let bolt_x_mm = [
            keep[1] + self.washer_r,
            self.washer_r - keep[0],
            notch[1] + edge,
            edge - notch[0],
            0.5 * self.min_length - edge,
        ]
        .into_iter()
        .fold(0.0, f64::max);
        let length_mm = self.min_length.max(2.0 * (bolt_x_mm + edge));
        Ok(SaddleType {
            id: format!("{prefix}-SAD-{a0:02.0}"),
            crossing_deg: Some([a0, a1]),
            length_mm,
            cap_width_mm,
            bolt_x_mm,
            tabs: vec![[-0.5 * length_mm, notch[0]], [notch[1], 0.5 * length_mm]],
        })
    }

    /// Overhang of A slat `slat` beyond its end nodes: the slot, the saddle and the lean of
    /// an angled end (mm).
    pub fn a_end_overhang(&self, slat: &Slat, r: &SingleReport) -> [f64; 2] {
        let at_end = |k: usize| {
            let s = if k == 0 { 0.0 } else { slat.length_mm };
            if slat.features.iter().all(|f| (f.s_mm - s).abs() > 1e-3) {
                return 0.0;
            }
            let near = |x: f64| (x - s).abs() < 1e-3;
            let mut need: f64 = 20.0;
            for sl in r.slots.iter().filter(|x| x.slat == slat.id && near(x.s_mm)) {
                need = need.max(0.5 * sl.width_mm + 15.0);
            }
            for sd in r
                .saddles
                .iter()
                .filter(|x| x.carrier == slat.id && near(x.s_mm))
            {
                need = need.max(0.5 * r.types[sd.kind].length_mm + 5.0);
            }
            let lean = 0.5 * slat.width_mm * slat.end_cuts[k].angle_deg.to_radians().tan().abs();
            need + lean
        };
        [at_end(0), at_end(1)]
    }

    /// The slots and cross-bolt holes of the piece `p` of A slat `slat` (its span
    /// `[s0, s1)`); `top`: the outer edge is at y = width.
    pub fn a_features(
        &self,
        p: &mut Part,
        slat: &Slat,
        top: bool,
        r: &SingleReport,
        s0: f64,
        s1: f64,
    ) {
        let w = slat.width_mm;
        let inside = |s: f64| s >= s0 && s < s1;
        let y_bolt = if top {
            w - self.below_edge
        } else {
            self.below_edge
        };
        for sd in r.saddles.iter().filter(|x| x.carrier == slat.id) {
            if !inside(sd.s_mm) {
                continue;
            }
            let bx = r.types[sd.kind].bolt_x_mm;
            for dx in [-bx, bx] {
                let k = p.holes.len() + 1;
                p.holes.push(Hole {
                    id: format!("{}-H{:02}", p.id, k),
                    x_mm: p.datum_x_mm + sd.s_mm + dx,
                    y_mm: y_bolt,
                    diameter_mm: self.hole,
                    feature: format!("{} cross bolt", sd.node),
                });
            }
        }
        // Slots as notches in the blank: those on the y = 0 edge in increasing x, those on
        // the y = width edge in decreasing x (the outline runs anticlockwise).
        let mut bottom: Vec<[f64; 2]> = Vec::new();
        let mut upper: Vec<[f64; 2]> = Vec::new();
        for sl in r
            .slots
            .iter()
            .filter(|x| x.slat == slat.id && inside(x.s_mm))
        {
            let x = p.datum_x_mm + sl.s_mm;
            let range = [x - 0.5 * sl.width_mm, x + 0.5 * sl.width_mm];
            if sl.from_outer == top {
                upper.push(range);
            } else {
                bottom.push(range);
            }
        }
        if bottom.is_empty() && upper.is_empty() {
            return;
        }
        bottom.sort_by(|a, b| a[0].total_cmp(&b[0]));
        upper.sort_by(|a, b| b[0].total_cmp(&a[0]));
        let h = 0.5 * w;
        let o = &p.outline;
        debug_assert_eq!(o.len(), 4, "a slat blank has four corners");
        let mut out = vec![o[0]];
        for [a, b] in &bottom {
            out.extend([(*a, 0.0), (*a, h), (*b, h), (*b, 0.0)].map(|(x, y)| Vertex::new(x, y)));
        }
        out.extend([o[1], o[2]]);
        for [a, b] in &upper {
            out.extend(
                [(*b, w), (*b, w - h), (*a, w - h), (*a, w)].map(|(x, y)| Vertex::new(x, y)),
            );
        }
        out.push(o[3]);
        p.outline = out;
    }

    /// The plates of `n` saddles of type `ty`: the cap with the stud's place marked, and the
    /// flanges or their tabs with the cross-bolt holes (two of each per saddle).
    pub fn saddle_parts(&self, ty: &SaddleType, n: u32, label_h: f64) -> Vec<Part> {
        let plate = |id: String, l: f64, w: f64, q: u32| Part {
            id: id.clone(),
            kind: PartKind::SaddlePlate,
            family: "hardware".into(),
            level: String::new(),
            material: self.material.clone(),
            thickness_mm: self.plate,
            outline: rectangle(l, w),
            holes: Vec::new(),
            marks: Vec::new(),
            grain: Grain::Free,
            quantity: q,
            source: ty.id.clone(),
            datum_x_mm: 0.0,
            length_mm: l,
            width_mm: w,
            end_cuts_deg: [0.0, 0.0],
            span_s_mm: None,
            nested: true,
        };
        let half = 0.5 * ty.length_mm;
        let mut cap = plate(format!("{}-CAP", ty.id), ty.length_mm, ty.cap_width_mm, n);
        // The stud's place: a cross at the cap's centre.
        let (cx, cy, arm) = (half, 0.5 * ty.cap_width_mm, 0.4 * ty.cap_width_mm);
        cap.marks.push(Mark::Line {
            a: [cx - arm, cy],
            b: [cx + arm, cy],
        });
        cap.marks.push(Mark::Line {
            a: [cx, cy - arm],
            b: [cx, cy + arm],
        });
        let mut out = vec![cap];
        let single = ty.tabs.len() == 1;
        for (k, [x0, x1]) in ty.tabs.iter().enumerate() {
            let id = if single {
                format!("{}-FL", ty.id)
            } else {
                format!("{}-FL{}", ty.id, k + 1)
            };
            let mut p = plate(id, x1 - x0, self.flange_depth, 2 * n);
            // The flange hangs from the cap: its free edge is y = 0, the bolt `below_edge`
            // under the slat's edge.
            for bx in [-ty.bolt_x_mm, ty.bolt_x_mm] {
                if bx > *x0 && bx < *x1 {
                    let k = p.holes.len() + 1;
                    p.holes.push(Hole {
                        id: format!("{}-H{:02}", p.id, k),
                        x_mm: bx - x0,
                        y_mm: self.flange_depth - self.below_edge,
                        diameter_mm: self.hole,
                        feature: "cross bolt".into(),
                    });
                }
            }
            out.push(p);
        }
        for p in &mut out {
            label(p, label_h);
        }
        out
    }
}
