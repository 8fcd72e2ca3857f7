//! The set-out of the jigs the double A lamellas are laminated in.
//!
//! A standing slat follows its asymptotic curve by bending about its weak axis (the curve's
//! geodesic curvature) and twisting. Glued straight and bent afterwards, the twins and their
//! blocks would bend as one section three slat thicknesses deep, and its outer faces would
//! take three times the stress of a single slat. So each lamella's twins are glued standing
//! on edge in a jig bent to the lamella's weak-axis curve: the pair keeps that curve, each
//! twin keeps its own bending stress, and on site the lamella only twists.
//!
//! The jig's curve is the lamella's development: its reference line (the twins' gap centre at
//! the slats' mid-height, where the marks are measured) laid flat with the same length and
//! the same weak-axis curvature at every point. Points are given at every joint the twins
//! share, in a plane frame whose x axis runs from the lamella's start to its end.

use std::collections::BTreeMap;

use lamella_core::{Role, Vec3};

use crate::pipeline::StripSet;
use crate::slats::reference_width_offset_m;

/// One set-out point of a jig: the lamella (strip ID), the joint (node or mid-grid point ID,
/// or `start`/`end` for the lamella's ends), its distance along the reference line from the
/// start and its place in the jig's plane (mm).
#[derive(Debug, Clone, PartialEq)]
pub struct JigPoint {
    pub lamella: String,
    pub point: String,
    pub s_mm: f64,
    pub x_mm: f64,
    pub y_mm: f64,
}

/// Longest stretch of a jig without a set-out point (metres): between joints further apart,
/// stations (`point` = `station`) carry the curve, whose sagitta over 150 mm stays a few
/// millimetres at the roofs' curvatures.
const STATION_M: f64 = 0.15;

/// Samples per metre of lamella along which the development is integrated: steps of 2 mm,
/// so that chord and arc differ by far less than a micrometre at the roofs' curvatures.
const SAMPLES_PER_M: f64 = 500.0;

/// One sample of a developed line: its strip parameter, its distance along the line and its
/// plane point (metres), and the direction the line leaves it in (radians from +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub s_m: f64,
    pub xy: [f64; 2],
    pub theta: f64,
}

/// The developed reference line of the double A lamella on `strip`, from `t0` to `t1`,
/// through the parameters `marks` (which it keeps as samples), starting at the origin along
/// +x. Its length is the reference line's; its turn is the slat's bending about its weak
/// axis: the turn of the slat frame's tangent about the width direction, towards the slat
/// plane's normal. (The turn about that normal is in-plane curvature, which a flat slat
/// cannot take and the jig leaves out; the reference line's own tangent also tilts with
/// the twist, which the jig takes out.)
pub fn develop(set: &StripSet, strip: usize, (t0, t1): (f64, f64), marks: &[f64]) -> Vec<Sample> {
    let s = &set.strips[strip];
    let lam = reference_width_offset_m(s);
    let chord = (s.curve.spline.point(t1) - s.curve.spline.point(t0)).norm();
    let n = ((chord * SAMPLES_PER_M).ceil() as usize).max(8);
    let mut ts: Vec<f64> = (0..=n)
        .map(|k| match k == n {
            true => t1,
            false => t0 + (t1 - t0) * k as f64 / n as f64,
        })
        .chain(marks.iter().copied().filter(|&t| t > t0 && t < t1))
        .collect();
    ts.sort_by(f64::total_cmp);
    ts.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * (t1 - t0).abs());
    // Per sample: parameter, reference point, the frame's tangent and width direction.
    let frames: Vec<(f64, Vec3, Vec3, Vec3)> = ts
        .iter()
        .filter_map(|&t| {
            let f = s.side_frame(t)?;
            Some((t, f.point + f.width_dir * lam, f.t, f.width_dir))
        })
        .collect();
    let mut out: Vec<Sample> = Vec::with_capacity(frames.len());
    for (k, &(t, p, tan, w)) in frames.iter().enumerate() {
        let Some(&(_, p0, tan0, w0)) = k.checked_sub(1).and_then(|j| frames.get(j)) else {
            out.push(Sample {
                t,
                s_m: 0.0,
                xy: [0.0, 0.0],
                theta: 0.0,
            });
            continue;
        };
        let prev = out[k - 1];
        let axis = (w0 + w).normalize();
        let theta = prev.theta + tan0.cross(&tan).dot(&axis).atan2(tan0.dot(&tan));
        let len = (p - p0).norm();
        let mid = 0.5 * (prev.theta + theta);
        out.push(Sample {
            t,
            s_m: prev.s_m + len,
            xy: [prev.xy[0] + len * mid.cos(), prev.xy[1] + len * mid.sin()],
            theta,
        });
    }
    out
}

/// The jig set-out of every double A lamella in `set`: one point at each end and at each
/// joint of its first twin, stations between joints further apart than [`STATION_M`],
/// turned so that the end lies on the x axis. The plane is seen from the slats' upper edges
/// (the side the web normal points to, as built): x, y and that side make a right-handed
/// frame, the slat plane's normal (its offset side) along +y. Where the first twin's blank
/// (`blanks`: its ends in mm from the slat datum, by slat ID) runs on past its strip's end
/// (an A slat reaches past its end joint far enough for the end block), a `blank_start` or
/// `blank_end` point carries the set-out on along the end's tangent: past its last block
/// the slat is free and stays straight.
pub fn jig_points(set: &StripSet, blanks: &BTreeMap<String, [f64; 2]>) -> Vec<JigPoint> {
    let index: BTreeMap<&str, usize> = set
        .strips
        .iter()
        .enumerate()
        .map(|(k, s)| (s.id.as_str(), k))
        .collect();
    let mut out = Vec::new();
    for slat in set
        .slats
        .iter()
        .filter(|s| s.role.is_a() && s.role.twin == Some(0))
    {
        let Some(&k) = index.get(slat.strip.as_str()) else {
            continue;
        };
        if set.strips[k].line.role != Role::A {
            continue;
        }
        let marks: Vec<f64> = slat.features.iter().map(|f| f.t).collect();
        let dev = develop(set, k, (slat.t_start, slat.t_end), &marks);
        let Some(end) = dev.last().map(|d| d.xy) else {
            continue;
        };
        // Turn the plane so that the chord from start to end runs along +x.
        let phi = end[1].atan2(end[0]);
        let (c, s) = (phi.cos(), phi.sin());
        let turn = |p: [f64; 2]| [c * p[0] + s * p[1], -s * p[0] + c * p[1]];
        let point = |name: &str, d: Sample| {
            let q = turn(d.xy);
            JigPoint {
                lamella: slat.strip.clone(),
                point: name.to_string(),
                s_mm: d.s_m * 1e3,
                x_mm: q[0] * 1e3,
                y_mm: q[1] * 1e3,
            }
        };
        let nearest = |t: f64| {
            dev.iter()
                .copied()
                .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
        };
        let at_end = |t: f64| slat.features.iter().any(|f| f.t == t);
        // How far the blank runs on past each end of the development (m), measured from
        // the nearest joint, where the twin's and the reference line's lengths agree.
        let past = |k: usize| -> f64 {
            let (Some(b), Some(f)) = (
                blanks.get(&slat.id),
                match k {
                    0 => slat.features.first(),
                    _ => slat.features.last(),
                },
            ) else {
                return 0.0;
            };
            let Some(d) = nearest(f.t) else { return 0.0 };
            match k {
                0 => (f.s_mm - b[0]) * 1e-3 - (d.s_m - dev[0].s_m),
                _ => (b[1] - f.s_mm) * 1e-3 - (dev[dev.len() - 1].s_m - d.s_m),
            }
        };
        let run_on = |d: Sample, by: f64| Sample {
            s_m: d.s_m + by,
            xy: [d.xy[0] + by * d.theta.cos(), d.xy[1] + by * d.theta.sin()],
            ..d
        };
        let before = past(0);
        if before > BLANK_MIN_M {
            out.push(point("blank_start", run_on(dev[0], -before)));
        }
        if !at_end(slat.t_start) {
            out.push(point("start", dev[0]));
        }
        for (k, f) in slat.features.iter().enumerate() {
            let Some(d) = nearest(f.t) else {
                continue;
            };
            out.push(point(&f.node, d));
            let Some(next) = slat.features.get(k + 1).and_then(|g| nearest(g.t)) else {
                continue;
            };
            let n = ((next.s_m - d.s_m) / STATION_M).ceil().max(1.0) as usize;
            for j in 1..n {
                let s = d.s_m + (next.s_m - d.s_m) * j as f64 / n as f64;
                let at = dev.partition_point(|x| x.s_m < s).min(dev.len() - 1);
                out.push(point("station", dev[at]));
            }
        }
        if !at_end(slat.t_end) {
            out.push(point("end", dev[dev.len() - 1]));
        }
        let after = past(1);
        if after > BLANK_MIN_M {
            out.push(point("blank_end", run_on(dev[dev.len() - 1], after)));
        }
    }
    out
}

/// A blank reaching less than this past its strip's end (metres) needs no set-out point.
const BLANK_MIN_M: f64 = 0.5e-3;

#[cfg(test)]
mod tests {
    use super::*;

    /// The twins are marked along their own offset lines in 3D (`slats`' arc lengths, from
    /// the offset curves' speed); laid in the jig, each twin runs along the developed line at
    /// its offset, whose length between two joints is the developed arc less the offset
    /// times the turn. Both must agree: else the blocks glued at the marks would not sit
    /// square across the gap once the lamella is bent.
    #[test]
    fn twins_along_the_jig_curve_keep_their_marks() {
        let t = crate::scenario::load_template("bamboo-roof").expect("template");
        let web = crate::pipeline::strip_web(&t).expect("web");
        let set =
            crate::pipeline::strips_and_slats(&web, Some(&t), &Default::default()).expect("set");
        let (mut judged, mut worst, mut turned) = (0, 0.0_f64, 0.0_f64);
        for first in set
            .slats
            .iter()
            .filter(|s| s.role.is_a() && s.role.twin == Some(0))
        {
            let k = set
                .strips
                .iter()
                .position(|s| s.id == first.strip)
                .expect("strip");
            let marks: Vec<f64> = first.features.iter().map(|f| f.t).collect();
            let dev = develop(&set, k, (first.t_start, first.t_end), &marks);
            let at = |t: f64| {
                dev.iter()
                    .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
                    .copied()
                    .expect("sample")
            };
            let twins = set
                .slats
                .iter()
                .filter(|s| s.strip == first.strip && s.role.is_a() && s.role.twin.is_some());
            for tw in twins {
                let d = tw.offset_mm * 1e-3;
                for w in tw.features.windows(2) {
                    let (a, b) = (at(w[0].t), at(w[1].t));
                    assert!((a.t - w[0].t).abs() < 1e-12 && (b.t - w[1].t).abs() < 1e-12);
                    let flat = (b.s_m - a.s_m) - d * (b.theta - a.theta);
                    let marked = (w[1].s_mm - w[0].s_mm) * 1e-3;
                    worst = worst.max((flat - marked).abs());
                    turned = turned.max((d * (b.theta - a.theta)).abs());
                    judged += 1;
                }
            }
        }
        eprintln!(
            "{judged} joint spacings: jig within {:.4} mm of the marks (the offset's share up to {:.2} mm)",
            worst * 1e3,
            turned * 1e3
        );
        assert!(judged > 600, "{judged} spacings judged");
        // The offset's share is what a straight jig would miss: the test sees it.
        assert!(turned > 0.5e-3, "{turned}");
        assert!(worst < 0.01e-3, "{} mm", worst * 1e3);
    }
}
