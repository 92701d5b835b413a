#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Threshold sensitivity of the interaction classifier on saved R4 runs (docs/validation.md
"Classifier sensitivity"): every threshold halved and doubled, one at a time, each variant
`nf_lab --classify-only SAVED` (no simulation; docs/natural_fractures.md "Re-classifying saved
runs").

  classifier_sensitivity.py --nf-lab build/examples/nf_lab --saved DIR --work WORK [--md FILE]

DIR is an `nf_lab` output (DIR/test<N>/classifier_input.json; the tests present are used).
Prints a markdown table: per variant, the wings (plus_x / minus_x) whose primary class differs from
the defaults, as `test.wing: default -> variant`. min_cracks (3) is varied to 2 and 6 (whole
numbers); pressure_threshold_Pa (0) only sets the pressurised length, which no class reads,
and is left out.
"""
import argparse
import json
import os
import subprocess
import sys

DEFAULTS = {"reach_d": 1.0, "link_d": 2.0, "approach_length_d": 8.0, "reinitiation_band_d": 3.0,
            "continuation_length_d": 3.0, "min_cracks": 3, "offset_threshold_d": 3.0, "tip_radius_d": 3.0,
            "parallel_min_length_d": 4.0, "slip_threshold_d": 0.005, "slip_min_length_d": 3.0,
            "min_line_angle_deg": 20.0}


def flag(key):
    return "--classifier-" + key.replace("_", "-")


def saved_tests(saved):
    """The tests of SAVED that have a classifier_input.json."""
    return [k for k in range(1, 8) if os.path.exists(os.path.join(saved, "test%d" % k, "classifier_input.json"))]


def classify(nf_lab, saved, out, extra, tests):
    cls = {}
    for k in tests:
        o = "%s_test%d" % (out, k)
        p = subprocess.run([nf_lab, "--classify-only", saved, "--test", str(k), "--out", o, "--quiet", "--overwrite"] +
                           extra, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if p.returncode != 0:
            return None, p.stderr.strip().splitlines()[-1] if p.stderr.strip() else "exit %d" % p.returncode
        with open(os.path.join(o, "summary.json")) as f:
            s = json.load(f)
        for t in s["tests"]:
            for w in t["wings"]:
                also = "+".join(w["also"])
                cls[(t["test"], w["wing"])] = w["class"] + ("(" + also + ")" if also else "")
    return cls, None


def short(c):
    return c.split("(")[0]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--nf-lab", required=True)
    ap.add_argument("--saved", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--md")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    tests = saved_tests(a.saved)
    if not tests:
        print("no SAVED/test<N>/classifier_input.json in " + a.saved, file=sys.stderr)
        return 1
    base, err = classify(a.nf_lab, a.saved, os.path.join(a.work, "default"), [], tests)
    if base is None:
        print("default classification failed: " + err, file=sys.stderr)
        return 1
    lines = ["| threshold (default) | value | wings whose primary class changes (test.wing: default → variant) |",
             "|---|---|---|"]
    flips = {}
    for key, d in DEFAULTS.items():
        values = [2, 6] if key == "min_cracks" else [d / 2, d * 2]
        for v in values:
            vs = str(int(v)) if key == "min_cracks" else repr(float(v))
            cls, err = classify(a.nf_lab, a.saved, os.path.join(a.work, "%s_%s" % (key, vs)), [flag(key), vs], tests)
            if cls is None:
                lines.append("| `%s` (%s) | %s | refused: %s |" % (key, d, vs, err))
                continue
            ch = []
            for k in sorted(base):
                if short(cls[k]) != short(base[k]):
                    ch.append("%d.%s: %s → %s" % (k[0], k[1], short(base[k]), short(cls[k])))
                    flips.setdefault(k, []).append("%s=%s" % (key, vs))
            lines.append("| `%s` (%s) | %s | %s |" % (key, d, vs, "; ".join(ch) if ch else "none"))
    lines.append("")
    lines.append("| test.wing | default class | flips under |")
    lines.append("|---|---|---|")
    for k in sorted(base):
        lines.append("| %d.%s | %s | %s |" % (k[0], k[1], base[k], ", ".join(flips.get(k, [])) or "none (robust)"))
    text = "\n".join(lines) + "\n"
    print(text)
    if a.md:
        with open(a.md, "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
