#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A small natural-fracture run of hydraulic_fracture checked against its own records
(docs/natural_fractures.md "Natural fractures in hydraulic_fracture").

  nf_small_run.py --exe HYDRAULIC_FRACTURE --work DIR --scenario FILE -- ARGS...

Runs EXE --scenario FILE ARGS --out DIR/run and checks:
1. summary.json has the scenario keys (breakdown_pressure_MPa, breakdown_time_s,
   pressure_rebound_MPa, wall_time_s, stop_reason, wings) and two wings, plus_x and minus_x,
   each with class (one of the seven), also, offset_mm, tip, intersection_time_s,
   intersection_pressure_MPa, reinitiation_pressure_MPa;
2. per wing, the class agrees with the records: no_intersection <=> no intersection time; a
   wing that met a fracture has its intersection pressure equal to the wellbore pressure of
   pressure_time.csv interpolated at its intersection time (1e-9 relative), a re-initiation
   no earlier than the intersection, and recorded joint opening or slip on that fracture;
   a straight or offset cross has at least 3 matrix cracks of frames/end/cracks.csv past the
   fracture on that wing's side (|x - x_c| > |x_f| + one mean diameter) formed after the
   intersection;
3. the hydraulic fracture runs along sigma_H across the fractures of the scenario (90 deg,
   a quarter of the side from the wellbore): at least one wing meets a fracture;
4. vtk/natural_fractures.vtp holds one cell per natural-fracture joint (summary count > 0);
5. with --nf-lab NF_LAB: `nf_lab --classify-only` on the saved run reproduces its wings
   (classify_only below).
Exit 0 when all holds.
"""
import bisect
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys

CLASSES = {"no_intersection", "arrest", "straight_cross", "offset_cross", "tip_start", "parallel_propagation",
           "shear_slippage"}
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def interp(ts, ps, t):
    k = bisect.bisect_left(ts, t)
    if k <= 0:
        return ps[0]
    if k >= len(ts):
        return ps[-1]
    t0, t1 = ts[k - 1], ts[k]
    return ps[k - 1] + (ps[k] - ps[k - 1]) * (t - t0) / (t1 - t0) if t1 > t0 else ps[k]


def main():
    a = sys.argv[1:]
    exe = a[a.index("--exe") + 1]
    work = a[a.index("--work") + 1]
    scenario = a[a.index("--scenario") + 1]
    args = a[a.index("--") + 1:] if "--" in a else []
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    out = os.path.join(work, "run")
    p = subprocess.run([exe, "--scenario", scenario, "--out", out] + args, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    check(p.returncode == 0, "run exits 0 (got %d): %s" % (p.returncode, p.stderr[-500:]))
    if p.returncode != 0:
        return 1
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    for k in ("breakdown_pressure_MPa", "breakdown_time_s", "pressure_rebound_MPa", "wall_time_s", "stop_reason",
              "wings"):
        check(k in s, "summary has '%s'" % k)
    wings = s.get("wings", [])
    check([w.get("wing") for w in wings] == ["plus_x", "minus_x"], "two wings plus_x, minus_x")

    # records: pressure series, crack log at the end, particles (centre), joints' x of the scenario
    ts, ps = [0.0], [0.0]
    with open(os.path.join(out, "pressure_time.csv")) as f:
        for r in csv.DictReader(f):
            ts.append(float(r["time_s"]))
            ps.append(float(r["wellbore_pressure_MPa"]))
    with open(os.path.join(out, "frames", "end", "particles.csv")) as f:
        parts = [(float(r["x_m"]), float(r["y_m"]), float(r["radius_m"])) for r in csv.DictReader(f)]
    xs = [q[0] for q in parts]
    ys = [q[1] for q in parts]
    cx, cy = 0.5 * (min(xs) + max(xs)), 0.5 * (min(ys) + max(ys))
    d = 2 * sum(q[2] for q in parts) / len(parts)
    with open(os.path.join(out, "frames", "end", "cracks.csv")) as f:
        cracks = [(float(r["time_s"]), float(r["x_m"]), float(r["y_m"])) for r in csv.DictReader(f)]
    x_f = float(re.search(r"x_m\s*=\s*([-0-9.e+]+)", open(scenario).read()).group(1))

    met = 0
    for w in wings:
        name = w.get("wing")
        for k in ("class", "also", "offset_mm", "tip", "intersection_time_s", "intersection_pressure_MPa",
                  "reinitiation_pressure_MPa"):
            check(k in w, "%s has '%s'" % (name, k))
        c = w.get("class")
        check(c in CLASSES and all(x in CLASSES for x in w.get("also", [])), "%s: class %s is one of the seven" % (name, c))
        ti = w.get("intersection_time_s")
        check((c == "no_intersection") == (ti is None), "%s: no_intersection <=> no intersection time (%s, %s)" % (name, c, ti))
        if ti is None:
            continue
        met += 1
        pi = interp(ts, ps, ti)
        check(abs(w["intersection_pressure_MPa"] - pi) <= 1e-9 * max(1.0, abs(pi)),
              "%s: intersection pressure %.6f MPa = P(t_i) of pressure_time.csv %.6f" % (name, w["intersection_pressure_MPa"], pi))
        tr = w.get("reinitiation_time_s")
        check(tr is None or tr >= ti, "%s: re-initiation %s s not before the intersection %s s" % (name, tr, ti))
        check(w["opened_length_mm"] + w["slipped_length_mm"] > 0,
              "%s: the fracture it met opened or slipped (opened %.2f mm, slipped %.2f mm)" %
              (name, w["opened_length_mm"], w["slipped_length_mm"]))
        if c in ("straight_cross", "offset_cross"):
            sign = 1 if name == "plus_x" else -1
            past = [q for q in cracks if q[0] >= ti and sign * (q[1] - cx) > abs(x_f) + d]
            check(len(past) >= 3, "%s: %s with %d matrix cracks past the fracture after t_i (>= 3)" % (name, c, len(past)))
    check(met >= 1, "the hydraulic fracture along sigma_H meets a fracture on at least one wing (%d)" % met)

    vtp = open(os.path.join(out, "vtk", "natural_fractures.vtp"), "rb").read()
    m = re.search(rb'NumberOfLines="(\d+)"', vtp)
    n = int(m.group(1)) if m else -1
    check(s.get("natural_fracture_joints", 0) > 0 and n == s.get("natural_fracture_joints"),
          "natural_fractures.vtp has one line per joint (%d, summary %s)" % (n, s.get("natural_fracture_joints")))
    if "--nf-lab" in a:
        classify_only(a[a.index("--nf-lab") + 1], work, out, s)
    if failures:
        print("%d failure(s)" % len(failures))
        return 1
    return 0


def classify_only(nf_lab, work, out, s):
    """5. nf_lab --classify-only on the saved run (its classifier_input.json) gives the run's
    classes with the run's thresholds (echoed in summary.json `classifier`), and other thresholds
    are echoed; a bad threshold flag is exit 2 naming the flag and the range."""
    saved = os.path.join(work, "saved")
    os.makedirs(saved)
    os.symlink(os.path.abspath(out), os.path.join(saved, "test1"))
    check(len(s.get("classifier", {})) == 13, "summary.json echoes the 13 classifier thresholds")
    check(s.get("classifier", {}).get("reach_d") == 1 and s.get("classifier", {}).get("min_cracks") == 3,
          "summary.json classifier has the defaults (reach_d 1, min_cracks 3)")
    same = os.path.join(work, "classify_same")
    p = subprocess.run([nf_lab, "--classify-only", saved, "--test", "1", "--out", same, "--quiet"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(p.returncode == 0, "classify-only exits 0 (got %d): %s" % (p.returncode, p.stderr[-500:]))
    if p.returncode == 0:
        with open(os.path.join(same, "summary.json")) as f:
            c = json.load(f)
        t = c["tests"][0]
        check(t["run_classes_equal"], "re-classified classes equal the run's")
        check(t["wings"] == s["wings"], "re-classified wings entries equal the run's summary.json wings")
        check(c["classifier"] == s["classifier"], "same thresholds echoed")
    other = os.path.join(work, "classify_other")
    p = subprocess.run([nf_lab, "--classify-only", saved, "--test", "1", "--out", other, "--quiet",
                        "--classifier-reach-d", "2", "--classifier-approach-length-d", "16"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(p.returncode == 0, "classify-only with other thresholds exits 0 (got %d)" % p.returncode)
    if p.returncode == 0:
        with open(os.path.join(other, "summary.json")) as f:
            c = json.load(f)
        check(c["classifier"]["reach_d"] == 2 and c["classifier"]["approach_length_d"] == 16,
              "other thresholds echoed (reach_d 2, approach_length_d 16)")
    bad = os.path.join(work, "classify_bad")
    p = subprocess.run([nf_lab, "--classify-only", saved, "--test", "1", "--out", bad, "--classifier-tip-radius-d", "-1"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(p.returncode == 2 and "'--classifier-tip-radius-d' = -1 is outside the allowed range (0, inf)" in p.stderr,
          "a bad threshold is exit 2 naming the flag and range (got %d: %s)" % (p.returncode, p.stderr[-300:]))
    check(not os.path.exists(bad), "nothing written for a bad threshold")


if __name__ == "__main__":
    sys.exit(main())
