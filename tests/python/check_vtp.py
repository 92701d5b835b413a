#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Runs the C++ sample writer and reads its files back with the standard library only:
XML structure and declared counts of the .vtp files, base64 appended blocks decoded at their
offsets, values against the closed formulas of vtk_sample_writer.cpp, ascii == appended, the
.pvd entries, and CSV/JSON read by Python's csv/json modules (floats bit-exact)."""
import base64
import csv
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

FMT = {"Float64": "d", "Float32": "f", "Int32": "i", "Int64": "q", "UInt8": "B"}
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def arrays(path):
    root = ET.parse(path).getroot()
    check(root.tag == "VTKFile" and root.get("type") == "PolyData", f"{path}: VTKFile PolyData")
    check(root.get("header_type") == "UInt64", f"{path}: header_type UInt64")
    app = root.find("AppendedData")
    blob = None
    if app is not None:
        check(app.get("encoding") == "base64", f"{path}: base64 encoding")
        blob = app.text[app.text.index("_") + 1:].strip()
    out = {}
    for parent in root.iter():
        for da in parent.findall("DataArray"):
            t, name = da.get("type"), da.get("Name")
            if da.get("format") == "ascii":
                conv = float if t.startswith("Float") else int
                vals = [conv(v) for v in da.text.split()]
            else:
                off = int(da.get("offset"))
                (nbytes,) = struct.unpack("<Q", base64.b64decode(blob[off:off + 12]))
                data = base64.b64decode(blob[off + 12:off + 12 + 4 * ((nbytes + 2) // 3)])
                check(len(data) == nbytes, f"{path}:{name}: decoded {len(data)} of {nbytes} bytes")
                size = struct.calcsize(FMT[t])
                vals = list(struct.unpack("<%d%s" % (nbytes // size, FMT[t]), data))
            key = (parent.tag, name)
            out[key] = (t, int(da.get("NumberOfComponents", "1")), vals)
    return root, out


def main():
    writer = sys.argv[1]
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([writer, d], check=True)
        n = 7
        pts = []
        for i in range(n):
            pts += [0.001 * i, 0.5 - 0.01 * i * i, 0.0]
        expect = {
            ("Points", "Points"): ("Float64", 3, pts),
            ("PointData", "radius_m"): ("Float64", 1, [1e-4 * (i + 1) for i in range(n)]),
            ("PointData", "velocity_m_per_s"): ("Float64", 3, sum(([0.1 * i, -0.1 * i, 0.0] for i in range(n)), [])),
            ("PointData", "id"): ("Int64", 1, [1000 + i for i in range(n)]),
            ("PointData", "state"): ("UInt8", 1, [i % 3 for i in range(n)]),
            ("PointData", "f32"): ("Float32", 1, [i / 4.0 for i in range(n)]),
            ("CellData", "normal_force_N"): ("Float64", 1, [0.0] * n + [1.5 * k for k in range(n - 1)]),
            ("Verts", "connectivity"): ("Int64", 1, list(range(n))),
            ("Verts", "offsets"): ("Int64", 1, list(range(1, n + 1))),
            ("Lines", "connectivity"): ("Int64", 1, sum(([k, k + 1] for k in range(n - 1)), [])),
            ("Lines", "offsets"): ("Int64", 1, [2 * (k + 1) for k in range(n - 1)]),
            ("FieldData", "TimeValue"): ("Float64", 1, [2.5]),
        }
        got = {}
        for name in ("sample_appended.vtp", "sample_ascii.vtp"):
            path = os.path.join(d, name)
            root, arrs = arrays(path)
            got[name] = arrs
            piece = root.find("PolyData/Piece")
            check(piece.get("NumberOfPoints") == str(n), f"{name}: NumberOfPoints")
            check(piece.get("NumberOfVerts") == str(n), f"{name}: NumberOfVerts")
            check(piece.get("NumberOfLines") == str(n - 1), f"{name}: NumberOfLines")
            for key, (t, nc, vals) in expect.items():
                check(key in arrs, f"{name}: array {key} present")
                if key not in arrs:
                    continue
                gt, gnc, gv = arrs[key]
                check(gt == t, f"{name}:{key}: type {gt} != {t}")
                check(gnc == nc, f"{name}:{key}: NumberOfComponents {gnc} != {nc}")
                tuples = (int(piece.get("NumberOfPoints")) if key[0] in ("Points", "PointData")
                          else 2 * n - 1 if key[0] == "CellData" else None)
                if tuples is not None:
                    check(len(gv) == tuples * nc, f"{name}:{key}: {len(gv)} values for {tuples} tuples")
                check(gv == vals, f"{name}:{key}: values {gv} != {vals}")
        check(got["sample_appended.vtp"] == got["sample_ascii.vtp"], "ascii and appended files hold the same values")

        _, dom = arrays(os.path.join(d, "domains.vtp"))
        check(dom[("Polys", "connectivity")][2] == [0, 1, 2, 3], "domain polygon connectivity")
        check(dom[("CellData", "pressure_Pa")][2] == [2.5e6], "domain pressure")

        pvd = ET.parse(os.path.join(d, "run.pvd")).getroot()
        ds = pvd.findall("Collection/DataSet")
        check([(x.get("timestep"), x.get("file")) for x in ds] ==
              [("0", "sample_appended.vtp"), ("2.5", "sample_ascii.vtp")], "pvd entries relative to the pvd")
        for x in ds:
            check(os.path.exists(os.path.join(d, x.get("file"))), f"pvd file {x.get('file')} exists")

        with open(os.path.join(d, "history.csv"), newline="") as f:
            rows = list(csv.reader(f))
        check(rows[0] == ["time_s", "wellbore_pressure_MPa"], "csv header")
        check([[float(a), float(b)] for a, b in rows[1:]] == [[0.1 * i, 1.0 / (i + 1)] for i in range(10)],
              "csv values bit-exact in Python")
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        check(s["label"] == 'sample "run"\n', "json string escapes")
        check(s["breakdown_pressure_MPa"] == 1.0 / 3.0, "json number bit-exact")
        check(s["nan_value"] is None, "NaN written as null")
        check(s["seeds"] == [1, 2, 3], "json array")
        check(not any(f.endswith(".tmp") for f in os.listdir(d)), "no temporary files left")
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all vtp/pvd/csv/json checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
