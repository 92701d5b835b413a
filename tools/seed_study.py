#!/usr/bin/env python3
"""Resolution and seed study of the R3 samples (issue 19 item 4): runs hydraulic_fracture for
every sample x variant x seed, one run at a time on one thread (OMP_NUM_THREADS=1), and writes
the table of mean +- sd per cell (docs/validation.md "Seed study").

Variants: `exact` = the default model (exact pressure forces, the material's fitted
micro-parameters where a fitted file exists, docs/hydraulic_fracture.md), `thesis` = the study
preset `--model study` (thesis forces, SPEC §2 micro-parameters, SPEC injection convention).

    python3 tools/seed_study.py --exe build/examples/hydraulic_fracture --out runs/seed_study
    python3 tools/seed_study.py --out runs/seed_study --table-only   # tabulate what has run

A run whose DIR/summary.json exists is not repeated (the study can be stopped and resumed; an
unfinished run's folder is cleared and run again). Runs go cheapest sample first.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

SAMPLES = ["sandstone2.7", "sandstone2.5", "sandstone1.2", "mortar", "sandstone1.1"]
VARIANTS = {"exact": ["--pressure-force", "exact"], "thesis": ["--model", "study"]}


def run_dir(out, sample, variant, resolution, seed):
    return os.path.join(out, f"{sample}_{variant}_{resolution}_s{seed}")


def mean_sd(v):
    v = [x for x in v if x is not None and not (isinstance(x, float) and math.isnan(x))]
    if not v:
        return None, None, 0
    m = sum(v) / len(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else float("nan")
    return m, sd, len(v)


def fmt(v, digits=2):
    m, sd, n = mean_sd(v)
    if n == 0:
        return "—"
    if n == 1 or math.isnan(sd):
        return f"{m:.{digits}f}"
    return f"{m:.{digits}f} ± {sd:.{digits}f}"


def table(out, samples, variants, resolution, seeds):
    rows = ["| sample | variant (micro-parameters) | runs | initiation [MPa] | first wellbore break [MPa] | "
            "breakdown [MPa] | P_b / H–W specimen | T specimen [MPa] | wall time per run, 1 thread [s] |",
            "|---|---|---|---|---|---|---|---|---|"]
    for s in samples:
        for v in variants:
            js, walls = [], []
            for seed in seeds:
                f = os.path.join(run_dir(out, s, v, resolution, seed), "summary.json")
                if os.path.exists(f):
                    with open(f) as fh:
                        js.append(json.load(fh))
                    w = os.path.join(run_dir(out, s, v, resolution, seed), "wall_time_outer_s.txt")
                    walls.append(float(open(w).read()) if os.path.exists(w) else js[-1].get("wall_time_s"))
            if not js:
                rows.append(f"| {s} | {v} | 0 of {len(seeds)} | — | — | — | — | — | — |")
                continue
            choice = js[0].get("micro_parameters_choice", "?")
            src = "fitted" if choice == "fitted" else "SPEC §2"
            def g(k):
                return [j.get(k) for j in js]
            seeds_done = ", ".join(str(int(j.get("seed"))) for j in js)
            wmin, wmax = min(walls), max(walls)
            rows.append(f"| {s} | {v} ({src}) | {len(js)} (seeds {seeds_done}) | {fmt(g('initiation_pressure_MPa'))} | "
                        f"{fmt(g('first_wellbore_break_pressure_MPa'))} | {fmt(g('breakdown_pressure_MPa'))} | "
                        f"{fmt(g('breakdown_over_hubbert_willis_specimen'))} | {fmt(g('specimen_tensile_strength_MPa'))} | "
                        f"{sum(walls) / len(walls):.0f} ({wmin:.0f}–{wmax:.0f}) |")
    return "\n".join(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default="build/examples/hydraulic_fracture")
    ap.add_argument("--out", required=True)
    ap.add_argument("--samples", nargs="+", default=SAMPLES, choices=SAMPLES)
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3])
    ap.add_argument("--resolution", default="coarse", choices=["coarse", "spec"])
    ap.add_argument("--table-only", action="store_true", help="only tabulate the runs that exist")
    a = ap.parse_args()
    if not a.table_only:
        os.makedirs(a.out, exist_ok=True)
        env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")
        for s in a.samples:
            for seed in a.seeds:
                for v in a.variants:
                    d = run_dir(a.out, s, v, a.resolution, seed)
                    if os.path.exists(os.path.join(d, "summary.json")):
                        continue
                    cmd = [a.exe, "--sample", s, "--resolution", a.resolution, "--seed", str(seed), "--quiet",
                           "--vtk-every", "0", "--overwrite", "--out", d] + VARIANTS[v]
                    t0 = time.monotonic()
                    r = subprocess.run(cmd, env=env, capture_output=True, text=True)
                    wall = time.monotonic() - t0
                    print(f"{s} {v} seed {seed}: exit {r.returncode}, {wall:.0f} s", flush=True)
                    if r.returncode != 0:
                        print(r.stderr[-600:], file=sys.stderr)
                        continue
                    with open(os.path.join(d, "wall_time_outer_s.txt"), "w") as fh:
                        fh.write(f"{wall:.1f}\n")
    print(table(a.out, a.samples, a.variants, a.resolution, a.seeds))


if __name__ == "__main__":
    main()
