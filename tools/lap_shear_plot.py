#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Lap-shear force-displacement curves (docs/lap_shear.md) from lap_shear's CSVs, one per seed:
shear stress F / A against grip separation, the force across the interface as a dashed line,
the filling's target tau_0 and the mean tau from summary.json.

    lap_shear_plot.py DIR/curves/*.csv --labels ... --summary DIR/summary.json --out DIR/force_displacement.png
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
    ap.add_argument("csv", nargs="+", help="force_displacement CSV per seed")
    ap.add_argument("--labels", nargs="*")
    ap.add_argument("--summary")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    fig, ax = plt.subplots(figsize=(6.0, 4.5), dpi=100)
    for i, path in enumerate(a.csv):
        c = read_csv(path)
        lab = a.labels[i] if a.labels and i < len(a.labels) else path
        d_um = [1e3 * d for d in c["displacement_mm"]]
        line, = ax.plot(d_um, c["shear_stress_MPa"], "-", lw=1.2, label=lab)
        # the joints' share: interface force over the same area (F / A per kN of F)
        per_kn = [s / f for s, f in zip(c["shear_stress_MPa"], c["force_kN"]) if f > 0]
        if per_kn:
            ax.plot(d_um, [per_kn[-1] * f for f in c["interface_force_kN"]], "--", lw=0.8, color=line.get_color())
    title = "lap shear (solid: grips F / A, dashed: across the interface)"
    if a.summary:
        with open(a.summary) as f:
            s = json.load(f)
        ax.axhline(s["target_MPa"], color="k", lw=0.8, ls=":", label=f"target τ0 = {s['target_MPa']:g} MPa")
        title = (f"{s['filling']}: mean τ = {s['shear_strength_MPa']:.3f} MPa "
                 f"({100 * s['relative_error']:+.1f} %), sj_coh = {s['joint']['sj_coh'] / 1e6:.3f} MPa\n"
                 "solid: grips F / A, dashed: force across the interface / A")
    ax.set_xlabel("grip separation (µm)")
    ax.set_ylabel("shear stress F / A (MPa)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.out)
    print(f"lap_shear_plot: wrote {a.out}")


if __name__ == "__main__":
    main()
