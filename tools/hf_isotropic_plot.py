#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Breakdown pressure against isotropic stress (SPEC.md §4, R3b) from hf_isotropic's summary.json:
one marker set per notch direction and the least-squares line of all runs (intercept = the
hydraulic-fracturing tensile strength).

    hf_isotropic_plot.py DIR/summary.json --out DIR/breakdown_vs_stress.png
"""
import argparse
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("summary")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    with open(a.summary) as f:
        s = json.load(f)
    fig, ax = plt.subplots(figsize=(4.5, 3.5), dpi=110)
    notches = sorted({r["notch_deg"] for r in s["runs"]})
    for n, m in zip(notches, "os^v"):
        rs = [r for r in s["runs"] if r["notch_deg"] == n]
        ax.plot([r["stress_MPa"] for r in rs], [r["breakdown_pressure_MPa"] for r in rs], m, label=f"notch {n:g}°")
    fit = s["fit"]
    xs = [r["stress_MPa"] for r in s["runs"]]
    if fit["slope"] is not None and fit["slope"] == fit["slope"]:  # not NaN (JSON null when < 2 runs)
        x0, x1 = min(xs + [0.0]), max(xs)
        ax.plot([x0, x1], [fit["intercept_MPa"] + fit["slope"] * x for x in (x0, x1)], "k-",
                label=f"P_b = {fit['intercept_MPa']:.2f} + {fit['slope']:.2f} σ (R² = {fit['r_squared']:.3f})")
    ax.set_xlabel("isotropic stress σ [MPa]")
    ax.set_ylabel("breakdown pressure [MPa]")
    ax.set_title("mortar, isotropic stress (R3b)", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out)


if __name__ == "__main__":
    main()
