//! `schedules/bolts.csv` read back against `hardware.csv`, `parts.csv`, `blocks_spacers.csv`
//! and ISO 4014 thread lengths.

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::Path;

use super::outputs::csv;

/// `schedules/bolts.csv` against `hardware.csv` and ISO 4014: one row per node and mid-grid
/// bolt, as many of each designation as the hardware line orders, and every bolt clamps its
/// stack: its thread (ISO 4014 thread length b for M8: 22 mm up to 125 mm, 28 mm to 200 mm)
/// begins inside the stack plus one washer, and it reaches through the stack, two ISO 7089
/// washers (1.6 mm) and an ISO 4032 nut (6.8 mm). Returns the rows judged.
pub fn check_bolt_schedule(out: &Path) -> usize {
    let rows = csv(out, "bolts.csv");
    // Each part's depth along a bolt: a standing A slat's width, else its thickness.
    let depth: BTreeMap<String, f64> = csv(out, "parts.csv")
        .iter()
        .map(|p| {
            let key = match p["family"].starts_with('A') && p["kind"] == "slat" {
                true => "width_mm",
                false => "thickness_mm",
            };
            (p["id"].clone(), p[key].parse::<f64>().expect("size"))
        })
        .collect();
    // Packers by ID (`W-PK-3.0: packer 40 x 40 x 3.0 mm, …`): thickness and count ordered.
    let mut packers: BTreeMap<String, (f64, u32)> = BTreeMap::new();
    for h in csv(out, "hardware.csv")
        .iter()
        .filter(|h| h["item"] == "packer")
    {
        let (id, what) = h["designation"].split_once(": ").expect("ID: packer");
        let thick: f64 = what
            .split(" x ")
            .nth(2)
            .and_then(|t| t.split(' ').next())
            .and_then(|t| t.parse().ok())
            .unwrap_or_else(|| panic!("packer thickness in {}", h["designation"]));
        packers.insert(id.to_string(), (thick, h["count"].parse().expect("count")));
    }
    let depth: BTreeMap<String, f64> = depth
        .into_iter()
        .chain(packers.iter().map(|(id, (t, _))| (id.clone(), *t)))
        .collect();
    let mut packed: BTreeMap<String, u32> = BTreeMap::new();
    let spacers: u32 = csv(out, "blocks_spacers.csv")
        .iter()
        .filter(|r| r["kind"] == "spacer")
        .map(|r| r["quantity"].parse::<u32>().expect("quantity"))
        .sum();
    let mut per: BTreeMap<(String, String), u32> = BTreeMap::new();
    let (mut spaced, mut heads_off) = (0, Vec::new());
    // A mid-grid bolt's head bears on its lying slat, but where the build warns that lying
    // slats pass into their A lamella's depth (a rough web's curves missing each other).
    let warned: usize = std::fs::read_to_string(out.join("warnings.txt"))
        .expect("warnings.txt")
        .lines()
        .find_map(|l| {
            let (n, rest) = l.split_once(' ')?;
            rest.starts_with("mid-grid joints where the lying slat passes into")
                .then(|| n.parse().ok())?
        })
        .unwrap_or(0);
    for r in &rows {
        let item = match r["kind"].as_str() {
            "node" => "node bolt",
            "mid-grid" => "mid-grid bolt",
            k => panic!("{}: kind {k}", r["bolt"]),
        };
        *per.entry((item.to_string(), r["designation"].clone()))
            .or_default() += 1;
        let num = |k: &str| r[k].parse::<f64>().expect(k);
        let (l, grip) = (num("length_mm"), num("grip_mm"));
        assert!(
            r["designation"].contains(" - M8 x "),
            "{}",
            r["designation"]
        );
        let b = if l <= 125.0 { 22.0 } else { 28.0 };
        // Taper washers add their thickness at the bolt (`… (4.5 mm at the bolt)`).
        let taper_at: Vec<(bool, f64)> = r["taper_washers"]
            .split("; ")
            .filter(|w| !w.is_empty())
            .map(|w| {
                let (head, _) = w.rsplit_once(" mm at the bolt").expect("… mm at the bolt");
                let t = head.rsplit([' ', '(']).next().expect("thickness");
                let t = t
                    .parse::<f64>()
                    .unwrap_or_else(|_| panic!("thickness in {w}"));
                (w.starts_with("head: "), t)
            })
            .collect();
        let tapers: f64 = taper_at.iter().map(|(_, t)| t).sum();
        let under_head: f64 = taper_at.iter().filter(|(h, _)| *h).map(|(_, t)| t).sum();
        assert!(
            l - b <= grip + tapers + 1.6,
            "{}: plain shank past the stack",
            r["bolt"]
        );
        assert!(
            l >= grip + tapers + 2.0 * 1.6 + 6.8,
            "{}: too short for its stack and {tapers} mm of taper washers",
            r["bolt"]
        );
        // What it clamps, head first: known parts, the head on the first layer, and every
        // shear plane (between two layers) on the plain shank, under the head's washer.
        let layers: Vec<Vec<&str>> = r["clamps"]
            .split(" / ")
            .map(|l| l.split('+').collect())
            .collect();
        assert!(layers.len() >= 2, "{}: clamps {}", r["bolt"], r["clamps"]);
        // A gap the nut would not close (1 mm or more) holds packers of its whole
        // millimetres; a smaller one none.
        let gap = num("gap_mm");
        let mut filled = 0.0;
        for id in layers
            .iter()
            .flatten()
            .filter(|id| packers.contains_key(**id))
        {
            filled += packers[*id].0;
            *packed.entry(id.to_string()).or_default() += 1;
        }
        // Packers in 0.5 mm steps, rounded down; none under 1 mm. (A gap printed within
        // 0.05 mm of a step may be either side of it.)
        let step = |g: f64| {
            let f = (g / 0.5).floor() * 0.5;
            if f >= 1.0 { f } else { 0.0 }
        };
        let fits = [gap - 0.05, gap, gap + 0.05]
            .iter()
            .any(|&g| step(g) == filled);
        assert!(
            fits && (gap - filled < 0.55 || filled == 0.0 && gap < 1.05),
            "{}: a {gap} mm gap holds {filled} mm of packers",
            r["bolt"]
        );
        assert_eq!(r["head_on"], r["clamps"].split(" / ").next().unwrap_or(""));
        assert_eq!(r["washers"], "2", "{}", r["bolt"]);
        if r["kind"] == "mid-grid" && !depth.get(r["head_on"].as_str()).is_some_and(|&d| d < 20.0) {
            // A warned clash: the lying slat within the A lamella's depth; no shear plane
            // between them to place.
            heads_off.push(r["bolt"].clone());
            continue;
        }
        // Under the head: its washer, and its taper washer where the face slopes.
        let mut plane = 1.6 + under_head;
        for layer in &layers[..layers.len() - 1] {
            let d = layer
                .iter()
                .map(|id| {
                    *depth
                        .get(*id)
                        .unwrap_or_else(|| panic!("{}: no part {id}", r["bolt"]))
                })
                .fold(0.0, f64::max);
            plane += d;
            assert!(
                plane <= l - b,
                "{}: a shear plane {plane} mm under the head, on the thread (from {} mm)",
                r["bolt"],
                l - b
            );
        }
        spaced += layers
            .iter()
            .flatten()
            .filter(|p| p.ends_with("-SPC"))
            .count() as u32;
    }
    assert_eq!(
        spaced, spacers,
        "level spacers in bolts.csv against blocks_spacers.csv"
    );
    assert!(
        heads_off.len() <= warned,
        "{} mid-grid heads off their lying slat, {warned} clashes warned: {heads_off:?}",
        heads_off.len()
    );
    let ordered: BTreeMap<(String, String), u32> = csv(out, "hardware.csv")
        .iter()
        .filter(|r| r["item"] == "node bolt" || r["item"] == "mid-grid bolt")
        .map(|r| {
            let count = r["count"].parse().expect("count");
            ((r["item"].clone(), r["designation"].clone()), count)
        })
        .collect();
    assert_eq!(per, ordered, "bolts.csv against hardware.csv");
    let ordered_packers: BTreeMap<String, u32> = packers
        .iter()
        .map(|(id, (_, n))| (id.clone(), *n))
        .collect();
    assert_eq!(
        packed, ordered_packers,
        "packers in bolts.csv against hardware.csv"
    );
    // A face more than 3° off square to its bolt bears on a taper washer, and hardware.csv
    // orders as many of each as bolts.csv places.
    let mut tapers: BTreeMap<String, u32> = BTreeMap::new();
    for r in &rows {
        let named: Vec<(&str, &str)> = r["taper_washers"]
            .split("; ")
            .filter(|e| !e.is_empty())
            .map(|e| e.split_once(": ").expect("end: washer"))
            .collect();
        for end in ["head", "nut"] {
            let tilt: f64 = r[&format!("{end}_tilt_deg")].parse().expect("tilt");
            let washer = named.iter().find(|(e, _)| *e == end);
            // (A tilt printed as 3.0 may be either side of the limit.)
            assert!(
                washer.is_some() == (tilt > 3.0) || (tilt - 3.0).abs() < 0.051,
                "{}: its {end} face {tilt}° off square, taper washer {washer:?}",
                r["bolt"]
            );
            if let Some((_, w)) = washer {
                *tapers.entry(w.to_string()).or_default() += 1;
            }
        }
    }
    let ordered: BTreeMap<String, u32> = csv(out, "hardware.csv")
        .iter()
        .filter(|r| r["item"] == "taper washer")
        .map(|r| (r["designation"].clone(), r["count"].parse().expect("count")))
        .collect();
    assert_eq!(
        tapers, ordered,
        "taper washers in bolts.csv against hardware.csv"
    );
    rows.len()
}
