#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The sweep survives SIGKILL and recomputes nothing finished (issue 21 items 2, 3; docs/sweep.md).

  sweep_resume.py --sweep SWEEP --exe HYDRAULIC_FRACTURE --sbatch tools/sweep.sbatch --work DIR
                  --table T --base B [--every N] [--parallel PATH] -- HF OPTIONS

1. A: `sweep run --all -j 1` uninterrupted, then `collect`: results.csv has a row per run with
   both wings' classes, results.json two wings per run; with matplotlib, the figures exist,
   grid.png is 3 panels in a row, class_counts.csv counts the 6 wings over the 3 values of b.
2. B: the same sweep, SIGKILLed (the sweep process) once run 1 is done and run 2 has written
   a checkpoint; no hydraulic_fracture of B outlives it (PR_SET_PDEATHSIG); `status` then says
   1 finished, run 2 interrupted; `collect` on this partial sweep exits 0 with run 1's entry equal
   to A's, runs 2 and 3 interrupted / pending with their inputs and null outputs (CSV and JSON),
   and (with matplotlib) a 3-panel grid and class counts of run 1's 2 wings; `run --all` again resumes: run 1 is not recomputed (its
   manifest and summary.json are byte-identical, one attempt), run 2 continues from its own
   checkpoint (a second attempt with --restart), run 3 runs once. B's results.json equals A's
   (but the wall times and attempt counts), and every output file of every run equals A's
   (tests/restart/kill_and_restart.py compare_dirs: CSV byte for byte, JSON by value without
   wall_time*).
3. C: tools/sweep.sbatch run as a Slurm array task would run it (SLURM_ARRAY_TASK_ID=3; no
   --index) runs index 3 only, its manifest records the task, and its outputs equal A's run 3;
   a SLURM_ARRAY_TASK_ID that is not a whole number is refused (exit 2).
4. Two processes on one index: while one `sweep run --index 1` of folder D runs, a second is
   refused (exit 4, naming the run's lock and "another process") and the first ends with 0;
   `run --index 1` again afterwards says it finished before and recomputes nothing.
4b. `run --all` on D while another process holds run 2's lock (this script, flock(2)): `status`
   shows run 2 running, run 2 is skipped and reported, run 3 runs, exit 4; once the lock is
   free, `run --all` runs run 2 only, and its outputs equal A's.
5. (--parallel PATH) docs/sweep.md's GNU parallel command over `run --index {}` (-j 2): every
   run's outputs equal A's; the same command again recomputes nothing.
Exit status 0 when all holds.
"""
import argparse
import csv
import fcntl
import json
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "restart"))
import kill_and_restart as kr  # noqa: E402

check = kr.check


def sweep(o, *args, env=None, wait=True):
    cmd = [o.sweep] + list(args)
    print("+ " + " ".join(cmd), flush=True)
    e = dict(os.environ)
    e.pop("SLURM_ARRAY_TASK_ID", None)
    e["HFDEM_PYTHON"] = "/bin/false"  # no pictures: the comparison skips them, and they cost seconds
    e.update(env or {})
    if not wait:
        return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=e)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=e)
    if p.returncode != 0:
        print(p.stdout + p.stderr, flush=True)
    return p


def run_args(o, out):
    return ["run", "--table", o.table, "--base", o.base, "--out", out, "--hydraulic-fracture", o.exe,
            "--checkpoint-every", o.every, "--quiet"]


def read(path):
    with open(path, "rb") as f:
        return f.read()


def results(path):
    with open(path) as f:
        r = json.load(f)
    for run in r["runs"]:
        for k in ("wall_time_s", "attempts"):
            run.pop(k, None)
    r["sweep"].pop("folder", None)
    return r


def children_of(pid):
    """Processes whose parent is pid (Linux /proc)."""
    kids = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open("/proc/%s/stat" % d) as f:
                    if int(f.read().rsplit(")", 1)[1].split()[1]) == pid:
                        kids.append(int(d))
            except (OSError, IndexError, ValueError):
                pass
    return kids


def alive(pid):
    try:
        with open("/proc/%d/stat" % pid) as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def partial_collect(o, B, ra):
    """`collect` on the killed sweep B (run 1 done, run 2 interrupted, run 3 pending): it reports
    what finished and marks the rest, so a sweep stopped part way can be read."""
    e = {k: v for k, v in os.environ.items() if k != "HFDEM_PYTHON"}  # the figures too, with matplotlib
    p = subprocess.run([o.sweep, "collect", "--out", B], env=e, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(p.returncode == 0 and "3 runs (1 done, 0 failed)" in p.stdout,
          "collect on the killed sweep: exit %d, %s" % (p.returncode, (p.stdout + p.stderr).strip()[-300:]))
    with open(os.path.join(B, "results.json")) as f:
        rj = json.load(f)
    sw = {k: rj["sweep"][k] for k in ("runs", "done", "failed", "running", "interrupted", "pending")}
    check(sw == {"runs": 3, "done": 1, "failed": 0, "running": 0, "interrupted": 1, "pending": 1},
          "partial results.json counts 1 done, 1 interrupted, 1 pending: %s" % sw)
    runs = {r["index"]: r for r in rj["runs"]}
    check([runs[i]["state"] for i in (1, 2, 3)] == ["done", "interrupted", "pending"], "partial: the runs' states")
    r1 = dict(runs[1])
    for k in ("wall_time_s", "attempts"):
        r1.pop(k, None)
    check(r1 == ra["runs"][0], "partial: run 1's entry equals the uninterrupted sweep's")
    check(all(runs[i]["wings"] == [] and runs[i]["breakdown_pressure_MPa"] is None and runs[i]["b_cm"] is not None
              for i in (2, 3)), "partial: runs 2 and 3 keep their inputs, no wings, null outputs")
    with open(os.path.join(B, "results.csv")) as f:
        rows = list(csv.DictReader(f))
    check(len(rows) == 3 and rows[0]["wing1_class"] and rows[0]["breakdown_pressure_MPa"] and
          [r["state"] for r in rows] == ["done", "interrupted", "pending"] and
          all(r["wing1_class"] == "" and r["breakdown_pressure_MPa"] == "" for r in rows[1:]),
          "partial results.csv: 3 rows, outputs of run 1 only")
    if "figures skipped" not in p.stderr:
        fig = os.path.join(B, "figures")
        with open(os.path.join(fig, "grid.png"), "rb") as f:
            head = f.read(24)
        check(struct.unpack(">II", head[16:24]) == (960, 340), "partial grid.png: still 3 panels (two of them the runs' states)")
        with open(os.path.join(fig, "class_counts.csv")) as f:
            cc = [r for r in csv.DictReader(f) if r["parameter"] == "b_cm"]
        check(sum(int(r["wings"]) for r in cc) == 2 and {r["value"] for r in cc} == {"1.8"},
              "partial class_counts.csv: the 2 wings of the done run only")


def main():
    ap = argparse.ArgumentParser()
    for k in ("sweep", "exe", "work", "table", "base", "sbatch"):
        ap.add_argument("--" + k, required=True)
    ap.add_argument("--parallel", help="GNU parallel: also run the documented `parallel --joblog --resume` form")
    ap.add_argument("--every", default="20")
    ap.add_argument("--git-info", help="the build's generated hfdem_git_info.hpp: the manifest's git_commit must be its commit")
    ap.add_argument("hf", nargs=argparse.REMAINDER)
    o = ap.parse_args()
    hf = [x for x in o.hf if x != "--"]
    shutil.rmtree(o.work, ignore_errors=True)
    os.makedirs(o.work)
    A, B, C, D, E = (os.path.join(o.work, x) for x in "ABCDE")

    # 1. the uninterrupted sweep
    p = sweep(o, *run_args(o, A), "--all", "-j", "1", "--", *hf)
    check(p.returncode == 0, "uninterrupted sweep A ends with status 0 (%d)" % p.returncode)
    p = sweep(o, "collect", "--out", A, "--no-figures")
    check(p.returncode == 0, "collect A")
    ra = results(os.path.join(A, "results.json"))
    check(all(r["state"] == "done" for r in ra["runs"]) and len(ra["runs"]) == 3, "A: 3 runs done")
    with open(os.path.join(A, "results.csv")) as f:
        rows = list(csv.DictReader(f))
    check(len(rows) == 3 and [r["b_cm"] for r in rows] == ["1.8", "2.2", "2.6"] and
          all(r["wing1_class"] and r["wing2_class"] and r["breakdown_pressure_MPa"] for r in rows),
          "results.csv: one row per run with b_cm, both wings' classes and the breakdown pressure")
    with open(os.path.join(A, "results.json")) as f:
        wings = [w["class"] for r in json.load(f)["runs"] for w in r["wings"]]
    check(len(wings) == 6, "results.json: two wings per run (%s)" % wings)
    # the figures, when the interpreter the sweep was built with has matplotlib
    e = {k: v for k, v in os.environ.items() if k != "HFDEM_PYTHON"}
    p = subprocess.run([o.sweep, "collect", "--out", A], env=e, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if "figures skipped" not in p.stderr:
        fig = os.path.join(A, "figures")
        check(p.returncode == 0 and all(os.path.exists(os.path.join(fig, n))
                                        for n in ("grid.png", "classes.png", "rebound.png", "class_counts.csv")),
              "collect writes grid.png, classes.png, rebound.png, class_counts.csv (exit %d)" % p.returncode)
        with open(os.path.join(fig, "grid.png"), "rb") as f:
            head = f.read(24)
        check(struct.unpack(">II", head[16:24]) == (960, 340), "grid.png: 3 panels of 320 x 340 px in one row")
        with open(os.path.join(fig, "class_counts.csv")) as f:
            cc = [r for r in csv.DictReader(f) if r["parameter"] == "b_cm"]
        check(sum(int(r["wings"]) for r in cc) == 6 and sorted({r["value"] for r in cc}) == ["1.8", "2.2", "2.6"],
              "class_counts.csv: the 6 wings counted over the 3 values of b")

    # 2. killed once run 1 is done and run 2 has a checkpoint, then resumed
    proc = sweep(o, *run_args(o, B), "--all", "-j", "1", "--", *hf, wait=False)
    done1 = os.path.join(B, "runs", "0001", "done")
    ck2 = os.path.join(B, "runs", "0002", "out", "checkpoint.hfdem")
    t0 = time.monotonic()
    while not (os.path.exists(done1) and os.path.exists(ck2)) and proc.poll() is None and time.monotonic() - t0 < 300:
        time.sleep(0.01)
    kids = children_of(proc.pid)
    killed = proc.poll() is None
    if killed:
        proc.send_signal(signal.SIGKILL)
    proc.wait()
    check(killed and proc.returncode == -signal.SIGKILL, "sweep B killed by SIGKILL while run 2 ran (status %s)" % proc.returncode)
    time.sleep(0.3)
    check(kids and not any(alive(k) for k in kids), "no hydraulic_fracture of B outlives the sweep (%s)" % kids)
    check(not os.path.exists(os.path.join(B, "runs", "0002", "done")), "run 2 unfinished at the kill")
    st = sweep(o, "status", "--out", B)
    check(st.returncode == 0 and "1/3 finished" in st.stdout and "0002 interrupted" in st.stdout,
          "status after the kill: 1/3 finished, run 2 interrupted: %s" % st.stdout.strip().replace("\n", " | "))
    m1 = read(os.path.join(B, "runs", "0001", "manifest.json"))
    s1 = read(os.path.join(B, "runs", "0001", "out", "summary.json"))
    partial_collect(o, B, ra)
    p = sweep(o, *run_args(o, B), "--all", "-j", "1", "--", *hf)
    check(p.returncode == 0, "resumed sweep B ends with status 0 (%d)" % p.returncode)
    check(read(os.path.join(B, "runs", "0001", "manifest.json")) == m1 and
          read(os.path.join(B, "runs", "0001", "out", "summary.json")) == s1,
          "run 1 (finished before the kill) not recomputed: manifest and summary.json unchanged")
    with open(os.path.join(B, "runs", "0001", "manifest.json")) as f:
        check(len(json.load(f)["attempts"]) == 1, "run 1: one attempt")
    with open(os.path.join(B, "runs", "0002", "manifest.json")) as f:
        att = json.load(f)["attempts"]
    check(len(att) == 2 and att[0]["end_utc"] is None and att[0].get("end_unrecorded") and att[1]["restart_from_checkpoint"] and
          "--restart" in att[1]["command"] and att[1]["exit_status"] == 0,
          "run 2: killed attempt, then continued from its checkpoint (%s)" %
          [(a.get("end_utc"), a.get("exit_status"), a.get("restart_from_checkpoint")) for a in att])
    with open(os.path.join(B, "runs", "0003", "manifest.json")) as f:
        check(len(json.load(f)["attempts"]) == 1, "run 3: one attempt")
    p = sweep(o, "collect", "--out", B, "--no-figures")
    rb = results(os.path.join(B, "results.json"))
    check(ra == rb, "results.json of the killed and resumed sweep equals the uninterrupted one's")
    for k in ("0001", "0002", "0003"):
        kr.compare_dirs(os.path.join(A, "runs", k, "out"), os.path.join(B, "runs", k, "out"))
    t_before = os.path.getmtime(os.path.join(B, "runs", "0003", "done"))
    p = sweep(o, *run_args(o, B), "--all", "-j", "2", "--", *hf)
    check(p.returncode == 0 and os.path.getmtime(os.path.join(B, "runs", "0003", "done")) == t_before,
          "a third `run --all` on the finished sweep recomputes nothing")

    # 3. the Slurm array variable selects the run: tools/sweep.sbatch as a Slurm task would run it
    e = dict(os.environ, SLURM_ARRAY_TASK_ID="3", SLURM_ARRAY_JOB_ID="4242", HFDEM_SWEEP=o.sweep, HFDEM_PYTHON="/bin/false")
    cmd = ["bash", o.sbatch, o.table, o.base, C] + run_args(o, C)[7:] + ["--"] + hf
    print("+ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=e)
    runs = sorted(os.listdir(os.path.join(C, "runs"))) if os.path.isdir(os.path.join(C, "runs")) else []
    check(p.returncode == 0 and runs == ["0003"], "tools/sweep.sbatch with SLURM_ARRAY_TASK_ID=3: run 3 only (%s, status %d)" %
          (runs, p.returncode))
    with open(os.path.join(C, "runs", "0003", "manifest.json")) as f:
        m = json.load(f)
    check(m["attempts"][0]["slurm"] == {"SLURM_ARRAY_JOB_ID": "4242", "SLURM_ARRAY_TASK_ID": "3"},
          "the manifest records the array task: %s" % m["attempts"][0]["slurm"])
    for k in ("scenario", "seed", "git_commit", "library_version", "compiler", "host", "start_utc", "end_utc", "exit_status"):
        check(k in m, "manifest has '%s'" % k)
    if o.git_info:  # the commit embedded at build time (cmake/hfdem_git_info.cmake), not asked of git at run time
        with open(o.git_info) as f:
            got = re.search(r'HFDEM_GIT_COMMIT "([0-9a-f]{40})"', f.read())
        want = got.group(1) if got else None
        check(m["git_commit"] == want, "manifest git_commit %s is the build's %s" % (m["git_commit"], want))
    kr.compare_dirs(os.path.join(A, "runs", "0003", "out"), os.path.join(C, "runs", "0003", "out"))
    p = sweep(o, *run_args(o, C), "--", *hf, env={"SLURM_ARRAY_TASK_ID": "x7"})
    check(p.returncode == 2 and "SLURM_ARRAY_TASK_ID" in p.stderr, "SLURM_ARRAY_TASK_ID=x7 refused (exit %d)" % p.returncode)

    # 4. two processes, one index
    first = sweep(o, *run_args(o, D), "--index", "1", "--", *hf, wait=False)
    lock = os.path.join(D, "runs", "0001", ".hfdem.lock")
    t0 = time.monotonic()
    while not os.path.exists(os.path.join(D, "runs", "0001", "log.txt")) and first.poll() is None and time.monotonic() - t0 < 60:
        time.sleep(0.01)
    second = sweep(o, *run_args(o, D), "--index", "1", "--", *hf)
    running = first.poll() is None
    out, err = first.communicate()
    check(running and second.returncode == 4 and ".hfdem.lock" in second.stderr and "another process" in second.stderr,
          "a second process on index 1 is refused while the first runs (exit %d): %s" %
          (second.returncode, " ".join(second.stderr.split())[-200:]))
    check(first.returncode == 0, "the first process ends with 0 (%d)" % first.returncode)
    check(not os.path.exists(lock), "no lock file left")
    again = sweep(o, *run_args(o, D), "--index", "1", "--", *hf)
    check(again.returncode == 0 and "finished before" in again.stdout, "run --index 1 again: finished before, nothing recomputed")

    # 4b. `run --all` beside another holder of a run's lock (here this script, with flock(2) on the
    # run's lock file as a sweep process holds it): that run is skipped, the others run, exit 4;
    # once the lock is free, `run --all` runs the skipped one only
    os.makedirs(os.path.join(D, "runs", "0002"), exist_ok=True)
    lock2 = os.path.join(D, "runs", "0002", ".hfdem.lock")
    fd = os.open(lock2, os.O_RDWR | os.O_CREAT, 0o644)
    fcntl.flock(fd, fcntl.LOCK_EX)
    st = sweep(o, "status", "--out", D)
    check(st.returncode == 0 and "0002 running" in st.stdout, "status: the held run 2 is running: %s" % st.stdout.strip().replace("\n", " | "))
    loud = [a for a in run_args(o, D) if a != "--quiet"]
    held = sweep(o, *loud, "--all", "-j", "1", "--", *hf)
    fcntl.flock(fd, fcntl.LOCK_UN)
    os.close(fd)
    os.unlink(lock2)
    check(held.returncode == 4 and "run 0002 is being run by another process; skipped" in held.stderr,
          "run --all with run 2 held elsewhere: run 2 skipped, exit 4 (%d)" % held.returncode)
    check(os.path.exists(os.path.join(D, "runs", "0003", "done")) and not os.path.exists(os.path.join(D, "runs", "0002", "done")) and
          not os.path.exists(os.path.join(D, "runs", "0002", "manifest.json")),
          "run 3 done beside the held run 2, which was not started")
    stamp = [os.path.getmtime(os.path.join(D, "runs", k, "done")) for k in ("0001", "0003")]
    p = sweep(o, *run_args(o, D), "--all", "-j", "1", "--", *hf)
    check(p.returncode == 0 and os.path.exists(os.path.join(D, "runs", "0002", "done")) and
          stamp == [os.path.getmtime(os.path.join(D, "runs", k, "done")) for k in ("0001", "0003")],
          "run --all once the lock is free: run 2 run, runs 1 and 3 not recomputed (exit %d)" % p.returncode)
    kr.compare_dirs(os.path.join(A, "runs", "0002", "out"), os.path.join(D, "runs", "0002", "out"))

    # 5. the GNU parallel form of docs/sweep.md, twice: the second recomputes nothing
    if o.parallel:
        q = lambda a: "'" + a.replace("'", "'\\''") + "'"  # noqa: E731
        listing = "%s list --table %s --base %s | tail -n +2 | cut -d, -f1" % (q(o.sweep), q(o.table), q(o.base))
        job = " ".join(q(a) for a in [o.sweep] + run_args(o, E) + ["--index", "{}", "--"] + hf)
        cmd = "mkdir -p %s && %s | %s --joblog %s --resume -j 2 %s" % (q(E), listing, q(o.parallel), q(os.path.join(E, "joblog")), job)
        env = dict(os.environ, OMP_NUM_THREADS="1", HFDEM_PYTHON="/bin/false")
        print("+ " + cmd, flush=True)
        p = subprocess.run(cmd, shell=True, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        check(p.returncode == 0, "GNU parallel over `run --index {}` ends with 0 (%d) %s" % (p.returncode, p.stderr[-300:]))
        for k in ("0001", "0002", "0003"):
            kr.compare_dirs(os.path.join(A, "runs", k, "out"), os.path.join(E, "runs", k, "out"))
        stamp = [os.path.getmtime(os.path.join(E, "runs", k, "done")) for k in ("0001", "0002", "0003")]
        p = subprocess.run(cmd, shell=True, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        check(p.returncode == 0 and stamp == [os.path.getmtime(os.path.join(E, "runs", k, "done")) for k in ("0001", "0002", "0003")],
              "the same parallel command again (--resume) recomputes nothing")

    print("sweep_resume: " + ("all checks hold" if not kr.failures else "%d checks failed" % len(kr.failures)))
    return 1 if kr.failures else 0


if __name__ == "__main__":
    sys.exit(main())
