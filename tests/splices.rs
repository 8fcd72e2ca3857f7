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
