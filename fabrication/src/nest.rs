//! Nesting parts on boards and sheets.
//!
//! Slats are long strips of one width, so the packing is by shelves: parts sorted by width
//! (then length), each shelf as high as its first part and filled along the board's length
//! best-fit (the shelf left with the least room); a board of 80 mm slats becomes lanes.
//! Bamboo parts keep their grain along the board (0° or 180°), other parts may also turn by
//! 90°. A part slides along its shelf against the outlines already there ([`crate::slide`]),
//! as it is or turned by 180°, whichever leaves more room: slanted end cuts of consecutive
//! slats interlock, leaning or tapered glass panels nest into each other. The gap between
//! parts (plus the kerf) and the sheet margin are options. Every board type of the material
//! is tried and the one with the best utilization kept.

use crate::FabricationError;
use crate::parts::{Grain, Part};
use crate::slide::{Shape, clear_x};
use crate::template::Template;

/// A board or sheet that parts are cut from (mm). `length_mm` runs along x (the grain).
#[derive(Debug, Clone, PartialEq)]
pub struct SheetType {
    pub material: String,
    pub thickness_mm: f64,
    pub length_mm: f64,
    pub width_mm: f64,
}

/// Nesting options (mm). Defaults: 6 mm gap, 10 mm margin, no kerf.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct NestOptions {
    pub part_gap_mm: f64,
    pub sheet_margin_mm: f64,
    /// Added to the gap (the outlines stay nominal).
    pub kerf_mm: f64,
}

impl Default for NestOptions {
    fn default() -> Self {
        NestOptions {
            part_gap_mm: 6.0,
            sheet_margin_mm: 10.0,
            kerf_mm: 0.0,
        }
    }
}

impl NestOptions {
    /// Options with the gap between parts, the margin along the sheet edges and the kerf
    /// (all mm; the options struct may grow, so callers outside the crate build it here).
    pub fn new(part_gap_mm: f64, sheet_margin_mm: f64, kerf_mm: f64) -> Self {
        NestOptions {
            part_gap_mm,
            sheet_margin_mm,
            kerf_mm,
        }
    }
}

/// One copy of a part on a sheet: rotate the part's outline by `rotation_deg` about its
/// origin, then translate by `(dx_mm, dy_mm)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placed {
    pub part: usize,
    pub copy: u32,
    pub rotation_deg: u32,
    pub dx_mm: f64,
    pub dy_mm: f64,
}

impl Placed {
    /// A point of the part frame in the sheet frame.
    pub fn apply(&self, x: f64, y: f64) -> (f64, f64) {
        let (xr, yr) = match self.rotation_deg {
            90 => (-y, x),
            180 => (-x, -y),
            270 => (y, -x),
            _ => (x, y),
        };
        (xr + self.dx_mm, yr + self.dy_mm)
    }
}

/// A nested sheet.
#[derive(Debug, Clone, PartialEq)]
pub struct Sheet {
    pub id: String,
    pub stock: SheetType,
    pub placed: Vec<Placed>,
    /// Σ part area / sheet area.
    pub utilization: f64,
}

impl Sheet {
    /// Area of the stock sheet (mm²).
    pub fn area_mm2(&self) -> f64 {
        self.stock.length_mm * self.stock.width_mm
    }

    /// Area of the parts on it (mm²).
    pub fn part_area_mm2(&self) -> f64 {
        self.utilization * self.area_mm2()
    }

    /// How many copies of each part (index into the nested parts) it holds, by part index.
    pub fn part_counts(&self) -> std::collections::BTreeMap<usize, u32> {
        let mut out = std::collections::BTreeMap::new();
        for p in &self.placed {
            *out.entry(p.part).or_insert(0) += 1;
        }
        out
    }
}

/// The sheets each part is cut from, with the copies on each (`S01:2 S03:1` in sheet order),
/// by part index.
pub fn sheets_of_parts(sheets: &[Sheet]) -> std::collections::BTreeMap<usize, String> {
    let mut out: std::collections::BTreeMap<usize, Vec<String>> = Default::default();
    for s in sheets {
        for (part, n) in s.part_counts() {
            out.entry(part).or_default().push(format!("{}:{n}", s.id));
        }
    }
    out.into_iter().map(|(k, v)| (k, v.join(" "))).collect()
}

struct Item {
    part: usize,
    copy: u32,
    l: f64,
    w: f64,
    /// Index of the part's outlines in the packing's shape list.
    shapes: usize,
}

/// A part's outline in the orientation the grain and the board allow, and turned by 180°.
type Turns = [(u32, Shape); 2];

struct Shelf {
    y: f64,
    h: f64,
    /// Right end of the rightmost part.
    x: f64,
    /// The parts on the shelf: their outline (shape list index, turn) and x of its box.
    placed: Vec<(usize, usize, f64)>,
}

struct Open {
    shelves: Vec<Shelf>,
    top: f64,
    placed: Vec<Placed>,
}

fn orient(part: &Part, usable_l: f64, usable_w: f64) -> Option<(f64, f64, u32)> {
    let b = part.bbox();
    let (l, w) = (b[2] - b[0], b[3] - b[1]);
    let fits = |l: f64, w: f64| l <= usable_l + 1e-9 && w <= usable_w + 1e-9;
    if fits(l, w) && (part.grain == Grain::AlongX || l >= w || !fits(w, l)) {
        return Some((l, w, 0));
    }
    if part.grain == Grain::Free && fits(w, l) {
        return Some((w, l, 90));
    }
    None
}

/// Where `shape` goes on `sh`: the smallest x at which it keeps the gap to the parts near the
/// shelf's right end (sliding into their end cuts or slants), if it still fits.
fn slide_onto(sh: &Shelf, shapes: &[Turns], shape: &Shape, gap: f64, usable_l: f64) -> Option<f64> {
    let mut x = 0.0f64;
    for &(i, k, px) in &sh.placed {
        let p = &shapes[i][k].1;
        // Parts come sorted by height, so no part is taller than those before it on its shelf:
        // a part cleared by its right neighbour at every height is cleared by the ones further
        // left too, and those that end a whole part length before the shelf's end need no test.
        if px + p.l < sh.x - shape.l - 2.0 * gap {
            continue;
        }
        if let Some(need) = clear_x(p, px, sh.y, shape, sh.y, gap) {
            x = x.max(need);
        }
    }
    (x + shape.l <= usable_l + 1e-9).then_some(x)
}

/// Per open sheet and shelf, where each turn of a shape slides onto the shelf (see
/// [`slide_onto`]).
type Slid = Vec<Vec<[Option<f64>; 2]>>;

fn pack(parts: &[Part], idx: &[usize], stock: &SheetType, o: &NestOptions) -> Option<Vec<Open>> {
    let m = o.sheet_margin_mm;
    let gap = o.part_gap_mm + o.kerf_mm;
    let (ul, uw) = (stock.length_mm - 2.0 * m, stock.width_mm - 2.0 * m);
    let mut items = Vec::new();
    let mut shapes: Vec<Turns> = Vec::with_capacity(idx.len());
    for &p in idx {
        let part = &parts[p];
        let (l, w, rotation) = orient(part, ul, uw)?;
        let turned = (rotation + 180) % 360;
        shapes.push([
            (rotation, Shape::new(part, rotation)),
            (turned, Shape::new(part, turned)),
        ]);
        for copy in 0..part.quantity {
            items.push(Item {
                part: p,
                copy,
                l,
                w,
                shapes: shapes.len() - 1,
            });
        }
    }
    items.sort_by(|a, b| {
        b.w.total_cmp(&a.w)
            .then(b.l.total_cmp(&a.l))
            .then(parts[a.part].id.cmp(&parts[b.part].id))
            .then(a.copy.cmp(&b.copy))
    });
    let mut sheets: Vec<Open> = Vec::new();
    // Where each turn of the last item's shape slides onto each shelf: copies of one part
    // come in a row, and only the shelf the previous copy went on has changed since.
    let mut memo: Option<(usize, Slid)> = None;
    let mut dirty: Option<(usize, usize)> = None;
    for it in &items {
        let mut slid = match memo.take() {
            Some((shape, slid)) if shape == it.shapes => slid,
            _ => Vec::new(),
        };
        if let Some((si, hi)) = dirty.take() {
            if let Some(row) = slid.get_mut(si) {
                row.truncate(hi);
            }
        }
        slid.resize(sheets.len(), Vec::new());
        for (s, row) in sheets.iter().zip(slid.iter_mut()) {
            for sh in &s.shelves[row.len()..] {
                let turns = &shapes[it.shapes];
                row.push([0, 1].map(|k| slide_onto(sh, &shapes, &turns[k].1, gap, ul)));
            }
        }
        // Best fit: the shelf and turn, on any open sheet, that the part leaves the least room
        // in (and whose height wastes least); otherwise a new shelf on the first sheet with
        // room.
        let mut spot = None;
        let mut best_left = f64::INFINITY;
        for (si, s) in sheets.iter().enumerate() {
            for (hi, sh) in s.shelves.iter().enumerate() {
                if it.w > sh.h + 1e-9 {
                    continue;
                }
                for (k, (_, shape)) in shapes[it.shapes].iter().enumerate() {
                    if let Some(x) = slid[si][hi][k] {
                        let left = (ul - x - shape.l) + 10.0 * (sh.h - it.w);
                        if left < best_left - 1e-9 {
                            best_left = left;
                            spot = Some((si, Some((hi, k, x))));
                        }
                    }
                }
            }
        }
        if spot.is_none() {
            spot = sheets
                .iter()
                .position(|s| s.top + it.w <= uw + 1e-9)
                .map(|si| (si, None));
        }
        let (si, at) = match spot {
            Some(s) => s,
            None => {
                sheets.push(Open {
                    shelves: Vec::new(),
                    top: 0.0,
                    placed: Vec::new(),
                });
                (sheets.len() - 1, None)
            }
        };
        let s = &mut sheets[si];
        let (hi, k, x) = match at {
            Some(a) => a,
            None => {
                s.shelves.push(Shelf {
                    y: s.top,
                    h: it.w,
                    x: 0.0,
                    placed: Vec::new(),
                });
                s.top += it.w + gap;
                (s.shelves.len() - 1, 0, 0.0)
            }
        };
        dirty = Some((si, hi));
        memo = Some((it.shapes, slid));
        let sh = &mut s.shelves[hi];
        let (rotation, shape) = &shapes[it.shapes][k];
        // The turned outline's box starts at (x, shelf y).
        s.placed.push(Placed {
            part: it.part,
            copy: it.copy,
            rotation_deg: *rotation,
            dx_mm: m + x - shape.min.0,
            dy_mm: m + sh.y - shape.min.1,
        });
        sh.x = sh.x.max(x + shape.l);
        sh.placed.push((it.shapes, k, x));
    }
    Some(sheets)
}

/// Nests every sheet part of `parts` on the sheet types of its material and thickness.
/// `prefix` starts the sheet IDs (`R-S01-bamboo`).
pub fn nest(
    parts: &[Part],
    stock: &[SheetType],
    o: &NestOptions,
    prefix: &str,
) -> Result<Vec<Sheet>, FabricationError> {
    if cfg!(debug_assertions) {
        for p in parts {
            if let Err(e) = p.validate() {
                panic!("a part reached the nesting broken: {e}");
            }
        }
    }
    let mut groups: Vec<(String, f64, Vec<usize>)> = Vec::new();
    for (k, p) in parts.iter().enumerate() {
        if !p.nested || p.quantity == 0 {
            continue;
        }
        match groups
            .iter_mut()
            .find(|g| g.0 == p.material && (g.1 - p.thickness_mm).abs() < 1e-9)
        {
            Some(g) => g.2.push(k),
            None => groups.push((p.material.clone(), p.thickness_mm, vec![k])),
        }
    }
    // Groups are independent: nested side by side on the machine's cores, numbered in order.
    let nested = crate::pipeline::parallel_map(&groups, |g| nest_group(parts, stock, o, g));
    let mut out = Vec::new();
    for ((material, _, _), sheets) in groups.iter().zip(nested) {
        for (st, s) in sheets? {
            let used: f64 = s.placed.iter().map(|p| parts[p.part].area_mm2()).sum();
            out.push(Sheet {
                id: format!("{prefix}-S{:02}-{material}", out.len() + 1),
                utilization: used / (st.length_mm * st.width_mm),
                stock: st,
                placed: s.placed,
            });
        }
    }
    if cfg!(debug_assertions) {
        for sheet in &out {
            if let Err(e) = crate::validate::validate_sheet(sheet, parts, o) {
                panic!("the nesting made a broken sheet: {e}");
            }
        }
    }
    Ok(out)
}

/// Nests the parts `idx` of one material and thickness on that stock: the sheets with the
/// stock each is cut from, in order (a smaller last sheet where it takes the remainder).
fn nest_group(
    parts: &[Part],
    stock: &[SheetType],
    o: &NestOptions,
    (material, thickness, idx): &(String, f64, Vec<usize>),
) -> Result<Vec<(SheetType, Open)>, FabricationError> {
    let (material, thickness) = (material.as_str(), *thickness);
    let types: Vec<&SheetType> = stock
        .iter()
        .filter(|s| s.material == material && (s.thickness_mm - thickness).abs() < 1e-9)
        .collect();
    if types.is_empty() {
        return Err(FabricationError::Part {
            part: parts[idx[0]].id.clone(),
            message: format!("no stock of {material} {thickness} mm thick to cut it from"),
        });
    }
    let area: f64 = idx
        .iter()
        .map(|&k| parts[k].area_mm2() * parts[k].quantity as f64)
        .sum();
    let mut best: Option<(f64, &SheetType, Vec<Open>)> = None;
    let mut tail_stock: Option<(SheetType, Open)> = None;
    for st in &types {
        if let Some(sheets) = pack(parts, idx, st, o) {
            let u = area / (sheets.len() as f64 * st.length_mm * st.width_mm);
            if best.as_ref().is_none_or(|b| u > b.0 + 1e-12) {
                best = Some((u, st, sheets));
            }
        }
    }
    // The last sheet often holds a remainder: move it to a smaller stock type when that
    // takes it on one sheet.
    if let Some((_, st, sheets)) = best.as_mut() {
        if let Some(last) = sheets.last() {
            let rest: Vec<usize> = last.placed.iter().map(|p| p.part).collect();
            let mut single: Vec<Part> = Vec::new();
            let mut counts: Vec<(usize, u32)> = Vec::new();
            for &k in &rest {
                match counts.iter_mut().find(|c| c.0 == k) {
                    Some(c) => c.1 += 1,
                    None => counts.push((k, 1)),
                }
            }
            for &(k, n) in &counts {
                let mut p = parts[k].clone();
                p.quantity = n;
                single.push(p);
            }
            let idx_single: Vec<usize> = (0..single.len()).collect();
            let mut smaller: Vec<&&SheetType> = types
                .iter()
                .filter(|t| t.length_mm * t.width_mm < st.length_mm * st.width_mm)
                .collect();
            smaller
                .sort_by(|a, b| (a.length_mm * a.width_mm).total_cmp(&(b.length_mm * b.width_mm)));
            for small in smaller {
                if let Some(mut packed) = pack(&single, &idx_single, small, o) {
                    if packed.len() == 1 {
                        let mut sheet = packed.remove(0);
                        for p in &mut sheet.placed {
                            p.part = counts[p.part].0;
                        }
                        sheets.pop();
                        tail_stock = Some(((*small).clone(), sheet));
                        break;
                    }
                }
            }
        }
    }
    let Some((_, st, sheets)) = best else {
        // Name the first part that fits no board.
        let big = idx
            .iter()
            .find(|&&k| {
                types.iter().all(|st| {
                    let m = o.sheet_margin_mm;
                    orient(&parts[k], st.length_mm - 2.0 * m, st.width_mm - 2.0 * m).is_none()
                })
            })
            .copied()
            .unwrap_or(idx[0]);
        let b = parts[big].bbox();
        return Err(FabricationError::Part {
            part: parts[big].id.clone(),
            message: format!(
                "{:.1} x {:.1} mm is larger than every {material} board (margin {} mm)",
                b[2] - b[0],
                b[3] - b[1],
                o.sheet_margin_mm
            ),
        });
    };
    let mut out: Vec<(SheetType, Open)> = sheets.into_iter().map(|s| ((*st).clone(), s)).collect();
    out.extend(tail_stock);
    Ok(out)
}

/// Nests the sheet parts on the template's boards with its gap, margin and kerf.
pub fn nest_for(t: &Template, parts: &[Part]) -> Result<Vec<Sheet>, FabricationError> {
    let stock: Vec<SheetType> = t
        .stock
        .boards
        .iter()
        .map(|b| SheetType {
            material: b.material.clone(),
            thickness_mm: b.thickness_mm,
            length_mm: b.length_mm,
            width_mm: b.width_mm,
        })
        .collect();
    let nest_opts = NestOptions::new(
        t.nesting.part_gap_mm,
        t.nesting.sheet_margin_mm,
        t.nesting.kerf_mm,
    );
    nest(parts, &stock, &nest_opts, &t.scenario.id_prefix)
}

/// Utilization of `sheets` (Σ nested part area / Σ sheet area) and how close their count comes
/// to its lower bound: Σ over stock types of ⌈Σ part area / sheet area⌉ sheets, as a share of
/// the sheet area used.
pub fn utilization_and_bound(parts: &[Part], sheets: &[Sheet]) -> (f64, f64) {
    let part_area: f64 = parts
        .iter()
        .filter(|p| p.nested)
        .map(|p| p.area_mm2() * p.quantity as f64)
        .sum();
    let sheet_area: f64 = sheets.iter().map(Sheet::area_mm2).sum();
    let mut bound_area = 0.0;
    let mut seen: Vec<String> = Vec::new();
    for s in sheets {
        let key = format!("{}|{}", s.stock.material, s.stock.thickness_mm);
        if seen.contains(&key) {
            continue;
        }
        seen.push(key);
        let area: f64 = parts
            .iter()
            .filter(|p| {
                p.nested
                    && p.material == s.stock.material
                    && (p.thickness_mm - s.stock.thickness_mm).abs() < 1e-9
            })
            .map(|p| p.area_mm2() * p.quantity as f64)
            .sum();
        let one = s.area_mm2();
        bound_area += (area / one).ceil() * one;
    }
    (
        part_area / sheet_area.max(1e-9),
        bound_area / sheet_area.max(1e-9),
    )
}
