#!/usr/bin/python3
"""Runs gran-sim onto small tmpfs mounts until the disk is full, and checks what it leaves.

Usage: disk_full.py --bin DIR --shim LIB --out DIR --size SIZE [--size SIZE ...]

For each SIZE (as tmpfs takes it: 40k, 1m, ...) the script mounts a tmpfs of that size at its
own mount point under --out, runs gran-sim there with a collision log (a run that needs more
than any SIZE) under the LD_PRELOAD shim LIB (tests/hostile/flush_log.cpp, which logs the
committed frame count after every flush that succeeded: the frames the writer completed), and
unmounts exactly that mount point again. Each run must:
- exit with 1 and say "no space left on the device", with the number of frames it kept, which
  must be the number the shim logged last;
- leave nothing but the trajectory: no `.partial`, no `.lock`, and no file at all if no frame
  was complete;
- leave a file that every reader opens with exactly those frames (check_readers.py: gran,
  h5py, MDAnalysis, h5dump, gran-analyze validate);
- resumed on a disk with space (a copy in --out), give bit for bit the uninterrupted run.
The sizes must include one too small for the first frame and one that holds some frames; the
script says so if they do not. Exits 77 (ctest's skip) if it cannot mount (not root, or no
permission in this container), 1 if any check failed.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from kill_sim import same_data  # noqa: E402

SKIP = 77
FRAMES = 100


def sim_command(bin_dir, path):
    return [os.path.join(bin_dir, "gran-sim"), "--particles", "400", "--frames", str(FRAMES),
            "--frame-interval", "0.1", "--collision-log", "all", "--seed", "21", "-q",
            "-o", path]


def gran_frames(gran_analyze, path):
    """The frame count gran-analyze info reports, or None."""
    run = subprocess.run([gran_analyze, "info", path], capture_output=True, text=True,
                         timeout=120)
    match = re.search(r"frames:\s*(\d+)", run.stdout)
    return int(match.group(1)) if run.returncode == 0 and match else None


def mount(point, size):
    """Mounts a tmpfs of `size` at `point`; False if this host does not let us."""
    if os.geteuid() != 0:
        return False
    run = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size},mode=0755", "tmpfs",
                          point], capture_output=True, text=True)
    return run.returncode == 0


def unmount(point):
    subprocess.run(["umount", point], check=True)


def check_size(args, size, reference):
    """Runs one size; returns (frames kept, list of failures)."""
    point = tempfile.mkdtemp(prefix=f"mnt-{size}-", dir=args.out)
    if not mount(point, size):
        os.rmdir(point)
        return None, []
    failures = []
    kept = None
    log = os.path.join(args.out, f"flush-{size}.log")
    if os.path.exists(log):
        os.remove(log)
    try:
        output = os.path.join(point, "run.h5md")
        env = dict(os.environ, LD_PRELOAD=args.shim, GRAN_FLUSH_LOG=log)
        run = subprocess.run(sim_command(args.bin, output), capture_output=True, text=True,
                             env=env, timeout=300)
        message = run.stderr.strip()
        logged = 0
        if os.path.exists(log):
            with open(log) as f:
                lines = f.read().split()
            logged = int(lines[-1]) if lines else 0
        if run.returncode != 1:
            failures.append(f"exit {run.returncode}, expected 1: {message[:300]}")
        if "no space left on the device" not in message or output not in message:
            failures.append(f"message does not name the file and the full disk: {message[:300]}")
        match = re.search(r"keeps the (\d+) frames completed", message)
        kept = int(match.group(1)) if match else 0
        if not match and "no frame was complete, so no file is kept" not in message:
            failures.append(f"message says nothing of the frames kept: {message[:300]}")
        if kept != logged:
            failures.append(f"message says {kept} frames kept, the writer completed {logged}")
        left = sorted(os.listdir(point))
        expected = ["run.h5md"] if kept > 0 else []
        if left != expected:
            failures.append(f"left {left}, expected {expected}")
        if kept > 0 and os.path.exists(output):
            # In a process of its own: MDAnalysis keeps the file open, and the mount busy.
            readers = subprocess.run(
                [sys.executable, os.path.join(HERE, "check_readers.py"),
                 os.path.join(args.bin, "gran-analyze"), f"{output}={kept}"],
                capture_output=True, text=True, timeout=600)
            frames = gran_frames(os.path.join(args.bin, "gran-analyze"), output)
            if readers.returncode != 0:
                failures.append("readers: " + (readers.stdout + readers.stderr).strip()[-300:])
            elif frames != kept:
                failures.append(f"gran reads {frames} frames, {kept} were kept")
            copy = os.path.join(args.out, f"resumed-{size}.h5md")
            shutil.copyfile(output, copy)
            resume = subprocess.run([os.path.join(args.bin, "gran-sim"), "--resume", copy, "-q"],
                                    capture_output=True, text=True, timeout=300)
            if resume.returncode != 0:
                failures.append(f"resume: exit {resume.returncode}: {resume.stderr[:300]}")
            else:
                differ = same_data(reference, copy)
                if differ:
                    failures.append(f"resumed file differs from the uninterrupted run: {differ[:5]}")
                else:
                    os.remove(copy)
    finally:
        unmount(point)
        os.rmdir(point)
    return kept, failures


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin", required=True)
    parser.add_argument("--shim", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--size", action="append", required=True)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    reference = os.path.join(args.out, "reference.h5md")
    if os.path.exists(reference):
        os.remove(reference)
    subprocess.run(sim_command(args.bin, reference), check=True)

    failed = False
    kept_by_size = {}
    for size in args.size:
        kept, failures = check_size(args, size, reference)
        if kept is None:
            print(f"cannot mount a tmpfs here (needs root and mount permission): skipped")
            return SKIP
        kept_by_size[size] = kept
        print(f"{size}: {kept} frames kept, " + ("ok" if not failures else "; ".join(failures)),
              flush=True)
        failed = failed or bool(failures)
    if not any(k == 0 for k in kept_by_size.values()) or \
            not any(0 < k < FRAMES for k in kept_by_size.values()):
        print(f"the sizes must include one too small for frame 0 and one that holds some of the "
              f"{FRAMES} frames, found {kept_by_size}")
        failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
