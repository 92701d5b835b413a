"""Shared part of the example checks (check_compose_*.py): run an example with --out into a
fresh work folder, print its output, read its summary.json, and collect named checks.

  run = example_run.start(sys.argv[1:], timeout)   # argv: --work DIR EXE
  run.check(ok, what) ...; run.finish()            # exit 1 if any check failed
"""
import json
import os
import shutil
import subprocess
import sys


class Run:
    def __init__(self, argv, timeout):
        work = os.path.abspath(argv[argv.index("--work") + 1])
        exe = os.path.abspath(argv[-1])
        shutil.rmtree(work, ignore_errors=True)
        p = subprocess.run([exe, "--out", work], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=timeout)
        print(p.stdout + p.stderr, end="")
        self.failures = []
        self.check(p.returncode == 0, "exit status %d (want 0)" % p.returncode)
        path = os.path.join(work, "summary.json")
        if not os.path.exists(path):
            print("FAIL no summary.json in %s" % work)
            sys.exit(1)
        with open(path) as f:
            self.summary = json.load(f)

    def check(self, ok, what):
        print(("ok   " if ok else "FAIL ") + what, flush=True)
        if not ok:
            self.failures.append(what)

    def finish(self):
        sys.exit(1 if self.failures else 0)


def start(argv, timeout):
    return Run(argv, timeout)
