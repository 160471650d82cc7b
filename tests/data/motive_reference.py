#!/usr/bin/python3
"""An independent reader of OptiTrack Motive CSV exports for eva's tests
(Python's csv module): one rigid body's frames where it was tracked, its
position in metres (Length Units) and rotation quaternion, written as eva's
CSV: t,x,y,z,qx,qy,qz,qw.

usage: motive_reference.py EXPORT.csv RIGID_BODY enu|motive OUT.csv

enu: Motive's Y-up axes turned Z up by +90 degrees about x: a vector
(x, y, z) becomes (x, -z, y), the rotation's axis alike. motive: as exported.
"""
import csv
import sys

src, body, frame, dst = sys.argv[1:5]
rows = list(csv.reader(open(src, newline="")))
settings = dict(zip(rows[0][0::2], rows[0][1::2]))
scale = {"Meters": 1.0, "Centimeters": 0.01, "Millimeters": 0.001}[settings["Length Units"]]
header = {r[1]: r for r in rows[1:8] if len(r) > 1 and r[0] == ""}
axes_row = next(i for i, r in enumerate(rows) if r and r[0] == "Frame")
quantities = next(r for r in rows[1:axes_row] if len(r) > 1 and r[0] == "" and r[1] == "")
columns = {}
for c, name in enumerate(header["Name"]):
    if name == body and header["Type"][c] == "Rigid Body":
        columns[(quantities[c], rows[axes_row][c])] = c
keys = [("Rotation", a) for a in "XYZW"] + [("Position", a) for a in "XYZ"]
with open(dst, "w") as out:
    out.write("t,x,y,z,qx,qy,qz,qw\n")
    for r in rows[axes_row + 1:]:
        cells = [r[columns[k]] if columns[k] < len(r) else "" for k in keys]
        if not r or all(c == "" for c in cells):
            continue
        qx, qy, qz, qw, x, y, z = (float(c) for c in cells)
        x, y, z = x * scale, y * scale, z * scale
        if frame == "enu":
            x, y, z = x, -z, y
            qx, qy, qz = qx, -qz, qy
        out.write(",".join(repr(v) for v in (float(r[1]), x, y, z, qx, qy, qz, qw)) + "\n")
