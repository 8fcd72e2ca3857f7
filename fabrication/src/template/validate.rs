//! [`Template::validate`]: every numeric value against its documented range (README, *Template
//! value ranges*) and the cross-references between tables, each refusal naming its key path.

use std::collections::BTreeMap;

use lamella_core::rotational::Profile;

use super::{Bolt, FileWeb, RotationalWeb, Template, TemplateIssue, WebSpec};
use crate::hardware::nut_and_washer;

/// Largest distance of a template length from the origin (metres).
const MAX_SITE_M: f64 = 1000.0;

pub(super) fn issue(key: &str, message: String) -> TemplateIssue {
    TemplateIssue {
        key: key.to_string(),
        message,
    }
}

/// `Ok` when `lo ≤ v ≤ hi` (NaN fails), else an issue at `key` stating the range and unit.
pub(super) fn range(key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), TemplateIssue> {
    if v >= lo && v <= hi {
        return Ok(());
    }
    Err(issue(
        key,
        format!("{} is outside the range {lo}–{hi}{unit}", shown(v)),
    ))
}

/// A value as a user wrote it: plain up to a billion, in exponent form beyond (1e308, not a
/// 309-digit integer).
fn shown(v: f64) -> String {
    if v.abs() < 1e9 {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// [`range`] for a value that must be positive: `0 < v ≤ hi`.
pub(super) fn positive(key: &str, v: f64, hi: f64, unit: &str) -> Result<(), TemplateIssue> {
    if v > 0.0 && v <= hi {
        return Ok(());
    }
    Err(issue(
        key,
        format!("{} must be positive and at most {hi}{unit}", shown(v)),
    ))
}

/// `Ok` if `name` is a key of `defined`, else an issue at `key` listing what is defined.
pub(super) fn known<T>(
    key: &str,
    name: &str,
    what: &str,
    defined: &BTreeMap<String, T>,
) -> Result<(), TemplateIssue> {
    if defined.contains_key(name) {
        return Ok(());
    }
    Err(issue(
        key,
        format!(
            "unknown {what} `{name}` (defined: {})",
            defined.keys().cloned().collect::<Vec<_>>().join(", ")
        ),
    ))
}

/// Metric threads with a nut and washer table (`crate::hardware::nut_and_washer`).
const THREADS: [&str; 6] = ["M8", "M10", "M12", "M16", "M20", "M24"];

/// A bolt at `key`: a known metric thread and a length of 10–2000 mm.
pub(super) fn bolt(key: &str, b: &Bolt) -> Result<(), TemplateIssue> {
    let d = b
        .thread
        .strip_prefix('M')
        .and_then(|d| d.parse::<f64>().ok());
    if !THREADS.contains(&b.thread.as_str()) || d.and_then(nut_and_washer).is_none() {
        return Err(issue(
            &format!("{key}.thread"),
            format!(
                "`{}` is not a thread Lamella has nut and washer sizes for ({})",
                b.thread,
                THREADS.join(", ")
            ),
        ));
    }
    if !crate::hardware::known_standard(&b.standard) {
        return Err(issue(
            &format!("{key}.standard"),
            format!(
                "`{}` is not a bolt standard Lamella knows the thread length of ({})",
                b.standard,
                crate::hardware::STANDARDS.join(", ")
            ),
        ));
    }
    range(
        &format!("{key}.length_mm"),
        b.length_mm,
        10.0,
        2000.0,
        " mm",
    )
}

impl Template {
    /// Checks values and cross-references; the first problem found, with its key path.
    pub fn validate(&self) -> Result<(), TemplateIssue> {
        let p = &self.scenario.id_prefix;
        if p.is_empty() || p.len() > 8 || !p.chars().all(|c| c.is_ascii_uppercase()) {
            return Err(issue(
                "scenario.id_prefix",
                "must be one to eight capital letters A-Z".into(),
            ));
        }
        super::validate_info::scenario(&self.scenario)?;
        super::validate_info::specification(self)?;
        self.validate_web()?;
        for (name, m) in &self.materials {
            let key = |f: &str| format!("materials.{name}.{f}");
            range(
                &key("density_kg_m3"),
                m.density_kg_m3,
                1.0,
                25_000.0,
                " kg/m³",
            )?;
            if let Some(e) = m.youngs_modulus_gpa {
                positive(&key("youngs_modulus_gpa"), e, 1500.0, " GPa")?;
            }
            if let Some(g) = m.shear_modulus_gpa {
                positive(&key("shear_modulus_gpa"), g, 1000.0, " GPa")?;
            }
            if let Some(nu) = m.poissons_ratio
                && !(0.0..0.5).contains(&nu)
            {
                return Err(issue(
                    &key("poissons_ratio"),
                    format!("{} must be at least 0 and below 0.5", shown(nu)),
                ));
            }
            if let Some(f) = m.strength_mpa {
                positive(&key("strength_mpa"), f, 10_000.0, " MPa")?;
            }
        }
        let material = |key: &str, name: &str| known(key, name, "material", &self.materials);
        for (name, s) in &self.sections {
            material(&format!("sections.{name}.material"), &s.material)?;
            range(
                &format!("sections.{name}.width_mm"),
                s.width_mm,
                1.0,
                2000.0,
                " mm",
            )?;
            let key = format!("sections.{name}.thickness_mm");
            range(&key, s.thickness_mm, 0.5, 2000.0, " mm")?;
        }
        self.validate_lamellas()?;
        self.validate_hardware()?;
        if self.stock.boards.is_empty() {
            return Err(issue("stock.boards", "at least one board is needed".into()));
        }
        for (k, b) in self.stock.boards.iter().enumerate() {
            let key = |f: &str| format!("stock.boards[{k}].{f}");
            material(&key("material"), &b.material)?;
            range(&key("thickness_mm"), b.thickness_mm, 0.5, 1000.0, " mm")?;
            range(&key("width_mm"), b.width_mm, 10.0, 10_000.0, " mm")?;
            range(&key("length_mm"), b.length_mm, 10.0, 50_000.0, " mm")?;
            if let Some(c) = b.count {
                range(&key("count"), c as f64, 1.0, 1e6, "")?;
            }
        }
        let splice = self.stock.splice_length_mm;
        range("stock.splice_length_mm", splice, 0.0, 5000.0, " mm")?;
        let n = &self.nesting;
        range("nesting.part_gap_mm", n.part_gap_mm, 0.0, 1000.0, " mm")?;
        range(
            "nesting.sheet_margin_mm",
            n.sheet_margin_mm,
            0.0,
            1000.0,
            " mm",
        )?;
        range("nesting.kerf_mm", n.kerf_mm, 0.0, 50.0, " mm")?;
        if n.time_limit_s.is_some() {
            return Err(issue(
                "nesting.time_limit_s",
                "was removed: nesting is deterministic and nothing ever read this limit \
                 (the roof nests in 0.7 s, the facade in seconds); delete the key"
                    .into(),
            ));
        }
        let o = &self.output;
        range(
            "output.label_height_mm",
            o.label_height_mm,
            0.5,
            200.0,
            " mm",
        )?;
        let tol = o.boundary_tolerance_mm;
        range("output.boundary_tolerance_mm", tol, 1e-4, 10.0, " mm")?;
        range(
            "output.mesh_tolerance_mm",
            o.mesh_tolerance_mm,
            1e-3,
            100.0,
            " mm",
        )?;
        if let Some(p) = &self.panels {
            material("panels.material", &p.material)?;
            range("panels.thickness_mm", p.thickness_mm, 1.0, 100.0, " mm")?;
            let stress = p.max_bending_stress_mpa;
            positive("panels.max_bending_stress_mpa", stress, 1000.0, " MPa")?;
            if let Some(ply) = p.ply_thickness_mm {
                range("panels.ply_thickness_mm", ply, 0.5, 100.0, " mm")?;
                if ply > p.thickness_mm {
                    return Err(issue(
                        "panels.ply_thickness_mm",
                        format!("{ply} is thicker than the panel ({} mm)", p.thickness_mm),
                    ));
                }
                if let Some(il) = p.interlayer_mm {
                    range("panels.interlayer_mm", il, 0.0, 10.0, " mm")?;
                    let plies = ((p.thickness_mm + il) / (ply + il)).round().max(1.0);
                    let whole = plies * ply + (plies - 1.0) * il;
                    if (whole - p.thickness_mm).abs() > 0.05 {
                        return Err(issue(
                            "panels.thickness_mm",
                            format!(
                                "{} mm is not whole plies of {ply} mm with {il} mm interlayers \
                                 between them ({plies} plies make {whole} mm)",
                                p.thickness_mm
                            ),
                        ));
                    }
                }
            }
            range(
                "panels.edge_clearance_mm",
                p.edge_clearance_mm,
                0.0,
                1000.0,
                " mm",
            )?;
            range("panels.corner_clip_mm", p.corner_clip_mm, 0.0, 100.0, " mm")?;
            super::validate_info::panel_words(p)?;
        }
        self.validate_joint()?;
        super::saddle::validate(self)
    }

    fn validate_web(&self) -> Result<(), TemplateIssue> {
        let r = match &self.web {
            WebSpec::Rotational(r) => r,
            WebSpec::File(f) => return validate_file_web(f),
        };
        let RotationalWeb {
            profile,
            angle_step_deg,
            angle_range_deg: [a0, a1],
            z_range_m: [z0, z1],
            first_step_m,
            crop,
            ..
        } = r;
        range("web.angle_step_deg", *angle_step_deg, 0.1, 45.0, "°")?;
        for v in [a0, a1] {
            range("web.angle_range_deg", *v, -360.0, 360.0, "°")?;
        }
        if !(a1 > a0 && a1 - a0 <= 360.0) {
            return Err(issue(
                "web.angle_range_deg",
                format!("[{a0}, {a1}] must increase and span at most 360°"),
            ));
        }
        for v in [z0, z1] {
            range("web.z_range_m", *v, -MAX_SITE_M, MAX_SITE_M, " m")?;
        }
        if !(z1 > z0) {
            return Err(issue(
                "web.z_range_m",
                format!("[{z0}, {z1}] must increase"),
            ));
        }
        if let Some(s) = first_step_m {
            positive("web.first_step_m", *s, 100.0, " m")?;
        }
        let (name, lengths, z_waist, exponent): (&str, Vec<(&str, f64)>, f64, Option<f64>) =
            match *profile {
                Profile::Funnel {
                    radius_min_m,
                    z_waist_m,
                    coefficient,
                    exponent,
                } => (
                    "funnel",
                    vec![("radius_min_m", radius_min_m), ("coefficient", coefficient)],
                    z_waist_m,
                    Some(exponent),
                ),
                Profile::Catenoid {
                    waist_radius_m,
                    z_waist_m,
                } => (
                    "catenoid",
                    vec![("waist_radius_m", waist_radius_m)],
                    z_waist_m,
                    None,
                ),
                Profile::Hyperboloid {
                    waist_radius_m,
                    c_m,
                    z_waist_m,
                } => (
                    "hyperboloid",
                    vec![("waist_radius_m", waist_radius_m), ("c_m", c_m)],
                    z_waist_m,
                    None,
                ),
            };
        let key = |f: &str| format!("web.profile.{name}.{f}");
        for (f, v) in lengths {
            positive(&key(f), v, MAX_SITE_M, "")?;
        }
        range(&key("z_waist_m"), z_waist, -MAX_SITE_M, MAX_SITE_M, " m")?;
        if let Some(e) = exponent {
            if !(e > 1.0 && e <= 10.0) {
                return Err(issue(
                    &key("exponent"),
                    format!("{e} must be above 1 and at most 10"),
                ));
            }
        }
        if let Some(sq) = crop.as_ref().and_then(|c| c.square.as_ref()) {
            for v in sq.min_xy_m {
                range("web.crop.square.min_xy_m", v, -MAX_SITE_M, MAX_SITE_M, " m")?;
            }
            range("web.crop.square.size_m", sq.size_m, 0.01, MAX_SITE_M, " m")?;
        }
        for (k, p) in crop.iter().flat_map(|c| c.planes.iter()).enumerate() {
            let len = p.normal.iter().map(|x| x * x).sum::<f64>().sqrt();
            let far = p.point_m.iter().any(|x| !(x.abs() <= MAX_SITE_M));
            if !(len.is_finite() && len > 0.0) || far {
                return Err(issue(
                    &format!("web.crop.planes[{k}]"),
                    format!("needs a point within ±{MAX_SITE_M} m and a finite, non-zero normal"),
                ));
            }
        }
        Ok(())
    }

    fn validate_hardware(&self) -> Result<(), TemplateIssue> {
        let h = &self.hardware;
        bolt("hardware.node_bolt", &h.node_bolt)?;
        if let Some(b) = &h.mid_bolt {
            bolt("hardware.mid_bolt", b)?;
        }
        if let Some(b) = &h.spacer_bolt {
            bolt("hardware.spacer_bolt", b)?;
        }
        if let Some(fx) = &h.fixings {
            super::validate_info::fixings(fx)?;
        }
        let a = &self.lamellas.a;
        if a.segment_at_nodes && a.spacer_interval_mm > 0.0 && h.spacer_bolt.is_none() {
            return Err(issue(
                "hardware.spacer_bolt",
                "the beams' spacer holes (lamellas.a.spacer_interval_mm) need a spacer_bolt \
                 through both strips and the spacer"
                    .into(),
            ));
        }
        if self.lamellas.g.shifted && h.mid_bolt.is_none() {
            return Err(issue(
                "hardware.mid_bolt",
                "shifted G lamellas connect off the nodes and need a mid_bolt".into(),
            ));
        }
        range(
            "hardware.washers_per_bolt",
            h.washers_per_bolt as f64,
            0.0,
            4.0,
            "",
        )?;
        let d = h.hole_diameter_mm;
        let bolt_d = h
            .mid_bolt
            .iter()
            .chain([&h.node_bolt])
            .map(Bolt::diameter_mm)
            .fold(0.0, f64::max);
        // Only sections already known are compared; unknown names are refused above.
        let narrowest = [&self.lamellas.a.section, &self.lamellas.g.section]
            .into_iter()
            .filter_map(|s| self.sections.get(s))
            .map(|s| s.width_mm)
            .fold(f64::INFINITY, f64::min);
        if !(d >= bolt_d && d <= 0.5 * narrowest) {
            return Err(issue(
                "hardware.hole_diameter_mm",
                format!(
                    "{d} must be at least the bolt diameter ({bolt_d} mm) and at most half the \
                     narrowest lamella section ({narrowest} mm wide)"
                ),
            ));
        }
        range("hardware.spare_percent", h.spare_percent, 0.0, 100.0, " %")
    }

    fn validate_joint(&self) -> Result<(), TemplateIssue> {
        let Some(j) = &self.joint else {
            return Ok(());
        };
        let h = &self.hardware;
        bolt("joint.bolt", &j.bolt)?;
        if j.bolt.thread != h.node_bolt.thread {
            return Err(issue(
                "joint.bolt.thread",
                format!(
                    "{} differs from the node bolt's {}: the schedule has one nut and washer \
                     for both",
                    j.bolt.thread, h.node_bolt.thread
                ),
            ));
        }
        known("joint.material", &j.material, "material", &self.materials)?;
        for (k, v) in [
            ("web_thickness_mm", j.web_thickness_mm),
            ("ear_thickness_mm", j.ear_thickness_mm),
            ("ear_length_mm", j.ear_length_mm),
            ("ear_width_mm", j.ear_width_mm),
            ("web_reach_mm", j.web_reach_mm),
            ("hole_offset_mm", j.hole_offset_mm),
        ] {
            positive(&format!("joint.{k}"), v, 2000.0, " mm")?;
        }
        range("joint.clearance_mm", j.clearance_mm, 0.0, 1000.0, " mm")?;
        range(
            "joint.seat_thickness_mm",
            j.seat_thickness_mm,
            0.0,
            1000.0,
            " mm",
        )?;
        if !self.lamellas.a.segment_at_nodes || !self.lamellas.a.double {
            return Err(issue(
                "joint",
                "joins double A beams segmented at the nodes (lamellas.a.double and \
                 segment_at_nodes)"
                    .into(),
            ));
        }
        Ok(())
    }
}

/// The keys of a web read from a file.
fn validate_file_web(f: &FileWeb) -> Result<(), TemplateIssue> {
    if f.file.trim().is_empty() {
        return Err(issue(
            "web.file",
            "is empty: name an .obj or .json file".into(),
        ));
    }
    positive("web.scale", f.scale, 1e6, "")?;
    for v in f.origin_m {
        range("web.origin_m", v, -MAX_SITE_M, MAX_SITE_M, " m")?;
    }
    positive(
        "web.max_residual",
        f.max_residual,
        0.1,
        " (relative to the mean edge)",
    )?;
    for (k, p) in f.boundary.iter().enumerate() {
        let len = p.normal.iter().map(|x| x * x).sum::<f64>().sqrt();
        let far = p.point_m.iter().any(|x| !(x.abs() <= MAX_SITE_M));
        if !(len.is_finite() && len > 0.0) || far {
            return Err(issue(
                &format!("web.boundary[{k}]"),
                format!("needs a point within ±{MAX_SITE_M} m and a finite, non-zero normal"),
            ));
        }
    }
    Ok(())
}
