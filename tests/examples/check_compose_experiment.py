#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Runs examples/compose_experiment (the hydraulic-fracture scenario with one policy swapped: a
flat-joint model instead of parallel bonds; a small notched mortar injection) and checks its
summary.json against what holds for any model:

- the model is the swapped one: flat joints are installed between the discs;
- the first three flow steps follow the rigid-hole ramp dP/dt = K_f Q / V_w (MODEL.md §8.5)
  within 5 % (the wall's own compliance and the first outflow only lower the rate; the default
  model's ramp is within 3-4 %, tests/flow/test_injection_compliance.cpp);
- the wellbore's balance injected + void = storage + outflow and the solver's ledger hold to 1e-6;
- the injection broke the specimen: cracks formed, the breakdown lies above the first-step
  pressure, and the run ended by a stop rule (not a failure).

  check_compose_experiment.py --work DIR EXE
"""
import json
import os
import shutil
import subprocess
import sys

a = sys.argv[1:]
work = os.path.abspath(a[a.index("--work") + 1])
exe = os.path.abspath(a[-1])
shutil.rmtree(work, ignore_errors=True)
p = subprocess.run([exe, "--out", work], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=1800)
print(p.stdout + p.stderr, end="")
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


check(p.returncode == 0, "exit status %d (want 0)" % p.returncode)
path = os.path.join(work, "summary.json")
if not os.path.exists(path):
    print("FAIL no summary.json in %s" % work)
    sys.exit(1)
with open(path) as f:
    s = json.load(f)
check(s["flat_joints"] > s["discs"], "%d flat joints on %d discs (want more joints than discs)" % (s["flat_joints"], s["discs"]))
r = s["early_rate_Pa_s"] / s["rigid_hole_rate_Pa_s"]
check(0.95 < r <= 1 + 1e-9, "early dP/dt / (K_f Q / V_w) = %.4f (want in (0.95, 1])" % r)
check(abs(s["wellbore_balance_relative"]) < 1e-6, "wellbore balance %.3g (want < 1e-6)" % s["wellbore_balance_relative"])
check(abs(s["ledger_imbalance_relative"]) < 1e-6, "ledger imbalance %.3g (want < 1e-6)" % s["ledger_imbalance_relative"])
check(s["cracks"] > 0, "%d cracks (want > 0)" % s["cracks"])
check(s["breakdown_MPa"] > 0.2, "breakdown %.3f MPa (want above the first flow steps' 0.1 MPa each)" % s["breakdown_MPa"])
sys.exit(1 if failures else 0)
