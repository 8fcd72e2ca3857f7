//! Mid-grid joints of the double A lamellas where their bolts are: on the lamella's mid-plane,
//! where the lying slat's centre curve crosses it.
//!
//! A G lamella's line passes the web's mid-grid vertex, but the A lamella's spline, which
//! interpolates its nodes only, passes beside it (a fraction of a millimetre on the roof, some
//! millimetres on a rough optimized web). The bolt fills the gap between the A lamella's twins,
//! so it stands on that lamella's mid-plane: the G slat's hole goes where its curve crosses
//! that plane, and the twins' joint (which their blocks flank) to the point of the A curve
//! abreast of the hole.

use std::collections::{BTreeMap, BTreeSet};

use lamella_core::Role;
use lamella_core::strips::Strip;

use crate::slats::{Slat, slat_arc_length};

/// How far a mid-grid joint may move along either curve (metres): further, the curves run too
/// nearly along each other for a crossing to be told, and the joint stays at the web's point.
const MAX_MOVE_M: f64 = 0.01;

/// Moves the mid-grid features of the lying slats in `slats` onto the mid-planes of the
/// double A lamellas through the same points, and the twins' features there abreast of them,
/// keeping the distances along each slat consistent with its other features. A lying slat
/// that ends at such a joint ends where its hole moves to (its end cut keeps its angle); a
/// joint stays where a feature would pass a neighbour.
pub fn onto_a_lamellas(strips: &[Strip], slats: &mut [Slat]) {
    let doubled: BTreeSet<&str> = slats
        .iter()
        .filter(|s| s.role.is_a() && s.role.twin.is_some())
        .map(|s| s.strip.as_str())
        .collect();
    // Every mid-grid point of a double A lamella: its strip and parameter there.
    let mut on_a: BTreeMap<String, (&Strip, f64)> = BTreeMap::new();
    for s in strips
        .iter()
        .filter(|s| s.line.role == Role::A && doubled.contains(s.id.as_str()))
    {
        for (m, &t) in s.line.between.iter().zip(&s.curve.mid_params) {
            if let Some(m) = m.as_ref().filter(|m| m.feature.is_some()) {
                on_a.insert(m.id.clone(), (s, t));
            }
        }
    }
    if on_a.is_empty() {
        return;
    }
    let by_id: BTreeMap<&str, &Strip> = strips.iter().map(|s| (s.id.as_str(), s)).collect();
    // The lying slats first: each joint that moves gives the A parameter abreast of it.
    let mut a_params: BTreeMap<String, f64> = BTreeMap::new();
    for slat in slats.iter_mut().filter(|s| !s.role.is_a()) {
        let Some(strip) = by_id.get(slat.strip.as_str()) else {
            continue;
        };
        for k in 0..slat.features.len() {
            let f = &slat.features[k];
            let Some(&(a, ta)) = on_a.get(&f.node) else {
                continue;
            };
            let Some((ta, tg)) = meet(a, ta, strip, f.t) else {
                continue;
            };
            if move_lying(slat, k, tg, strip) {
                a_params.insert(slat.features[k].node.clone(), ta);
            }
        }
    }
    // Then the twins, both or neither at a joint.
    let mut moves: Vec<(usize, usize, f64, f64)> = Vec::new();
    let mut stuck: BTreeSet<String> = BTreeSet::new();
    for (i, slat) in slats.iter().enumerate().filter(|(_, s)| s.role.is_a()) {
        let Some(strip) = by_id.get(slat.strip.as_str()) else {
            continue;
        };
        for (k, f) in slat.features.iter().enumerate() {
            let Some(&ta) = a_params.get(&f.node) else {
                continue;
            };
            match interior_s(slat, k, ta, strip) {
                Some(s_mm) => moves.push((i, k, ta, s_mm)),
                None => {
                    stuck.insert(f.node.clone());
                }
            }
        }
    }
    for (i, k, ta, s_mm) in moves {
        let f = &mut slats[i].features[k];
        if !stuck.contains(&f.node) {
            f.t = ta;
            f.s_mm = s_mm;
        }
    }
}

/// Moves feature `k` of the lying `slat` (on `strip`) to parameter `t`, `false` (and nothing
/// moved) where it would reach a neighbouring feature. A feature the slat ends at takes the
/// slat's end along: the slat's datum stays its first feature and its length its last.
fn move_lying(slat: &mut Slat, k: usize, t: f64, strip: &Strip) -> bool {
    let n = slat.features.len();
    let d = slat.offset_mm * 1e-3;
    let at_start = k == 0 && slat.features[0].t == slat.t_start && n > 1;
    let at_end = k + 1 == n && slat.features[k].t == slat.t_end && n > 1;
    if at_start {
        if !(t < slat.features[1].t) {
            return false;
        }
        let grow_mm = 1e3 * slat_arc_length(strip, d, t, slat.t_start);
        slat.t_start = t;
        slat.features[0].t = t;
        for f in &mut slat.features[1..] {
            f.s_mm += grow_mm;
        }
        slat.length_mm += grow_mm;
        return true;
    }
    if at_end {
        let prev = &slat.features[k - 1];
        if !(t > prev.t) {
            return false;
        }
        let s_mm = prev.s_mm + 1e3 * slat_arc_length(strip, d, prev.t, t);
        slat.t_end = t;
        slat.length_mm = s_mm;
        let f = &mut slat.features[k];
        f.t = t;
        f.s_mm = s_mm;
        return true;
    }
    let Some(s_mm) = interior_s(slat, k, t, strip) else {
        return false;
    };
    let f = &mut slat.features[k];
    f.t = t;
    f.s_mm = s_mm;
    true
}

/// Where feature `k` of `slat` (on `strip`), neither its first nor its last, lies along the
/// slat when it moves to parameter `t` (mm from the slat's datum); `None` for an end feature
/// or one that would reach a neighbour.
fn interior_s(slat: &Slat, k: usize, t: f64, strip: &Strip) -> Option<f64> {
    if k == 0 || k + 1 >= slat.features.len() {
        return None;
    }
    let prev = &slat.features[k - 1];
    let s_mm = prev.s_mm + 1e3 * slat_arc_length(strip, slat.offset_mm * 1e-3, prev.t, t);
    (s_mm > prev.s_mm && s_mm < slat.features[k + 1].s_mm).then_some(s_mm)
}

/// The parameters `(ta, tg)` near `(ta0, tg0)` where the lying strip `g`'s centre curve
/// crosses the mid-plane of the A strip `a`, at the point of the A curve abreast of the
/// crossing (the A tangent square to the line between them): alternating steps, since the
/// plane turns little over the move. `None` where either moves more than [`MAX_MOVE_M`] or
/// the curves run along each other.
fn meet(a: &Strip, ta0: f64, g: &Strip, tg0: f64) -> Option<(f64, f64)> {
    let (mut ta, mut tg) = (ta0, tg0);
    for _ in 0..6 {
        let fa = a.side_frame(ta)?;
        tg = crossing(g, tg, fa.point, fa.across)?;
        let h = g.side_frame(tg)?.point;
        let before = ta;
        ta = abreast(a, ta, h)?;
        if ((ta - before) * a.curve.spline.derivs(ta, false)[1].norm()).abs() < 1e-10 {
            break;
        }
    }
    let far = |s: &Strip, t: f64, t0: f64| {
        ((t - t0) * s.curve.spline.derivs(t0, false)[1].norm()).abs() > MAX_MOVE_M
    };
    let fa = a.side_frame(ta)?;
    let on_plane = (g.side_frame(tg)?.point - fa.point).dot(&fa.across).abs() < 1e-8;
    (on_plane && !far(a, ta, ta0) && !far(g, tg, tg0)).then_some((ta, tg))
}

/// The parameter near `t0` where `strip`'s centre curve passes abreast of `h` (its tangent
/// square to the line to `h`): Newton steps along the unit tangent.
fn abreast(strip: &Strip, t0: f64, h: lamella_core::Vec3) -> Option<f64> {
    let mut t = t0;
    for _ in 0..8 {
        let fr = strip.side_frame(t)?;
        let speed = strip.curve.spline.derivs(t, false)[1].norm();
        if !(speed > 0.0) {
            return None;
        }
        let step = (fr.point - h).dot(&fr.t) / speed;
        t -= step;
        if (step * speed).abs() < 1e-11 {
            return Some(t);
        }
    }
    None
}

/// The parameter near `t0` where `strip`'s centre curve crosses the plane through `point`
/// with unit normal `across`: Newton steps along the unit tangent, `None` where the curve runs
/// nearly along the plane or the steps do not settle.
fn crossing(
    strip: &Strip,
    t0: f64,
    point: lamella_core::Vec3,
    across: lamella_core::Vec3,
) -> Option<f64> {
    let mut t = t0;
    for _ in 0..8 {
        let fr = strip.side_frame(t)?;
        let g = (fr.point - point).dot(&across);
        let slope = fr.t.dot(&across);
        if !(slope.abs() > 0.05) {
            return None;
        }
        let speed = strip.curve.spline.derivs(t, false)[1].norm();
        let step = g / slope / speed;
        t -= step;
        if (step * speed).abs() < 1e-11 {
            return Some(t);
        }
    }
    None
}
