#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Runs examples/compose_model (a model composed from policies: viscous damping, fixed step; a
constant-rate injection into the central pore of a sealed bonded lattice) and checks its
summary.json against storage alone (MODEL.md §8.4 eq. 4-5, no outflow):

- fluid mass balance from the pressures and the pore geometry, independent of the solver's
  ledger: Q t = sum_d V_d P_d / K_f + (V(t) - V(0)), within 5e-4 of Q t (the linearised storage
  of eq. 4-5 that the solver books differs from this by the order of (P / K_f)(dV / (Q t)),
  about 1e-4 here; measured 8.7e-5);
- the volume-weighted mean pore pressure rises at the storage-only rate K_f Q / V(0): the
  measured rate within 1 % (measured 0.9944: the pores dilate by 1.1e-4 of V, which takes 0.56 %
  of the injected volume; dilation can only lower the rate: measured <= storage-only x (1 + 1e-9));
- mean and wellbore pressures rise at every flow step, no bond breaks (before breakdown);
- the solver's own ledger balances to 1e-9.

  check_compose_model.py --work DIR EXE
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import example_run  # noqa: E402

run = example_run.start(sys.argv[1:], timeout=300)
check = run.check
s = run.summary
q_t = s["rate_m2_s"] * s["time_s"]
check(abs(s["injected_m3"] - q_t) <= 1e-12 * q_t, "injected %.6g m^3 = Q t %.6g m^3" % (s["injected_m3"], q_t))
check(abs(s["mass_balance_relative_error"]) < 5e-4,
      "mass balance from pressures and geometry: relative error %.3g (want < 5e-4)" % s["mass_balance_relative_error"])
r = s["rate_ratio"]
check(0.99 < r <= 1 + 1e-9, "mean-pressure rate / (K_f Q / V) = %.6f (want in (0.99, 1])" % r)
check(abs(s["pore_dilation_fraction"]) < 1e-3, "pore dilation %.3g of V (want < 1e-3)" % s["pore_dilation_fraction"])
check(s["pressure_rise_monotone"], "mean and wellbore pressures rise at every flow step")
check(s["wellbore_pressure_MPa"] > s["mean_pressure_MPa"] > 0,
      "wellbore %.4f MPa > mean %.4f MPa > 0" % (s["wellbore_pressure_MPa"], s["mean_pressure_MPa"]))
check(s["bonds_broken"] == 0, "no bond broke (%d)" % s["bonds_broken"])
check(abs(s["ledger_imbalance_relative"]) < 1e-9, "ledger imbalance %.3g (want < 1e-9)" % s["ledger_imbalance_relative"])
run.finish()
