//! The slat stress schedule.

use crate::csv::table;
use crate::fmt_fixed as f;

/// `schedules/slat_stresses.csv`: what bending each slat onto its strip takes (see
/// `lamella_fabrication::feasibility`), one row per slat; stresses in MPa, curvatures and
/// twist in 1/m and rad/m, places in mm from the slat's start.
pub fn stress_csv(stresses: &[lamella_fabrication::feasibility::SlatStress]) -> Vec<u8> {
    let header = [
        "slat",
        "material",
        "weak_curvature_1_per_m",
        "weak_at_mm",
        "bending_mpa",
        "twist_rad_per_m",
        "twist_at_mm",
        "shear_mpa",
        "edge_mpa",
        "von_mises_mpa",
        "in_plane_curvature_1_per_m",
        "in_plane_mpa",
        "strength_mpa",
        "utilisation",
        "judged_as",
    ];
    let opt = |v: Option<f64>, d: usize| v.map_or(String::new(), |v| f(v, d));
    let rows: Vec<Vec<String>> = stresses
        .iter()
        .map(|s| {
            vec![
                s.slat.clone(),
                s.material.clone(),
                f(s.weak_curvature_per_m, 4),
                f(s.weak_at_mm, 0),
                f(s.bending_mpa, 1),
                f(s.twist_per_m, 4),
                f(s.twist_at_mm, 0),
                opt(s.shear_mpa, 1),
                f(s.edge_mpa, 1),
                f(s.von_mises_mpa, 1),
                f(s.in_plane_curvature_per_m, 4),
                f(s.in_plane_mpa, 1),
                opt(s.strength_mpa, 0),
                opt(s.utilisation(), 3),
                if s.bar {
                    "shop-bent bar".into()
                } else {
                    "sprung strip".into()
                },
            ]
        })
        .collect();
    table(&header, &rows).into_bytes()
}
