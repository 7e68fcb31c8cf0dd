#!/usr/bin/python3
"""SIGKILLs gran-sim at random moments and checks every reader against the frames it completed.

Usage: kill_sim.py --bin DIR --shim LIB --out DIR --kills K [--collision-log all]
                   [--particles N] [--resume-every M] [--seed S] [--kill-resumes]

Each kill: gran-sim runs under the LD_PRELOAD shim LIB (tests/hostile/flush_log.cpp), which logs
the committed frame count after every H5Fflush that returned; it is SIGKILLed after a random
delay, and the last logged count is the number of frames it completed. check_readers.py then
checks gran, h5py, h5dump and MDAnalysis against that count. Every M-th killed file is also
resumed to the end and compared with an uninterrupted run of the same parameters, bit for bit
(every dataset but the run records and the command line). With --kill-resumes, what is killed is
`gran-sim --resume` of a finished 3-frame run instead of a fresh run, so the killed file must
hold those 3 frames and every frame the resume completed. Prints the totals; exits 1 if any
file failed.
"""
import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def sim_command(args, path, frames):
    return [os.path.join(args.bin, "gran-sim"), "--particles", str(args.particles),
            "--packing", "0.3", "--frames", str(frames), "--frame-interval", "0.05",
            "--equilibrate", "1", "--seed", str(args.seed), "--collision-log",
            args.collision_log, "-q", "-o", path]


def make_reference(args, reference):
    """The uninterrupted run resumes are compared with, made anew: one left by a run with other
    options would differ."""
    if os.path.exists(reference):
        os.remove(reference)
    subprocess.run(sim_command(args, reference, args.frames), check=True)


def same_data(a, b):
    """Names of datasets that differ between files a and b (run records excluded)."""
    differ = []
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        def visit(name, obj):
            if not isinstance(obj, h5py.Dataset) or name.startswith("parameters"):
                return
            if obj.is_virtual:
                return
            if name not in fb or not np.array_equal(obj[()], fb[name][()]):
                differ.append(name)
        fa.visititems(visit)
    return differ


def check_files(args, pending, totals):
    """Runs check_readers.py on (path, completed) pairs; removes the files that passed."""
    if not pending:
        return
    run = subprocess.run([sys.executable, os.path.join(HERE, "check_readers.py"),
                          os.path.join(args.bin, "gran-analyze")] +
                         [f"{p}={c}" for p, c in pending], capture_output=True, text=True)
    for line in run.stdout.splitlines():
        totals["files"] += 1
        if not line.endswith(" ok"):
            totals["failed"] += 1
            print("FAIL", line, flush=True)
    for p, _ in pending:
        if os.path.exists(p) and not any(p in line and not line.endswith(" ok")
                                         for line in run.stdout.splitlines()):
            os.remove(p)
    pending.clear()


def resume_matches(args, path, reference):
    """Resumes a copy of path to args.frames; the differences from reference (empty: none)."""
    copy = path + ".resumed.h5md"
    shutil.copyfile(path, copy)
    resume = subprocess.run([os.path.join(args.bin, "gran-sim"), "--resume", copy,
                             "--frames", str(args.frames), "-q"],
                            capture_output=True, text=True)
    differ = ["exit %d %s" % (resume.returncode, resume.stderr.strip()[:200])] \
        if resume.returncode != 0 else same_data(reference, copy)
    if not differ:
        os.remove(copy)
    return differ


def check_resume(args, path, reference, totals):
    """Resumes a copy of path and counts whether it matches reference bit for bit."""
    totals["resumed"] += 1
    differ = resume_matches(args, path, reference)
    if differ:
        print("RESUME DIFFERS", path, differ[:5], flush=True)
    else:
        totals["resume_identical"] += 1


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin", required=True)
    parser.add_argument("--shim", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--kills", type=int, default=20)
    parser.add_argument("--collision-log", default="none")
    parser.add_argument("--particles", type=int, default=64)
    parser.add_argument("--frames", type=int, default=400)
    parser.add_argument("--resume-every", type=int, default=0)
    parser.add_argument("--min-delay", type=float, default=0.2)
    parser.add_argument("--max-delay", type=float, default=1.5)
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--batch", type=int, default=25)
    parser.add_argument("--kill-resumes", action="store_true")
    args = parser.parse_args()
    # SIGTERM (a harness's timeout, pkill) unwinds like an exception, so the running gran-sim
    # is killed on the way out rather than left writing for ever.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))
    os.makedirs(args.out, exist_ok=True)
    rng = random.Random(args.seed)
    reference = os.path.join(args.out, "reference.h5md")
    if args.resume_every:
        make_reference(args, reference)
    base, base_frames = os.path.join(args.out, "base.h5md"), 3
    if args.kill_resumes:
        if os.path.exists(base):
            os.remove(base)
        subprocess.run(sim_command(args, base, base_frames), check=True)
    totals = {"kills": 0, "files": 0, "failed": 0, "before_frame_0": 0, "resumed": 0,
              "resume_identical": 0, "frames_completed": 0}
    pending = []

    for kill in range(args.kills):
        path = os.path.join(args.out, f"killed{kill}.h5md")
        log = path + ".flushes"
        for stale in (path, log, path + ".partial"):
            if os.path.exists(stale):
                os.remove(stale)
        env = dict(os.environ, LD_PRELOAD=args.shim, GRAN_FLUSH_LOG=log)
        command = sim_command(args, path, 10 ** 7)
        if args.kill_resumes:
            shutil.copyfile(base, path)
            command = [command[0], "--resume", path, "--frames", str(10 ** 7), "-q"]
        child = subprocess.Popen(command, env=env,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            time.sleep(rng.uniform(args.min_delay, args.max_delay))
        finally:  # also when this script is stopped: the run is open-ended and would go on
            child.send_signal(signal.SIGKILL)
        if child.wait() != -signal.SIGKILL:
            totals["failed"] += 1
            print("FAIL", path, f"gran-sim ended with exit {child.returncode} before the kill",
                  flush=True)
        totals["kills"] += 1
        lines = open(log).read().split() if os.path.exists(log) else []
        if os.path.exists(log):
            os.remove(log)
        completed = int(lines[-1]) if lines else (base_frames if args.kill_resumes else 0)
        if not os.path.exists(path):  # the file appears once its first frame is complete
            totals["before_frame_0"] += 1
            if completed:
                totals["failed"] += 1
                print("FAIL", path, f"missing, {completed} frames completed", flush=True)
            continue
        totals["frames_completed"] += completed
        # A file without a complete frame cannot be resumed (gran-sim says so): start again.
        if args.resume_every and kill % args.resume_every == 0 and 0 < completed < args.frames:
            check_resume(args, path, reference, totals)
        pending.append((path, completed))
        if len(pending) >= args.batch:
            check_files(args, pending, totals)
            print("so far:", " ".join(f"{k}={v}" for k, v in totals.items()), flush=True)
    check_files(args, pending, totals)
    print(" ".join(f"{k}={v}" for k, v in totals.items()), flush=True)
    bad_resumes = totals["resumed"] - totals["resume_identical"]
    return 1 if totals["failed"] or bad_resumes else 0


if __name__ == "__main__":
    sys.exit(main())
