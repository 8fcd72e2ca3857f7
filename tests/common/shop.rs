//! A shop planner's audit of a build folder, from the files alone: every bolt clamps what
//! the schedule says it clamps, every coupling block fits between its marks on both twins,
//! every hole of the beams and spacers has a fastener through it. The tables of the bolt
//! standards are written out here from ISO 4014/4032/7089, not taken from the code.

use std::collections::BTreeMap;
use std::path::Path;

use dxf::entities::EntityType;

use super::outputs::csv;

/// ISO 4032 nut height m, ISO 7089 washer thickness h and the coarse pitch P (mm) by thread.
fn nut_washer_pitch(thread: &str) -> (f64, f64, f64) {
    match thread {
        "M8" => (6.8, 1.6, 1.25),
        "M10" => (8.4, 2.0, 1.5),
        "M12" => (10.8, 2.5, 1.75),
        "M16" => (14.8, 3.0, 2.0),
        "M20" => (18.0, 3.0, 2.5),
        "M24" => (21.5, 4.0, 3.0),
        t => panic!("no table for {t}"),
    }
}

/// ISO 4014's thread length b (mm) of an M`d` × `l` bolt: 2d + 6 up to 125 mm, 2d + 12 up to
/// 200 mm, 2d + 25 beyond.
fn iso4014_thread_mm(d: f64, l: f64) -> f64 {
    if l <= 125.0 {
        2.0 * d + 6.0
    } else if l <= 200.0 {
        2.0 * d + 12.0
    } else {
        2.0 * d + 25.0
    }
}

/// How many bolt lines of `hardware.csv` were judged. Every bolt (a line with a length) must
/// be long enough for grip, two washers, the nut and a pitch past it, and an ISO 4014 bolt's
/// plain shank (l − b, b = 2d + 6 / 2d + 12 / 2d + 25 for l ≤ 125 / ≤ 200 / above) must end
/// inside what it clamps, so that the nut bears.
pub fn bolts_clamp(out: &Path, washers: f64) -> usize {
    let mut judged = 0;
    for r in csv(out, "hardware.csv") {
        // Nuts and washers have no length; wood screws (the fillers' fixings) clamp no grip
        // with a nut: tests/build.rs checks their length against slat and gap.
        if r["length_mm"].is_empty() || r["item"].ends_with(" screw") {
            continue;
        }
        let l: f64 = r["length_mm"].parse().expect("length");
        let grip: f64 = r["grip_mm"].parse().expect("grip");
        // `... ISO 4014 - M8 x 180 - 8.8`
        let des = &r["designation"];
        let thread = des
            .split(" - ")
            .nth(1)
            .and_then(|s| s.split(" x ").next())
            .expect("thread");
        assert!(des.contains(&format!(" x {l} ")), "{des} vs {l}");
        let d: f64 = thread[1..].parse().expect("diameter");
        let (m, h, p) = nut_washer_pitch(thread);
        let stud = r["item"].contains("stud");
        let w = if stud { 1.0 } else { washers };
        let clamp = grip + w * h;
        assert!(
            l >= clamp + m + p - 1e-9,
            "{}: {des} is {l} mm, needs {}",
            r["item"],
            clamp + m + p
        );
        if des.contains("ISO 4014") {
            let b = iso4014_thread_mm(d, l);
            assert!(
                l - b <= clamp + 1e-9,
                "{}: {des} has a {} mm plain shank, it clamps {clamp} mm",
                r["item"],
                l - b
            );
        }
        judged += 1;
    }
    judged
}

/// The slats of `slats.json`, by ID: their joint positions (node → mm from the datum).
fn slat_features(out: &Path) -> BTreeMap<String, BTreeMap<String, f64>> {
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("slats.json")).expect("slats.json"))
            .expect("json");
    v["slats"]
        .as_array()
        .expect("slats")
        .iter()
        .map(|s| {
            let f = s["features"]
                .as_array()
                .expect("features")
                .iter()
                .map(|f| {
                    (
                        f["node"].as_str().expect("node").to_string(),
                        f["s_mm"].as_f64().expect("s"),
                    )
                })
                .collect();
            (s["id"].as_str().expect("id").to_string(), f)
        })
        .collect()
}

/// x of every `MARK_LINE` line of a part DXF that spans the part's width (mm).
fn mark_lines(path: &Path) -> Vec<f64> {
    let d = dxf::Drawing::load_file(path).expect("DXF reads");
    d.entities()
        .filter(|e| e.common.layer == "MARK_LINE")
        .filter_map(|e| match &e.specific {
            EntityType::Line(l) if (l.p1.x - l.p2.x).abs() < 1e-6 => Some(l.p1.x),
            EntityType::LwPolyline(p) if p.vertices.len() == 2 => {
                let (a, b) = (&p.vertices[0], &p.vertices[1]);
                ((a.x - b.x).abs() < 1e-6).then_some(a.x)
            }
            _ => None,
        })
        .collect()
}

/// The part pieces of each slat (a spliced slat has several), by slat ID: each piece's ID,
/// the x of the slat datum on it (`part_geometry`) and its blank length (`parts.csv`), mm.
pub fn slat_pieces(out: &Path) -> BTreeMap<String, Vec<(String, f64, f64)>> {
    let geometry: serde_json::Value = serde_json::from_slice(
        &std::fs::read(out.join("schedules/schedules.json")).expect("schedules.json"),
    )
    .expect("json");
    let blank: BTreeMap<String, f64> = csv(out, "parts.csv")
        .iter()
        .map(|r| {
            (
                r["id"].clone(),
                r["blank_length_mm"].parse().expect("blank"),
            )
        })
        .collect();
    let mut pieces: BTreeMap<String, Vec<(String, f64, f64)>> = BTreeMap::new();
    for g in geometry["part_geometry"].as_array().expect("geometry") {
        if g["kind"] == "slat" {
            let len = blank[g["id"].as_str().expect("id")];
            pieces
                .entry(g["source"].as_str().expect("source").to_string())
                .or_default()
                .push((
                    g["id"].as_str().expect("id").to_string(),
                    g["datum_x_mm"].as_f64().expect("datum"),
                    len,
                ));
        }
    }
    pieces
}

/// Every block of `blocks.csv` on both twins of its lamella, placed from `slats.json` and the
/// schedule's own ends (printed to 0.1 mm): it starts at least `gap_mm / 2` from its joint
/// (more where the bolt leans) and is as long as its block type; on each slat, blocks either
/// side of one bolt keep the gap and all others at least `clearance_mm`; both ends of every
/// block are mark lines in the slat's part DXF (within the printing's 0.05 mm), and the
/// schedule's second-twin columns give the places of that twin's marks. The block
/// counts per length equal `blocks_spacers.csv`. Returns the block ends found among the marks.
pub fn blocks_fit_marks(out: &Path, gap_mm: f64, clearance_mm: f64) -> usize {
    let slats = slat_features(out);
    let rows = csv(out, "blocks.csv");
    assert!(!rows.is_empty(), "no blocks");
    let lengths: BTreeMap<String, f64> = csv(out, "blocks_spacers.csv")
        .iter()
        .filter(|r| r["kind"] == "block")
        .map(|r| (r["id"].clone(), r["length_mm"].parse().expect("length")))
        .collect();
    let mut per_type: BTreeMap<String, u32> = BTreeMap::new();
    let mut twins_checked = 0usize;
    // (start, end, joint) of every block along each slat.
    let mut spans: BTreeMap<String, Vec<(f64, f64, String)>> = BTreeMap::new();
    for r in &rows {
        *per_type.entry(r["block"].clone()).or_default() += 1;
        let len = lengths[&r["block"]];
        let side = if r["side"] == "start" { -1.0 } else { 1.0 };
        let (from, to): (f64, f64) = (
            r["from_mm"].parse().expect("from"),
            r["to_mm"].parse().expect("to"),
        );
        assert!(
            (to - from - len).abs() <= 0.1 + 1e-9,
            "{} at {}: {from}..{to} mm for a {len} mm block",
            r["slat"],
            r["joint"]
        );
        // The near end, from the joint along the first twin (positive).
        let s_first = slats[r["slat"].as_str()][r["joint"].as_str()];
        let near = if side > 0.0 {
            from - s_first
        } else {
            s_first - to
        };
        assert!(
            near >= 0.5 * gap_mm - 0.05 - 1e-9,
            "{} at {}: a block {near:.2} mm from the bolt axis, inside the {gap_mm} mm gap",
            r["slat"],
            r["joint"]
        );
        for slat in [&r["slat"], &r["twin"]] {
            let s = slats[slat.as_str()][r["joint"].as_str()];
            let a = s + side * near;
            let b = a + side * len;
            if slat == &r["twin"] {
                // The schedule's second-twin figures are the same place on that twin.
                let (tf, tt): (f64, f64) = (
                    r["twin_from_mm"].parse().expect("twin_from_mm"),
                    r["twin_to_mm"].parse().expect("twin_to_mm"),
                );
                assert!(
                    (tf - a.min(b)).abs() <= 0.1 + 1e-9 && (tt - a.max(b)).abs() <= 0.1 + 1e-9,
                    "{} at {}: blocks.csv puts it at {tf}..{tt} mm on {slat}, its marks are at \
                     {:.2}..{:.2}",
                    r["slat"],
                    r["joint"],
                    a.min(b),
                    a.max(b)
                );
                twins_checked += 1;
            }
            spans
                .entry(slat.clone())
                .or_default()
                .push((a.min(b), a.max(b), r["joint"].clone()));
        }
    }
    assert_eq!(
        twins_checked,
        rows.len(),
        "every block's second-twin place checked"
    );
    for r in csv(out, "blocks_spacers.csv")
        .iter()
        .filter(|r| r["kind"] == "block")
    {
        assert_eq!(
            per_type.get(&r["id"]).copied().unwrap_or(0),
            r["quantity"].parse::<u32>().expect("quantity"),
            "{}",
            r["id"]
        );
    }
    let pieces = slat_pieces(out);
    let mut found = 0;
    let mut marks_of: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for (slat, list) in &mut spans {
        list.sort_by(|a, b| a.0.total_cmp(&b.0));
        for w in list.windows(2) {
            let need = if w[0].2 == w[1].2 {
                gap_mm
            } else {
                clearance_mm
            };
            assert!(
                w[1].0 - w[0].1 >= need - 0.1 - 1e-6,
                "{slat}: blocks at {} and {} are {:.2} mm apart, need {need}",
                w[0].2,
                w[1].2,
                w[1].0 - w[0].1
            );
        }
        for (a, b, joint) in list.iter() {
            for s in [a, b] {
                let piece = pieces[slat.as_str()]
                    .iter()
                    .find(|(_, datum, len)| (0.0..=*len).contains(&(datum + s)));
                let Some((id, datum, _)) = piece else {
                    panic!("{slat}: block end at {s} mm ({joint}) lies on no piece");
                };
                let marks = marks_of
                    .entry(id.clone())
                    .or_insert_with(|| mark_lines(&out.join("parts").join(format!("{id}.dxf"))));
                assert!(
                    marks.iter().any(|x| (x - (datum + s)).abs() <= 0.05 + 1e-6),
                    "{id}: no mark at {:.2} mm for the block at {joint}",
                    datum + s
                );
                found += 1;
            }
        }
    }
    found
}

/// Every nested part is on the sheets `parts.csv` names, as many copies as its quantity; each
/// sheet DXF lists the same parts and counts on its `INFO` layer (`<id> x <n>`) and has as
/// many outlines on `CUT_OUTER` as it lists copies. Returns the sheets checked.
pub fn sheet_lists_match(out: &Path) -> usize {
    let mut from_csv: BTreeMap<String, BTreeMap<String, u32>> = BTreeMap::new();
    for r in csv(out, "parts.csv") {
        let mut total = 0;
        for entry in r["sheets"].split(' ').filter(|e| !e.is_empty()) {
            let (sheet, n) = entry.rsplit_once(':').expect("sheet:count");
            let n: u32 = n.parse().expect("count");
            total += n;
            from_csv
                .entry(sheet.to_string())
                .or_default()
                .insert(r["id"].clone(), n);
        }
        assert_eq!(
            total,
            r["quantity"].parse::<u32>().expect("quantity"),
            "{}: on sheets {}",
            r["id"],
            r["sheets"]
        );
    }
    let panels: std::collections::BTreeSet<String> = csv(out, "panels.csv")
        .into_iter()
        .map(|r| r["id"].clone())
        .collect();
    let mut checked = 0;
    for e in std::fs::read_dir(out.join("sheets")).expect("sheets") {
        let path = e.expect("entry").path();
        if path.extension().and_then(|x| x.to_str()) != Some("dxf") {
            continue;
        }
        let id = path.file_stem().and_then(|s| s.to_str()).expect("name");
        let d = dxf::Drawing::load_file(&path).expect("DXF reads");
        let mut listed: BTreeMap<String, u32> = BTreeMap::new();
        let mut outlines = 0;
        for ent in d.entities() {
            match &ent.specific {
                EntityType::Text(t) if ent.common.layer == "INFO" => {
                    if let Some((part, n)) = t.value.rsplit_once(" x ") {
                        if let Ok(n) = n.parse::<u32>() {
                            listed.insert(part.to_string(), n);
                        }
                    }
                }
                EntityType::LwPolyline(_) if ent.common.layer == "CUT_OUTER" => outlines += 1,
                _ => {}
            }
        }
        // Glass panels are nested but listed in panels.csv, not parts.csv.
        let expected = from_csv.get(id).cloned().unwrap_or_default();
        let listed_parts: BTreeMap<String, u32> = listed
            .iter()
            .filter(|(p, _)| !panels.contains(*p))
            .map(|(p, n)| (p.clone(), *n))
            .collect();
        assert_eq!(listed_parts, expected, "{id}: INFO list against parts.csv");
        assert_eq!(outlines, listed.values().sum::<u32>(), "{id}: outlines");
        checked += 1;
    }
    checked
}

/// One bar piece of a cut profile line (mullion or press strip) from `cutlist.csv`: where it
/// starts along its line (mm from the line's first piece's start) and its holes there
/// (position along the line, diameter).
pub struct LinePiece {
    pub kind: String,
    pub start_mm: f64,
    pub length_mm: f64,
    pub holes: Vec<(f64, f64)>,
}

/// The mullion and press strip pieces of every G line of a build (`F-G-001-m01`, `-p01`, …
/// under `F-G-001`), laid end to end in their order with an open joint of `gap_mm` between
/// pieces of one kind; both kinds start at the line's start.
pub fn profile_lines(out: &Path, gap_mm: f64) -> BTreeMap<String, Vec<LinePiece>> {
    let floats = |s: &str| -> Vec<f64> {
        s.split_whitespace()
            .map(|v| v.parse().expect("number"))
            .collect()
    };
    let mut lines: BTreeMap<String, Vec<LinePiece>> = BTreeMap::new();
    let mut next: BTreeMap<(String, String), f64> = BTreeMap::new();
    for r in csv(out, "cutlist.csv") {
        let kind = r["kind"].clone();
        if kind != "mullion" && kind != "press strip" {
            continue;
        }
        let (line, _) = r["id"].rsplit_once('-').expect("a piece number");
        let len: f64 = r["length_mm"].parse().expect("length");
        let start = next.entry((line.to_string(), kind.clone())).or_insert(0.0);
        let holes = floats(&r["holes_at_mm"])
            .into_iter()
            .zip(floats(&r["hole_diameters_mm"]))
            .map(|(x, d)| (*start + x, d))
            .collect();
        lines.entry(line.to_string()).or_default().push(LinePiece {
            kind,
            start_mm: *start,
            length_mm: len,
            holes,
        });
        *start += len + gap_mm;
    }
    lines
}

/// One bolt's stack from its head: the thicknesses (mm) of what it passes, washer first, and
/// after which of them a shear plane falls.
pub struct Stack<'a> {
    pub item: &'a str,
    pub layers_mm: &'a [f64],
    pub plane_after: &'a [usize],
}

/// For each stack, the `hardware.csv` line of its bolt states the unthreaded shank (ISO 4014:
/// l − b − 5P, the run-out taking five pitches; to the CSV's 0.1 mm), the number of shear planes and how many
/// fall on the thread, as the stack and the standard give them. Returns the lines judged.
pub fn shear_planes_stated(out: &Path, stacks: &[Stack]) -> usize {
    let rows = csv(out, "hardware.csv");
    let mut judged = 0;
    for s in stacks {
        let r = rows
            .iter()
            .find(|r| r["item"] == s.item)
            .unwrap_or_else(|| panic!("no {} in hardware.csv", s.item));
        let des = &r["designation"];
        assert!(des.contains("ISO 4014"), "{des}");
        let l: f64 = r["length_mm"].parse().expect("length");
        let thread = des
            .split(" - ")
            .nth(1)
            .and_then(|x| x.split(" x ").next())
            .expect("thread");
        let d: f64 = thread[1..].parse().expect("diameter");
        let (_, _, p) = nut_washer_pitch(thread);
        let b = iso4014_thread_mm(d, l);
        let shank = l - b - 5.0 * p;
        let at: Vec<f64> = s
            .plane_after
            .iter()
            .map(|&k| s.layers_mm[..=k].iter().sum())
            .collect();
        let on_thread = at.iter().filter(|&&x| x > shank).count();
        let num = |k: &str| {
            r[k].parse::<f64>()
                .unwrap_or_else(|_| panic!("{k}: {}", r[k]))
        };
        assert!(
            (num("unthreaded_shank_mm") - shank).abs() <= 0.05 + 1e-9,
            "{}: shank {} against {shank}",
            s.item,
            r["unthreaded_shank_mm"]
        );
        assert_eq!(num("shear_planes") as usize, at.len(), "{}", s.item);
        assert_eq!(
            num("shear_planes_on_thread") as usize,
            on_thread,
            "{}: planes at {at:?} mm, shank {shank} mm",
            s.item
        );
        judged += 1;
    }
    judged
}
