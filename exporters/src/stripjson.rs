//! `strips.json` and `slats.json`: the strips contract (coordinates in metres, `t` the
//! parameter of the strip's centre curve, lengths in millimetres where the key says `_mm`).

use lamella_core::Vec3;
use lamella_core::bspline::BSpline;
use lamella_core::strip_curve::tangent_tilt_deg;
use serde_json::{Value, json};

use lamella_fabrication::pipeline::StripSet;

/// Rounds to 1e-12 (metres: a picometre), so the files do not carry float noise that differs
/// between equivalent computations; the same rounding everywhere keeps output reproducible.
pub fn r12(x: f64) -> f64 {
    let y = (x * 1e12).round() / 1e12;
    if y == 0.0 { 0.0 } else { y }
}

/// Rounds millimetre values to 1e-6 mm (a nanometre).
pub fn r6(x: f64) -> f64 {
    let y = (x * 1e6).round() / 1e6;
    if y == 0.0 { 0.0 } else { y }
}

fn point(p: &Vec3) -> Value {
    json!([r12(p.x), r12(p.y), r12(p.z)])
}

fn spline(s: &BSpline) -> Value {
    json!({
        "degree": s.degree(),
        "knots": s.knots().iter().map(|&k| r12(k)).collect::<Vec<_>>(),
        "control_points": s.control_points().iter().map(point).collect::<Vec<_>>(),
    })
}

/// The strips document.
pub fn strips_json(set: &StripSet) -> String {
    let strips: Vec<Value> = set
        .strips
        .iter()
        .map(|s| {
            let u = &s.curve.node_params;
            let nodes: Vec<Value> = s
                .line
                .nodes
                .iter()
                .zip(u)
                .map(|(p, &t)| json!({"id": p.id, "t": r12(t), "p": point(&p.position)}))
                .collect();
            let mids: Vec<Value> = s
                .line
                .between
                .iter()
                .zip(&s.curve.mid_params)
                .filter_map(|(p, &t)| p.as_ref().map(|p| (p, t)))
                .map(
                    |(p, t)| json!({"id": p.id, "t": r12(t), "p": point(&s.curve.spline.point(t))}),
                )
                .collect();
            let tilt = s
                .line
                .nodes
                .iter()
                .zip(u)
                .map(|(p, &t)| tangent_tilt_deg(&s.curve.spline, t, &p.normal))
                .fold(0.0, f64::max);
            let boundaries: Vec<Value> = s
                .boundaries
                .iter()
                .map(|b| {
                    let mut v = spline(&b.spline);
                    v["offset_mm"] = json!(r6(b.offset_m * 1e3));
                    v["max_deviation_mm"] = json!(r6(b.max_deviation_m * 1e3));
                    v
                })
                .collect();
            let warnings: Vec<Value> = s
                .warnings
                .iter()
                .map(|w| {
                    json!({
                        "kind": w.kind.name(),
                        "strip": s.id,
                        "t_start": r12(w.t_start),
                        "t_end": r12(w.t_end),
                        "worst": r6(w.worst),
                        "message": w.message,
                    })
                })
                .collect();
            json!({
                "id": s.id,
                "family": s.line.role.name(),
                "grid_family": s.line.family.name(),
                "width_mm": r6(s.spec.width_m * 1e3),
                "placement": format!("{:?}", s.spec.placement).to_lowercase(),
                "model": s.model.name(),
                "max_ruling_angle_deg": r6(s.max_ruling_angle_deg),
                "centre": spline(&s.curve.spline),
                "boundaries": boundaries,
                "nodes": nodes,
                "mids": mids,
                "osculating_error_deg": r12(s.curve.osculating_error_deg),
                "tangent_tilt_max_deg": r6(tilt),
                "between_nodes": {
                    "in_plane_curvature_max_per_m": r6(s.fidelity.in_plane_curvature_per_m),
                    "in_plane_t": r12(s.fidelity.in_plane_at),
                    "in_plane_near_node": s.fidelity.in_plane_node,
                    "in_plane_bow_max_mm": r6(s.fidelity.in_plane_bow_m * 1e3),
                    "in_plane_bow_span": [s.fidelity.bow_span.0, s.fidelity.bow_span.1],
                    "in_between_points": s.fidelity.between_compared,
                    "in_between_deviation_max_mm": r6(s.fidelity.between_deviation_m * 1e3),
                    "in_between_worst_point": s.fidelity.between_point,
                },
                "warnings": warnings,
            })
        })
        .collect();
    let doc = json!({"format": "lamella-strips", "version": 1, "units": "m", "strips": strips});
    let mut text = serde_json::to_string_pretty(&doc).unwrap_or_default();
    text.push('\n');
    text
}

/// The slats document.
pub fn slats_json(set: &StripSet) -> String {
    let slats: Vec<Value> = set
        .slats
        .iter()
        .map(|s| {
            json!({
                "id": s.id,
                "strip": s.strip,
                "level": s.level,
                "offset_mm": r6(s.offset_mm),
                "t_start": r12(s.t_start),
                "t_end": r12(s.t_end),
                "length_mm": r6(s.length_mm),
                "width_mm": r6(s.width_mm),
                "thickness_mm": r6(s.thickness_mm),
                "end_cuts": s.end_cuts.iter().map(|c| json!({
                    "end": c.end, "angle_deg": r6(c.angle_deg), "along": c.along
                })).collect::<Vec<_>>(),
                "features": s.features.iter().map(|f| json!({
                    "id": f.id, "kind": f.kind.name(), "node": f.node,
                    "t": r12(f.t), "s_mm": r6(f.s_mm)
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    let doc = json!({
        "format": "lamella-slats",
        "version": 1,
        "units": "mm",
        "end_cut_convention": "angle_deg: angle in the flat slat between the cut line and the \
            width direction, positive when the cut leans towards the far end on the positive \
            side (web-normal side for A slats); 0 = square cut",
        "slats": slats,
    });
    let mut text = serde_json::to_string_pretty(&doc).unwrap_or_default();
    text.push('\n');
    text
}
