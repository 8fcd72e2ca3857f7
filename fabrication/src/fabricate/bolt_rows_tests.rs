//! Tests of the bolt schedule's taper washers and packers.
use super::taper_washer;

/// Each face ends within the square limit of its bolt: a standard taper where its slope
/// is near enough, a cut wedge beyond.
#[test]
fn taper_washers_square_the_face() {
    assert_eq!(taper_washer(2.9, "M8", 8.0), None);
    let std = |a: f64| taper_washer(a, "M8", 8.0).expect("a washer");
    assert!(std(4.0).contains("DIN 434"), "{}", std(4.0));
    assert!(std(6.0).contains("DIN 434"), "{}", std(6.0));
    assert!(std(9.0).contains("DIN 435"), "{}", std(9.0));
    assert!(std(15.6).contains("cut to 16°"), "{}", std(15.6));
    // A DIN 435 (14 %) washer for M8 is 4.5 mm thick at the bolt: 3 mm at its thin edge
    // and 11 mm up its slope.
    assert!((super::taper_thickness_mm(8.0, 8.0) - (3.0 + 11.0 * 0.14)).abs() < 1e-9);
    // Every angle up to 30° is left within the limit by what is chosen.
    for k in 31..300 {
        let a = f64::from(k) * 0.1;
        let w = std(a);
        let left = if let Some(pct) = [("DIN 434", 8.0), ("DIN 435", 14.0)]
            .iter()
            .find(|(n, _)| w.contains(n))
            .map(|c| c.1)
        {
            (a - f64::atan(pct * 1e-2).to_degrees()).abs()
        } else {
            (a - a.round()).abs()
        };
        assert!(left <= 3.0, "{a}°: {w}");
    }
}

/// A gap whose faces lie 8° apart takes a tapered packer cut to that angle, named with
/// it and its thickness at the bolt; one whose faces lie 2° apart a plain one.
#[test]
fn wedge_gaps_take_tapered_packers() {
    use super::super::stacks::{Pass, Stack};
    use lamella_core::Vec3;
    let t = crate::scenario::load_template("bamboo-roof").expect("roof");
    let tilted = |deg: f64| {
        let a = f64::to_radians(deg);
        Vec3::new(a.sin(), 0.0, a.cos())
    };
    let rows = |deg: f64| {
        let passes = std::collections::BTreeMap::from([(
            "P".to_string(),
            vec![
                Pass {
                    slat: Some(("A1".into(), 0.0)),
                    along_m: [0.0, 0.08],
                    tilt_deg: 0.0,
                    face: Vec3::z(),
                },
                Pass {
                    slat: Some(("G".into(), 0.0)),
                    along_m: [0.0902, 0.0982],
                    tilt_deg: deg,
                    face: tilted(deg),
                },
            ],
        )]);
        let stack = Stack {
            from_m: 0.0,
            to_m: 0.0982,
            gap_m: 0.0102,
            tapers_mm: 0.0,
        };
        let stacks = std::collections::BTreeMap::from([("P".to_string(), stack)]);
        let mids = std::collections::BTreeSet::from(["P".to_string()]);
        let part_of = |s: &str, _: f64| Some(s.to_string());
        let naming = super::Naming {
            part_of: &part_of,
            spacer: &|_| None,
            standing: &|s| s.starts_with('A'),
        };
        let lengths = Default::default();
        super::bolt_rows(&t, "R", (&stacks, &passes), (&lengths, &mids), &naming)
    };
    let steep = rows(8.0);
    assert_eq!(steep.len(), 1);
    let pk = &steep[0].packers;
    assert_eq!(pk.len(), 1);
    assert_eq!(
        (pk[0].id.as_str(), pk[0].thick_mm, pk[0].taper_deg),
        ("R-PK-10.0-T8", 10.0, Some(8.0))
    );
    assert_eq!(steep[0].clamps, ["G", "R-PK-10.0-T8", "A1"]);
    let flat = rows(2.0);
    assert_eq!(flat[0].packers[0].id, "R-PK-10.0");
    assert_eq!(flat[0].packers[0].taper_deg, None);
    let lines = super::packer_lines(&steep, 8.0, 9.0, 5.0).expect("lines");
    assert!(
        lines[0]
            .designation
            .contains("faces 8° apart (7.2 to 12.8 mm across)"),
        "{}",
        lines[0].designation
    );
}
