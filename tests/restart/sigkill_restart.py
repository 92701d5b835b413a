#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A run killed with SIGKILL at random moments and restarted each time equals the uninterrupted run.

  sigkill_restart.py --exe EXE --work DIR --every E [--kills K] [--seed S] -- ARGS...

1. EXE ARGS --out DIR/A                                     (the uninterrupted run)
2. EXE ARGS --out DIR/B --checkpoint-every E; once its first checkpoint exists it is killed
   with SIGKILL after a random delay (Python's random.Random(S)), then restarted with
   --restart DIR/B/checkpoint.hfdem and killed again, K times in all; the last restart runs
   to its end. A kill may land in any phase, a checkpoint write included: the checkpoint is
   written atomically (io/atomic_file.hpp), so the one on disk is always whole.
3. every output file of A and B compared as kill_and_restart.py does (CSV, PVD, VTP byte for
   byte, JSON by value without the wall_time* keys).
Exit status 0 when all holds.
"""
import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import kill_and_restart as kr


def wait_for(path, proc, timeout):
    t0 = time.monotonic()
    while not os.path.exists(path):
        if proc.poll() is not None or time.monotonic() - t0 > timeout:
            return False
        time.sleep(0.02)
    return True


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--every", required=True)
    ap.add_argument("--kills", type=int, default=4)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("args", nargs=argparse.REMAINDER)
    o = ap.parse_args()
    args = [x for x in o.args if x != "--"]
    shutil.rmtree(o.work, ignore_errors=True)
    A, B = (os.path.join(o.work, d) for d in ("A", "B"))
    os.makedirs(o.work)

    t0 = time.monotonic()
    p = kr.run([o.exe] + args + ["--out", A], expect=0)
    kr.check(p.returncode == 0, "uninterrupted run ends with status 0")
    span = max(time.monotonic() - t0, 1.0)  # the kills fall inside the run's own duration

    rng = random.Random(o.seed)
    ck = os.path.join(B, "checkpoint.hfdem")
    killed = 0
    for k in range(o.kills):
        cmd = [o.exe] + args + ["--out", B, "--checkpoint-every", o.every]
        if os.path.exists(ck):
            cmd += ["--restart", ck]
        print("+ " + " ".join(cmd), flush=True)
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        if not wait_for(ck, proc, 10 * span):
            proc.wait()
            kr.check(False, "run %d wrote a checkpoint before it ended (status %s)" % (k, proc.returncode))
            break
        time.sleep(rng.uniform(0.0, 0.25 * span))
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
            killed += 1
        proc.wait()
        print("   killed: %s (status %d)" % ("yes" if proc.returncode == -signal.SIGKILL else "no, it ended first",
                                             proc.returncode), flush=True)
        if proc.returncode != -signal.SIGKILL:
            break
    kr.check(killed >= 1, "%d SIGKILLs landed during the run" % killed)
    kr.check(not os.path.exists(os.path.join(B, "summary.json")) or killed < o.kills,
             "no summary.json after the last kill")

    p = kr.run([o.exe] + args + ["--out", B, "--checkpoint-every", o.every, "--restart", ck], expect=0)
    kr.check(p.returncode == 0, "the final restart ends with status 0")
    kr.compare_dirs(A, B)
    print("sigkill_restart: " + ("all checks hold" if not kr.failures else "%d checks failed" % len(kr.failures)))
    return 1 if kr.failures else 0


if __name__ == "__main__":
    sys.exit(main())
