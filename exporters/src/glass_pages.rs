//! The book's glass drawings: one per panel, four to a page, each the panel's cut outline
//! (its DXF) to a standard scale as seen from outside, with every edge's length and corner's
//! angle, which edges the mullions clamp and which are sealed joints, the corner nodes, the
//! sticker's place, and what the glazier orders it by.

use crate::book::{BLACK, BLUE, GREY, RED, header, standard_scale};

/// The setting blocks' colour.
const GREEN: [f64; 3] = [0.0, 0.55, 0.0];
use crate::fmt_fixed;
use crate::labels::Labels;
use crate::pdf::{Font, Page};
use lamella_fabrication::panels::edges::{EdgeRole, panel_edges};
use lamella_fabrication::panels::{PanelInfo, corner_indices};
use lamella_fabrication::parts::Part;
use lamella_fabrication::template::Panels;

/// Drawings per page, and the room (mm) of each drawing on the A3 page.
const PER_PAGE: usize = 4;
const CELL_H: f64 = 62.0;
const DRAW_W: f64 = 270.0;
const DRAW_H: f64 = 46.0;

/// The glass drawing pages of `panels` (their parts from `parts`, by ID).
pub(crate) fn glass_pages(
    pages: &mut Vec<Page>,
    sub: &str,
    spec: &Panels,
    panels: &[PanelInfo],
    parts: &[Part],
) {
    for chunk in panels.chunks(PER_PAGE) {
        let mut pg = Page::new();
        header(
            &mut pg,
            "Glass panels",
            &format!(
                "{sub}: each cut outline as seen from outside, mm; blue: clamped on the mullion \
                 named, red: end joint (sealed), grey: corner cut, green: setting block"
            ),
        );
        for (k, info) in chunk.iter().enumerate() {
            if let Some(part) = parts.iter().find(|p| p.id == info.id) {
                drawing(&mut pg, spec, info, part, 262.0 - CELL_H * k as f64);
            }
        }
        pages.push(pg);
    }
}

/// One panel's drawing in the cell whose top is at `top` (mm on the page).
fn drawing(pg: &mut Page, spec: &Panels, info: &PanelInfo, part: &Part, top: f64) {
    let q: Vec<[f64; 2]> = part.outline.iter().map(|v| [v.x_mm, v.y_mm]).collect();
    let n = q.len();
    if n < 3 {
        return;
    }
    let (w, h) = (info.width_mm, info.height_mm);
    let scale = standard_scale(w, DRAW_W).max(standard_scale(h, DRAW_H));
    let (ox, oy) = (28.0, top - 9.0 - DRAW_H + 0.5 * (DRAW_H - h / scale));
    let tr = |p: [f64; 2]| [ox + p[0] / scale, oy + p[1] / scale];
    // The drawing's labels keep clear of each other and of the sticker's box.
    let mut labels = Labels::default();
    let st = tr(info.sticker_at_mm);
    labels.reserve([st[0] - 4.0, st[1] - 1.5, st[0] + 4.0, st[1] + 1.5]);
    pg.pen(BLACK, 0.2);
    pg.text(
        [15.0, top - 4.0],
        3.5,
        Font::Sans,
        &format!(
            "{}   {} x {} mm (bounding box), {} m2, {} kg, scale 1:{}",
            info.id,
            fmt_fixed(w, 1),
            fmt_fixed(h, 1),
            fmt_fixed(info.area_m2, 3),
            fmt_fixed(info.mass_kg, 1),
            fmt_fixed(scale, 0)
        ),
    );
    // The developed grid: its corners are the panel's corner nodes.
    let cols = info.grid_cols.max(1);
    let f = &info.grid_flat_mm;
    let c = centroid(&q);
    // The marks the labels keep clear of: the corner nodes' circles and the setting blocks
    // (each drawn 1 mm wide on paper, outside the edge it bears on).
    let last = f.len().saturating_sub(1);
    for p in [
        f.first(),
        f.get(cols - 1),
        f.get(last + 1 - cols),
        f.get(last),
    ]
    .into_iter()
    .flatten()
    {
        let a = tr(*p);
        labels.reserve([a[0] - 0.6, a[1] - 0.6, a[0] + 0.6, a[1] + 0.6]);
    }
    let block_mm = spec
        .glazing
        .as_ref()
        .and_then(|g| g.carriers.as_ref())
        .map_or(0.0, |c| c.block_length_mm);
    let block_marks: Vec<[[f64; 2]; 4]> = info.seating.as_ref().map_or(Vec::new(), |st| {
        st.seats
            .iter()
            .map(|seat| {
                let (p, n) = (seat.at_mm, seat.push);
                let along = [n[1] * 0.5 * block_mm, -n[0] * 0.5 * block_mm];
                let a = tr([p[0] - along[0], p[1] - along[1]]);
                let b = tr([p[0] + along[0], p[1] + along[1]]);
                [a, b, [b[0] - n[0], b[1] - n[1]], [a[0] - n[0], a[1] - n[1]]]
            })
            .collect()
    });
    for m in &block_marks {
        let xs = m.map(|p| p[0]);
        let ys = m.map(|p| p[1]);
        labels.reserve([
            xs.iter().copied().fold(f64::INFINITY, f64::min),
            ys.iter().copied().fold(f64::INFINITY, f64::min),
            xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ys.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ]);
    }
    // Corners at the ends of a corner cut: their angles go with the cut's label.
    let mut at_cut = vec![false; n];
    let corners = corner_indices(&q);
    for e in panel_edges(&q, info) {
        let (from, to, run, len, mid) = (e.from, e.to, e.run, e.length_mm, e.mid);
        let kind = e.role;
        if kind == EdgeRole::Cut {
            at_cut[from] = true;
            at_cut[to] = true;
        }
        let (rgb, width) = match kind {
            EdgeRole::Mullion(_) => (BLUE, 0.5),
            EdgeRole::End => (RED, 0.35),
            EdgeRole::Cut => (GREY, 0.35),
        };
        pg.pen(rgb, width);
        let pts: Vec<[f64; 2]> = run.iter().map(|&p| tr(p)).collect();
        pg.polyline(&pts, false);
        // The length just outside the edge's middle (outward: away from the centroid); a
        // cut's inside it, with the angles at its two ends.
        let (dx, dy) = (mid[0] - c[0], mid[1] - c[1]);
        let d = dx.hypot(dy).max(1e-9);
        let at = tr(mid);
        let off = if kind == EdgeRole::Cut { -9.0 } else { 3.5 };
        let label = match kind {
            EdgeRole::Mullion(s) if !info.mullions[s].is_empty() => {
                format!("{} (on {})", fmt_fixed(len, 1), info.mullions[s])
            }
            EdgeRole::Cut => format!(
                "cut {}: {}/{}d",
                fmt_fixed(len, 1),
                fmt_fixed(interior_deg(&q, from), 1),
                fmt_fixed(interior_deg(&q, to), 1)
            ),
            _ => fmt_fixed(len, 1),
        };
        // Monospaced at 2 mm: 1.2 mm a character; the text starts away from the edge on
        // its outer side (or ends there, on the left).
        let wide = 1.2 * label.len() as f64;
        let outward = if kind == EdgeRole::Cut { -dx } else { dx };
        let x0 = if outward >= 0.0 { 0.0 } else { -wide };
        pg.pen(BLACK, 0.1);
        labels.place(
            pg,
            [at[0] + off * dx / d + x0, at[1] + off * dy / d - 0.8],
            2.0,
            Font::Mono,
            &label,
        );
    }
    // Corner angles inside each corner.
    for &k in corners.iter().filter(|&&k| !at_cut[k]) {
        let p = q[k];
        let (dx, dy) = (c[0] - p[0], c[1] - p[1]);
        let d = dx.hypot(dy).max(1e-9);
        let inward = 6.0 * scale;
        let at = tr([p[0] + inward * dx / d, p[1] + inward * dy / d]);
        let angle = interior_deg(&q, k);
        labels.place(
            pg,
            [at[0] - 3.0, at[1] - 0.8],
            1.8,
            Font::Mono,
            &format!("{}d", fmt_fixed(angle, 1)),
        );
    }
    // The corner nodes (the grid's corners: where the node axes stand, outside the glass).
    pg.pen(GREY, 0.1);
    for (node, at) in [
        (&info.corners[0], f.first()),
        (&info.corners[3], f.get(cols - 1)),
        (&info.corners[1], f.get(last + 1 - cols)),
        (&info.corners[2], f.get(last)),
    ] {
        if let Some(&p) = at {
            let a = tr(p);
            pg.circle(a, 0.5);
            let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
            let d = dx.hypot(dy).max(1e-9);
            let right = if dx >= 0.0 { 1.5 } else { -9.5 };
            labels.place(
                pg,
                [a[0] + right, a[1] + 2.5 * dy / d - 0.6],
                1.8,
                Font::Sans,
                node,
            );
        }
    }
    // The setting blocks, outside the glass edges they bear on, each with its load.
    if let Some(st) = &info.seating {
        pg.pen(GREEN, 0.3);
        for (k, seat) in st.seats.iter().enumerate() {
            let [a, b, _, _] = block_marks[k];
            let n = seat.push;
            pg.polyline(&block_marks[k], true);
            // Its name just outside the edge (the loads are in the notes).
            let m = [
                0.5 * (a[0] + b[0]) - n[0] * 2.5,
                0.5 * (a[1] + b[1]) - n[1] * 2.5,
            ];
            labels.place(
                pg,
                [m[0] - 1.2, m[1] - 0.6],
                1.6,
                Font::Sans,
                &format!("B{}", k + 1),
            );
        }
        pg.pen(BLACK, 0.1);
    }
    // The sticker, on the outer face.
    let s = tr(info.sticker_at_mm);
    pg.pen(BLACK, 0.15);
    pg.polyline(
        &[
            [s[0] - 4.0, s[1] - 1.5],
            [s[0] + 4.0, s[1] - 1.5],
            [s[0] + 4.0, s[1] + 1.5],
            [s[0] - 4.0, s[1] + 1.5],
        ],
        true,
    );
    pg.text([s[0] - 3.4, s[1] - 0.7], 1.6, Font::Sans, "label");
    // What it is ordered and checked by.
    let notes = [
        crate::glass::build_up(spec),
        spec.heat_treatment.clone(),
        format!(
            "{}{}",
            spec.interlayer.as_deref().unwrap_or(""),
            if spec.interlayer.is_some() { ", " } else { "" }
        ) + &spec.edge_work,
        format!(
            "corners cut: {} clipped, {} clear of node bolts",
            info.clipped_corners, info.node_cuts
        ),
        format!(
            "cold-bent to R {} m, warp {} mm: {} MPa ({})",
            fmt_fixed(info.bend_radius_m, 2),
            fmt_fixed(info.warp_mm, 0),
            fmt_fixed(info.bend_stress_mpa, 1),
            if info.bend_ok { "ok" } else { "over the limit" }
        ),
        format!(
            "seats on its mullions at up to {} deg; sides bow {} mm",
            fmt_fixed(info.seat_angle_deg, 1),
            fmt_fixed(info.edge_bow_mm, 1)
        ),
        info.seating.as_ref().map_or_else(
            || "no setting blocks".to_string(),
            |st| {
                let load = |k: usize| fmt_fixed(st.seats[k].load_n, 0);
                format!(
                    "blocks (green): B1 {}, B2 {} N (end), B3 {} N (mullion)",
                    load(0),
                    load(1),
                    load(2)
                )
            },
        ),
        format!("outline: parts/{}.dxf", info.id),
    ];
    for (k, line) in notes.iter().enumerate() {
        pg.text([300.0, top - 11.0 - 4.2 * k as f64], 2.6, Font::Sans, line);
    }
    pg.pen(GREY, 0.1);
    pg.line([15.0, top - CELL_H + 3.0], [405.0, top - CELL_H + 3.0]);
}

fn centroid(q: &[[f64; 2]]) -> [f64; 2] {
    let n = q.len() as f64;
    [
        q.iter().map(|p| p[0]).sum::<f64>() / n,
        q.iter().map(|p| p[1]).sum::<f64>() / n,
    ]
}

/// The interior angle (degrees) of convex polygon `q` at vertex `k`.
fn interior_deg(q: &[[f64; 2]], k: usize) -> f64 {
    let n = q.len();
    let (p, a, b) = (q[(k + n - 1) % n], q[k], q[(k + 1) % n]);
    let (u, v) = ([p[0] - a[0], p[1] - a[1]], [b[0] - a[0], b[1] - a[1]]);
    let cos = (u[0] * v[0] + u[1] * v[1]) / (u[0].hypot(u[1]) * v[0].hypot(v[1]));
    cos.clamp(-1.0, 1.0).acos().to_degrees()
}
