//! DXF cut files (DESIGN §3): R2000 by default (R12 on request), millimetres (`$INSUNITS` 4),
//! closed LWPOLYLINE outlines, CIRCLE holes on `DRILL_D<dia>` layers, single-stroke labels as
//! polylines on `MARK_TEXT`, marks on `MARK_LINE`, the sheet outline on `SHEET`, a plain text
//! line on `INFO`; holes and marks are written before the outer contours; origin at the
//! sheet's lower left. R12 has neither LWPOLYLINE nor `$INSUNITS`: outlines become POLYLINE
//! entities and the units are only the convention (millimetres).
//!
//! Every part outline carries extended data (XDATA) of the application `LAMELLA`: the part's
//! ID, then its kind, so CAM software can name what it nests and cuts without reading the
//! engraving.
//!
//! The `dxf` crate stamps the creation/update times and two random GUIDs into the header; they
//! are replaced by fixed values after writing so the same input gives the same bytes.

use dxf::entities::{Circle, Entity, EntityType, Line, LwPolyline, Text};
use dxf::enums::{AcadVersion, DrawingUnits, Units};
use dxf::tables::{AppId, Layer};
use dxf::{Color, Drawing, LwPolylineVertex, Point, XData, XDataItem};
use lamella_fabrication::nest::{Placed, Sheet};
use lamella_fabrication::parts::{Mark, Part};

use crate::ExportError;
use crate::fmt_fixed;
use crate::font::text_polylines;

/// Text height of a joint's ID on the `INFO` layer (mm).
const JOINT_NOTE_MM: f64 = 3.0;

/// The registered application name of the outlines' extended data.
pub const XDATA_APP: &str = "LAMELLA";

/// Which DXF release to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DxfVersion {
    R12,
    R2000,
}

/// The layer of a drill diameter: `DRILL_D9`, `DRILL_D17.5`.
pub fn drill_layer(d: f64) -> String {
    let s = fmt_fixed(d, 3);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("DRILL_D{s}")
}

/// Where entities go: the `dxf` crate's drawing (R2000), or DXF text written directly (R12,
/// see `r12_document`).
enum Target {
    R2000(Box<Drawing>),
    R12(String),
}

struct Writer {
    target: Target,
    layers: Vec<String>,
    colors: Vec<u8>,
}

impl Writer {
    fn new(version: DxfVersion) -> Self {
        let target = match version {
            DxfVersion::R12 => Target::R12(String::new()),
            DxfVersion::R2000 => {
                let mut d = Drawing::new();
                d.header.version = AcadVersion::R2000;
                d.header.default_drawing_units = Units::Millimeters;
                d.header.drawing_units = DrawingUnits::Metric;
                d.add_app_id(AppId {
                    name: XDATA_APP.into(),
                    ..Default::default()
                });
                Target::R2000(Box::new(d))
            }
        };
        let mut w = Writer {
            target,
            layers: Vec::new(),
            colors: Vec::new(),
        };
        for (name, color) in [
            ("CUT_INNER", 1),
            ("CUT_OUTER", 1),
            ("MARK_TEXT", 5),
            ("MARK_LINE", 5),
            ("SHEET", 8),
            ("INFO", 3),
        ] {
            w.layer(name, color);
        }
        w
    }

    fn layer(&mut self, name: &str, color: u8) {
        if self.layers.iter().any(|l| l == name) {
            return;
        }
        self.layers.push(name.to_string());
        self.colors.push(color);
        if let Target::R2000(d) = &mut self.target {
            d.add_layer(Layer {
                name: name.to_string(),
                color: Color::from_index(color),
                ..Default::default()
            });
        }
    }

    fn add(&mut self, layer: &str, e: EntityType) {
        if let Target::R12(r12) = &mut self.target {
            let g = |v: f64| fmt_fixed(v, 6);
            let body = match &e {
                EntityType::Circle(c) => format!(
                    "0\nCIRCLE\n8\n{layer}\n10\n{}\n20\n{}\n30\n0.0\n40\n{}\n",
                    g(c.center.x),
                    g(c.center.y),
                    g(c.radius)
                ),
                EntityType::Line(l) => format!(
                    "0\nLINE\n8\n{layer}\n10\n{}\n20\n{}\n30\n0.0\n11\n{}\n21\n{}\n31\n0.0\n",
                    g(l.p1.x),
                    g(l.p1.y),
                    g(l.p2.x),
                    g(l.p2.y)
                ),
                EntityType::Text(t) => format!(
                    "0\nTEXT\n8\n{layer}\n10\n{}\n20\n{}\n30\n0.0\n40\n{}\n1\n{}\n",
                    g(t.location.x),
                    g(t.location.y),
                    g(t.text_height),
                    t.value
                ),
                _ => String::new(),
            };
            r12.push_str(&body);
            return;
        }
        if let Target::R2000(d) = &mut self.target {
            let mut ent = Entity::new(e);
            ent.common.layer = layer.to_string();
            d.add_entity(ent);
        }
    }

    fn polyline(&mut self, layer: &str, pts: &[(f64, f64, f64)], closed: bool) {
        self.polyline_tagged(layer, pts, closed, &[]);
    }

    /// A polyline with the strings `tag` as its `LAMELLA` extended data (none when empty).
    fn polyline_tagged(
        &mut self,
        layer: &str,
        pts: &[(f64, f64, f64)],
        closed: bool,
        tag: &[String],
    ) {
        if let Target::R12(r12) = &mut self.target {
            // R12 has no LWPOLYLINE: the old POLYLINE with VERTEX entities.
            let g = |v: f64| fmt_fixed(v, 6);
            r12.push_str(&format!(
                "0\nPOLYLINE\n8\n{layer}\n66\n1\n10\n0.0\n20\n0.0\n30\n0.0\n70\n{}\n",
                u8::from(closed)
            ));
            if !tag.is_empty() {
                r12.push_str(&format!("1001\n{XDATA_APP}\n"));
                for t in tag {
                    r12.push_str(&format!("1000\n{t}\n"));
                }
            }
            for &(x, y, bulge) in pts {
                r12.push_str(&format!(
                    "0\nVERTEX\n8\n{layer}\n10\n{}\n20\n{}\n30\n0.0\n42\n{}\n",
                    g(x),
                    g(y),
                    g(bulge)
                ));
            }
            r12.push_str(&format!("0\nSEQEND\n8\n{layer}\n"));
            return;
        }
        let mut p = LwPolyline {
            vertices: pts
                .iter()
                .map(|&(x, y, bulge)| LwPolylineVertex {
                    x,
                    y,
                    bulge,
                    ..Default::default()
                })
                .collect(),
            ..Default::default()
        };
        p.set_is_closed(closed);
        if let Target::R2000(d) = &mut self.target {
            let mut ent = Entity::new(EntityType::LwPolyline(p));
            ent.common.layer = layer.to_string();
            if !tag.is_empty() {
                ent.common.x_data.push(XData {
                    application_name: XDATA_APP.into(),
                    items: tag.iter().cloned().map(XDataItem::Str).collect(),
                });
            }
            d.add_entity(ent);
        }
    }

    fn part(&mut self, part: &Part, place: &dyn Fn(f64, f64) -> (f64, f64), flip: bool) {
        for h in &part.holes {
            let layer = drill_layer(h.diameter_mm);
            self.layer(&layer, 7);
            let (x, y) = place(h.x_mm, h.y_mm);
            self.add(
                &layer,
                EntityType::Circle(Circle::new(Point::new(x, y, 0.0), 0.5 * h.diameter_mm)),
            );
        }
        for m in &part.marks {
            match m {
                Mark::Line { a, b } => {
                    let (p, q) = (place(a[0], a[1]), place(b[0], b[1]));
                    self.add(
                        "MARK_LINE",
                        EntityType::Line(Line::new(
                            Point::new(p.0, p.1, 0.0),
                            Point::new(q.0, q.1, 0.0),
                        )),
                    );
                }
                Mark::Text {
                    at,
                    height_mm,
                    text,
                } => {
                    for stroke in text_polylines(text, at[0], at[1], *height_mm) {
                        let pts: Vec<(f64, f64, f64)> = stroke
                            .iter()
                            .map(|p| {
                                let (x, y) = place(p[0], p[1]);
                                (x, y, 0.0)
                            })
                            .collect();
                        self.polyline("MARK_TEXT", &pts, false);
                    }
                }
                Mark::Note {
                    at,
                    height_mm,
                    angle_deg,
                    text,
                } => {
                    let (x, y) = place(at[0], at[1]);
                    // A part placed mirrored (a sheet's flipped part) reads its note mirrored
                    // in angle, not in its letters.
                    let a = if flip { -angle_deg } else { *angle_deg };
                    self.info_at(text, x, y, *height_mm, a);
                }
                Mark::Joint { x_mm, id } => {
                    // Its ID across the part, centred on the joint, up from the lower edge;
                    // the part's turn on the sheet turns the text with it.
                    let h = JOINT_NOTE_MM;
                    let (x, y) = place(x_mm + 0.35 * h, h);
                    let up = place(x_mm + 0.35 * h, h + 1.0);
                    let a = (up.1 - y).atan2(up.0 - x).to_degrees();
                    self.info_at(id, x, y, h, a);
                }
            }
        }
        let pts: Vec<(f64, f64, f64)> = part
            .outline
            .iter()
            .map(|v| {
                let (x, y) = place(v.x_mm, v.y_mm);
                (x, y, if flip { -v.bulge } else { v.bulge })
            })
            .collect();
        let tag = [part.id.clone(), part.kind.name().to_string()];
        self.polyline_tagged("CUT_OUTER", &pts, true, &tag);
    }

    fn info(&mut self, text: &str, x: f64, y: f64, h: f64) {
        self.info_at(text, x, y, h, 0.0);
    }

    /// An `INFO` text at `(x, y)`, `h` high, running at `angle_deg` from the x axis.
    fn info_at(&mut self, text: &str, x: f64, y: f64, h: f64, angle_deg: f64) {
        let t = Text {
            location: Point::new(x, y, 0.0),
            text_height: h,
            rotation: angle_deg,
            value: text.to_string(),
            ..Default::default()
        };
        self.add("INFO", EntityType::Text(t));
    }

    /// A complete R12 file: header (version and the drawing's extent), the linetype and layer
    /// tables, the entities.
    fn r12_document(&self, entities: &str) -> Vec<u8> {
        let mut out = String::from(
            "0\nSECTION\n2\nHEADER\n9\n$ACADVER\n1\nAC1009\n9\n$MEASUREMENT\n70\n1\n0\nENDSEC\n",
        );
        out.push_str("0\nSECTION\n2\nTABLES\n");
        out.push_str(
            "0\nTABLE\n2\nLTYPE\n70\n1\n0\nLTYPE\n2\nCONTINUOUS\n70\n0\n3\nSolid line\n72\n65\n73\n0\n40\n0.0\n0\nENDTAB\n",
        );
        out.push_str(&format!(
            "0\nTABLE\n2\nLAYER\n70\n{}\n",
            self.layers.len() + 1
        ));
        out.push_str("0\nLAYER\n2\n0\n70\n0\n62\n7\n6\nCONTINUOUS\n");
        for (name, color) in self.layers.iter().zip(&self.colors) {
            out.push_str(&format!(
                "0\nLAYER\n2\n{name}\n70\n0\n62\n{color}\n6\nCONTINUOUS\n"
            ));
        }
        out.push_str(&format!(
            "0\nENDTAB\n0\nTABLE\n2\nAPPID\n70\n1\n0\nAPPID\n2\n{XDATA_APP}\n70\n0\n"
        ));
        out.push_str("0\nENDTAB\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n");
        out.push_str(entities);
        out.push_str("0\nENDSEC\n0\nEOF\n");
        out.into_bytes()
    }

    /// The file's bytes; `what` names the drawing in an error.
    fn finish(self, what: &str) -> Result<Vec<u8>, ExportError> {
        match &self.target {
            Target::R12(entities) => Ok(self.r12_document(entities)),
            Target::R2000(d) => {
                let mut buf = Vec::new();
                d.save(&mut buf).map_err(|source| ExportError::Dxf {
                    what: what.to_string(),
                    source,
                })?;
                Ok(normalise_header(&buf))
            }
        }
    }
}

/// Replaces the time stamps and GUIDs the writer puts in the header by fixed values.
fn normalise_header(bytes: &[u8]) -> Vec<u8> {
    let text = String::from_utf8_lossy(bytes);
    let mut lines: Vec<String> = text.lines().map(|l| l.to_string()).collect();
    let mut k = 0;
    while k + 3 < lines.len() {
        let name = lines[k + 1].trim().to_string();
        if lines[k].trim() == "9" {
            let fixed = match name.as_str() {
                "$TDCREATE" | "$TDUCREATE" | "$TDUPDATE" | "$TDUUPDATE" => {
                    Some("2451545.0".to_string())
                }
                "$FINGERPRINTGUID" | "$VERSIONGUID" => {
                    Some("{00000000-0000-0000-0000-000000000000}".to_string())
                }
                _ => None,
            };
            if let Some(v) = fixed {
                lines[k + 3] = v;
            }
        }
        if name == "ENDSEC" {
            break;
        }
        k += 1;
    }
    let mut out = lines.join("\r\n");
    out.push_str("\r\n");
    out.into_bytes()
}

/// The DXF of one nested sheet: its outline on `SHEET`, every placed part, an `INFO` line.
pub fn sheet_dxf(
    sheet: &Sheet,
    parts: &[Part],
    project: &lamella_fabrication::template::ScenarioInfo,
    version: DxfVersion,
) -> Result<Vec<u8>, ExportError> {
    let mut w = Writer::new(version);
    let (l, wd) = (sheet.stock.length_mm, sheet.stock.width_mm);
    w.polyline(
        "SHEET",
        &[(0.0, 0.0, 0.0), (l, 0.0, 0.0), (l, wd, 0.0), (0.0, wd, 0.0)],
        true,
    );
    for p in &sheet.placed {
        let part = crate::placed_part(sheet, parts, p)?;
        let place = |x: f64, y: f64| Placed::apply(p, x, y);
        w.part(part, &place, false);
        if part.kind == lamella_fabrication::parts::PartKind::GlassPanel {
            // Glass carries no engraving: its ID stands at its centroid on INFO (not cut), so
            // the table operator can tell near-identical panels apart.
            let n = part.outline.len().max(1) as f64;
            let cx = part.outline.iter().map(|v| v.x_mm).sum::<f64>() / n;
            let cy = part.outline.iter().map(|v| v.y_mm).sum::<f64>() / n;
            let (x, y) = place(cx, cy);
            w.info(&part.id, x, y, 40.0);
        }
    }
    w.info(
        &format!(
            "{} {} {} mm {} x {} mm, {} parts, utilization {} %",
            sheet.id,
            sheet.stock.material,
            fmt_fixed(sheet.stock.thickness_mm, 1),
            fmt_fixed(l, 0),
            fmt_fixed(wd, 0),
            sheet.placed.len(),
            fmt_fixed(100.0 * sheet.utilization, 1)
        ),
        0.0,
        wd + 10.0,
        8.0,
    );
    // The parts on the sheet, a line each beside it, for the shop to check off.
    for (k, (part, n)) in sheet.part_counts().into_iter().enumerate() {
        let id = parts.get(part).map_or("?", |p| p.id.as_str());
        w.info(
            &format!("{id} x {n}"),
            l + 20.0,
            wd - 10.0 - 12.0 * k as f64,
            8.0,
        );
    }
    w.info(&project.title_block(&sheet.id), 0.0, wd + 22.0, 8.0);
    w.finish(&sheet.id)
}

/// The DXF of one part in its own frame (origin at the blank's lower left).
pub fn part_dxf(part: &Part, version: DxfVersion) -> Result<Vec<u8>, ExportError> {
    let mut w = Writer::new(version);
    w.part(part, &|x, y| (x, y), false);
    let b = part.bbox();
    w.info(
        &format!(
            "{} {} {} {} mm x{}",
            part.id,
            part.kind.name(),
            part.material,
            fmt_fixed(part.thickness_mm, 1),
            part.quantity
        ),
        b[0],
        b[3] + 10.0,
        5.0,
    );
    w.finish(&part.id)
}
