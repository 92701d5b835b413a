#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Real-client check of the VTK output (issue 23, docs/outputs.md "VTK snapshots"): an example
that writes .pvd series runs with --out given relative, absolute and with "..", then every
DataSet of every .pvd it wrote is resolved from the .pvd's own folder (as ParaView does) and
read with VTK's own vtkXMLPolyDataReader (Debian python3-vtk9):
  - the entry is a relative path and the file exists,
  - the reader reports no error and reads as many points as the file's Piece declares,
  - the particles layer has points.

  check_vtk_client.py --work DIR -- EXE ARGS...   (EXE gets --out appended)

Exit 0 when all holds, 1 with the failures listed, 77 (ctest: skipped) without python3-vtk9.
"""
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

try:
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
except ImportError as e:  # the test is skipped, visibly
    print("SKIPPED: VTK's Python bindings are missing (apt-get install python3-vtk9): %s" % e)
    sys.exit(77)

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def declared_points(path):
    """NumberOfPoints summed over the Pieces the .vtp declares."""
    root = ET.parse(path).getroot()
    return sum(int(p.get("NumberOfPoints", "0")) for p in root.iter("Piece"))


def read_with_vtk(path):
    """(points read, error messages) of vtkXMLPolyDataReader on `path`."""
    errors = []
    r = vtkXMLPolyDataReader()
    r.AddObserver("ErrorEvent", lambda obj, ev: errors.append("%s on %s" % (ev, path)))
    r.GetExecutive().AddObserver("ErrorEvent", lambda obj, ev: errors.append("%s (executive) on %s" % (ev, path)))
    if not r.CanReadFile(path):
        errors.append("CanReadFile is false for " + path)
        return 0, errors
    r.SetFileName(path)
    r.Update()
    out = r.GetOutput()
    return (out.GetNumberOfPoints() if out is not None else 0), errors


def check_series(out_dir, label):
    pvds = []
    for root, _, names in os.walk(out_dir):
        pvds += [os.path.join(root, n) for n in names if n.endswith(".pvd")]
    check(len(pvds) > 0, "%s: the run wrote .pvd collections (%d)" % (label, len(pvds)))
    entries = 0
    for pvd in sorted(pvds):
        folder = os.path.dirname(os.path.abspath(pvd))
        datasets = list(ET.parse(pvd).getroot().iter("DataSet"))
        check(len(datasets) > 0, "%s: %s lists data sets" % (label, os.path.relpath(pvd, out_dir)))
        for ds in datasets:
            entries += 1
            f = ds.get("file", "")
            where = "%s: %s -> %s" % (label, os.path.relpath(pvd, out_dir), f)
            if os.path.isabs(f) or not f:
                check(False, where + " is a relative path")
                continue
            path = os.path.normpath(os.path.join(folder, f))
            if not os.path.isfile(path):
                check(False, where + " exists beside the .pvd")
                continue
            n, errors = read_with_vtk(path)
            want = declared_points(path)
            ok = not errors and n == want and (n > 0 or not os.path.basename(pvd).startswith("particles"))
            if not ok:
                check(False, "%s: vtkXMLPolyDataReader read %d points (file declares %d), errors %s" %
                      (where, n, want, errors))
    check(entries > 0, "%s: %d .pvd entries resolved from their .pvd's folder and read by vtkXMLPolyDataReader" %
          (label, entries))


def main():
    args = sys.argv[1:]
    work = os.path.abspath(args[args.index("--work") + 1])
    cmd = args[args.index("--") + 1:]
    cmd[0] = os.path.abspath(cmd[0])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(work, "cwd", "sub"))
    cwd = os.path.join(work, "cwd")
    cases = [
        ("relative --out", cwd, "rel/out", os.path.join(cwd, "rel", "out")),
        ("absolute --out", cwd, os.path.join(work, "abs", "out"), os.path.join(work, "abs", "out")),
        ("--out with ..", os.path.join(cwd, "sub"), "../up/x/../out", os.path.join(cwd, "up", "out")),
    ]
    for label, run_in, out_arg, out_dir in cases:
        p = subprocess.run(cmd + ["--out", out_arg], cwd=run_in, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
        check(p.returncode == 0, "%s (%s, run in %s): exit status %d %s" %
              (label, out_arg, os.path.relpath(run_in, work), p.returncode, p.stderr.strip()[-300:]))
        if p.returncode == 0:
            check_series(out_dir, label)
    print("check_vtk_client: " + ("all checks hold" if not failures else "%d checks failed" % len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
