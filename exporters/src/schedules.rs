//! The schedules a fabricator orders from (DESIGN §3): parts, hardware, blocks and spacers,
//! panels, cut list and materials, as CSV (UTF-8) and one JSON document.

use crate::csv::table;
use crate::fmt_fixed;
pub use crate::stresses::stress_csv;
use lamella_fabrication::nest::Sheet;
use lamella_fabrication::parts::{Part, PartKind};
use serde_json::{Value, json};

use lamella_fabrication::fabricate::Fabrication;
use lamella_fabrication::template::Template;

fn f(v: f64, d: usize) -> String {
    fmt_fixed(v, d)
}

fn density(t: &Template, material: &str) -> f64 {
    t.materials.get(material).map_or(0.0, |m| m.density_kg_m3)
}

/// `masses.csv`: the pieces and mass of the cut parts per material (density × outline area ×
/// thickness, quantities included) and their total. Bolts, nuts, washers, screws and glue
/// are not weighed.
/// A part's mass (kg): outline area × thickness × density, only the walls of a hollow
/// G profile (a mullion whose section has `wall_mm`).
fn mass(t: &Template, p: &Part) -> f64 {
    let solid = p.mass_kg(density(t, &p.material));
    match t.sections.get(&t.lamellas.g.section) {
        Some(s) if p.kind == PartKind::Mullion => solid * s.solid_fraction(),
        _ => solid,
    }
}

fn masses_csv(t: &Template, fab: &Fabrication) -> String {
    let mut by: std::collections::BTreeMap<&str, (u64, f64)> = std::collections::BTreeMap::new();
    for p in &fab.parts {
        let e = by.entry(p.material.as_str()).or_default();
        e.0 += u64::from(p.quantity);
        e.1 += mass(t, p) * f64::from(p.quantity);
    }
    let (pieces, kg) = by.values().fold((0, 0.0), |a, v| (a.0 + v.0, a.1 + v.1));
    let mut rows: Vec<Vec<String>> = by
        .iter()
        .map(|(m, (n, kg))| vec![m.to_string(), n.to_string(), fmt_fixed(*kg, 1)])
        .collect();
    rows.push(vec![
        "total cut parts".into(),
        pieces.to_string(),
        fmt_fixed(kg, 1),
    ]);
    table(&["material", "pieces", "mass_kg"], &rows)
}

/// Bars needed for cut-list pieces of one material and section: first-fit decreasing on the
/// longest bar of that material (with the part gap as saw allowance).
fn bars_needed(lengths: &mut [f64], bar: f64, gap: f64) -> usize {
    lengths.sort_by(|a, b| b.total_cmp(a));
    let mut bars: Vec<f64> = Vec::new();
    for &l in lengths.iter() {
        match bars.iter_mut().find(|r| **r + 1e-9 >= l) {
            Some(r) => *r -= l + gap,
            None => bars.push(bar - l - gap),
        }
    }
    bars.len()
}

/// File name → contents of every schedule.
pub fn schedules(t: &Template, fab: &Fabrication, sheets: &[Sheet]) -> Vec<(String, Vec<u8>)> {
    let parts = &fab.parts;
    let on_sheets = lamella_fabrication::nest::sheets_of_parts(sheets);
    let part_rows: Vec<Vec<String>> = parts
        .iter()
        .enumerate()
        .filter(|(_, p)| p.nested && !matches!(p.kind, PartKind::GlassPanel))
        .map(|(k, p)| {
            let b = p.bbox();
            vec![
                p.id.clone(),
                p.kind.name().into(),
                p.family.clone(),
                p.level.clone(),
                p.quantity.to_string(),
                p.material.clone(),
                f(p.thickness_mm, 1),
                f(p.width_mm, 1),
                f(p.length_mm, 1),
                f(b[2] - b[0], 1),
                p.holes.len().to_string(),
                f(p.end_cuts_deg[0], 2),
                f(p.end_cuts_deg[1], 2),
                f(mass(t, p), 3),
                on_sheets.get(&k).cloned().unwrap_or_default(),
            ]
        })
        .collect();
    let parts_csv = table(&parts_csv_header(), &part_rows);
    let hw_rows: Vec<Vec<String>> = fab
        .hardware
        .iter()
        .map(|h| {
            vec![
                h.item.clone(),
                h.designation.clone(),
                h.count.to_string(),
                h.spare.to_string(),
                (h.count + h.spare).to_string(),
                h.length_mm.map_or(String::new(), |l| f(l, 1)),
                h.grip_mm.map_or(String::new(), |g| f(g, 1)),
                h.shear.map_or(String::new(), |s| f(s.shank_mm, 1)),
                h.shear.map_or(String::new(), |s| s.planes.to_string()),
                h.shear.map_or(String::new(), |s| s.on_thread.to_string()),
            ]
        })
        .collect();
    let hw_header = [
        "item",
        "designation",
        "count",
        "spare",
        "total",
        "length_mm",
        "grip_mm",
        "unthreaded_shank_mm",
        "shear_planes",
        "shear_planes_on_thread",
    ];
    let hw_csv = table(&hw_header, &hw_rows);
    let small: Vec<&Part> = parts
        .iter()
        .filter(|p| {
            matches!(
                p.kind,
                PartKind::Block
                    | PartKind::Spacer
                    | PartKind::SplicePlate
                    | PartKind::JointPlate
                    | PartKind::Packer
                    | PartKind::Sleeve
                    | PartKind::SaddlePlate
            )
        })
        .collect();
    let bs_rows: Vec<Vec<String>> = small
        .iter()
        .map(|p| {
            vec![
                p.id.clone(),
                p.kind.name().into(),
                p.quantity.to_string(),
                p.material.clone(),
                f(p.length_mm, 1),
                f(p.width_mm, 1),
                f(p.thickness_mm, 1),
            ]
        })
        .collect();
    let bs_csv = table(
        &[
            "id",
            "kind",
            "quantity",
            "material",
            "length_mm",
            "width_mm",
            "thickness_mm",
        ],
        &bs_rows,
    );
    let panel_rows: Vec<Vec<String>> = fab
        .panels
        .iter()
        .map(|p| {
            vec![
                p.id.clone(),
                p.corners.join(" "),
                f(p.width_mm, 1),
                f(p.height_mm, 1),
                f(p.area_m2, 4),
                f(p.mass_kg, 2),
                f(p.bend_radius_m, 2),
                f(p.warp_mm, 1),
                f(p.bend_stress_mpa, 2),
                if p.bend_ok { "yes" } else { "no" }.into(),
                f(p.seat_angle_deg, 2),
            ]
            .into_iter()
            .chain(crate::glass::seating_cells(p.seating.as_ref()))
            .collect()
        })
        .collect();
    let panels_csv = table(
        &[
            "id",
            "corners",
            "width_mm",
            "height_mm",
            "area_m2",
            "mass_kg",
            "bend_radius_m",
            "warp_mm",
            "bend_stress_mpa",
            "bend_ok",
            "seat_angle_deg",
            "lowest_corner",
            "block_nodes",
            "block_from_corner_mm",
            "block_loads_n",
            "block_pressure_mpa",
            "carrier_overhang_mm",
        ],
        &panel_rows,
    );
    // Parts not nested here are cut from bars, or (glass) ordered made to size.
    let cut: Vec<&Part> = parts
        .iter()
        .filter(|p| !p.nested && p.kind != PartKind::GlassPanel)
        .collect();
    let cut_rows: Vec<Vec<String>> = cut
        .iter()
        .map(|p| {
            vec![
                p.id.clone(),
                p.kind.name().into(),
                p.quantity.to_string(),
                p.material.clone(),
                if p.kind == PartKind::Sleeve {
                    // A sleeve is cut from tube: outer diameter, bored for its bolt.
                    format!(
                        "tube Ø{} bore Ø{}",
                        f(p.width_mm, 1),
                        f(t.hardware.hole_diameter_mm, 1)
                    )
                } else if p.kind == PartKind::Spacer && !p.holes.is_empty() {
                    // A bar spacer is bored along its length, centred, for its bolt.
                    format!(
                        "{} x {} bored Ø{} along",
                        f(p.width_mm, 1),
                        f(p.thickness_mm, 1),
                        f(t.hardware.hole_diameter_mm, 1)
                    )
                } else {
                    let hollow = t
                        .sections
                        .get(&t.lamellas.g.section)
                        .and_then(|s| s.wall_mm)
                        .filter(|_| p.kind == PartKind::Mullion);
                    match hollow {
                        Some(w) => format!(
                            "{} x {} x {} hollow",
                            f(p.width_mm, 1),
                            f(p.thickness_mm, 1),
                            f(w, 1)
                        ),
                        None => format!("{} x {}", f(p.width_mm, 1), f(p.thickness_mm, 1)),
                    }
                },
                f(p.length_mm, 1),
                f(p.end_cuts_deg[0], 2),
                f(p.end_cuts_deg[1], 2),
                p.holes
                    .iter()
                    .map(|h| f(h.x_mm, 1))
                    .collect::<Vec<_>>()
                    .join(" "),
                p.holes
                    .iter()
                    .map(|h| f(h.diameter_mm, 1))
                    .collect::<Vec<_>>()
                    .join(" "),
                p.holes
                    .iter()
                    .map(|h| f(h.y_mm - 0.5 * p.width_mm, 1))
                    .collect::<Vec<_>>()
                    .join(" "),
                p.holes
                    .iter()
                    .map(|h| lamella_fabrication::fixings::hole_work(t, p, h))
                    .collect::<Vec<_>>()
                    .join("; "),
                fab.bends
                    .get(&p.id)
                    .map_or_else(String::new, |b| f(b.radius_m, 2)),
                fab.bends
                    .get(&p.id)
                    .map_or_else(String::new, |b| f(b.rise_mm, 1)),
            ]
        })
        .collect();
    let cut_csv = table(
        &[
            "id",
            "kind",
            "quantity",
            "material",
            "section_mm",
            "length_mm",
            "end_angle_start_deg",
            "end_angle_end_deg",
            "holes_at_mm",
            "hole_diameters_mm",
            "hole_offsets_mm",
            "hole_work",
            "bend_radius_m",
            "rise_mm",
        ],
        &cut_rows,
    );
    // Materials to buy: sheets per stock type, bars for the cut list.
    let mut mat_rows: Vec<Vec<String>> = Vec::new();
    let mut keys: Vec<(String, String, String, String)> = Vec::new();
    for s in sheets {
        let k = (
            s.stock.material.clone(),
            f(s.stock.thickness_mm, 1),
            f(s.stock.width_mm, 0),
            f(s.stock.length_mm, 0),
        );
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    for k in &keys {
        let group: Vec<&Sheet> = sheets
            .iter()
            .filter(|s| {
                s.stock.material == k.0
                    && f(s.stock.thickness_mm, 1) == k.1
                    && f(s.stock.width_mm, 0) == k.2
                    && f(s.stock.length_mm, 0) == k.3
            })
            .collect();
        let sheet_area: f64 = group.iter().map(|s| s.area_mm2()).sum();
        let used: f64 = group.iter().map(|s| s.part_area_mm2()).sum();
        mat_rows.push(vec![
            k.0.clone(),
            "sheet".into(),
            k.1.clone(),
            k.2.clone(),
            k.3.clone(),
            group.len().to_string(),
            f(used * 1e-6, 3),
            f(sheet_area * 1e-6, 3),
            f(100.0 * used / sheet_area.max(1e-9), 1),
        ]);
    }
    // Glass panels are bought made to size: their net area is what is ordered.
    let glass: Vec<&Part> = parts
        .iter()
        .filter(|p| p.kind == PartKind::GlassPanel)
        .collect();
    if let Some(first) = glass.first() {
        let area: f64 = glass.iter().map(|p| p.area_mm2() * p.quantity as f64).sum();
        let count: u32 = glass.iter().map(|p| p.quantity).sum();
        mat_rows.push(vec![
            first.material.clone(),
            "ordered panels".into(),
            f(first.thickness_mm, 1),
            String::new(),
            String::new(),
            count.to_string(),
            f(area * 1e-6, 3),
            f(area * 1e-6, 3),
            f(100.0, 1),
        ]);
    }
    let mut bar_groups: Vec<(String, f64, f64, Vec<f64>, bool)> = Vec::new();
    for p in &cut {
        let tube = p.kind == PartKind::Sleeve;
        let g = bar_groups.iter_mut().find(|g| {
            g.0 == p.material && g.1 == p.width_mm && g.2 == p.thickness_mm && g.4 == tube
        });
        let lens = std::iter::repeat_n(p.length_mm, p.quantity as usize);
        match g {
            Some(g) => g.3.extend(lens),
            None => bar_groups.push((
                p.material.clone(),
                p.width_mm,
                p.thickness_mm,
                lens.collect(),
                tube,
            )),
        }
    }
    // The G profile's wall, where it is hollow (the facade's mullions are tubes, not bars).
    let g_wall = t.sections.get(&t.lamellas.g.section).and_then(|s| {
        s.wall_mm
            .map(|w| (s.material.as_str(), s.width_mm, s.thickness_mm, w))
    });
    for (m, w, th, mut lens, tube) in bar_groups {
        let stock = match g_wall {
            _ if tube => "tube".to_string(),
            Some((gm, gw, gt, wall)) if gm == m && gw == w && gt == th => {
                format!("hollow profile, {} mm wall", f(wall, 1))
            }
            _ => "bar".to_string(),
        };
        let bar = t
            .stock
            .boards
            .iter()
            .filter(|b| b.material == m)
            .map(|b| b.length_mm)
            .fold(0.0, f64::max);
        let total: f64 = lens.iter().sum();
        let n = if bar > 0.0 {
            bars_needed(&mut lens, bar, t.nesting.part_gap_mm)
        } else {
            0
        };
        mat_rows.push(vec![
            m,
            stock,
            f(th, 1),
            f(w, 0),
            f(bar, 0),
            n.to_string(),
            f(total * 1e-3, 3),
            f(n as f64 * bar * 1e-3, 3),
            f(100.0 * total / (n as f64 * bar).max(1e-9), 1),
        ]);
    }
    let mat_csv = table(
        &[
            "material",
            "stock",
            "thickness_mm",
            "width_mm",
            "length_mm",
            "count",
            "used_m2_or_m",
            "bought_m2_or_m",
            "utilization_pct",
        ],
        &mat_rows,
    );
    let masses_csv = masses_csv(t, fab);
    let to_json = |header: &[&str], rows: &[Vec<String>]| -> Value {
        Value::Array(
            rows.iter()
                .map(|r| {
                    Value::Object(
                        header
                            .iter()
                            .zip(r)
                            .map(|(h, v)| (h.to_string(), json!(v)))
                            .collect(),
                    )
                })
                .collect(),
        )
    };
    let doc = json!({
        "format": "lamella-schedules",
        "version": 1,
        "units": "mm",
        "parts": to_json(&parts_csv_header(), &part_rows),
        "hardware": to_json(&hw_header, &hw_rows),
        "nodes": fab.node_count,
        "mid_grid_connections": fab.mid_count,
        // Geometry of every part in its own frame, for programs that place or check holes.
        "part_geometry": parts.iter().map(|p| json!({
            "id": p.id,
            "kind": p.kind.name(),
            "source": p.source,
            "quantity": p.quantity,
            "nested": p.nested,
            "datum_x_mm": p.datum_x_mm,
            "holes": p.holes.iter().map(|h| json!({
                "id": h.id, "x_mm": h.x_mm, "y_mm": h.y_mm,
                "diameter_mm": h.diameter_mm, "feature": h.feature,
            })).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    });
    let mut doc = doc;
    if let Some(r) = &fab.single {
        doc["saddles"] = crate::saddles::saddles_json(r);
    }
    if !fab.blocks.is_empty() {
        doc["blocks"] = crate::blocks::blocks_json(&fab.blocks);
    }
    if !fab.bolts.is_empty() {
        doc["bolts"] = crate::bolts::bolts_json(&fab.bolts);
    }
    let (nodes, stages) = crate::erection::erection_json(&fab.erection);
    doc["nodes"] = nodes;
    doc["erection"] = stages;
    if !fab.erection.jigs.is_empty() {
        doc["jigs"] = crate::erection::jigs_json(&fab.erection);
    }
    let mut json_text = serde_json::to_string_pretty(&doc).unwrap_or_default();
    json_text.push('\n');
    let mut out: Vec<(String, Vec<u8>)> = vec![
        ("schedules/parts.csv".into(), parts_csv.into_bytes()),
        ("schedules/hardware.csv".into(), hw_csv.into_bytes()),
        ("schedules/blocks_spacers.csv".into(), bs_csv.into_bytes()),
        ("schedules/panels.csv".into(), panels_csv.into_bytes()),
        ("schedules/cutlist.csv".into(), cut_csv.into_bytes()),
        ("schedules/materials.csv".into(), mat_csv.into_bytes()),
        ("schedules/masses.csv".into(), masses_csv.into_bytes()),
        ("schedules/schedules.json".into(), json_text.into_bytes()),
    ];
    out.extend(crate::erection::erection_files(&fab.erection));
    if !t.specification.is_empty() {
        out.push((
            "schedules/specification.csv".into(),
            specification_csv(&t.specification).into_bytes(),
        ));
    }
    if !fab.bolts.is_empty() {
        out.push((
            "schedules/bolts.csv".into(),
            crate::bolts::bolts_csv(&fab.bolts),
        ));
    }
    if !fab.blocks.is_empty() {
        out.push((
            "schedules/blocks.csv".into(),
            crate::blocks::blocks_csv(&fab.blocks),
        ));
    }
    if let Some(r) = &fab.single {
        out.push((
            "schedules/saddles.csv".into(),
            crate::saddles::saddles_csv(r),
        ));
    }
    if let (Some(spec), false) = (&t.panels, fab.panels.is_empty()) {
        out.push((
            "schedules/glass_order.csv".into(),
            crate::glass::glass_order_csv(spec, &fab.panels),
        ));
        out.push((
            "schedules/glass_labels.csv".into(),
            crate::glass::glass_labels_csv(&fab.panels),
        ));
    }
    out
}

/// `schedules/specification.csv`: one row per item, `subject,item,text`.
pub fn specification_csv(spec: &lamella_fabrication::template::Specification) -> String {
    let rows: Vec<Vec<String>> = spec
        .iter()
        .flat_map(|(subject, items)| {
            items
                .iter()
                .map(move |(item, text)| vec![subject.clone(), item.clone(), text.clone()])
        })
        .collect();
    table(&["subject", "item", "text"], &rows)
}

/// The specification as the book prints it: a heading per subject, then `item: text`.
pub fn specification_lines(spec: &lamella_fabrication::template::Specification) -> Vec<String> {
    let mut out = Vec::new();
    for (subject, items) in spec {
        if !out.is_empty() {
            out.push(String::new());
        }
        let mut head: Vec<char> = subject.replace('_', " ").chars().collect();
        if let Some(c) = head.first_mut() {
            *c = c.to_ascii_uppercase();
        }
        out.push(head.into_iter().collect());
        for (item, text) in items {
            out.push(format!("  {}: {text}", item.replace('_', " ")));
        }
    }
    out
}

fn parts_csv_header() -> [&'static str; 15] {
    [
        "id",
        "kind",
        "family",
        "level",
        "quantity",
        "material",
        "thickness_mm",
        "width_mm",
        "length_mm",
        "blank_length_mm",
        "hole_count",
        "end_cut_start_deg",
        "end_cut_end_deg",
        "mass_kg",
        "sheets",
    ]
}
