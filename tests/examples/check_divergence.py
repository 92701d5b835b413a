#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A diverging run stops with exit status 3 (analysis/divergence_guard.hpp, docs/failure.md):

  check_divergence.py --work DIR --want TEXT [--want TEXT ...] -- EXE ARGS...

runs EXE ARGS --out DIR/out and checks that it exits 3, that stderr names every TEXT (the guard,
"flow step"), that summary.json was not written (the folder is visibly unfinished) and that
pressure_time.csv holds the record of the step that tripped the guard (not with --no-record: a
laboratory test of calibrate, lab/guards.hpp, has no per-step record). Exit 0 when all holds.
"""
import csv
import os
import re
import shutil
import subprocess
import sys


def main():
    a = sys.argv[1:]
    cut = a.index("--")
    opts, cmd = a[:cut], a[cut + 1:]
    work = os.path.abspath(opts[opts.index("--work") + 1])
    wants = [opts[k + 1] for k, x in enumerate(opts) if x == "--want"]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    out = os.path.join(work, "out")
    p = subprocess.run(cmd + ["--out", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=500)
    err = p.stderr
    failures = []
    if p.returncode != 3:
        failures.append("exit %s, want 3" % p.returncode)
    for w in wants:
        if w not in err:
            failures.append("stderr does not name '%s'" % w)
    if os.path.exists(os.path.join(out, "summary.json")):
        failures.append("summary.json written by a diverged run")
    m = re.search(r"flow step (\d+)", err)
    rows = 0
    try:
        with open(os.path.join(out, "pressure_time.csv")) as f:
            rows = sum(1 for _ in csv.DictReader(f))
    except OSError:
        pass
    if "--no-record" not in opts and (not m or rows != int(m.group(1))):
        failures.append("pressure_time.csv has %d records, the guard named step %s" % (rows, m.group(1) if m else "?"))
    print("stderr: " + " ".join(err.split())[-400:])
    for f in failures:
        print("FAIL " + f)
    print("check_divergence: " + ("all checks hold" if not failures else "%d checks failed" % len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
