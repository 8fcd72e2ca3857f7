//! A web the user brings (`[web] file = ...`): read, converted to metres in Lamella's axes,
//! its families settled against the construction system, and gated on its residual before
//! anything is cut from it.

use lamella_core::detect::detect;
use lamella_core::optimize::{Edits, OptimizeOptions, optimize};
use lamella_core::residual::{FOLD_TURNING_LIMIT_DEG, residuals};
use lamella_core::web::node_id;
use lamella_core::{Crop, CropPlane, Vec3, Web};

use crate::FabricationError;
use crate::system::SystemInfo;
use crate::template::{FileWeb, Units, UpAxis};

/// Mean edge lengths (metres) a gridshell's web plausibly has: a web outside them was read in
/// the wrong unit (an OBJ in mm read as metres has a mean edge of hundreds of metres).
pub const PLAUSIBLE_MEAN_EDGE_M: [f64; 2] = [0.01, 50.0];

/// A user's web, ready for strips, with what was done to it.
#[derive(Debug, Clone)]
pub struct UserWeb {
    pub web: Web,
    /// What reading, detecting and polishing did, for the build's notes.
    pub notes: Vec<String>,
    /// SHA-256 (hex) of the file's bytes as read: the manifest records the very bytes the
    /// package was built from.
    pub source_sha256: String,
}

fn spec(key: &str, message: String) -> FabricationError {
    FabricationError::key(key, message)
}

/// `p` from the file's axes and unit to Lamella's (metres, z up), placed at `origin_m`.
fn to_metres(p: &Vec3, f: &FileWeb, units: Units) -> Vec3 {
    let q = match f.up {
        UpAxis::Z => *p,
        // The file holds (x, z, −y): y = −file z, z = file y.
        UpAxis::Y => Vec3::new(p.x, -p.z, p.y),
    };
    let m = q.map(|v| units.to_metres(v));
    let m = if f.scale == 1.0 { m } else { m * f.scale };
    (m + Vec3::from(f.origin_m)).map(snap)
}

/// Grid (metres) user coordinates are snapped to: 2⁻³⁰ m, under a nanometre. The same web
/// written in mm and in m reads back to doubles an ulp apart, and the strip fits turn an ulp
/// into differences in the twelfth decimal of the cut files; on this grid both read to the
/// same doubles, so they give the same package. Exact for coordinates within ±2²² m.
const SNAP_M: f64 = 1.0 / (1u64 << 30) as f64;

fn snap(v: f64) -> f64 {
    (v / SNAP_M).round() * SNAP_M
}

/// Reads `f`, converts it, settles its families for `system` and checks it can be built: a
/// known, fabricable type the system takes, not folded, within the residual gate (or polished
/// when the project asks for it).
pub fn load_user_web(f: &FileWeb, system: &SystemInfo) -> Result<UserWeb, FabricationError> {
    let path = f.path();
    let shown = path.display().to_string();
    let is_json = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let bytes = lamella_core::load::read_input(&path)?;
    let source_sha256 = sha256_hex(&bytes);
    let (raw, read_notes) = lamella_core::load::web_from_bytes(&bytes, &path)?;
    let mut notes: Vec<String> = read_notes
        .into_iter()
        .map(|w| format!("web `{shown}`: {w}"))
        .collect();
    let units = match (f.units, is_json) {
        (Some(u), true) if u != Units::Metre => {
            return Err(spec(
                "web.units",
                format!(
                    "`{}`: a web.json is in metres by definition; use `scale` to resize it",
                    u.name()
                ),
            ));
        }
        (Some(u), _) => u,
        (None, true) => Units::Metre,
        (None, false) => {
            let l = raw.mean_edge_length();
            return Err(spec(
                "web.units",
                format!(
                    "an OBJ file has no unit: say which unit `{shown}` is in (m, cm, mm or in); \
                     its mean edge is {l:.6} in the file's unit ({})",
                    unit_hint(l)
                ),
            ));
        }
    };
    if !(f.scale > 0.0 && f.scale.is_finite()) {
        return Err(spec(
            "web.scale",
            format!("{} must be a positive number", f.scale),
        ));
    }
    let positions: Vec<Vec3> = raw
        .vertices()
        .map(|(_, _, p)| to_metres(&p, f, units))
        .collect();
    let mut web = raw.with_vertex_positions(&positions)?;
    let l = web.mean_edge_length();
    let [lo, hi] = PLAUSIBLE_MEAN_EDGE_M;
    if !(l >= lo && l <= hi) {
        return Err(spec(
            "web.units",
            format!(
                "read in {} × {}, `{shown}` has a mean edge of {l:.4} m, outside the {lo}–{hi} m \
                 a gridshell has: is the unit right? ({})",
                units.name(),
                f.scale,
                unit_hint(l / units.metres() / f.scale)
            ),
        ));
    }
    notes.insert(
        0,
        format!(
            "web `{shown}`: {} vertices read in {} (× {}), mean edge {l:.4} m",
            web.vertex_count(),
            units.name(),
            f.scale
        ),
    );
    web = settle(web, f, system, &shown, &mut notes)?;
    let fams = web.families();
    let report = residuals(&web, &fams)?;
    if let Some(t) = report
        .turning
        .iter()
        .find(|t| t.max_deg > FOLD_TURNING_LIMIT_DEG)
    {
        let at = t.worst.map_or("?".into(), |(i, j)| node_id(i, j));
        return Err(FabricationError::Folded {
            file: shown,
            family: t.family.name().to_string(),
            turn_deg: t.max_deg,
            at,
            limit_deg: FOLD_TURNING_LIMIT_DEG,
        });
    }
    let worst = report
        .residuals
        .iter()
        .max_by(|a, b| a.stat.max.total_cmp(&b.stat.max));
    let measured = report.max_residual();
    if measured > f.max_residual {
        if !f.polish {
            let w = worst.expect("a residual above the gate exists");
            return Err(FabricationError::ResidualAboveGate {
                file: shown,
                kind: w.kind.key().to_string(),
                measured,
                at: w.stat.worst.map_or("?".into(), |(i, j)| node_id(i, j)),
                limit: f.max_residual,
            });
        }
        let (out, rep) = optimize(&web, &Edits::default(), &OptimizeOptions::near_input())
            .map_err(|source| FabricationError::WebIn {
                context: format!("web `{shown}`: polishing"),
                source,
            })?;
        if !(rep.residual_final <= f.max_residual) {
            return Err(FabricationError::PolishShort {
                file: shown,
                reached: rep.residual_final,
                limit: f.max_residual,
            });
        }
        notes.push(format!(
            "web `{shown}` polished from residual {measured:.3e} to {:.3e} in {} iterations: \
             largest move {:.2} mm ({:.4} mean edges), RMS {:.2} mm",
            rep.residual_final,
            rep.iterations,
            rep.max_move_m * 1e3,
            rep.max_move_m / rep.mean_edge_m,
            rep.rms_move_m * 1e3
        ));
        web = out;
    }
    Ok(UserWeb {
        web: with_boundary_planes(web, f)?,
        notes,
        source_sha256,
    })
}

fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The unit a mean edge of `l` (in the file's unit) suggests.
fn unit_hint(l: f64) -> String {
    let fits = |u: Units| {
        let m = l * u.metres();
        (PLAUSIBLE_MEAN_EDGE_M[0]..=PLAUSIBLE_MEAN_EDGE_M[1]).contains(&m)
    };
    let ok: Vec<&str> = [
        Units::Metre,
        Units::Centimetre,
        Units::Millimetre,
        Units::Inch,
    ]
    .into_iter()
    .filter(|u| fits(*u))
    .map(Units::name)
    .collect();
    if ok.is_empty() {
        "no unit gives a plausible mean edge: check `scale`".into()
    } else {
        format!("plausible as {}", ok.join(" or "))
    }
}

/// The families of `web`: the project's, the file's own, or the best fit of every type, which
/// must then be one the system builds.
fn settle(
    web: Web,
    f: &FileWeb,
    system: &SystemInfo,
    shown: &str,
    notes: &mut Vec<String>,
) -> Result<Web, FabricationError> {
    let web = if let Some(map) = &f.families {
        let text = map
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(",");
        let fams = lamella_core::load::parse_families(&text)
            .map_err(|e| spec("web.families", e.to_string()))?;
        if fams.web_type().is_none() {
            return Err(spec(
                "web.families",
                format!("`{}` is not a known web type", fams.describe()),
            ));
        }
        web.with_families(fams)
    } else if web.web_type().is_some() {
        web
    } else {
        let d = detect(&web, None)?;
        notes.push(format!(
            "web `{shown}`: families detected as {} ({}), residual RMS {:.2e}",
            d.families.describe(),
            d.web_type.name(),
            d.score
        ));
        web.with_families(d.families)
    };
    let t = crate::ensure_fabricable(&web)?;
    system.check_accepts(t)?;
    Ok(web)
}

/// The project's boundary planes (`[[web.boundary]]`), normalized and labelled.
pub fn boundary_planes(f: &FileWeb) -> Result<Vec<CropPlane>, FabricationError> {
    let mut out = Vec::new();
    for (k, p) in f.boundary.iter().enumerate() {
        let n = Vec3::from(p.normal);
        if !(n.norm() > 0.0 && n.norm().is_finite()) || p.point_m.iter().any(|x| !x.is_finite()) {
            return Err(spec(
                &format!("web.boundary[{k}]"),
                "needs a finite point and a finite, non-zero normal".into(),
            ));
        }
        let n = n.normalize();
        out.push(CropPlane {
            point: p.point_m,
            normal: [n.x, n.y, n.z],
            label: if p.label.is_empty() {
                format!("boundary {}", k + 1)
            } else {
                p.label.clone()
            },
        });
    }
    Ok(out)
}

/// `web` with the project's boundary planes added to its crop's boundaries (where edge
/// lamellas and supports look for them).
fn with_boundary_planes(web: Web, f: &FileWeb) -> Result<Web, FabricationError> {
    let planes = boundary_planes(f)?;
    if planes.is_empty() {
        return Ok(web);
    }
    let mut crop: Crop = web.crop().clone();
    crop.boundaries.extend(planes);
    Ok(web.with_crop(crop))
}
