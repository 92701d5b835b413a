#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A whole run on 1 and on 2 OpenMP threads writes the same outputs.

  thread_determinism.py --exe EXE --work DIR -- ARGS...

Runs EXE ARGS --out DIR/t1 with OMP_NUM_THREADS=1 and --out DIR/t2 with OMP_NUM_THREADS=2,
then compares every output file as kill_and_restart.py does (CSV, PVD, VTP byte for byte,
JSON by value without the wall_time* keys). The library's reductions run in a fixed order
whatever the thread count (docs/architecture.md), so the outputs must be identical.

  --margin KEY=RECORDED:TOL (repeatable): the run's summary.json `divergence_margins` (the
maximum of each divergence guard's quantity over the run, docs/failure.md "Divergence guards")
must have KEY's max within TOL of RECORDED, and every guard that is on (limit > 0) must stay
below its default limit: a normal run does not touch the thresholds.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

import kill_and_restart as kr


def check_margins(summary, margins):
    """The recorded guard margins of one run, and no guard that is on at or past its limit."""
    with open(summary) as f:
        m = json.load(f)["divergence_margins"]
    kr.check(m["guards_enabled"] is True, "the divergence guards are on (their defaults)")
    for key, e in m.items():
        if isinstance(e, dict) and e["limit"] > 0:
            kr.check(e["max"] < e["limit"], "%s: max %.6g below its default limit %.6g" % (key, e["max"], e["limit"]))
    for spec in margins:
        key, rest = spec.split("=", 1)
        recorded, tol = (float(x) for x in rest.split(":"))
        got = m[key]["max"]
        kr.check(abs(got - recorded) <= tol, "%s: max %.6g = recorded %.6g +- %.3g (limit %.6g)"
                 % (key, got, recorded, tol, m[key]["limit"]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--margin", action="append", default=[], metavar="KEY=RECORDED:TOL")
    ap.add_argument("args", nargs=argparse.REMAINDER)
    o = ap.parse_args()
    args = [x for x in o.args if x != "--"]
    shutil.rmtree(o.work, ignore_errors=True)
    os.makedirs(o.work)
    out = {}
    for n in (1, 2):
        out[n] = os.path.join(o.work, "t%d" % n)
        env = dict(os.environ, OMP_NUM_THREADS=str(n), OMP_WAIT_POLICY="passive")
        cmd = [o.exe] + args + ["--out", out[n]]
        print("+ OMP_NUM_THREADS=%d %s" % (n, " ".join(cmd)), flush=True)
        p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if p.returncode != 0:
            print(p.stderr[-4000:])
        kr.check(p.returncode == 0, "the run on %d thread(s) ends with status 0" % n)
    kr.compare_dirs(out[1], out[2])
    if o.margin:
        check_margins(os.path.join(out[1], "summary.json"), o.margin)
    print("thread_determinism: " + ("all checks hold" if not kr.failures else "%d checks failed" % len(kr.failures)))
    return 1 if kr.failures else 0


if __name__ == "__main__":
    sys.exit(main())
