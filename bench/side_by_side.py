#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Speed ratios of two builds measured side by side: the builds run alternately (old, new,
old, new, ...) with one thread each, so the load of a shared machine falls on both alike.

  bench/side_by_side.py bench OLD_BENCH NEW_BENCH [--reps 5] [--filter REGEX] [--min-time 0.3]
      Google-benchmark binaries: per benchmark the median CPU time of each build and old / new.
  bench/side_by_side.py run OLD_EXE NEW_EXE [--reps 3] -- ARGS...
      Any program (e.g. examples/hydraulic_fracture): the median user CPU time of `EXE ARGS`
      and old / new. An argument {out} is replaced by a fresh output folder per run
      (/tmp/side_by_side/<old|new>_<k>), whose summary.json, when written, is kept.
"""
import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys

ENV = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")


def bench_once(binary, flt, min_time):
    out = subprocess.run([binary, f"--benchmark_filter={flt}", f"--benchmark_min_time={min_time}",
                          "--benchmark_format=json"], env=ENV, check=True, capture_output=True, text=True).stdout
    res = {}
    for b in json.loads(out)["benchmarks"]:
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
        res[b["name"]] = b["cpu_time"] * scale
    return res


def run_once(exe, args, out):
    if out:
        shutil.rmtree(out, ignore_errors=True)
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
    subprocess.run([exe] + [out if a == "{out}" else a for a in args], env=ENV, check=True,
                   stdout=subprocess.DEVNULL)
    return resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime - before


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=["bench", "run"])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--reps", type=int, default=0)
    ap.add_argument("--filter", default=".")
    ap.add_argument("--min-time", default="0.3")
    argv = sys.argv[1:]
    cut = argv.index("--") if "--" in argv else len(argv)
    a = ap.parse_args(argv[:cut])
    a.args = argv[cut + 1:]
    reps = a.reps or (5 if a.mode == "bench" else 3)
    if a.mode == "bench":
        runs = {"old": [], "new": []}
        for _ in range(reps):
            for k in ("old", "new"):
                runs[k].append(bench_once(getattr(a, k), a.filter, a.min_time))
        names = [n for n in runs["old"][0] if all(n in r for r in runs["new"])]
        print(f"median CPU time of {reps} alternating runs [ms], one thread")
        print(f"{'benchmark':52s} {'old':>9s} {'new':>9s} {'old/new':>8s}")
        for n in names:
            o = statistics.median(r[n] for r in runs["old"])
            w = statistics.median(r[n] for r in runs["new"])
            print(f"{n:52s} {o:9.3f} {w:9.3f} {o / w:8.2f}")
        return 0
    args = a.args
    times = {"old": [], "new": []}
    for k in range(reps):
        for which in ("old", "new"):
            out = f"/tmp/side_by_side/{which}_{k}" if "{out}" in args else ""
            times[which].append(run_once(getattr(a, which), args, out))
            print(f"{which} {k}: {times[which][-1]:.2f} s user", file=sys.stderr)
    o, w = statistics.median(times["old"]), statistics.median(times["new"])
    print("user CPU [s] old: " + ", ".join(f"{t:.2f}" for t in times["old"]) +
          "; new: " + ", ".join(f"{t:.2f}" for t in times["new"]))
    print(f"median old {o:.2f} s, new {w:.2f} s, old / new {o / w:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
