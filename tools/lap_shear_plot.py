#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Lap-shear force-displacement curve (docs/lap_shear.md) from lap_shear's CSV: shear stress
F / A against grip separation, the interface (joint) force as a dashed line, the peak tau and
the filling's target tau_0 from summary.json.

    lap_shear_plot.py DIR/force_displacement.csv --summary DIR/summary.json --out DIR/force_displacement.png
"""
import argparse
import csv
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("--summary")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    c = read_csv(a.csv)
    fig, ax = plt.subplots(figsize=(6.0, 4.5), dpi=100)
    d_um = [1e3 * d for d in c["displacement_mm"]]
    ax.plot(d_um, c["shear_stress_MPa"], "-", label="grips: F / A")
    force = c["force_kN"]
    scale = [s / f if f else 0.0 for s, f in zip(c["shear_stress_MPa"], force)]
    k = max(range(len(force)), key=lambda i: abs(force[i]))
    ratio = scale[k] if force[k] else 0.0
    ax.plot(d_um, [ratio * f for f in c["interface_force_kN"]], "--", label="joints: interface force / A")
    title = "lap shear"
    if a.summary:
        with open(a.summary) as f:
            s = json.load(f)
        ax.axhline(s["target_MPa"], color="k", lw=0.8, ls=":", label=f"target τ0 = {s['target_MPa']:g} MPa")
        title = (f"{s['filling']}: τ = {s['shear_strength_MPa']:.3f} MPa "
                 f"({100 * s['relative_error']:+.1f} %), sj_coh = {s['joint']['sj_coh'] / 1e6:.3f} MPa")
    ax.set_xlabel("grip separation (µm)")
    ax.set_ylabel("shear stress F / A (MPa)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out)
    print(f"lap_shear_plot: wrote {a.out}")


if __name__ == "__main__":
    main()
