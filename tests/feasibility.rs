//! Issue 15, item 4: the stress of bending each slat onto its strip, checked against closed
//! forms (helices on a cylinder) and against the figures measured independently on the shipped
//! packages.

mod common;

use lamella_core::cylinder::{CylinderAggOptions, cylinder_agg};
use lamella_fabrication::feasibility::slat_stresses;
use lamella_fabrication::pipeline::{StripWeb, strip_web, strips_and_slats};
use lamella_fabrication::scenario::load_template;

/// On a cylinder of radius R a helix at angle φ to the circles has normal curvature cos²φ / R
/// and geodesic torsion sin φ cos φ / R; a lying slat along it bends about its weak axis by the
/// first and twists by the second. The rulings are straight and keep their normal: neither.
#[test]
fn lying_slats_on_cylinder_helices_bend_and_twist_as_the_closed_forms_say() {
    let (r, step) = (5.0, 0.4);
    let web = cylinder_agg(&CylinderAggOptions {
        radius_m: r,
        arc_step_m: step,
        height_step_m: step,
        rows: 12,
        cols: 12,
    })
    .expect("cylinder");
    let t = load_template("bamboo-roof").expect("template");
    let mut set =
        strips_and_slats(&StripWeb::from(web), Some(&t), &Default::default()).expect("strips");
    // The exact cylinder normals at the nodes: the web's own are one-sided estimates at the
    // boundary, where they add up to 17 % to an end span's twist.
    for strip in &mut set.strips {
        for p in &mut strip.line.nodes {
            let exact = lamella_core::Vec3::new(p.position.x, p.position.y, 0.0).normalize();
            p.normal = if exact.dot(&p.normal) < 0.0 {
                -exact
            } else {
                exact
            };
        }
    }
    let stresses = slat_stresses(&t, &set);
    let phi: f64 = std::f64::consts::FRAC_PI_4; // equal arc and height steps
    let (kn, tg) = (phi.cos().powi(2) / r, phi.sin() * phi.cos() / r);
    let (e_mpa, h_m, b_m) = (11_000.0, 0.008, 0.08);
    let mut helices = 0;
    let mut rulings = 0;
    for s in &stresses {
        let slat = set.slats.iter().find(|x| x.id == s.slat).expect("slat");
        if slat.role.is_a() {
            assert!(s.weak_curvature_per_m < 1e-6, "{s:?}");
            assert!(s.twist_per_m < 1e-6, "{s:?}");
            rulings += 1;
            continue;
        }
        assert!(
            (s.weak_curvature_per_m - kn).abs() <= 0.03 * kn,
            "{}: κ {} against {kn}",
            s.slat,
            s.weak_curvature_per_m
        );
        assert!(
            (s.twist_per_m - tg).abs() <= 0.03 * tg,
            "{}: twist {} against {tg}",
            s.slat,
            s.twist_per_m
        );
        let bending = e_mpa * 0.5 * h_m * kn;
        assert!((s.bending_mpa - bending).abs() <= 0.03 * bending, "{s:?}");
        let edge = e_mpa * tg * tg * b_m * b_m / 12.0;
        assert!((s.edge_mpa - edge).abs() <= 0.07 * edge, "{s:?}");
        // A helix lies on the cylinder: nothing in the slat's own plane but the error of the
        // node axes interpolated linearly between nodes (6 % of κ here, 0.057 rad apart).
        assert!(s.in_plane_curvature_per_m < 0.08 * kn, "{s:?}");
        helices += 1;
    }
    assert!(
        helices >= 10 && rulings >= 5,
        "{helices} helices, {rulings} rulings"
    );
}

/// The shipped packages against the figures measured independently of this code (issue 15):
/// roof slats about 42 MPa, the facade's 200 × 5 steel beam strips about 183 MPa in bending.
#[test]
fn the_scenarios_take_the_stresses_measured_independently() {
    let roof = load_template("bamboo-roof").expect("roof");
    let set = strips_and_slats(
        &strip_web(&roof).expect("web"),
        Some(&roof),
        &Default::default(),
    )
    .expect("strips");
    let s = slat_stresses(&roof, &set);
    assert_eq!(s.len(), set.slats.len(), "every roof slat is judged");
    let vm = s.iter().map(|x| x.von_mises_mpa).fold(0.0, f64::max);
    assert!((38.0..=46.0).contains(&vm), "roof {vm} MPa");
    assert!(s.iter().all(|x| x.utilisation().is_some_and(|u| u < 1.0)));
    // The in-plane figure over the strength is named where no bow warning covers the strip:
    // the slats whose strips bow just under the 1 mm bound (R-A1-010, R-A2-001 and twins).
    let named = lamella_fabrication::feasibility::stress_warnings(&s, &set);
    let expected: Vec<&str> = s
        .iter()
        .filter(|x| x.in_plane_mpa > 80.0)
        .filter(|x| {
            let slat = set.slats.iter().find(|l| l.id == x.slat).expect("slat");
            let strip = set
                .strips
                .iter()
                .find(|st| st.id == slat.strip)
                .expect("strip");
            strip.fidelity.in_plane_bow_m <= 1e-3
        })
        .map(|x| x.slat.as_str())
        .collect();
    assert_eq!(named.len(), expected.len(), "{named:?}");
    assert!(expected.len() >= 4, "{expected:?}");
    for id in &expected {
        assert!(
            named.iter().any(|w| w.starts_with(&format!("slat {id}:"))),
            "{id}"
        );
    }

    let facade = load_template("steel-glass-facade").expect("facade");
    let set = strips_and_slats(
        &strip_web(&facade).expect("web"),
        Some(&facade),
        &Default::default(),
    )
    .expect("strips");
    let s = slat_stresses(&facade, &set);
    assert_eq!(
        s.len(),
        set.slats.len(),
        "every beam strip and mullion is judged"
    );
    let (beams, mullions): (Vec<_>, Vec<_>) = s.iter().partition(|x| x.material == "steel");
    assert_eq!(mullions.len(), 37, "mullions");
    assert!(mullions.iter().all(|x| x.bar) && beams.iter().all(|x| !x.bar));
    let bending = beams.iter().map(|x| x.bending_mpa).fold(0.0, f64::max);
    assert!((175.0..=191.0).contains(&bending), "facade {bending} MPa");
}

/// The book prints the stress schedule like the others: every slat's row of
/// `slat_stresses.csv`, its von Mises figure beside its ID, on the schedule's pages.
#[test]
#[ignore = "needs pdftotext (poppler-utils), which scripts/test.sh installs"]
fn the_book_prints_every_slats_stresses() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("o");
    common::outputs::build_with("bamboo-roof", &out, &["--only", "csv,pdf"]);
    let rows = common::outputs::csv(&out, "slat_stresses.csv");
    let pages = common::outputs::pdf_pages(&out.join("book.pdf"), true);
    let text: String = pages
        .iter()
        .filter(|p| p.contains("Schedule schedules/slat_stresses.csv"))
        .cloned()
        .collect();
    let lines: Vec<&str> = text.lines().collect();
    let mut found = 0;
    for r in &rows {
        let line = lines
            .iter()
            .find(|l| l.split_whitespace().next() == Some(r["slat"].as_str()))
            .unwrap_or_else(|| panic!("{} not in the book's stress schedule", r["slat"]));
        assert!(
            line.split_whitespace().any(|w| w == r["von_mises_mpa"]),
            "{}: {} MPa not on its line `{line}`",
            r["slat"],
            r["von_mises_mpa"]
        );
        found += 1;
    }
    assert_eq!(found, 63, "roof slats in the book");
}

/// The mullions are judged as the shop-bent bars the cut list describes: the largest
/// curvature of each one's pieces there (circumradius of points 3D along the bar's own
/// line) is its slat's weak-axis curvature in `slat_stresses.csv` to within 3 %; the
/// von Mises figure is of what is sprung on site (in-plane bending and twist), under the
/// forming's own figure and under the alloy's proof strength.
#[test]
fn facade_mullions_are_judged_as_shop_bent_bars() {
    let out = common::outputs::shared_build("steel-glass-facade");
    let stresses: std::collections::BTreeMap<String, std::collections::BTreeMap<String, String>> =
        common::outputs::csv(&out, "slat_stresses.csv")
            .into_iter()
            .map(|r| (r["slat"].clone(), r))
            .collect();
    let mut bent: std::collections::BTreeMap<String, f64> = Default::default();
    for r in common::outputs::csv(&out, "cutlist.csv") {
        if r["kind"] != "mullion" || r["bend_radius_m"].is_empty() {
            continue;
        }
        // `F-G-003-m01` is cut from slat `F-G-003-C`.
        let (strip, _) = r["id"].rsplit_once("-m").expect("piece id");
        let k = 1.0 / r["bend_radius_m"].parse::<f64>().expect("radius");
        let e = bent.entry(format!("{strip}-C")).or_default();
        *e = e.max(k);
    }
    let num = |r: &std::collections::BTreeMap<String, String>, k: &str| -> f64 {
        r[k].parse().unwrap_or_else(|_| panic!("{k}: {}", r[k]))
    };
    for (slat, k) in &bent {
        let r = stresses
            .get(slat)
            .unwrap_or_else(|| panic!("{slat} not judged"));
        assert_eq!(r["material"], "aluminium");
        let kw = num(r, "weak_curvature_1_per_m");
        assert!(
            (k / kw - 1.0).abs() < 0.03,
            "{slat}: cut list 1/R {k}, κ_w {kw}"
        );
        assert!(num(r, "von_mises_mpa") < num(r, "bending_mpa"), "{slat}");
        assert!(num(r, "utilisation") < 1.0, "{slat}");
    }
    assert_eq!(bent.len(), 37, "mullions compared");
}
