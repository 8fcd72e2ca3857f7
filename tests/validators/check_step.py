"""Reads a build's STEP assembly with OpenCASCADE (OCP, as cadquery ships it) through XDE.

Usage: check_step.py <build folder> <relative volume limit>
Checks: every solid valid (BRepCheck); one solid per schedule part piece, named with its ID
(the quantity of every ID in the schedules, in all `counts.parts` of the manifest) and the
bolts besides (`counts.model_hardware_solids`); colours; slat volumes against
length x width x thickness minus their holes. Prints one JSON line of measured figures.
"""
import csv
import json
import math
import os
import sys

from OCP.BRepCheck import BRepCheck_Analyzer
from OCP.BRepGProp import BRepGProp
from OCP.GProp import GProp_GProps
from OCP.IFSelect import IFSelect_RetDone
from OCP.Quantity import Quantity_Color
from OCP.STEPCAFControl import STEPCAFControl_Reader
from OCP.TCollection import TCollection_ExtendedString
from OCP.TDataStd import TDataStd_Name
from OCP.TDF import TDF_LabelSequence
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
doc = TDocStd_Document(TCollection_ExtendedString("XmlOcaf"))
reader = STEPCAFControl_Reader()
reader.SetNameMode(True)
reader.SetColorMode(True)
if reader.ReadFile(path) != IFSelect_RetDone or not reader.Transfer(doc):
    sys.exit("STEP file not read")
shapes = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
colors = XCAFDoc_DocumentTool.ColorTool_s(doc.Main())
labels = TDF_LabelSequence()
shapes.GetShapes(labels)
solids, names, coloured, invalid = 0, {}, 0, []
for i in range(1, labels.Length() + 1):
    lab = labels.Value(i)
    shape = shapes.GetShape_s(lab)
    if shape.ShapeType() != TopAbs_SOLID:
        continue
    attr = TDataStd_Name()
    nm = None
    if lab.FindAttribute(TDataStd_Name.GetID_s(), attr):
        nm = attr.Get().ToExtString()
    solids += 1
    if not BRepCheck_Analyzer(shape).IsValid():
        invalid.append(nm)
    c = Quantity_Color()
    if colors.GetColor(shape, XCAFDoc_ColorType.XCAFDoc_ColorSurf, c) or \
            colors.GetColor(lab, XCAFDoc_ColorType.XCAFDoc_ColorSurf, c) or \
            colors.GetColor(lab, XCAFDoc_ColorType.XCAFDoc_ColorGen, c):
        coloured += 1
    # The adaptive integration (relative error 1e-9): the fixed-order default is off by whole
    # percents on faces with many knot spans.
    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(shape, props, 1e-9)
    names.setdefault(nm, []).append(props.Mass())
if invalid:
    sys.exit(f"{len(invalid)} invalid solids, e.g. {invalid[:3]}")
counts = manifest["counts"]
if sum(quantity.values()) != counts["parts"]:
    sys.exit(f"schedules list {sum(quantity.values())} pieces, the manifest {counts['parts']}")
for pid, q in sorted(quantity.items()):
    if len(names.get(pid, [])) != q:
        sys.exit(f"{pid}: {len(names.get(pid, []))} solids, the schedules say {q}")
others = [n for n in names if n not in quantity]
extra = sum(len(names[n]) for n in others)
if extra != counts["model_hardware_solids"] or solids != counts["parts"] + extra:
    sys.exit(f"{solids} solids: {extra} besides the parts, manifest says "
             f"{counts['model_hardware_solids']}")
if any("-B-" not in (n or "") for n in others):
    sys.exit(f"unnamed or unknown solids: {[n for n in others if '-B-' not in (n or '')][:5]}")
if coloured != solids:
    sys.exit(f"only {coloured} of {solids} solids have a colour")
# Slat volumes: length x width x thickness (their blanks are L x w parallelograms) minus the
# holes drilled through the thickness.
worst, checked, holed = 0.0, 0, 0
for nm, vols in names.items():
    p = parts.get(nm)
    if p is None or p["kind"] not in ("slat", "beam strip"):
        continue
    t = float(p["thickness_mm"])
    nominal = float(p["length_mm"]) * float(p["width_mm"]) * t - hole_area.get(nm, 0.0) * t
    for v in vols:
        rel = abs(v - nominal) / nominal
        worst = max(worst, rel)
        checked += 1
        holed += int(p["hole_count"]) > 0
        if rel > limit:
            sys.exit(f"{nm}: volume {v:.0f} mm3, nominal {nominal:.0f} mm3 ({100 * rel:.3f} %)")
report = {"solids": solids, "part_pieces": counts["parts"], "bolts": extra,
          "ids": len(names), "coloured": coloured,
          "slats_checked": checked, "with_holes": holed, "worst_slat_volume_rel": worst}
print(json.dumps(report))
