//! The facade's glass developed on its mullions.

use lamella_core::Role;

/// The development keeps the mullions' lengths: along both long sides, the flat grid of every
/// panel is as long as its mullion span on the glass mid-plane, measured by integrating the
/// mullion's offset curve (`slats::slat_arc_length`), within 0.5 mm. (Developed on the node
/// chords, the sides were 2.0–2.5 mm short on 2.3 m spans.)
#[test]
fn developed_sides_have_the_mullions_arc_lengths() {
    let t = crate::scenario::load_template("steel-glass-facade").expect("template");
    let web = crate::pipeline::strip_web(&t).expect("web");
    let set =
        crate::pipeline::strips_and_slats(&web, Some(&t), &Default::default()).expect("strips");
    let fab = crate::fabricate::fabricate(&t, &set).expect("parts");
    let lift = t.glass_mid_mm() * 1e-3;
    let (mut judged, mut worst) = (0, 0.0f64);
    for info in &fab.panels {
        let cols = info.grid_cols;
        let side = |j: usize| -> f64 {
            let pts: Vec<[f64; 2]> = info
                .grid_flat_mm
                .iter()
                .skip(j)
                .step_by(cols)
                .copied()
                .collect();
            pts.windows(2)
                .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
                .sum()
        };
        // Corners 0 → 1 lie on the first side's mullion, 3 → 2 on the second's.
        for (j, (a, b)) in [(0, (0, 1)), (cols - 1, (3, 2))] {
            let (ca, cb) = (&info.corners[a], &info.corners[b]);
            let (strip, ka, kb) = set
                .strips
                .iter()
                .filter(|s| s.line.role == Role::G)
                .find_map(|s| {
                    let k = |id: &String| s.line.nodes.iter().position(|p| &p.id == id);
                    Some((s, k(ca)?, k(cb)?))
                })
                .expect("the mullion through both corners");
            let (ta, tb) = (strip.curve.node_params[ka], strip.curve.node_params[kb]);
            let mid = 0.5 * (ta + tb);
            let f = strip.side_frame(mid).expect("frame");
            let up = strip.line.nodes[ka].normal;
            let d = if f.across.dot(&up) >= 0.0 {
                lift
            } else {
                -lift
            };
            let arc = crate::slats::slat_arc_length(strip, d, ta.min(tb), ta.max(tb)) * 1e3;
            let err = side(j) - arc;
            worst = worst.max(err.abs());
            assert!(
                err.abs() < 0.5,
                "{}: side {j} is {:.2} mm, its mullion {arc:.2} mm",
                info.id,
                side(j)
            );
            judged += 1;
        }
    }
    assert_eq!(judged, 2 * fab.panels.len());
    assert!(judged >= 280, "{judged} sides");
    eprintln!("{judged} panel sides within {worst:.3} mm of their mullions' arc lengths");
}
