//! Issue 16 (shop review): how the roof's long slats are spliced.

mod common;
use common::outputs::*;

/// The two slats of a double lamella are not butted at the same station: where both are
/// spliced, the second's butt sits at least a splice plate's length (300 mm) before the
/// first's, so the lamella never has both slats cut in one section.
#[test]
fn twin_slats_are_spliced_at_staggered_stations() {
    let out = shared_build("bamboo-roof");
    let parts = csv(&out, "parts.csv");
    let len = |id: &str| -> Option<f64> {
        parts
            .iter()
            .find(|r| r["id"] == id)
            .map(|r| r["length_mm"].parse().expect("length"))
    };
    let mut pairs = 0;
    for r in parts.iter().filter(|r| r["id"].ends_with("1-p1")) {
        let first = &r["id"];
        let twin = format!("{}2-p1", &first[..first.len() - 4]);
        let Some(b) = len(&twin) else { continue };
        let a: f64 = r["length_mm"].parse().expect("length");
        assert!(
            a - b >= 0.95 * 300.0,
            "{first} butted at {a} mm, {twin} at {b} mm"
        );
        pairs += 1;
    }
    assert!(pairs >= 10, "{pairs} spliced twin pairs");
}

/// The facade's mullions and press strips come from 6 m bars. Each line of both ends where
/// it started (same length, the open joints between pieces included); a mullion butts a
/// fifth of a node span past a node (between 0.18 and 0.22 of the span between the node
/// bolts' holes either side), a press strip midway, and no press strip butt is within 300 mm
/// of a mullion butt; every mullion butt has its spigot in hardware.csv.
#[test]
fn facade_mullions_butt_away_from_mid_span_and_from_the_press_strips() {
    let out = shared_build("steel-glass-facade");
    let t = lamella_fabrication::scenario::load_template("steel-glass-facade").expect("template");
    let splice = t
        .lamellas
        .g
        .splice
        .as_ref()
        .expect("the facade's mullion splice");
    let lines = common::shop::profile_lines(&out, splice.gap_mm);
    let (mut butts, mut judged, mut nearest) = (0u32, 0, f64::INFINITY);
    for (line, pieces) in &lines {
        let of = |kind: &str| -> Vec<&common::shop::LinePiece> {
            pieces.iter().filter(|p| p.kind == kind).collect()
        };
        let (m, p) = (of("mullion"), of("press strip"));
        let end =
            |v: &[&common::shop::LinePiece]| v.last().map_or(0.0, |x| x.start_mm + x.length_mm);
        assert!(
            (end(&m) - end(&p)).abs() < 0.2,
            "{line}: {} vs {}",
            end(&m),
            end(&p)
        );
        let nodes: Vec<f64> = m
            .iter()
            .flat_map(|x| x.holes.iter().filter(|h| h.1 == 18.0).map(|h| h.0))
            .collect();
        let butt_at = |v: &[&common::shop::LinePiece]| -> Vec<f64> {
            v.iter()
                .skip(1)
                .map(|x| x.start_mm - 0.5 * splice.gap_mm)
                .collect()
        };
        let fraction = |b: f64| -> f64 {
            let before = nodes
                .iter()
                .copied()
                .filter(|&n| n < b)
                .fold(f64::NAN, f64::max);
            let after = nodes
                .iter()
                .copied()
                .filter(|&n| n > b)
                .fold(f64::NAN, f64::min);
            (b - before) / (after - before)
        };
        let (mb, pb) = (butt_at(&m), butt_at(&p));
        for &b in &mb {
            let f = fraction(b);
            assert!(
                (0.18..=0.22).contains(&f),
                "{line}: mullion butt at {f:.3} of its span"
            );
            for &q in &pb {
                nearest = nearest.min((b - q).abs());
            }
            butts += 1;
        }
        for &q in &pb {
            let f = fraction(q);
            assert!(
                (0.48..=0.52).contains(&f),
                "{line}: press strip butt at {f:.3} of its span"
            );
        }
        judged += 1;
    }
    assert!(
        judged > 30 && butts > 20,
        "{judged} lines, {butts} mullion butts"
    );
    assert!(
        nearest >= 300.0,
        "a press strip butt {nearest:.0} mm from a mullion butt"
    );
    assert_eq!(hardware_count(&out, "mullion spigot"), butts);
    eprintln!(
        "{butts} mullion butts on {judged} lines, press strip butts at least {nearest:.0} mm away"
    );
}
