//! The neutral part model every fabrication output is written from.
//!
//! A part is flat: an outline in its own millimetre frame (x along the grain or the slat, y
//! across, origin at the lower left of the blank), holes, marks and a label. Exporters see only
//! this model (and the nesting placements), never strips or webs.

/// What a part is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum PartKind {
    Slat,
    Block,
    Spacer,
    SplicePlate,
    BeamStrip,
    JointPlate,
    /// Packer plate between a joint web and a beam strip.
    Packer,
    /// Distance sleeve on a node bolt.
    Sleeve,
    Mullion,
    PressStrip,
    GlassPanel,
    /// A plate of a welded saddle (single-lamella system).
    SaddlePlate,
}

impl PartKind {
    pub fn name(self) -> &'static str {
        match self {
            PartKind::Slat => "slat",
            PartKind::Block => "block",
            PartKind::Spacer => "spacer",
            PartKind::SplicePlate => "splice plate",
            PartKind::BeamStrip => "beam strip",
            PartKind::JointPlate => "joint plate",
            PartKind::Packer => "packer",
            PartKind::Sleeve => "sleeve",
            PartKind::Mullion => "mullion",
            PartKind::PressStrip => "press strip",
            PartKind::GlassPanel => "glass panel",
            PartKind::SaddlePlate => "saddle plate",
        }
    }
}

/// An outline vertex; `bulge` is the DXF bulge of the edge to the next vertex (0 = straight).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertex {
    pub x_mm: f64,
    pub y_mm: f64,
    pub bulge: f64,
}

impl Vertex {
    pub fn new(x_mm: f64, y_mm: f64) -> Self {
        Vertex {
            x_mm,
            y_mm,
            bulge: 0.0,
        }
    }
}

/// A drilled hole.
#[derive(Debug, Clone, PartialEq)]
pub struct Hole {
    /// `<part>-H05`.
    pub id: String,
    pub x_mm: f64,
    pub y_mm: f64,
    pub diameter_mm: f64,
    /// The slat feature (or node) it belongs to.
    pub feature: String,
}

/// A mark engraved or drawn on the part.
#[derive(Debug, Clone, PartialEq)]
pub enum Mark {
    Line {
        a: [f64; 2],
        b: [f64; 2],
    },
    Text {
        at: [f64; 2],
        height_mm: f64,
        text: String,
    },
    /// A note for the shop, neither cut nor engraved (the `INFO` layer): what a glass
    /// panel's edge is, since glass takes no marks. `at` is its text's start (mm), the text
    /// running at `angle_deg` from the x axis.
    Note {
        at: [f64; 2],
        height_mm: f64,
        angle_deg: f64,
        text: String,
    },
    /// Where a joint lies along the part (mm in the part frame): the bolt between a double
    /// lamella's twins there, which no hole shows. Named on the `INFO` layer across the part
    /// and dimensioned on the drawings; neither cut nor engraved.
    Joint {
        x_mm: f64,
        id: String,
    },
}

/// Which way a part may be turned when nested.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Grain {
    /// Grain along x: 0° or 180° only (bamboo).
    AlongX,
    /// Any multiple of 90°.
    Free,
}

/// One part (all copies of it share the ID and the geometry).
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    pub id: String,
    pub kind: PartKind,
    /// `A1`, `A2`, `G`, or `hardware`/`glass` for parts that belong to no family.
    pub family: String,
    pub level: String,
    /// Material key of the template.
    pub material: String,
    pub thickness_mm: f64,
    /// Closed outline, counter-clockwise, first vertex not repeated.
    pub outline: Vec<Vertex>,
    pub holes: Vec<Hole>,
    pub marks: Vec<Mark>,
    pub grain: Grain,
    pub quantity: u32,
    /// The slat, strip or node the part comes from.
    pub source: String,
    /// x of the slat datum (its first feature, `s_mm = 0`) in the part frame.
    pub datum_x_mm: f64,
    /// Nominal length along x and width along y of the blank (mm).
    pub length_mm: f64,
    pub width_mm: f64,
    /// End-cut angles (degrees, slats.json convention), 0 for square ends.
    pub end_cuts_deg: [f64; 2],
    /// The stretch of its slat the part covers, as distances from the slat datum (mm): where
    /// the 3D model places it. `None` for parts that are not cut along a slat.
    pub span_s_mm: Option<[f64; 2]>,
    /// Whether the part is nested on boards or sheets (and drawn in cut files); otherwise it
    /// is cut to length from a bar and appears in the cut list.
    pub nested: bool,
}

impl Part {
    /// Area of the outline (mm², shoelace; bulges are not used by the generators).
    pub fn area_mm2(&self) -> f64 {
        polygon_area(&self.outline)
    }

    /// Net area: outline minus holes (mm²).
    pub fn net_area_mm2(&self) -> f64 {
        self.area_mm2()
            - self
                .holes
                .iter()
                .map(|h| std::f64::consts::PI * 0.25 * h.diameter_mm * h.diameter_mm)
                .sum::<f64>()
    }

    /// Bounding box `[xmin, ymin, xmax, ymax]` of the outline (mm).
    pub fn bbox(&self) -> [f64; 4] {
        let mut b = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for v in &self.outline {
            b[0] = b[0].min(v.x_mm);
            b[1] = b[1].min(v.y_mm);
            b[2] = b[2].max(v.x_mm);
            b[3] = b[3].max(v.y_mm);
        }
        b
    }

    /// Mass of one copy (kg) for a density in kg/m³.
    pub fn mass_kg(&self, density_kg_m3: f64) -> f64 {
        self.net_area_mm2() * self.thickness_mm * 1e-9 * density_kg_m3
    }
}

/// Signed area of a polygon (mm², positive counter-clockwise).
pub fn polygon_area(p: &[Vertex]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|k| {
            let (a, b) = (p[k], p[(k + 1) % n]);
            a.x_mm * b.y_mm - b.x_mm * a.y_mm
        })
        .sum::<f64>()
        * 0.5
}

/// The blank of a straight slat of `length_mm` × `width_mm` between its datum ends, extended
/// by `overhang_mm` at both ends and cut at the two end-cut angles (see `slats`): the cut
/// lines pass through the slat axis (y = width/2) at the blank ends. The outline is shifted so
/// that its lowest x is 0; returns the outline and the datum x.
pub fn slat_blank(
    length_mm: f64,
    width_mm: f64,
    overhang_mm: f64,
    end_cuts_deg: [f64; 2],
) -> (Vec<Vertex>, f64) {
    let half = 0.5 * width_mm;
    let (t0, t1) = (
        end_cuts_deg[0].to_radians().tan(),
        end_cuts_deg[1].to_radians().tan(),
    );
    let x0 = |y: f64| (y - half) * t0;
    let x1 = |y: f64| length_mm + 2.0 * overhang_mm + (y - half) * t1;
    let pts = [
        (x0(0.0), 0.0),
        (x1(0.0), 0.0),
        (x1(width_mm), width_mm),
        (x0(width_mm), width_mm),
    ];
    let shift = pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let outline = pts
        .iter()
        .map(|&(x, y)| Vertex::new(x - shift, y))
        .collect();
    (outline, overhang_mm - shift)
}

/// A rectangle `[0, l] × [0, w]`.
pub fn rectangle(l: f64, w: f64) -> Vec<Vertex> {
    vec![
        Vertex::new(0.0, 0.0),
        Vertex::new(l, 0.0),
        Vertex::new(l, w),
        Vertex::new(0.0, w),
    ]
}

/// Whether point `(x, y)` lies inside the polygon (even-odd rule).
pub fn point_in_polygon(p: &[Vertex], x: f64, y: f64) -> bool {
    let n = p.len();
    let mut inside = false;
    for k in 0..n {
        let (a, b) = (p[k], p[(k + 1) % n]);
        if (a.y_mm > y) != (b.y_mm > y) {
            let xi = a.x_mm + (y - a.y_mm) / (b.y_mm - a.y_mm) * (b.x_mm - a.x_mm);
            if x < xi {
                inside = !inside;
            }
        }
    }
    inside
}

/// Distance from `(x, y)` to the polygon's boundary (mm).
pub fn distance_to_outline(p: &[Vertex], x: f64, y: f64) -> f64 {
    let n = p.len();
    (0..n)
        .map(|k| {
            let (a, b) = (p[k], p[(k + 1) % n]);
            let (dx, dy) = (b.x_mm - a.x_mm, b.y_mm - a.y_mm);
            let l2 = dx * dx + dy * dy;
            let t = if l2 > 0.0 {
                (((x - a.x_mm) * dx + (y - a.y_mm) * dy) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            ((a.x_mm + t * dx - x).powi(2) + (a.y_mm + t * dy - y).powi(2)).sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_blank_has_length_plus_overhangs() {
        let (o, datum) = slat_blank(1000.0, 80.0, 50.0, [0.0, 0.0]);
        assert!((polygon_area(&o) - 1100.0 * 80.0).abs() < 1e-9);
        assert!((datum - 50.0).abs() < 1e-12);
    }

    #[test]
    fn cut_ends_keep_the_axis_length() {
        // A parallelogram: same area as the square blank, datum moved by the cut's lean.
        let (o, datum) = slat_blank(1000.0, 80.0, 50.0, [30.0, 30.0]);
        assert!((polygon_area(&o) - 1100.0 * 80.0).abs() < 1e-6);
        let lean = 40.0 * 30f64.to_radians().tan();
        assert!((datum - (50.0 + lean)).abs() < 1e-9);
        assert!(point_in_polygon(&o, datum, 40.0));
    }
}
