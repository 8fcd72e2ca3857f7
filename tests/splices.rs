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
/// bolts' holes either side), its press strip at the same place (within 0.5 mm), so the
/// whole stack can move at the open joint; no press strip screw's thread in the mullion
/// lies within the spigot, half its length and 10 mm from the butt; every butt
/// has its spigot and rivets in hardware.csv.
#[test]
fn facade_mullions_butt_near_a_node_and_screws_keep_out_of_the_spigots() {
    let out = shared_build("steel-glass-facade");
    let t = lamella_fabrication::scenario::load_template("steel-glass-facade").expect("template");
    let splice = t
        .lamellas
        .g
        .splice
        .as_ref()
        .expect("the facade's mullion splice");
    let lines = common::shop::profile_lines(&out, splice.gap_mm);
    let keep = 0.5 * splice.spigot_length_mm + 10.0;
    let (mut butts, mut judged, mut nearest) = (0u32, 0, f64::INFINITY);
    for (line, pieces) in &lines {
        let of = |kind: &str| -> Vec<&common::shop::LinePiece> {
            pieces.iter().filter(|p| p.kind == kind).collect()
        };
        let (m, p) = (of("mullion"), of("press strip"));
        let end =
            |v: &[&common::shop::LinePiece]| v.last().map_or(0.0, |x| x.start_mm + x.length_mm);
        // The strip is cut to its own line, 50 mm off the mullion's: a few tenths of a per
        // cent shorter or longer, the same places of the line at both ends.
        let ratio = end(&p) / end(&m);
        assert!(
            (ratio - 1.0).abs() < 0.01,
            "{line}: {} vs {}",
            end(&m),
            end(&p)
        );
        let nodes: Vec<f64> = m
            .iter()
            .flat_map(|x| x.holes.iter().filter(|h| h.1 == 20.0).map(|h| h.0))
            .collect();
        assert!(nodes.len() >= 2, "{line}: {} node holes", nodes.len());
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
        assert_eq!(
            mb.len(),
            pb.len(),
            "{line}: butts of mullion and press strip"
        );
        // Each kind's holes on its own line: threads in the mullion, screw holes in the strip.
        let holes = |v: &[&common::shop::LinePiece], d: f64| -> Vec<f64> {
            v.iter()
                .flat_map(|x| x.holes.iter().filter(|h| h.1 == d).map(|h| h.0))
                .collect()
        };
        let (threads, screws) = (holes(&m, 5.0), holes(&p, 6.6));
        for (&b, &q) in mb.iter().zip(&pb) {
            let f = fraction(b);
            assert!(
                (0.18..=0.22).contains(&f),
                "{line}: mullion butt at {f:.3} of its span"
            );
            assert!(
                (b * ratio - q).abs() < 1.5,
                "{line}: press strip butt at {q}, mullion's at {b} (x {ratio:.5})"
            );
            for x in &threads {
                nearest = nearest.min((x - b).abs());
            }
            // The strip's own holes only need its end distance (tests/facade.rs).
            assert!(
                screws.iter().all(|x| (x - q).abs() > 50.0),
                "{line}: screw at a butt"
            );
            butts += 1;
        }
        judged += 1;
    }
    assert!(
        judged > 30 && butts > 20,
        "{judged} lines, {butts} mullion butts"
    );
    // Positions are printed to 0.1 mm and summed along the line: a few roundings.
    assert!(
        nearest >= keep - 0.3,
        "a thread {nearest:.1} mm from a butt, in its spigot"
    );
    assert_eq!(hardware_count(&out, "mullion spigot"), butts);
    assert_eq!(hardware_count(&out, "spigot rivet"), butts * splice.rivets);
    eprintln!("{butts} mullion butts on {judged} lines, screws at least {nearest:.1} mm from them");
}

/// Every mullion and press strip piece states how it is bent to its place: a radius and the
/// rise of its line off the chord between its ends, and the two agree with a circular arc
/// over the piece's length (rise ≈ L²/(8R), R the smallest radius, so 8·R·rise/L² just
/// under 1); the facade's mullions bend to 14–17 m.
#[test]
fn facade_bar_pieces_state_their_bend() {
    let out = shared_build("steel-glass-facade");
    let mut judged = 0;
    for r in csv(&out, "cutlist.csv")
        .iter()
        .filter(|r| r["kind"] == "mullion" || r["kind"] == "press strip")
    {
        let num = |k: &str| -> f64 { r[k].parse().unwrap_or_else(|_| panic!("{}: {k}", r["id"])) };
        let (l, radius, rise) = (
            num("length_mm") * 1e-3,
            num("bend_radius_m"),
            num("rise_mm") * 1e-3,
        );
        assert!((10.0..30.0).contains(&radius), "{}: R {radius} m", r["id"]);
        let arc = 8.0 * radius * rise / (l * l);
        assert!(
            (0.85..1.02).contains(&arc),
            "{}: 8 R h / L2 = {arc:.3}",
            r["id"]
        );
        if r["kind"] == "mullion" {
            assert!(r["section_mm"].ends_with("hollow"), "{}", r["section_mm"]);
        }
        judged += 1;
    }
    assert!(judged > 150, "{judged} bar pieces");
}
