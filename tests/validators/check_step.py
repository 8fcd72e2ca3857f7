"""Reads a STEP assembly with OpenCASCADE (OCP, as cadquery ships it) through XDE.

Usage: check_step.py <file.step> <parts.csv> <expected solids> <relative volume limit>
Checks: every solid valid (BRepCheck), the solid count, names, colours; slat volumes against
length x width x thickness. Prints one JSON line of measured figures.
"""
import json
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
from OCP.TopExp import TopExp_Explorer
from OCP.XCAFDoc import XCAFDoc_ColorType, XCAFDoc_DocumentTool

import csv

path, parts_path, expected = sys.argv[1], sys.argv[2], int(sys.argv[3])
limit = float(sys.argv[4])
import math
import os

parts = {r["id"]: r for r in csv.DictReader(open(parts_path))}
geometry = json.load(open(os.path.join(os.path.dirname(parts_path), "schedules.json")))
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
    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(shape, props)
    names.setdefault(nm, []).append(props.Mass())
if invalid:
    sys.exit(f"{len(invalid)} invalid solids, e.g. {invalid[:3]}")
if solids != expected:
    sys.exit(f"{solids} solids, expected {expected}")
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
report = {"solids": solids, "named": len(names), "coloured": coloured,
          "slats_checked": checked, "with_holes": holed, "worst_slat_volume_rel": worst}
print(json.dumps(report))
