#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""P_D profiles of the SPEC §3 flow validation (examples flow_linear, flow_radial), in the style of
the thesis figures: simulated domain pressures as dots, the analytical solution as a line, one
colour per requested time.

    python3 tools/flow_profiles.py out/flow_linear/summary.json --x x_D --out profiles.png

Reads summary.json ("profiles": [{"t_s", "t_D", "rms_error", "csv"}, ...]) and each profile CSV
(columns <x>, P_D_simulated, P_D_analytical) from the summary's directory. Headless (Agg).
Exit code 2 with a message on a malformed input.
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 100
SIZE_IN = (8.0, 6.0)
FIGURE_SIZE = (int(SIZE_IN[0] * DPI), int(SIZE_IN[1] * DPI))


def read_profile(path, xname):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r]
    header = [h.strip() for h in rows[0]]
    for need in (xname, "P_D_simulated", "P_D_analytical"):
        if need not in header:
            raise ValueError(f"{path}: missing column '{need}' (columns: {', '.join(header)})")
    ix, isim, iana = header.index(xname), header.index("P_D_simulated"), header.index("P_D_analytical")
    pts = [(float(r[ix]), float(r[isim]), float(r[iana])) for r in rows[1:]]
    return pts


def plot(summary_path, out, xname="x_D", log_x=False):
    with open(summary_path) as f:
        summary = json.load(f)
    if "profiles" not in summary:
        raise ValueError(f"{summary_path}: no 'profiles' array")
    base = os.path.dirname(os.path.abspath(summary_path))
    fig, ax = plt.subplots(figsize=SIZE_IN, dpi=DPI)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, prof in enumerate(summary["profiles"]):
        pts = read_profile(os.path.join(base, prof["csv"]), xname)
        c = colors[k % len(colors)]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", ms=2.5, color=c, alpha=0.6, mec="none")
        line = sorted({(p[0], p[2]) for p in pts})
        ax.plot([p[0] for p in line], [p[1] for p in line], "-", lw=1.4, color=c,
                label=f"t = {prof['t_s']:g} s, $t_D$ = {prof['t_D']:.4g}, RMS {prof['rms_error']:.3f}")
    ax.set_xlabel("$x_D$" if xname == "x_D" else "$R_D$")
    ax.set_ylabel("$P_D$")
    if log_x:
        ax.set_xscale("log")
    title = summary.get("example", "flow")
    k_md = summary.get("permeability_md")
    if k_md is not None:
        title += f" ({summary.get('scheme', '')}): k = {k_md:.4g} md"
    ax.set_title(title + " - dots: simulation, lines: analytical")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("summary")
    ap.add_argument("--x", default="x_D", choices=["x_D", "R_D"])
    ap.add_argument("--log-x", action="store_true")
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    try:
        plot(a.summary, a.out, a.x, a.log_x)
    except (OSError, ValueError, KeyError, json.JSONDecodeError) as e:
        print(f"flow_profiles: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
