#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Table-driven check of the examples' failure behaviour (issue 23, docs/failure.md):

1. every bad argument of the table below is refused with exit status 2, stderr names the flag
   as the user wrote it, and nothing is written (the --out folder is missing or empty);
2. a run into a folder locked by another run (flock on DIR/.hfdem.lock, held here) exits 4 and
   names the lock file and its holder's pid;
3. a fresh run into a non-empty folder exits 2 and leaves the folder as it was (no lock file
   left either), without --overwrite, and with --overwrite when no example wrote the folder;
4. (rock_specimen, a 4 s run) a finished run leaves summary.json and neither the lock nor the
   summary draft; a second fresh run into it exits 2; with --overwrite it exits 0 and the old
   files are gone; "--seed 010" is seed 10 (not octal 8).

  check_bad_arguments.py --work DIR --example NAME EXE
Exit 0 when all holds, 1 with the failures listed.
"""
import fcntl
import json
import os
import shutil
import subprocess
import sys

# scenario files with one defect each (tests/examples/scenarios)
SCENARIOS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "scenarios")
# the fitted micro-parameters of the source tree (examples/calibrate/fitted)
FITTED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "calibrate", "fitted")

# (arguments, flag that stderr must name); every row must exit with status 2
BAD = {
    "hydraulic_fracture": [
        (["--tensile-strength", "inf"], "--tensile-strength"),
        (["--rate", "1e300"], "--rate"),
        (["--pressure-step", "1e12"], "--pressure-step"),
        (["--pressure-step", "1e8"], "--pressure-step"),
        (["--rmin", "4e-3"], "--rmin"),
        (["--rmin", "-1"], "--rmin"),
        (["--mech-steps", "-1"], "--mech-steps"),
        (["--mech-steps", "0"], "--mech-steps"),
        (["--mech-steps", "99999999999999999999999"], "--mech-steps"),
        (["--seed", "-1"], "--seed"),
        (["--seed", "1e3"], "--seed"),
        (["--vtk-every", "abc"], "--vtk-every"),
        (["--stop-after-steps", "-2"], "--stop-after-steps"),
        (["--sample", "nosuch"], "--sample"),
        (["--resolution", "fine"], "--resolution"),
        (["--relaxation", "0"], "--relaxation"),
        (["--plateau-fraction", "1.5"], "--plateau-fraction"),
        (["--fluid-bulk-modulus", "-1"], "--fluid-bulk-modulus"),
        (["--ufr", "nan"], "--ufr"),
        (["--checkpoint-every", "-3"], "--checkpoint-every"),
        (["--checkpoint-every", "1e30"], "--checkpoint-every"),
        (["--aperture", "/nonexistent/aperture.toml"], "--aperture"),
        (["--aperture", "@misspelt.toml"], ["misspelt.toml", "aperture.residual_apperture"]),
        (["--aperture", "@wrong_type.toml"], ["wrong_type.toml", "aperture.residual_aperture", "string"]),
        (["--aperture", "@missing.toml"], ["missing.toml", "aperture.residual_aperture", "missing"]),
        (["--aperture", "@unknown_top.toml"], ["unknown_top.toml", "sigma_z"]),
        (["--aperture", "@bad_seed.toml"], ["bad_seed.toml", "seed"]),
        (["--aperture", "@boolean.toml"], ["boolean.toml", "aperture.half_closure_force", "boolean"]),
        (["--params", "/nonexistent/micro.toml"], "--params"),
        (["--params", "@micro_typo.toml"], ["micro_typo.toml", "micro.pb_cohh"]),
        (["--fitted-dir", "/nonexistent/fitted"], "--fitted-dir"),
        (["--model", "study", "--params", os.path.join(FITTED, "mortar.toml")], ["params", "--model study"]),
        (["--injection-compliance", "1"], "--injection-compliance"),
        (["--injection-compliance", "-1e-12"], "--injection-compliance"),
        (["--restart", "/nonexistent/checkpoint.hfdem"], "/nonexistent/checkpoint.hfdem"),
        (["--no-such-flag"], "--no-such-flag"),
        (["--scenario", "/nonexistent/scenario.toml"], "--scenario"),
        (["--fracture-pair", "0.03,0.03,15,cement"], "--fracture-pair"),
        (["--fracture-pair", "0.03,0.03,95,cement,2"], "--fracture-pair"),
        (["--fracture-pair", "0.03,abc,15,cement,2"], "--fracture-pair"),
        (["--fracture-pair", "0.03,0.03,15,epoxy,2"], "--fracture-pair"),
        (["--scenario", os.path.join(SCENARIOS, "unknown_key.toml")], "fracture_pair[0].colour"),
        (["--scenario", os.path.join(SCENARIOS, "bad_filling.toml")], "fracture[0].filling"),
        (["--scenario", os.path.join(SCENARIOS, "fracture_cuts_wellbore.toml")], "fractures[0] (distance to the wellbore centre)"),
    ],
    "hf_isotropic": [
        (["--stresses", "-1"], "--stresses"),
        (["--notches", "inf"], "--notches"),
        (["--seed", "-1"], "--seed"),
        (["--relaxation", "2"], "--relaxation"),
        (["--resolution", "fine"], "--resolution"),
        (["--params", "/nonexistent/micro.toml"], "--params"),
        (["--params", "@micro_typo.toml"], ["micro_typo.toml", "micro.pb_cohh"]),
        (["--fitted-dir", "/nonexistent/fitted"], "--fitted-dir"),
        (["--model", "study", "--params", os.path.join(FITTED, "mortar.toml")], ["params", "--model study"]),
    ],
    "rock_specimen": [
        (["--seed", "-1"], "--seed"),
        (["--seed", "1.5"], "--seed"),
        (["--rmin", "-1"], "--rmin"),
        (["--confinement", "inf"], "--confinement"),
        (["--material", "nosuch"], "--material"),
    ],
    "calibrate": [
        (["--seeds", "-1"], "--seeds"),
        (["--seeds", "0"], "--seeds"),
        (["--threads", "0"], "--threads"),
        (["--tests", "nosuch"], "--tests"),
        (["--stop-after-cycles", "-5"], "--stop-after-cycles"),
        (["--brazilian-loading-angle", "90"], "--brazilian-loading-angle"),
        # the library's checks of the suite and the fit, named by their flags
        (["--size-factor", "20"], "--size-factor"),
        (["--increment", "0.5"], "--increment"),
        (["--biaxial-rate", "0.5"], "--biaxial-rate"),
        (["--fit", "--search-size-factor", "20"], "--search-size-factor"),
        (["--fit", "--time-budget", "-1"], "--time-budget"),
        (["--contact", "nosuch"], "--contact"),
        (["--contact", "flat_joint", "--fj-nr", "9"], "--fj-nr"),
        (["--fit", "--brazilian-weight", "-1"], "--brazilian-weight"),
        (["--divergence-force-ratio", "0"], "--divergence-force-ratio"),
        (["--divergence-bond-breakage", "2"], "--divergence-bond-breakage"),
        (["--divergence-wall-stress", "inf"], "--divergence-wall-stress"),
    ],
    "calibrate_permeability": [
        (["--seed", "-1"], "--seed"),
        (["--tolerance", "2"], "--tolerance"),
        (["--target-md", "-1"], "--target-md"),
        (["--sample", "nosuch"], "--sample"),
        (["--material", "nosuch"], "--material"),
    ],
    "flow_linear": [
        (["--scheme", "nosuch"], "--scheme"),
        (["--checkpoint-every", "-1"], "--checkpoint-every"),
        (["--checkpoint-every", "1e30"], "--checkpoint-every"),
        (["--no-such-flag"], "--no-such-flag"),
    ],
    "flow_radial": [
        (["--radius", "abc"], "--radius"),
        (["--radius", "-1"], "--radius"),
        (["--cut", "nan"], "--cut"),
        (["--scheme", "nosuch"], "--scheme"),
    ],
    "nf_lab": [
        (["--test", "8"], "--test"),
        (["--test", "0"], "--test"),
        (["--test", "1,2"], "--test"),
        (["--test", "1", "--scenarios", "/nonexistent"], "--scenarios"),
        (["--no-such-flag"], "--no-such-flag"),
    ],
    "lap_shear": [
        (["--filling", "cement", "--seed", "-1"], "--seed"),
        (["--filling", "cement", "--seeds", "0"], "--seeds"),
        (["--filling", "cement", "--seeds", "abc"], "--seeds"),
        (["--filling", "cement", "--no-such-flag"], "--no-such-flag"),
    ],
    "compose_model": [
        (["--rate", "-1"], "--rate"),
        (["--rate", "inf"], "--rate"),
        (["--time", "0"], "--time"),
        (["--time", "1e3"], "--time"),
        (["--time", "abc"], "--time"),
        (["--no-such-flag"], "--no-such-flag"),
    ],
}

# files of the table ("@NAME" in a row is the path of FILES[NAME], written into the work folder)
FILES = {
    "misspelt.toml": "[aperture]\nresidual_apperture = 3.6e-6\nhalf_closure_force = 72.9\n",
    "micro_typo.toml": "material = \"mortar\"\n[micro]\npb_cohh = 5e7\n",
    "wrong_type.toml": "[aperture]\nresidual_aperture = \"3.6e-6\"\nhalf_closure_force = 72.9\n",
    "missing.toml": "[aperture]\nhalf_closure_force = 72.9\n",
    "unknown_top.toml": "sigma_z = 1e6\n[aperture]\nresidual_aperture = 3.6e-6\nhalf_closure_force = 72.9\n",
    "bad_seed.toml": "seed = -3\n[aperture]\nresidual_aperture = 3.6e-6\nhalf_closure_force = 72.9\n",
    "boolean.toml": "[aperture]\nresidual_aperture = 3.6e-6\nhalf_closure_force = true\n",
}

# valid arguments that reach the output folder at once (the lock and emptiness checks)
VALID = {
    "hydraulic_fracture": ["--quiet"],
    "hf_isotropic": ["--quiet"],
    "rock_specimen": ["--quiet", "--rmin", "2e-3"],
    "calibrate": ["--quiet", "--tests", "ucs", "--seeds", "1", "--size-factor", "0.25", "--threads", "1"],
    "calibrate_permeability": [],
    "flow_linear": ["--quiet"],
    "flow_radial": ["--quiet"],
    "lap_shear": ["--quiet", "--filling", "cement"],
    "nf_lab": ["--quiet", "--test", "1"],
    "compose_model": [],
}

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def run(exe, args, timeout=120):
    try:
        p = subprocess.run([exe] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
        return p.returncode, p.stderr
    except subprocess.TimeoutExpired:
        return None, "(timed out after %d s)" % timeout


def short(text):
    return " ".join(text.split())[-240:]


def main():
    a = sys.argv[1:]
    work = os.path.abspath(a[a.index("--work") + 1])
    name, exe = a[a.index("--example") + 1], os.path.abspath(a[a.index("--example") + 2])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    # 1. bad arguments: status 2, the flag named, nothing written
    for fname, text in FILES.items():
        with open(os.path.join(work, fname), "w") as f:
            f.write(text)
    for k, (args, flag) in enumerate(BAD[name]):
        out = os.path.join(work, "bad_%02d" % k)
        args = [os.path.join(work, x[1:]) if x.startswith("@") else x for x in args]
        rc, err = run(exe, args + ["--out", out], timeout=60)
        nothing = not os.path.exists(out) or not os.listdir(out)
        wanted = flag if isinstance(flag, list) else [flag]
        named = all(w in err for w in wanted)
        check(rc == 2 and named and nothing,
              "%s %s: exit %s (want 2), names %s: %s, wrote nothing: %s; stderr: %s" %
              (name, " ".join(args), rc, ", ".join(wanted), named, nothing, short(err)))

    valid = VALID[name]
    # 2. a locked folder: status 4, the lock file and the holder named
    locked = os.path.join(work, "locked")
    os.makedirs(locked)
    with open(os.path.join(locked, ".hfdem.lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        lock.write("%d\n" % os.getpid())
        lock.flush()
        rc, err = run(exe, valid + ["--out", locked])
        check(rc == 4 and ".hfdem.lock" in err and ("pid %d" % os.getpid()) in err,
              "%s into a locked --out: exit %s (want 4), stderr: %s" % (name, rc, short(err)))

    # 3. a non-empty folder: status 2 and the folder untouched, with and without --overwrite
    full = os.path.join(work, "full")
    os.makedirs(full)
    keep = os.path.join(full, "notes.txt")
    with open(keep, "w") as f:
        f.write("not an output\n")
    for extra, what in (([], "into a non-empty --out"), (["--overwrite"], "--overwrite into a folder no example wrote")):
        rc, err = run(exe, valid + ["--out", full] + extra)
        kept = sorted(os.listdir(full)) == ["notes.txt"]
        check(rc == 2 and "--overwrite" in err and kept,
              "%s %s: exit %s (want 2), folder left as it was: %s, stderr: %s" % (name, what, rc, kept, short(err)))

    # 4. a whole run (rock_specimen only: 4 s)
    if name == "rock_specimen":
        done = os.path.join(work, "done")
        rc, err = run(exe, valid + ["--seed", "010", "--out", done])
        files = sorted(os.listdir(done)) if os.path.isdir(done) else []
        check(rc == 0 and "summary.json" in files and ".hfdem.lock" not in files and
              ".summary.draft.json" not in files,
              "rock_specimen run: exit %s, summary.json written, no lock or draft left (%s)" % (rc, ", ".join(files)))
        if rc == 0:
            with open(os.path.join(done, "summary.json")) as f:
                seed = json.load(f)["seed"]
            check(seed == 10, "--seed 010 is seed 10, not octal 8 (summary seed %s)" % seed)
        old = os.path.join(done, "particles_999999.vtp")
        with open(old, "w") as f:
            f.write("old output\n")
        rc, err = run(exe, valid + ["--out", done])
        check(rc == 2 and os.path.exists(old), "a second fresh run into a finished --out: exit %s (want 2)" % rc)
        rc, err = run(exe, valid + ["--out", done, "--overwrite"])
        files = sorted(os.listdir(done)) if os.path.isdir(done) else []
        check(rc == 0 and not os.path.exists(old) and "summary.json" in files,
              "--overwrite clears the old outputs first: exit %s, old file gone: %s" % (rc, not os.path.exists(old)))

    print("check_bad_arguments %s: %s" % (name, "all checks hold" if not failures else "%d checks failed" % len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
