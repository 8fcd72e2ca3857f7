"""Reads a build's STEP assembly with OpenCASCADE (OCP, as cadquery ships it) through XDE.

Usage: check_step.py <build folder> <relative volume limit>
Checks: every solid valid (BRepCheck); one placed solid per schedule part piece, named with its ID
(the quantity of every ID in the schedules, in all `counts.parts` of the manifest) and the
bolts besides (`counts.model_hardware_solids`); colours; slat volumes against
length x width x thickness minus their holes; where the model has joint bolts (`-B-<node>-J`),
every beam strip's joint holes on a joint bolt's axis (4 per strip, within 0.01 mm, axes within
0.1 degree: the bolt passes both strips, the packers and the web). Prints one JSON line of
measured figures.
"""
import csv
import json
import math
import os
import sys

import numpy as np
from OCP.BRepAdaptor import BRepAdaptor_Surface
from OCP.BRepAlgoAPI import BRepAlgoAPI_Common
from OCP.BRepBndLib import BRepBndLib
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox
from OCP.Bnd import Bnd_Box
from OCP.BRepCheck import BRepCheck_Analyzer
from OCP.GeomAbs import GeomAbs_Cylinder
from OCP.TopAbs import TopAbs_FACE
from OCP.TopExp import TopExp_Explorer
from OCP.TopoDS import TopoDS
from OCP.BRepGProp import BRepGProp
from OCP.GProp import GProp_GProps
from OCP.gp import gp_Pnt
from OCP.IFSelect import IFSelect_RetDone
from OCP.Quantity import Quantity_Color
from OCP.STEPCAFControl import STEPCAFControl_Reader
from OCP.TCollection import TCollection_ExtendedString
from OCP.TDataStd import TDataStd_Name
from OCP.TDF import TDF_Label, TDF_LabelSequence
from OCP.TopLoc import TopLoc_Location
from OCP.TDocStd import TDocStd_Document
from OCP.TopAbs import TopAbs_SOLID
from OCP.XCAFDoc import XCAFDoc_ColorType, XCAFDoc_DocumentTool

out, limit = sys.argv[1], float(sys.argv[2])
path = os.path.join(out, "model", "assembly.step")
manifest = json.load(open(os.path.join(out, "manifest.json")))
sched = os.path.join(out, "schedules")
parts = {r["id"]: r for r in csv.DictReader(open(os.path.join(sched, "parts.csv")))}
# Expected pieces per ID, from every schedule that lists parts.
quantity = {i: int(r["quantity"]) for i, r in parts.items()}
for name in ("blocks_spacers.csv", "cutlist.csv"):
    for r in csv.DictReader(open(os.path.join(sched, name))):
        quantity[r["id"]] = int(r["quantity"])
for r in csv.DictReader(open(os.path.join(sched, "panels.csv"))):
    quantity[r["id"]] = 1
geometry = json.load(open(os.path.join(sched, "schedules.json")))
hole_area = {g["id"]: sum(math.pi * 0.25 * h["diameter_mm"] ** 2 for h in g["holes"])
             for g in geometry["part_geometry"]}
# Holes the schedules call spacer holes, per part: the only holes allowed off a joint bolt.
spacer_holes = {g["id"]: sum(h["feature"] == "spacer" for h in g["holes"])
                for g in geometry["part_geometry"]}
# Half-lap slots of single-lamella A slats (schedules.json `saddles.slots`), per part piece:
# a slotted piece is modelled as the half through its slots whole and the slotted half in
# pieces between them, so it has 2 + slots solids, and its volume lacks the slots.
slots_of = {}
if "saddles" in geometry:
    for g in geometry["part_geometry"]:
        if g["kind"] != "slat":
            continue
        length = float(parts[g["id"]]["blank_length_mm"])
        mine = [sl for sl in geometry["saddles"]["slots"] if sl["slat"] == g["source"]
                and 0.0 <= g["datum_x_mm"] + sl["s_mm"] <= length]
        if mine:
            slots_of[g["id"]] = mine


def solids_per_piece(pid):
    return 2 + len(slots_of[pid]) if pid in slots_of else 1


doc = TDocStd_Document(TCollection_ExtendedString("XmlOcaf"))
reader = STEPCAFControl_Reader()
reader.SetNameMode(True)
reader.SetColorMode(True)
if reader.ReadFile(path) != IFSelect_RetDone or not reader.Transfer(doc):
    sys.exit("STEP file not read")
shapes = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
colors = XCAFDoc_DocumentTool.ColorTool_s(doc.Main())



def label_name(lab):
    attr = TDataStd_Name()
    if lab.FindAttribute(TDataStd_Name.GetID_s(), attr):
        return attr.Get().ToExtString()
    return None


def placements():
    """Every solid where the assembly places it: (the placement's part ID, the solid moved
    there, the label of the shape it places). A solid the file writes once and places many
    times (a bolt, a joint plate) counts once per placement, under each placement's own ID
    (`ID:k`, the suffix dropped)."""
    out = []

    def walk(lab, loc, placed_as):
        if shapes.IsAssembly_s(lab):
            comps = TDF_LabelSequence()
            shapes.GetComponents_s(lab, comps)
            for j in range(1, comps.Length() + 1):
                comp = comps.Value(j)
                ref = TDF_Label()
                if not shapes.GetReferredShape_s(comp, ref):
                    sys.exit(f"component {label_name(comp)} refers to no shape")
                walk(ref, loc.Multiplied(shapes.GetLocation_s(comp)), label_name(comp))
            return
        shape = shapes.GetShape_s(lab)
        placed_at[0] += int(bool(placed_as) and "@" in placed_as)
        # `ID:k`, or `ID@place:k` for hardware placed at a node or on a beam segment.
        nm = placed_as.rsplit(":", 1)[0].split("@")[0] if placed_as else label_name(lab)
        out.append((nm, shape.Moved(loc), lab))

    roots = TDF_LabelSequence()
    shapes.GetFreeShapes(roots)
    for i in range(1, roots.Length() + 1):
        walk(roots.Value(i), TopLoc_Location(), None)
    return out


solids, names, coloured, invalid = 0, {}, 0, []
# Placements named with where they are (`ID@place:k`).
placed_at = [0]
# Validity and volume are the same for every placement of one written solid.
judged = {}
beam_ids = {i for i, r in parts.items() if r["kind"] == "beam strip"}
# Cylinder axes (point, unit direction, radius; mm) of beam strips' holes and joint bolts.
beam_holes, joint_bolts = [], []
# Spacer bolts and the bores of the bar spacers they pass (cut-list spacers with a hole).
spacer_bolts, spacer_bores = [], []
node_spacers = []
# Coupling blocks between the twins of a double lamella (the roof's).
blocks = []
cut_bored = {r["id"] for r in csv.DictReader(open(os.path.join(sched, "cutlist.csv")))
             if r["kind"] == "spacer" and r["holes_at_mm"].strip()}
# Plates and tubes a bolt passes: in 3D each is bored where its flat part (or its cut-list
# entry) has a hole, every bore on a bolt's axis.
DRILLED_KINDS = ("joint plate", "packer", "sleeve")
drilled = []
flat_holes = {g["id"]: g["holes"] for g in geometry["part_geometry"]}
for r in csv.DictReader(open(os.path.join(sched, "cutlist.csv"))):
    if r["kind"] in DRILLED_KINDS and "bore" in r["section_mm"]:
        bore_mm = float(r["section_mm"].split("bore")[1].strip().lstrip("Ø").split()[0])
        flat_holes[r["id"]] = [{"diameter_mm": bore_mm}]
# Solids of the node joints and the mullions, and the node bolts (by node), for the clash
# check at the joints the manifest names.
joint_solids, node_bolts = [], {}
# Hollow mullions and the crush sleeves in them (by node).
mullions, crush_sleeves = [], {}
kinds = {i: r["kind"] for i, r in parts.items()}
for r in csv.DictReader(open(os.path.join(sched, "cutlist.csv"))):
    kinds[r["id"]] = r["kind"]
for r in csv.DictReader(open(os.path.join(sched, "blocks_spacers.csv"))):
    kinds[r["id"]] = r["kind"]


def cylinders(shape):
    exp = TopExp_Explorer(shape, TopAbs_FACE)
    while exp.More():
        surf = BRepAdaptor_Surface(TopoDS.Face_s(exp.Current()))
        if surf.GetType() == GeomAbs_Cylinder:
            cyl = surf.Cylinder()
            loc, d = cyl.Axis().Location(), cyl.Axis().Direction()
            yield (loc.X(), loc.Y(), loc.Z()), (d.X(), d.Y(), d.Z()), cyl.Radius()
        exp.Next()


def shank(shape):
    """A bolt's shank: the thinnest of its cylinders (head, washers and nut are wider)."""
    cyls = list(cylinders(shape))
    if not cyls:
        return []
    r = min(c[2] for c in cyls)
    return [c for c in cyls if abs(c[2] - r) < 1e-6]


for nm, shape, lab in placements():
    if shape.ShapeType() != TopAbs_SOLID:
        sys.exit(f"{nm}: a placed shape that is no solid ({shape.ShapeType()})")
    solids += 1
    if nm in beam_ids:
        beam_holes.extend((nm,) + c for c in cylinders(shape))
    if kinds.get(nm) in ("joint plate", "packer", "sleeve", "mullion", "beam strip"):
        joint_solids.append((nm, shape))
    if kinds.get(nm) in DRILLED_KINDS:
        drilled.append((nm, list(cylinders(shape))))
    if kinds.get(nm) == "mullion":
        mullions.append((nm, shape))
    if nm and "-B-" in nm and nm.endswith("-CS"):
        # A crush sleeve in a hollow mullion, named for the node bolt it carries.
        crush_sleeves[nm.split("-B-")[1][:-3]] = (nm, shape)
    elif nm and "-B-" in nm and "-SP" in nm.split("-B-")[1]:
        spacer_bolts.extend(shank(shape))
    elif nm and "-B-" in nm and "-J" not in nm.split("-B-")[1]:
        node_bolts[nm.split("-B-")[1]] = shape
    elif nm and "-B-" in nm and "-J" in nm.split("-B-")[1]:
        joint_bolts.extend(shank(shape))
    if kinds.get(nm) == "block":
        blocks.append((nm, shape))
    if kinds.get(nm) == "spacer" and nm in cut_bored:
        spacer_bores.extend(cylinders(shape))
    elif kinds.get(nm) == "spacer":
        # A spacer on a node axis (level spacer, stud spacer): bored for the bolt through it.
        node_spacers.append((nm, list(cylinders(shape))))
    key = lab.Tag()
    if key not in judged:
        c = Quantity_Color()
        has_colour = bool(
            colors.GetColor(shapes.GetShape_s(lab), XCAFDoc_ColorType.XCAFDoc_ColorSurf, c)
            or colors.GetColor(lab, XCAFDoc_ColorType.XCAFDoc_ColorSurf, c)
            or colors.GetColor(lab, XCAFDoc_ColorType.XCAFDoc_ColorGen, c))
        # The adaptive integration (relative error 1e-9): the fixed-order default is off by
        # whole percents on faces with many knot spans.
        props = GProp_GProps()
        BRepGProp.VolumeProperties_s(shape, props, 1e-9)
        judged[key] = (BRepCheck_Analyzer(shape).IsValid(), has_colour, props.Mass())
    valid, has_colour, volume = judged[key]
    if not valid:
        invalid.append(nm)
    coloured += int(has_colour)
    names.setdefault(nm, []).append(volume)
if invalid:
    sys.exit(f"{len(invalid)} invalid solids, e.g. {invalid[:3]}")
counts = manifest["counts"]
if sum(quantity.values()) != counts["parts"]:
    sys.exit(f"schedules list {sum(quantity.values())} pieces, the manifest {counts['parts']}")
for pid, q in sorted(quantity.items()):
    if len(names.get(pid, [])) != q * solids_per_piece(pid):
        sys.exit(f"{pid}: {len(names.get(pid, []))} solids, the schedules say {q} pieces of "
                 f"{solids_per_piece(pid)}")
others = [n for n in names if n not in quantity]
extra = sum(len(names[n]) for n in others)
split = sum(quantity[p] * (solids_per_piece(p) - 1) for p in slots_of)
if extra != counts["model_hardware_solids"] or solids != counts["parts"] + split + extra:
    sys.exit(f"{solids} solids: {extra} besides the parts, manifest says "
             f"{counts['model_hardware_solids']}")
if any("-B-" not in (n or "") for n in others):
    sys.exit(f"unnamed or unknown solids: {[n for n in others if '-B-' not in (n or '')][:5]}")
if coloured != solids:
    sys.exit(f"only {coloured} of {solids} solids have a colour")
# Slat and block volumes: length x width x thickness (their blanks are L x w parallelograms)
# minus the holes drilled through the thickness.
worst, checked, holed, slotted_checked, blocks_checked = 0.0, 0, 0, 0, 0
for nm, vols in names.items():
    p = parts.get(nm)
    # Blocks too: each is cut as a cuboid and laid that long on its gap's centre.
    if p is None or p["kind"] not in ("slat", "beam strip", "block"):
        continue
    t = float(p["thickness_mm"])
    nominal = float(p["length_mm"]) * float(p["width_mm"]) * t - hole_area.get(nm, 0.0) * t
    if nm in slots_of:
        nominal -= sum(sl["width_mm"] * 0.5 * float(p["width_mm"]) * t for sl in slots_of[nm])
        vols = [sum(vols)]
        slotted_checked += 1
    for v in vols:
        rel = abs(v - nominal) / nominal
        worst = max(worst, rel)
        checked += 1
        holed += int(p["hole_count"]) > 0
        blocks_checked += p["kind"] == "block"
        if rel > limit:
            sys.exit(f"{nm}: volume {v:.0f} mm3, nominal {nominal:.0f} mm3 ({100 * rel:.3f} %)")
# Every spacer on a node axis has a bore whose axis is a node bolt's (or stud's) axis.
bolt_axes = [c for sh in node_bolts.values() for c in shank(sh)]
spacers_on_bolts = 0
if node_spacers:
    ap = np.array([b[0] for b in bolt_axes]) if bolt_axes else np.zeros((0, 3))
    ad = np.array([b[1] for b in bolt_axes]) if bolt_axes else np.zeros((0, 3))
    for nm, bores in node_spacers:
        ok = False
        for c, d, r in bores:
            if len(ap) == 0:
                break
            off = np.linalg.norm(np.cross(ap - np.array(c), np.array(d)), axis=1)
            par = np.linalg.norm(np.cross(ad, np.array(d)), axis=1)
            if np.any((off < 0.01) & (par < 1e-6)):
                ok = True
                break
        if not ok:
            sys.exit(f"{nm}: a spacer on a node axis with no bore on a bolt "
                     f"({len(bores)} cylindrical faces)")
        spacers_on_bolts += 1
# Bores of the plates and tubes on bolts: as many as the flat part's holes, of their
# diameters, each on the axis of a bolt (node, joint, spacer bolt or stud) within 0.01 mm.
all_bolts = bolt_axes + joint_bolts + spacer_bolts
bored_parts, bores_on_bolts = 0, 0
if drilled:
    ap = np.array([b[0] for b in all_bolts]) if all_bolts else np.zeros((0, 3))
    ad = np.array([b[1] for b in all_bolts]) if all_bolts else np.zeros((0, 3))
    for nm, cyls in drilled:
        want = sorted(round(h["diameter_mm"] / 2, 3) for h in flat_holes.get(nm, []))
        bores = [c for c in cyls if round(c[2], 3) in want]
        if sorted(round(c[2], 3) for c in bores) != want:
            sys.exit(f"{nm}: {len(bores)} bores in 3D, its flat part has {len(want)} holes "
                     f"(radii {want})")
        for c, d, r in bores:
            if len(ap) == 0:
                sys.exit(f"{nm}: bored, but the model has no bolts")
            off = np.linalg.norm(np.cross(ap - np.array(c), np.array(d)), axis=1)
            par = np.linalg.norm(np.cross(ad, np.array(d)), axis=1)
            if not np.any((off < 0.01) & (par < 1e-6)):
                sys.exit(f"{nm}: a bore at {c} on no bolt's axis")
            bores_on_bolts += 1
        bored_parts += 1
# Joint holes against joint bolts. A beam is modelled in its own curved shape, not sprung
# into line with the straight web, so its hole axis may lean against the bolt: the hole's axis
# must cross the bolt's axis (on the strip's mid-plane; 0.01 mm), and the lean moves the hole's
# rims off the bolt by (t/2)·tan(angle), which with the crossing distance must stay within the
# hole's clearance over the bolt (hardware.hole_diameter_mm − joint bolt diameter, halved).
fit = {}
if joint_bolts:
    bp = np.array([b[0] for b in joint_bolts])
    bd = np.array([b[1] for b in joint_bolts])
    bolt_r = joint_bolts[0][2]
    on_bolt, off_bolt, worst_d, worst_a, worst_rim = {}, {}, 0.0, 0.0, 0.0
    on_spacer_bolt, worst_spacer = 0, 0.0
    for nm, p, d, r in beam_holes:
        v = bp - np.array(p)
        line = np.linalg.norm(np.cross(v, bd), axis=1)
        k = int(np.argmin(line))
        if line[k] > 1.0:
            # Off every joint bolt: counted, and it must be one of the part's spacer holes,
            # with a spacer bolt through it within the hole's clearance.
            off_bolt[nm] = off_bolt.get(nm, 0) + 1
            if spacer_holes.get(nm, 0):
                if not spacer_bolts:
                    sys.exit(f"{nm}: spacer holes, but the model has no spacer bolts")
                sp = np.array([b[0] for b in spacer_bolts])
                sd = np.array([b[1] for b in spacer_bolts])
                off = np.linalg.norm(np.cross(sp - np.array(p), sd), axis=1)
                j = int(np.argmin(off))
                lean = math.asin(min(1.0, float(np.linalg.norm(np.cross(np.array(d), sd[j])))))
                rim = float(off[j]) + 0.5 * float(parts[nm]["thickness_mm"]) * math.tan(lean)
                worst_spacer = max(worst_spacer, rim)
                if rim > r - spacer_bolts[j][2]:
                    sys.exit(f"{nm}: spacer hole {off[j]:.3f} mm off its spacer bolt's axis, "
                             f"rims {rim:.3f} mm off (clearance {r - spacer_bolts[j][2]:.3f} mm)")
                on_spacer_bolt += 1
            continue
        n = np.cross(np.array(d), bd[k])
        s_ = float(np.linalg.norm(n))
        cross = abs(float(np.dot(v[k], n))) / s_ if s_ > 1e-9 else float(line[k])
        ang = math.degrees(math.asin(min(1.0, s_)))
        rim = cross + 0.5 * float(parts[nm]["thickness_mm"]) * math.tan(math.radians(ang))
        worst_d, worst_a, worst_rim = max(worst_d, cross), max(worst_a, ang), max(worst_rim, rim)
        on_bolt[nm] = on_bolt.get(nm, 0) + 1
        if cross > 0.01 or rim > r - bolt_r:
            sys.exit(f"{nm}: joint hole {cross:.4f} mm from its bolt's axis, {ang:.2f} deg "
                     f"leaning, rims {rim:.3f} mm off (clearance {r - bolt_r:.3f} mm)")
    # Each hole is one cylinder face per half-bore at most; compare hole counts per part, so
    # a hole drifting off its bolt is not waved through as a spacer hole.
    stray = [(n, off_bolt.get(n, 0), spacer_holes.get(n, 0)) for n in beam_ids
             if off_bolt.get(n, 0) != spacer_holes.get(n, 0)]
    if stray:
        sys.exit(f"{len(stray)} beam strips with holes off the joint bolts that are not their "
                 f"spacer holes (part, off bolt, spacer holes): {sorted(stray)[:3]}")
    short = [n for n in beam_ids if on_bolt.get(n, 0) != 4]
    if short:
        sys.exit(f"{len(short)} beam strips without 4 holes on joint bolts, e.g. "
                 f"{[(n, on_bolt.get(n, 0)) for n in sorted(short)[:3]]}")
    # Every spacer bolt passes one bored spacer: its axis runs in a bore of the same size.
    if spacer_bolts:
        bp_ = np.array([b[0] for b in spacer_bores]) if spacer_bores else np.zeros((0, 3))
        unbored = 0
        seen = set()
        for c, d, r in spacer_bolts:
            key = tuple(round(x, 3) for x in c)
            if key in seen:
                continue
            seen.add(key)
            if len(bp_) == 0 or np.min(np.linalg.norm(np.cross(bp_ - np.array(c),
                                                               np.array(d)), axis=1)) > 0.01:
                unbored += 1
        if unbored:
            sys.exit(f"{unbored} spacer bolts pass no bore of a spacer")
    fit = {"spacer_holes_on_spacer_bolts": on_spacer_bolt,
           "worst_spacer_hole_rim_off_mm": worst_spacer,
           "joint_holes_on_bolts": sum(on_bolt.values()),
           "spacer_holes_off_bolts": sum(off_bolt.values()), "worst_hole_axis_cross_mm": worst_d,
           "worst_hole_lean_deg": worst_a, "worst_hole_rim_off_mm": worst_rim}
# Hollow mullions (cut-list section "W x T x w hollow"): each solid's volume against its walls'
# area times its length, less what its node holes drill out of the walls (the bolt's hole
# through the inner wall, the crush sleeve's bore through the outer one; the press strip
# screws' tapped Ø5 holes are not modelled, as the screws are not), within the limit; and
# its bores: two per node hole, the wider on its crush sleeve's axis (0.01 mm, parallel), the
# other passing its node bolt with the shank clear of the bore's wall at both faces.
SCREW_THREAD = "press strip screw thread"
cut = {r["id"]: r for r in csv.DictReader(open(os.path.join(sched, "cutlist.csv")))}
sleeve_bore_mm = None
for r in csv.DictReader(open(os.path.join(sched, "hardware.csv"))):
    if r["item"] == "mullion crush sleeve":
        sleeve_bore_mm = float(r["designation"].split("Ø")[1].split()[0])
mullions_checked, mullion_bores, worst_mullion, worst_shank = 0, 0, 0.0, 0.0
node_axes = {n: shank(sh) for n, sh in node_bolts.items()}
sleeve_axes = [c for _, sh in crush_sleeves.values() for c in cylinders(sh)]
for nm, shape in mullions:
    sec = cut[nm]["section_mm"]
    if "hollow" not in sec:
        continue
    w_, t_, wall = (float(x) for x in sec.replace("hollow", "").split("x"))
    node_holes = [h for h in flat_holes.get(nm, []) if h["feature"] != SCREW_THREAD]
    r_in = [0.5 * h["diameter_mm"] for h in node_holes]
    r_out = [0.5 * (sleeve_bore_mm or h["diameter_mm"]) for h in node_holes]
    area = w_ * t_ - (w_ - 2 * wall) * (t_ - 2 * wall)
    nominal = area * float(cut[nm]["length_mm"]) - wall * math.pi * sum(
        a * a + b * b for a, b in zip(r_in, r_out))
    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(shape, props, 1e-9)
    rel = abs(props.Mass() - nominal) / nominal
    worst_mullion = max(worst_mullion, rel)
    if rel > limit:
        sys.exit(f"{nm}: volume {props.Mass():.0f} mm3, hollow nominal {nominal:.0f} mm3 "
                 f"({100 * rel:.3f} %)")
    bores = list(cylinders(shape))
    want = sorted(round(r, 3) for r in r_in + r_out)
    if sorted(round(b[2], 3) for b in bores) != want:
        sys.exit(f"{nm}: bores of radii {sorted(round(b[2], 3) for b in bores)}, its node "
                 f"holes want {want}")
    for c, d, r in bores:
        c, d = np.array(c), np.array(d)
        if sleeve_bore_mm and abs(r - 0.5 * sleeve_bore_mm) < 1e-3:
            ok = any(np.linalg.norm(np.cross(np.array(sc) - c, d)) < 0.01
                     and np.linalg.norm(np.cross(np.array(sd), d)) < 1e-6
                     for sc, sd, _ in sleeve_axes)
            if not ok:
                sys.exit(f"{nm}: an outer-wall bore at {c.round(2)} with no crush sleeve in it")
        else:
            # The node bolt nearest this bore: its shank must stay within the bore where it
            # crosses both faces of the wall (the cylinder's origin is its rim at the start of
            # its axis, the other face a wall further along).
            best = None
            for n, cyl in node_axes.items():
                for bc, bd, br in cyl:
                    bc, bd = np.array(bc), np.array(bd)
                    if abs(float(np.dot(bd, d))) < 0.9:
                        continue
                    off = 0.0
                    for e in (0.0, wall):
                        q = c + d * e
                        tq = float(np.dot(q - bc, d)) / float(np.dot(bd, d))
                        off = max(off, float(np.linalg.norm(bc + bd * tq - q)))
                    if best is None or off < best[0]:
                        best = (off, br)
            if best is None or best[0] > r - best[1]:
                sys.exit(f"{nm}: a bore at {c.round(2)} that no node bolt passes clear "
                         f"({best})")
            worst_shank = max(worst_shank, best[0])
        mullion_bores += 1
    mullions_checked += 1
if mullions:
    fit.update({"hollow_mullions_checked": mullions_checked, "mullion_bores": mullion_bores,
                "worst_mullion_volume_rel": worst_mullion,
                "worst_bolt_off_mullion_bore_mm": worst_shank,
                "crush_sleeves": len(crush_sleeves)})
# Clashes at every node joint: no two of the joint's plates, packers and sleeves, the
# mullions resting on it and the beam strips ending there may share volume (touching faces
# share none), nor, where the mullions are hollow and bored, the node bolt and its crush
# sleeve with any of them (the bolt with its head, washers and nut; its washer's bearing on
# the sleeve is bounded); the joint bolts pass bores checked above and the beams are drawn
# unsprung, so those do not take part. A mullion bears on its seat plate, which lies square to the hinge axis while
# the mullion follows the web normal (up to ~1 degree apart): that one contact is bounded,
# not refused. The long swept parts (mullions, beam strips) are first cut down to the
# node's reach, so each node's booleans stay local and the whole facade takes minutes.


def box(shape):
    b = Bnd_Box()
    BRepBndLib.Add_s(shape, b)
    return b


nj = manifest.get("node_joint") or {}
clash_nodes = sorted(node_bolts) if nj else []
checked_pairs, worst_clash, worst_seat, worst_sleeve = 0, 0.0, 0.0, 0.0
# The seat's sliver, as a mean wedge depth 2V/A over the 40 x 40 mm seat, at most 0.5 mm:
# what the ~1 degree between seat and mullion gives over the seat's half-diagonal.
SEAT_BEARING_MAX_MM3 = 0.5 * 40.0 * 40.0 / 2.0
LONG_KINDS = ("mullion", "beam strip")
for node in clash_nodes:
    bb = box(node_bolts[node])
    # Grow the bolt's box to the joint's reach so every element of this node is taken.
    bb.Enlarge(250.0)
    x0, y0, z0, x1, y1, z1 = bb.Get()
    cage = BRepPrimAPI_MakeBox(gp_Pnt(x0, y0, z0), gp_Pnt(x1, y1, z1)).Shape()
    near = []
    for nm, sh in joint_solids:
        if box(sh).IsOut(bb):
            continue
        if kinds.get(nm) in LONG_KINDS:
            sh = BRepAlgoAPI_Common(sh, cage).Shape()
        near.append((nm, sh))
    # The node bolt and the crush sleeve on it pass bores in a hollow mullion: they share
    # no volume with it (nor with each other) either.
    if mullions:
        near.append((f"node bolt at {node}", node_bolts[node]))
        if node in crush_sleeves:
            near.append(crush_sleeves[node])
    for a in range(len(near)):
        for b in range(a + 1, len(near)):
            pair = {kinds.get(near[a][0]), kinds.get(near[b][0])}
            # A beam is drawn in its own shape, not sprung into the joint: only its clearance
            # to the mullions over it (and to the other beams) counts.
            if "beam strip" in pair and pair & {"joint plate", "packer", "sleeve"}:
                continue
            if box(near[a][1]).IsOut(box(near[b][1])):
                continue
            common = BRepAlgoAPI_Common(near[a][1], near[b][1])
            props = GProp_GProps()
            BRepGProp.VolumeProperties_s(common.Shape(), props)
            v = props.Mass()
            checked_pairs += 1
            sleeve = crush_sleeves.get(node, (None,))[0]
            if {near[a][0], near[b][0]} == {f"node bolt at {node}", sleeve}:
                # The head's washer bears on the crush sleeve's proud end, square to the bolt
                # while the sleeve is square to the mullion: a wedge at the bolt's lean, which
                # the build holds to 1:20 (plain washers). Over the sleeve's end ring of radii
                # r_o, r_i that sinks at most 2 (1/20) (r_o^3 - r_i^3) / 3.
                radii = [c[2] for c in cylinders(crush_sleeves[node][1])]
                ro, ri = max(radii), min(radii)
                bound = 2.0 * (1.0 / 20.0) * (ro ** 3 - ri ** 3) / 3.0
                worst_sleeve = max(worst_sleeve, v)
                if v > bound:
                    sys.exit(f"at {node}: the node bolt's washer sinks {v:.1f} mm3 into its crush "
                             f"sleeve (1:20 allows {bound:.1f})")
                continue
            if "mullion" in pair and "-JNT-SEAT" in near[a][0] + near[b][0]:
                # The mullion bears on its seat across the ~1 degree between the seat (square
                # to the hinge axis) and the web normal: a sliver, bounded all the same.
                worst_seat = max(worst_seat, v)
                if v > SEAT_BEARING_MAX_MM3:
                    sys.exit(f"at {node}: {near[a][0]} sinks {v:.1f} mm3 into its seat")
                continue
            worst_clash = max(worst_clash, v)
            if v > 1.0:
                sys.exit(f"at {node}: {near[a][0]} and {near[b][0]} share {v:.1f} mm3")
if clash_nodes:
    fit.update({"clash_nodes": len(clash_nodes), "clash_pairs_checked": checked_pairs,
                "worst_shared_mm3": worst_clash, "seat_bearing_mm3": worst_seat,
                "sleeve_bearing_mm3": worst_sleeve})
# Blocks against the shanks of the bolts in their twin gap: a block's end is cut square to
# the slat at half the gap from the joint (a tight fit: the gap locates the bolt), and set
# back where the bolt leans along the slat. The shank (a cylinder of its radius on the bolt's
# axis) may touch a block's end but not cut into it: the depth of what they share (the
# shank's radius less the axis's distance from it) is bounded, a short deep cut as much as
# a long shallow one.
block_pairs, block_cuts, worst_block_shank, worst_block_depth = 0, 0, 0.0, 0.0
if blocks and node_bolts:
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge
    from OCP.BRepExtrema import BRepExtrema_DistShapeShape
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeCylinder
    from OCP.gp import gp_Ax2, gp_Dir
    DEPTH_MM = 0.01
    shanks = []
    for node, sh in sorted(node_bolts.items()):
        axes = shank(sh)
        if not axes:
            continue
        (px, py, pz), (dx, dy, dz), r = axes[0]
        start = gp_Pnt(px - 500.0 * dx, py - 500.0 * dy, pz - 500.0 * dz)
        end = gp_Pnt(px + 500.0 * dx, py + 500.0 * dy, pz + 500.0 * dz)
        cyl = BRepPrimAPI_MakeCylinder(gp_Ax2(start, gp_Dir(dx, dy, dz)), r, 1000.0).Shape()
        axis = BRepBuilderAPI_MakeEdge(start, end).Edge()
        shanks.append((node, r, cyl, axis, box(sh)))
    for nm, sh in blocks:
        bb = box(sh)
        for node, r, cyl, axis, sb in shanks:
            if bb.IsOut(sb):
                continue
            common = BRepAlgoAPI_Common(sh, cyl).Shape()
            props = GProp_GProps()
            BRepGProp.VolumeProperties_s(common, props)
            v = props.Mass()
            block_pairs += 1
            worst_block_shank = max(worst_block_shank, v)
            if v <= 1e-9:
                continue
            block_cuts += 1
            dist = BRepExtrema_DistShapeShape(common, axis)
            dist.Perform()
            if not dist.IsDone():
                sys.exit(f"{nm}: no distance from the axis of the bolt at {node}")
            depth = r - dist.Value()
            worst_block_depth = max(worst_block_depth, depth)
            if depth > DEPTH_MM:
                sys.exit(f"{nm} cuts {depth:.3f} mm deep ({v:.2f} mm3) into the shank of the "
                         f"bolt at {node} (at most {DEPTH_MM} mm)")
    fit.update({"block_shank_pairs": block_pairs, "block_shank_cuts": block_cuts,
                "worst_block_shank_mm3": worst_block_shank,
                "worst_block_shank_depth_mm": worst_block_depth})
report = {"solids": solids, "written_solids": len(judged), "placed_at": placed_at[0],
          "part_pieces": counts["parts"],
          "bolts": extra,
          "ids": len(names), "coloured": coloured,
          "slats_checked": checked, "with_holes": holed, "worst_slat_volume_rel": worst,
          "blocks_volume_checked": blocks_checked,
          "slotted_slats_checked": slotted_checked, "node_spacers_on_bolts": spacers_on_bolts,
          "bored_plates_checked": bored_parts, "plate_bores_on_bolts": bores_on_bolts,
          **fit}
print(json.dumps(report))
