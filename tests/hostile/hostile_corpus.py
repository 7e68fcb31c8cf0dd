#!/usr/bin/python3
"""Runs every gran command on a corpus of damaged and impossible trajectory files.

Usage: hostile_corpus.py --bin DIR --out DIR [--python DIR] [--random K] [--seed S]

The corpus: one small gran-sim run (the original), K random damages of it (byte flips inside
and outside the first 64 KiB, truncations, zeroed blocks) and hand-made impossible files
(positions outside the box, a box too small for the disks, negative mass, huge diameter, all
disks at one point, velocities of 1e308, every step 0, packing_fraction 5, frame_interval 0,
boxes of 1e-20 and 1e-300, every time 0). Every command (gran-analyze info, validate, corr,
collisions, pressure, vortex, snapshot; gran-sim --resume on a copy; with --python DIR, the
Python module built there reading every frame through gran.open and computing a velocity
correlation) runs on each file under a timeout. A run fails the test if it ends by a signal, times out, exits 1 ("internal error"),
prints an HDF5 diagnostic stack, or exits non-zero with a message that does not name the file
and an HDF5 path or parameter. Each hand-made file must be refused by validate and by every
analysis (the time-0 file only by the analyses that need times). Prints the totals; exits 1 on
any failure.
"""
import argparse
import os
import random
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

TIMEOUT = 30  # seconds; a healthy run on these small files takes well under one
P = "particles/disks"


def make_original(args, path):
    subprocess.run([os.path.join(args.bin, "gran-sim"), "--particles", "64", "--packing", "0.3",
                    "--frames", "8", "--frame-interval", "0.5", "--equilibrate", "1",
                    "--collision-log", "all", "--seed", "5", "-q", "-o", path], check=True)


def damaged(original, out, rng, count):
    data = open(original, "rb").read()
    files = []
    for k in range(count):
        kind = k % 4
        b = bytearray(data)
        if kind == 0:  # byte flips in the first 64 KiB (superblock, object headers, indices)
            for _ in range(rng.randint(1, 4)):
                b[rng.randrange(min(len(b), 65536))] ^= 1 << rng.randrange(8)
            name = "flip-head"
        elif kind == 1:  # byte flips anywhere after 64 KiB (chunks, later metadata)
            for _ in range(rng.randint(1, 4)):
                b[rng.randrange(min(65536, len(b) - 1), len(b))] ^= 1 << rng.randrange(8)
            name = "flip-tail"
        elif kind == 2:
            b = b[:rng.randrange(len(b))]
            name = "truncated"
        else:
            start = rng.randrange(len(b))
            size = rng.choice([64, 512, 4096])
            b[start:start + size] = bytes(len(b[start:start + size]))
            name = "zeroed"
        path = os.path.join(out, f"{name}-{k}.h5md")
        open(path, "wb").write(bytes(b))
        files.append(path)
    return files


# Which commands must refuse each hand-made file. Defects the reader finds at open: every
# command. Defects inside one frame: the commands that read every frame (the others never see
# it). Every time 0: the commands that need times, and nothing else.
AT_OPEN = {"info", "validate", "corr", "collisions", "pressure", "vortex", "vortex-lag",
           "snapshot", "resume"}
PER_FRAME = {"validate", "corr", "vortex", "vortex-lag"}
NEED_TIMES = {"pressure", "vortex-lag"}
PER_FRAME_CASES = {"outside-box", "one-point", "fast"}


def hand_made(original, out):
    """{path: the commands that must refuse it} for every impossible file."""
    def variant(name, change):
        path = os.path.join(out, f"made-{name}.h5md")
        shutil.copyfile(original, path)
        with h5py.File(path, "r+") as f:
            change(f)
        return path

    def set_all(dataset, value):
        dataset[...] = np.full(dataset.shape, value, dtype=dataset.dtype)

    def replace_parameter(f, key, value):
        del f["parameters"][key]
        f["parameters"][key] = value

    cases = {
        "outside-box": lambda f: f[P + "/position/value"].__setitem__((2, 3, 0), 1e6),
        "box-too-small": lambda f: set_all(f[P + "/box/edges/value"], 0.1),
        "negative-mass": lambda f: f[P + "/mass"].__setitem__(0, -1.0),
        "huge-diameter": lambda f: set_all(f[P + "/diameter"], 1e6),
        "one-point": lambda f: set_all(f[P + "/position/value"], 1.0),
        "fast": lambda f: f[P + "/velocity/value"].__setitem__((1, 0, 0), 1e308),
        "steps-zero": lambda f: set_all(f[P + "/position/step"], 0),
        "packing-5": lambda f: replace_parameter(f, "packing_fraction", 5.0),
        "interval-0": lambda f: replace_parameter(f, "frame_interval", 0.0),
        "box-1e-20": lambda f: set_all(f[P + "/box/edges/value"], 1e-20),
        "box-1e-300": lambda f: set_all(f[P + "/box/edges/value"], 1e-300),
    }
    made = {variant(name, change): (PER_FRAME if name in PER_FRAME_CASES else AT_OPEN)
            for name, change in cases.items()}
    made[variant("time-zero", lambda f: set_all(f[P + "/position/time"], 0.0))] = NEED_TIMES
    return made


# The Python module on one file: every frame read, one correlation computed. An exception is
# printed as its message (exit 1); a crash is a signal, a hang a timeout.
PYTHON_READER = """
import sys
sys.path.insert(0, sys.argv[1])
import gran
try:
    traj = gran.open(sys.argv[2])
    for frame in traj:
        frame.positions, frame.velocities, frame.box, frame.time
    gran.VelocityCorrelation().compute_trajectory(traj)
except Exception as error:
    sys.exit(f"{error}")
"""


def commands(args, path, scratch):
    a = os.path.join(args.bin, "gran-analyze")
    out = os.path.join(scratch, "result")
    copy = os.path.join(scratch, "resume.h5md")
    made = {
        "info": ([a, "info", path], None),
        "validate": ([a, "validate", path], None),
        "corr": ([a, "corr", path, "-o", out + ".csv"], None),
        "collisions": ([a, "collisions", path, "-o", out + ".csv"], None),
        "pressure": ([a, "pressure", path, "-o", out + ".csv"], None),
        "vortex": ([a, "vortex", path, "-o", out + ".csv", "--extent", "3"], None),
        "vortex-lag": ([a, "vortex", path, "-o", out + ".csv", "--extent", "3", "--lag", "1"],
                       None),
        "snapshot": ([a, "snapshot", path, "-o", out + ".svg"], None),
        "resume": ([os.path.join(args.bin, "gran-sim"), "--resume", copy, "--frames", "10", "-q"],
                   copy),
    }
    if args.python:
        made["python"] = ([sys.executable, "-c", PYTHON_READER, args.python, path], None)
    return made


def names_file_and_object(stderr, path):
    """The message names the file and an HDF5 path or a parameter after it."""
    return re.search(re.escape(path) + r": (/|--|@|[a-z_]+ )", stderr) is not None


def run_all(args, files, scratch, totals, failures):
    expected_refusals = files["made"]
    for done, path in enumerate(files["all"]):
        if done and done % 100 == 0:
            print(f"progress files={done} " + " ".join(f"{k}={v}" for k, v in totals.items()),
                  flush=True)
        for name, (command, copy_to) in commands(args, path, scratch).items():
            if copy_to:
                shutil.copyfile(path, copy_to)
                shown = copy_to
            else:
                shown = path
            totals["runs"] += 1
            try:
                run = subprocess.run(command, capture_output=True, text=True, timeout=TIMEOUT)
            except subprocess.TimeoutExpired:
                failures.append(f"{name} {path}: timeout after {TIMEOUT} s")
                totals["timeouts"] += 1
                continue
            problem = None
            if run.returncode < 0:
                problem = f"signal {-run.returncode}"
                totals["signals"] += 1
            elif "internal error" in run.stderr:
                problem = "internal error"
                totals["internal_errors"] += 1
            elif "HDF5-DIAG" in run.stderr:
                problem = "HDF5 diagnostic printed"
                totals["hdf5_stacks"] += 1
            elif run.returncode != 0 and not names_file_and_object(run.stderr, shown):
                problem = "message does not name the file and object"
                totals["unnamed_errors"] += 1
            elif path in expected_refusals:
                refusers = expected_refusals[path]
                if name in refusers and run.returncode == 0:
                    problem = "accepted an impossible file"
                    totals["accepted_impossible"] += 1
                if refusers is NEED_TIMES and name not in refusers and run.returncode != 0:
                    problem = "refused a file whose only defect is unknown times"
                    totals["accepted_impossible"] += 1
            if run.returncode == 0:
                totals["exit_0"] += 1
            else:
                totals["refused"] += 1
            if problem:
                failures.append(f"{name} {path}: {problem}: exit {run.returncode}: "
                                f"{run.stderr.strip()[:300]}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--python", help="directory holding the built gran Python package")
    parser.add_argument("--random", type=int, default=40)
    parser.add_argument("--seed", type=int, default=21)
    args = parser.parse_args()
    if os.path.isdir(args.out):
        shutil.rmtree(args.out)
    corpus = os.path.join(args.out, "corpus")
    scratch = os.path.join(args.out, "scratch")
    os.makedirs(corpus)
    os.makedirs(scratch)
    original = os.path.join(corpus, "original.h5md")
    make_original(args, original)
    rng = random.Random(args.seed)
    made = hand_made(original, corpus)
    files = {"made": made,
             "all": [original] + list(made) +
                    damaged(original, corpus, rng, args.random)}
    totals = {k: 0 for k in ("runs", "exit_0", "refused", "signals", "timeouts",
                             "internal_errors", "hdf5_stacks", "unnamed_errors",
                             "accepted_impossible")}
    failures = []
    run_all(args, files, scratch, totals, failures)
    for line in failures:
        print("FAIL", line)
    print(f"files={len(files['all'])} " + " ".join(f"{k}={v}" for k, v in totals.items()))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
