//! The glass schedules a glazier orders and labels from: `glass_order.csv`, one row per
//! panel with its size, build-up, heat treatment, interlayer, edge work and sharpest corner,
//! and `glass_labels.csv`, the sticker for each panel (glass is not engraved), with where it
//! goes.

use lamella_fabrication::panels::PanelInfo;
use lamella_fabrication::template::Panels;

use crate::csv::table;
use crate::fmt_fixed;

use lamella_fabrication::template::CLIP_BELOW_DEG;

/// Figures to one decimal, joined by `/` (one CSV field).
fn join(v: &[f64]) -> String {
    v.iter()
        .map(|x| fmt_fixed(*x, 1))
        .collect::<Vec<_>>()
        .join("/")
}

/// The build-up in words: `13.52 mm laminated of 2 x 6.0 mm plies with 1.52 mm interlayer`
/// (or without the interlayer's thickness when the system does not give it), or
/// `12.0 mm monolithic`.
pub fn build_up(spec: &Panels) -> String {
    match spec.ply_thickness_mm {
        Some(ply) if ply < spec.thickness_mm => {
            let il = spec.interlayer_mm.unwrap_or(0.0);
            let n = ((spec.thickness_mm + il) / (ply + il)).round().max(2.0);
            match spec.interlayer_mm {
                Some(il) => format!(
                    "{} mm laminated of {} x {} mm plies with {} mm interlayer{}",
                    fmt_fixed(spec.thickness_mm, 2),
                    n,
                    fmt_fixed(ply, 1),
                    fmt_fixed(il, 2),
                    if n > 2.0 { "s" } else { "" }
                ),
                None => format!(
                    "{} mm laminated of {} x {} mm plies",
                    fmt_fixed(spec.thickness_mm, 1),
                    n,
                    fmt_fixed(ply, 1)
                ),
            }
        }
        _ => format!("{} mm monolithic", fmt_fixed(spec.thickness_mm, 1)),
    }
}

/// `glass_order.csv`.
pub fn glass_order_csv(spec: &Panels, panels: &[PanelInfo]) -> Vec<u8> {
    let laminated = spec
        .ply_thickness_mm
        .is_some_and(|ply| ply < spec.thickness_mm);
    let interlayer = match (&spec.interlayer, laminated) {
        (Some(i), _) => i.clone(),
        (None, true) => "PVB 1.52 mm".into(),
        (None, false) => String::new(),
    };
    let rows: Vec<Vec<String>> = panels
        .iter()
        .map(|p| {
            vec![
                p.id.clone(),
                fmt_fixed(p.width_mm, 1),
                fmt_fixed(p.height_mm, 1),
                fmt_fixed(p.area_m2, 4),
                fmt_fixed(p.mass_kg, 2),
                build_up(spec),
                spec.heat_treatment.clone(),
                interlayer.clone(),
                spec.edge_work.clone(),
                fmt_fixed(p.min_corner_deg, 1),
                match (p.clipped_corners, p.min_corner_deg < CLIP_BELOW_DEG) {
                    (0, false) => "no".into(),
                    (0, true) => "yes, not clipped in the DXF".into(),
                    (n, _) => format!("clipped {n} x {} mm", fmt_fixed(spec.corner_clip_mm, 0)),
                },
                fmt_fixed(p.bend_radius_m, 2),
                fmt_fixed(p.edge_bow_mm, 1),
                p.node_cuts.to_string(),
                join(&p.edge_lengths_mm),
                join(&p.corner_angles_deg),
            ]
        })
        .collect();
    table(
        &[
            "id",
            "width_mm",
            "height_mm",
            "area_m2",
            "mass_kg",
            "build_up",
            "heat_treatment",
            "interlayer",
            "edge_work",
            "min_corner_deg",
            "clip_corner",
            "bend_radius_m",
            "edge_bow_mm",
            "node_cuts",
            "edges_mm",
            "corners_deg",
        ],
        &rows,
    )
    .into_bytes()
}

/// `glass_labels.csv`: the sticker text of each panel (its ID and corner nodes) and where it
/// goes: the inner face, at the centroid of the cut outline (mm in the panel's DXF frame).
pub fn glass_labels_csv(panels: &[PanelInfo]) -> Vec<u8> {
    let rows: Vec<Vec<String>> = panels
        .iter()
        .map(|p| {
            vec![
                p.id.clone(),
                format!("{} | corners {}", p.id, p.corners.join(" ")),
                "inner".into(),
                fmt_fixed(p.sticker_at_mm[0], 1),
                fmt_fixed(p.sticker_at_mm[1], 1),
            ]
        })
        .collect();
    table(&["panel", "sticker_text", "face", "x_mm", "y_mm"], &rows).into_bytes()
}

/// The setting-block columns of a panel's row: its lowest corner, and per block (under the
/// lower end at the lowest corner, at the other corner, against the mullion edge) the node
/// its carrier is beside, its middle's distance from the glass corner along the edge, its
/// load; the largest bearing pressure, and how far the end carriers reach beyond the
/// mullions' faces. Empty without carriers.
pub(crate) fn seating_cells(
    st: Option<&lamella_fabrication::panels::seats::Seating>,
) -> Vec<String> {
    let Some(st) = st else {
        return vec![String::new(); 6];
    };
    let join = |g: &dyn Fn(&lamella_fabrication::panels::seats::Seat) -> String| {
        st.seats.iter().map(g).collect::<Vec<_>>().join(" ")
    };
    vec![
        st.lowest.clone(),
        join(&|x| x.node.clone()),
        join(&|x| fmt_fixed(x.from_corner_mm, 1)),
        join(&|x| fmt_fixed(x.load_n, 0)),
        fmt_fixed(
            st.seats.iter().map(|x| x.pressure_mpa).fold(0.0, f64::max),
            2,
        ),
        fmt_fixed(st.carrier_overhang_mm, 1),
    ]
}
