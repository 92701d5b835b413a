#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Runs examples/compose_experiment (the hydraulic-fracture scenario with one policy swapped: a
flat-joint model instead of parallel bonds; a small notched mortar injection) and checks its
summary.json against what holds for any model:

- the model is the swapped one: flat joints are installed between the discs;
- the first three flow steps follow the rigid-hole ramp dP/dt = K_f Q / V_w (MODEL.md §8.5)
  within 10 % (measured 1.061 at seed 1), and the difference is the wellbore's own storage: the
  ratio equals 1 - (dV_w + outflow) / (Q t) of those steps within 1e-3 (dV_w < 0: the
  flat-joint specimen still settles under its confinement and squeezes the hole; the default
  model's ramp is 3-4 % below, tests/scenarios/test_hf_scheme.cpp);
- the wellbore's balance injected + void = storage + outflow and the solver's ledger hold to 1e-6;
- the injection broke the specimen: cracks formed, the breakdown lies above the first-step
  pressure, and the run ended by a stop rule (not a failure).

  check_compose_experiment.py --work DIR EXE
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import example_run  # noqa: E402

run = example_run.start(sys.argv[1:], timeout=1800)
check = run.check
s = run.summary
check(s["flat_joints"] > s["discs"], "%d flat joints on %d discs (want more joints than discs)" % (s["flat_joints"], s["discs"]))
r = s["early_rate_Pa_s"] / s["rigid_hole_rate_Pa_s"]
check(0.9 < r < 1.1, "early dP/dt / (K_f Q / V_w) = %.4f (want in (0.9, 1.1))" % r)
storage = 1 - s["early_wellbore_area_change_fraction"] - s["early_outflow_fraction"]
check(abs(r - storage) < 1e-3, "early ratio %.4f = 1 - (dV_w + outflow) / (Q t) = %.4f (want within 1e-3)" % (r, storage))
check(abs(s["wellbore_balance_relative"]) < 1e-6, "wellbore balance %.3g (want < 1e-6)" % s["wellbore_balance_relative"])
check(abs(s["ledger_imbalance_relative"]) < 1e-6, "ledger imbalance %.3g (want < 1e-6)" % s["ledger_imbalance_relative"])
check(s["cracks"] > 0, "%d cracks (want > 0)" % s["cracks"])
check(s["breakdown_MPa"] > 0.2, "breakdown %.3f MPa (want above the first flow steps' 0.1 MPa each)" % s["breakdown_MPa"])
run.finish()
