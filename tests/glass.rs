//! The facade's glass as the glazier receives it: `lamella build steel-glass-facade`'s glass
//! order, labels and panel DXFs read back (with the `dxf` crate) and checked against each
//! other and against the glazing's hardware lines.

mod common;
use common::outputs::*;

/// The glass can be ordered and labelled from the package: glass_order.csv and
/// glass_labels.csv have one row per panel of panels.csv; each panel's sharpest corner is
/// recomputed from its DXF outline (read with the `dxf` crate) and matches the order list to
/// 0.1°, with the clip flag exactly where it is under 25°; the sticker sits inside the outline
/// and names the panel's corner nodes; no glass DXF carries engraving strokes; the glazing's
/// gaskets (mullion edges), weather seal (the joints across the ends, each once) and setting
/// blocks agree with the same outlines.
#[test]
fn facade_glass_can_be_ordered_and_labelled() {
    use dxf::entities::EntityType;
    let out = shared_build("steel-glass-facade");
    let panels = csv(&out, "panels.csv");
    let order = csv(&out, "glass_order.csv");
    let labels = csv(&out, "glass_labels.csv");
    assert!(panels.len() > 100, "{} panels", panels.len());
    assert_eq!(order.len(), panels.len());
    assert_eq!(labels.len(), panels.len());
    let (mut clipped, mut compared, mut node_cut_total) = (0, 0, 0);
    let (mut side_mm, mut end_mm, mut ends) = (0.0, 0.0, 0usize);
    let mut joints = std::collections::BTreeSet::new();
    for ((p, o), l) in panels.iter().zip(&order).zip(&labels) {
        let id = &p["id"];
        assert_eq!((&o["id"], &l["panel"]), (id, id));
        assert_eq!(
            o["build_up"], "13.52 mm laminated of 2 x 6.0 mm plies with 1.52 mm interlayer",
            "{id}"
        );
        assert_eq!(o["interlayer"], "PVB 1.52 mm", "{id}");
        assert!(
            l["sticker_text"].ends_with(&p["corners"]),
            "{id}: {}",
            l["sticker_text"]
        );
        let d = dxf::Drawing::load_file(out.join("parts").join(format!("{id}.dxf"))).expect("DXF");
        let mut outline = Vec::new();
        for e in d.entities() {
            match &e.specific {
                EntityType::LwPolyline(pl) if e.common.layer == "CUT_OUTER" => {
                    outline = pl.vertices.iter().map(|v| [v.x, v.y]).collect::<Vec<_>>();
                }
                EntityType::LwPolyline(_) => {
                    assert_ne!(e.common.layer, "MARK_TEXT", "{id}: engraved glass");
                }
                _ => {}
            }
        }
        let n = outline.len();
        assert!(n >= 3, "{id}: outline");
        // The outline's chains between its corners (a turn over 3°): the two longest are
        // the mullion edges, the rest the ends (with any corner clips).
        let turns: Vec<usize> = (0..n)
            .filter(|&k| {
                let (a, b, c) = (outline[(k + n - 1) % n], outline[k], outline[(k + 1) % n]);
                let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
                (u[0] * v[1] - u[1] * v[0])
                    .atan2(u[0] * v[0] + u[1] * v[1])
                    .abs()
                    .to_degrees()
                    > 3.0
            })
            .collect();
        let seg = |k: usize| {
            let (a, b) = (outline[k], outline[(k + 1) % n]);
            (b[0] - a[0]).hypot(b[1] - a[1])
        };
        let mut chains: Vec<f64> = (0..turns.len())
            .map(|i| {
                let (from, to) = (turns[i], turns[(i + 1) % turns.len()]);
                let mut l = 0.0;
                let mut k = from;
                while k != to {
                    l += seg(k);
                    k = (k + 1) % n;
                }
                l
            })
            .collect();
        chains.sort_by(|a, b| b.total_cmp(a));
        // The order list's edges are these, in some order.
        let mut listed: Vec<f64> = o["edges_mm"]
            .split('/')
            .map(|v| v.parse().expect("edge"))
            .collect();
        listed.sort_by(|a, b| b.total_cmp(a));
        assert_eq!(listed.len(), chains.len(), "{id}: edges");
        for (a, b) in listed.iter().zip(&chains) {
            assert!(
                (a - b).abs() <= 0.051,
                "{id}: edge {a} mm listed, {b} mm in the DXF"
            );
        }
        assert_eq!(
            o["corners_deg"].split('/').count(),
            chains.len(),
            "{id}: corners"
        );
        side_mm += chains[0] + chains[1];
        end_mm += chains[2..].iter().sum::<f64>();
        let c: Vec<&str> = p["corners"].split(' ').collect();
        for (x, y) in [(c[0], c[3]), (c[1], c[2])] {
            joints.insert(if x < y { (x, y) } else { (y, x) });
        }
        ends += 2;
        let sharpest = (0..n)
            .map(|k| {
                let (a, b, c) = (outline[(k + n - 1) % n], outline[k], outline[(k + 1) % n]);
                let (u, v) = ([a[0] - b[0], a[1] - b[1]], [c[0] - b[0], c[1] - b[1]]);
                let dot = u[0] * v[0] + u[1] * v[1];
                let cross = u[0] * v[1] - u[1] * v[0];
                cross.abs().atan2(dot).to_degrees()
            })
            .fold(180.0, f64::min);
        let listed: f64 = o["min_corner_deg"].parse().expect("angle");
        // No corner of a cut outline under 25°: the panel's sharper ones are clipped, each by
        // a 10 mm edge (two corners where there was one), and the order says how many.
        assert!(sharpest >= 25.0, "{id}: a {sharpest}° corner left to chip");
        // Corners: where the outline turns by more than 3° (the long sides are developed
        // mullions, bowed by a few millimetres through many points).
        let corners = turns.len();
        // Corners cut back off the node bolts' washers add a corner each.
        let node_cuts: usize = o["node_cuts"].parse().expect("node cuts");
        node_cut_total += node_cuts;
        let corners = corners - node_cuts;
        if o["clip_corner"] == "no" {
            assert_eq!(corners, 4, "{id}");
            assert!(
                (listed - sharpest).abs() <= 0.051,
                "{id}: {listed} vs {sharpest}"
            );
        } else {
            let cut: usize = o["clip_corner"]
                .strip_prefix("clipped ")
                .and_then(|r| r.strip_suffix(" x 10 mm"))
                .and_then(|k| k.parse().ok())
                .unwrap_or_else(|| panic!("{id}: {}", o["clip_corner"]));
            assert!(listed < 25.0, "{id}: clipped at {listed}°");
            assert_eq!(corners, 4 + cut, "{id}: {cut} corner(s) clipped");
            let short = (0..n)
                .map(|k| {
                    let (a, b) = (outline[k], outline[(k + 1) % n]);
                    (b[0] - a[0]).hypot(b[1] - a[1])
                })
                .fold(f64::INFINITY, f64::min);
            assert!((short - 10.0).abs() < 1e-3, "{id}: clip edge {short} mm");
            clipped += 1;
        }
        // The sticker's point lies inside the (convex) outline: on the same side of every edge.
        let at: [f64; 2] = ["x_mm", "y_mm"].map(|k| l[k].parse().expect("sticker"));
        let sides: Vec<f64> = (0..n)
            .map(|k| {
                let (a, b) = (outline[k], outline[(k + 1) % n]);
                (b[0] - a[0]) * (at[1] - a[1]) - (b[1] - a[1]) * (at[0] - a[0])
            })
            .collect();
        assert!(
            sides.iter().all(|s| *s > 0.0) || sides.iter().all(|s| *s < 0.0),
            "{id}"
        );
        compared += 1;
    }
    assert_eq!(compared, panels.len());
    assert!(clipped > 0, "the review found panels down to 18.8°");
    assert!(
        node_cut_total > 100,
        "{node_cut_total} corners cut off the node bolts"
    );
    // Glazing, two-edge clamped: a gasket on both faces of both mullion edges (counted along
    // the mullion axes from node to node, so 0–8 % over the glass edges read here, which stop
    // at the edge clearance), a weather seal along each joint across the panel ends once (an
    // end's glass edge is the axis length less ~2 × 16 mm), three setting blocks a panel (on carriers: tests/glass_seats.rs).
    let hardware = csv(&out, "hardware.csv");
    let count = |item: &str| -> u64 {
        hardware
            .iter()
            .find(|r| r["item"] == item)
            .unwrap_or_else(|| panic!("hardware.csv has no {item}"))["count"]
            .parse()
            .expect("count")
    };
    let gasket = count("glazing gasket (m)") as f64;
    let glass_edges_m = 2.0 * side_mm * 1e-3;
    assert!(
        gasket >= glass_edges_m && gasket <= 1.08 * glass_edges_m + 1.0,
        "gasket {gasket} m against {glass_edges_m:.0} m of mullion edges"
    );
    let per_joint = end_mm / ends as f64 * 1e-3;
    let seal = count("weather seal (m)") as f64;
    let joints_m = per_joint * joints.len() as f64;
    assert!(
        seal >= joints_m && seal <= 1.12 * joints_m + 1.0,
        "seal {seal} m against {} joints of {per_joint:.3} m",
        joints.len()
    );
    assert!(
        joints.len() < ends,
        "neighbouring panels share their joints"
    );
    assert_eq!(count("setting block"), 3 * panels.len() as u64);
}

/// The book draws every panel once (poppler's `pdftotext`): a "Glass panels" page holds its
/// title line and its DXF's name, and the page carries every edge length of the order list
/// (glass_order.csv `edges_mm`, to 0.1 mm), the mullions of its two clamped sides and its
/// four corner nodes.
#[test]
#[ignore = "needs poppler's pdftotext, which scripts/test.sh installs"]
fn every_glass_panel_is_drawn_in_the_book() {
    let out = shared_build("steel-glass-facade");
    let order = csv(&out, "glass_order.csv");
    let panels = csv(&out, "panels.csv");
    let pages: Vec<String> = pdf_pages(&out.join("book.pdf"), false)
        .into_iter()
        .filter(|p| p.contains("Glass panels"))
        .collect();
    assert_eq!(pages.len(), panels.len().div_ceil(4), "glass pages");
    let (mut drawn, mut lengths) = (0, 0);
    for (o, p) in order.iter().zip(&panels) {
        let id = &o["id"];
        let page = pages
            .iter()
            .find(|pg| pg.contains(&format!("outline: parts/{id}.dxf")))
            .unwrap_or_else(|| panic!("{id} is not drawn"));
        let title = format!("{id} {} x {} mm", o["width_mm"], o["height_mm"]);
        assert!(page.contains(&title), "{id}: no title line {title}");
        for e in o["edges_mm"].split('/') {
            assert!(page.contains(e), "{id}: edge {e} mm not on its page");
            lengths += 1;
        }
        for node in p["corners"].split_whitespace() {
            assert!(page.contains(node), "{id}: corner {node} not on its page");
        }
        drawn += 1;
    }
    assert_eq!(drawn, panels.len());
    assert!(
        lengths >= 4 * drawn,
        "{lengths} edge lengths for {drawn} panels"
    );
    // Both clamped sides name their mullion (a G strip's ID).
    let named = pages
        .iter()
        .map(|pg| pg.matches("(on F-G-").count())
        .sum::<usize>();
    assert_eq!(named, 2 * drawn, "mullion sides named");
}

/// No two words on the book's glass drawings overlap, as poppler lays them out
/// (`pdftotext -bbox`, in points): F-P057/058 had a clipped corner's angles, a node's name,
/// a setting block's name and an edge length over each other (46 pairs on 36 pages).
#[test]
#[ignore = "needs poppler's pdftotext, which scripts/test.sh installs"]
fn glass_drawing_labels_do_not_overlap() {
    let out = shared_build("steel-glass-facade");
    let o = std::process::Command::new("pdftotext")
        .arg("-bbox")
        .arg(out.join("book.pdf"))
        .arg("-")
        .output()
        .expect("pdftotext runs");
    assert!(o.status.success(), "pdftotext failed");
    let html = String::from_utf8_lossy(&o.stdout);
    let (mut pages, mut words, mut pairs) = (0, 0, 0u64);
    for page in html.split("<page ").skip(1) {
        let boxes: Vec<([f64; 4], String)> = page
            .split("<word ")
            .skip(1)
            .filter_map(|w| {
                let num = |k: &str| -> Option<f64> {
                    let v = w.split(&format!("{k}=\"")).nth(1)?.split('"').next()?;
                    v.parse().ok()
                };
                let text = w.split('>').nth(1)?.split('<').next()?.to_string();
                Some((
                    [num("xMin")?, num("yMin")?, num("xMax")?, num("yMax")?],
                    text,
                ))
            })
            .collect();
        if boxes.len() < 2 || boxes[0].1 != "Glass" || boxes[1].1 != "panels" {
            continue;
        }
        pages += 1;
        words += boxes.len();
        for (i, (a, ta)) in boxes.iter().enumerate() {
            for (b, tb) in &boxes[i + 1..] {
                let ox = a[2].min(b[2]) - a[0].max(b[0]);
                let oy = a[3].min(b[3]) - a[1].max(b[1]);
                assert!(
                    ox <= 0.3 || oy <= 0.3,
                    "glass page {pages}: \"{ta}\" and \"{tb}\" overlap by {ox:.1} x {oy:.1} pt"
                );
                pairs += 1;
            }
        }
    }
    let panels = csv(&out, "panels.csv").len();
    assert_eq!(pages, panels.div_ceil(4), "glass pages judged");
    assert!(words > 40 * panels, "{words} words on the glass pages");
    assert!(pairs > 10_000, "{pairs} word pairs judged");
}

/// The glass comes bent: a press strip screw closes millimetres, a flat panel's far corner
/// would stand off by its warp (panels.csv, over 150 mm). The erection sequence sets each
/// panel delivered bent, names the largest warp, bends nothing on site, and screws the press
/// strips down after the panels are set.
#[test]
fn glazing_comes_bent_and_the_press_strips_only_close_the_gaskets() {
    let out = shared_build("steel-glass-facade");
    let warp = csv(&out, "panels.csv")
        .iter()
        .map(|r| r["warp_mm"].parse::<f64>().expect("warp"))
        .fold(0.0, f64::max);
    assert!(warp > 100.0, "{warp} mm");
    let stages = csv(&out, "erection.csv");
    let text = |k: usize| stages[k].values().cloned().collect::<Vec<_>>().join(" ");
    let set = (0..stages.len())
        .find(|&k| text(k).contains("delivered bent to its shape"))
        .expect("a glazing stage");
    assert!(
        text(set).contains(&format!("up to {warp:.0} mm")),
        "{}",
        text(set)
    );
    for k in 0..stages.len() {
        let t = text(k);
        assert!(
            !t.contains("bend it") && !t.contains("clamp bar"),
            "stage {k}: {t}"
        );
    }
    let press = (0..stages.len())
        .find(|&k| text(k).contains("Fit the press strips"))
        .expect("a press strip stage");
    assert!(
        press > set,
        "press strips at stage {press}, glass set at {set}"
    );
}

/// Whether `p` lies inside the closed polygon `poly` (even-odd rule).
fn inside(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut c = false;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
        {
            c = !c;
        }
    }
    c
}

/// Each panel's DXF names its edges for the glazier on INFO (glass takes no engraving): two
/// "clamped on mullion F-G-…" notes naming two different mullions, and an "end joint, sealed"
/// note for each long end, every note wholly inside the cut outline (its start and its end,
/// from its height and angle), none on a cutting layer.
#[test]
fn glass_dxfs_name_their_edges() {
    use dxf::entities::EntityType;
    let out = shared_build("steel-glass-facade");
    let panels = csv(&out, "panels.csv");
    let mut notes = 0;
    for p in &panels {
        let path = out.join("parts").join(format!("{}.dxf", p["id"]));
        let d = dxf::Drawing::load_file(&path).expect("DXF reads");
        let mut outline = Vec::new();
        let mut texts = Vec::new();
        for e in d.entities() {
            match &e.specific {
                EntityType::LwPolyline(pl) if e.common.layer == "CUT_OUTER" => {
                    outline = pl.vertices.iter().map(|v| [v.x, v.y]).collect();
                }
                EntityType::Text(t)
                    if t.value.contains("clamped") || t.value.contains("end joint") =>
                {
                    assert_eq!(e.common.layer, "INFO", "{}: {}", p["id"], t.value);
                    texts.push(t.clone());
                }
                _ => {}
            }
        }
        assert!(outline.len() >= 4, "{}: no outline", p["id"]);
        let mullions: std::collections::BTreeSet<String> = texts
            .iter()
            .filter_map(|t| t.value.strip_prefix("clamped on mullion "))
            .map(str::to_string)
            .collect();
        assert_eq!(mullions.len(), 2, "{}: {mullions:?}", p["id"]);
        assert!(
            mullions.iter().all(|m| m.starts_with("F-G-")),
            "{mullions:?}"
        );
        let ends = texts
            .iter()
            .filter(|t| t.value == "end joint, sealed")
            .count();
        assert!((1..=2).contains(&ends), "{}: {ends} end notes", p["id"]);
        for t in &texts {
            let a = t.rotation.to_radians();
            let w = 0.6 * t.text_height * t.value.chars().count() as f64;
            let (x, y) = (t.location.x, t.location.y);
            let up = [-a.sin() * t.text_height, a.cos() * t.text_height];
            for q in [
                [x, y],
                [x + w * a.cos(), y + w * a.sin()],
                [x + up[0], y + up[1]],
                [x + w * a.cos() + up[0], y + w * a.sin() + up[1]],
            ] {
                assert!(
                    inside(&outline, q),
                    "{}: `{}` leaves the glass at {q:?}",
                    p["id"],
                    t.value
                );
            }
            notes += 1;
        }
    }
    assert!(
        notes >= 3 * panels.len(),
        "{notes} notes on {} panels",
        panels.len()
    );
}
