#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes the landmark fixtures: the sample annulus (resources/landmarks/sample-annulus.csv,
taken as LPS) in each file layout 3D Slicer writes, with the conventions Slicer uses.
Every file must read back to the same LPS points. Run from this folder."""
import csv, json, pathlib

here = pathlib.Path(__file__).resolve().parent
rows = [r for r in csv.reader(l for l in open(here / "../../../resources/landmarks/sample-annulus.csv")
                                 if not l.startswith("#"))][1:]
lps = [[float(v) for v in r] for r in rows]
ras = [[-x, -y, z] for x, y, z in lps]
schema = "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#"

def point(i, p, label, status="defined"):
    return {"id": str(i + 1), "label": label, "description": "", "associatedNodeID": "vtkMRMLScalarVolumeNode1",
            "position": p, "orientation": [-1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0],
            "selected": True, "locked": False, "visibility": True, "positionStatus": status}

def markups(kind, system, pts, units="mm", extra=None):
    m = {"type": kind, "coordinateSystem": system, "coordinateUnits": units, "locked": False,
         "fixedNumberOfControlPoints": False, "labelFormat": "%N-%d", "lastUsedControlPointNumber": len(pts),
         "controlPoints": pts,
         "measurements": [{"name": "length", "enabled": True, "value": 81.3, "units": "mm", "printFormat": "%-#4.4g%s"}],
         "display": {"visibility": True, "opacity": 1.0, "color": [0.4, 1.0, 1.0], "selectedColor": [1.0, 0.5, 0.5],
                     "propertiesLabelVisibility": True, "pointLabelsVisibility": False, "textScale": 3.0,
                     "glyphType": "Sphere3D", "glyphScale": 1.0, "glyphSize": 5.0, "useGlyphScale": True,
                     "sliceProjection": False, "lineThickness": 0.2, "curveLineSizeMode": "UseLineThickness"}}
    if extra:
        m.update(extra)
    return m

def write_json(name, doc):
    (here / name).write_text(json.dumps(doc, indent=4) + "\n")

# Slicer 5.x: a closed curve in LPS with units as a string.
write_json("annulus-slicer5.mrk.json", {"@schema": schema, "markups": [markups(
    "ClosedCurve", "LPS", [point(i, p, f"CC-{i + 1}") for i, p in enumerate(lps)],
    extra={"curveType": "CardinalSpline", "numberOfPointsPerInterpolatingSegment": 10})]})

# Slicer 4.11: RAS, no units, no positionStatus, schema 1.0.0.
pts = [{"id": str(i + 1), "label": f"F-{i + 1}", "description": "", "associatedNodeID": "",
        "position": p, "orientation": [-1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0],
        "selected": True, "locked": False, "visibility": True} for i, p in enumerate(ras)]
write_json("annulus-slicer411-ras.mrk.json", {"@schema": schema.replace("1.0.3", "1.0.0"), "markups": [{
    "type": "Curve", "coordinateSystem": "RAS", "locked": False, "labelFormat": "%N-%d", "controlPoints": pts}]})

# Units as a triple, no coordinateSystem (LPS), a point list, and a plane markup before it.
m = markups("Fiducial", "LPS", [point(i, p, f"F-{i + 1}") for i, p in enumerate(lps)], units=["mm", "mm", "mm"])
del m["coordinateSystem"]
write_json("annulus-units-triple.mrk.json", {"@schema": schema, "markups": [
    {"type": "Plane", "coordinateSystem": "LPS", "controlPoints": []}, m]})

# Points Slicer has not placed: one "missing", one "preview", one with an empty position.
pts = [point(i, p, f"CC-{i + 1}") for i, p in enumerate(lps)]
pts.insert(3, point(90, [0.0, 0.0, 0.0], "skipped-missing", "missing"))
pts.insert(7, point(91, [1.0, 2.0, 3.0], "skipped-preview", "preview"))
pts.append(dict(point(92, "", "skipped-empty", "undefined"), position=""))
write_json("annulus-skipped.mrk.json", {"@schema": schema, "markups": [markups("ClosedCurve", "LPS", pts)]})

# .fcsv 4.10: CoordinateSystem as a number (0 = RAS).
lines = ["# Markups fiducial file version = 4.10", "# CoordinateSystem = 0",
         "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID"]
lines += [f"vtkMRMLMarkupsFiducialNode_{i},{x},{y},{z},0,0,0,1,1,1,0,F-{i + 1},,vtkMRMLScalarVolumeNode1"
          for i, (x, y, z) in enumerate(ras)]
(here / "annulus-v4.fcsv").write_text("\n".join(lines) + "\n")

# .fcsv 5.0: LPS by name.
lines = ["# Markups fiducial file version = 5.0", "# CoordinateSystem = LPS",
         "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID"]
lines += [f"{i + 1},{x},{y},{z},0,0,0,1,1,1,0,F-{i + 1},," for i, (x, y, z) in enumerate(lps)]
(here / "annulus-v5.fcsv").write_text("\n".join(lines) + "\n")

# .fcsv 5.2+: CRLF, quoted labels with commas and doubled quotes, two unnamed trailing columns.
lines = ["# Markups fiducial file version = 5.2", "# CoordinateSystem = RAS",
         "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID"]
lines += [f'{i + 1},{x},{y},{z},0,0,0,1,1,1,0,"Annulus, ""{i + 1}""","septal, anterior",,2,0'
          for i, (x, y, z) in enumerate(ras)]
(here / "annulus-v52.fcsv").write_bytes(("\r\n".join(lines) + "\r\n").encode())

# Legacy VTK poly data as Slicer writes a model: RAS stated in the header.
lines = ["# vtk DataFile Version 4.2", "3D Slicer output. SPACE=RAS", "ASCII", "DATASET POLYDATA",
         f"POINTS {len(ras)} double"]
lines += [f"{x} {y} {z}" for x, y, z in ras]
lines += [f"VERTICES {len(ras)} {2 * len(ras)}"] + [f"1 {i}" for i in range(len(ras))]
(here / "annulus-space-ras.vtk").write_text("\n".join(lines) + "\n")

# The annulus as a CT would place it: ctToBase (below, also in ../profiles/registered.json)
# maps these CT points onto the sample annulus in the base frame. Written in RAS, as 3D
# Slicer's scene is.
import math
axis = [1 / math.sqrt(14), 2 / math.sqrt(14), 3 / math.sqrt(14)]
half = math.radians(30.0) / 2
q = [math.cos(half)] + [math.sin(half) * a for a in axis]  # w, x, y, z
t = [40.0, -25.0, -60.0]
w, x, y, z = q
R = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
ct_lps = [[sum(R[r][c] * (p[r] - t[r]) for r in range(3)) for c in range(3)] for p in lps]  # R^T (p - t)
ct_ras = [[-a, -b, c] for a, b, c in ct_lps]
write_json("annulus-ct-ras.mrk.json", {"@schema": schema, "markups": [markups(
    "ClosedCurve", "RAS", [point(i, [round(v, 6) for v in p], f"TA-{i + 1}") for i, p in enumerate(ct_ras)])]})
profile = json.loads((here / "../../../resources/profiles/sim.json").read_text())
profile["name"] = "Simulated bench, CT registered"
profile["ctToBase"] = {"translationMm": t, "rotationQuaternionWxyz": [round(v, 12) for v in q]}
(here / "../profiles/registered.json").write_text(json.dumps(profile, indent=2) + "\n")
