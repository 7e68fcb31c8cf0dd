#!/usr/bin/python3
"""Kills gran-sim at every write of chosen frames and checks every reader against the frames it
completed.

Usage: split_kill.py --bin DIR --shim LIB --out DIR [--frame F ...] [--crossing-frame]
                     [--collision-log all] [--particles N] [--resume-every M]

For each frame F, gran-sim runs under the LD_PRELOAD shim LIB (tests/hostile/flush_log.cpp)
with GRAN_KILL_FRAME = F and GRAN_KILL_WRITE = 1, 2, ...: the shim SIGKILLs it right after the
W-th pwrite inside frame F, until a run completes frame F before its kill (every write point of
the frame has then been tried once). Frames at which chunk indices split cover every kill point
of a split (frame 64 with HDF5's default istore_k of 32; every third frame from frame 4 on in a
build with istore_k 2). --crossing-frame adds the first frame whose collision rows cross a
collision chunk boundary, whose rows the writer flushes mid-frame (found by a run of the same
parameters; needs --collision-log all). check_readers.py checks gran, h5py,
h5dump and MDAnalysis against the completed count; every M-th file is resumed and compared
with an uninterrupted run, bit for bit. Prints the totals; exits 1 if any file failed.
"""
import argparse
import os
import signal
import subprocess
import sys

import h5py
import numpy as np

from kill_sim import check_files, check_resume, make_reference, sim_command

COLLISION_CHUNK_ROWS = 1024  # formats/src/layout.hpp


def crossing_frame(args):
    """The first frame whose collision rows run into a second collision chunk."""
    path = os.path.join(args.out, "crossing.h5md")
    if os.path.exists(path):
        os.remove(path)
    subprocess.run(sim_command(args, path, 2000), check=True)
    with h5py.File(path, "r") as f:
        rows = f["checksums/frame"][:, 2]
    os.remove(path)
    first = np.concatenate(([0], rows[:-1]))
    crossing = np.flatnonzero((first // COLLISION_CHUNK_ROWS < (rows - 1) // COLLISION_CHUNK_ROWS)
                              & (rows > first) & (first % COLLISION_CHUNK_ROWS != 0))
    if crossing.size == 0:
        sys.exit("no frame of 2000 has collision rows crossing a chunk boundary")
    return int(crossing[0])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin", required=True)
    parser.add_argument("--shim", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--frame", type=int, action="append", default=[])
    parser.add_argument("--crossing-frame", action="store_true")
    parser.add_argument("--collision-log", default="none")
    parser.add_argument("--particles", type=int, default=64)
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--resume-every", type=int, default=0)
    parser.add_argument("--max-writes", type=int, default=100000)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    if args.crossing_frame:
        args.frame.append(crossing_frame(args))
        print("crossing frame:", args.frame[-1], flush=True)
    if not args.frame:
        parser.error("give --frame or --crossing-frame")
    args.frames = max(args.frame) + 2
    reference = os.path.join(args.out, "reference.h5md")
    if args.resume_every:
        make_reference(args, reference)
    totals = {"kills": 0, "files": 0, "failed": 0, "resumed": 0, "resume_identical": 0}
    for frame in args.frame:
        pending = []
        for write in range(1, args.max_writes):
            path = os.path.join(args.out, f"f{frame}w{write}.h5md")
            log = path + ".flushes"
            for stale in (path, log, path + ".partial"):
                if os.path.exists(stale):
                    os.remove(stale)
            env = dict(os.environ, LD_PRELOAD=args.shim, GRAN_FLUSH_LOG=log,
                       GRAN_KILL_FRAME=str(frame), GRAN_KILL_WRITE=str(write))
            run = subprocess.run(sim_command(args, path, args.frames + 10 ** 6), env=env,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            lines = open(log).read().split() if os.path.exists(log) else []
            if os.path.exists(log):
                os.remove(log)
            completed = int(lines[-1]) if lines else 0
            if run.returncode != -signal.SIGKILL:
                totals["failed"] += 1
                print("FAIL", path, f"gran-sim ended with exit {run.returncode}", flush=True)
                break
            totals["kills"] += 1
            if not os.path.exists(path):  # killed before frame 0 was complete
                if completed:
                    totals["failed"] += 1
                    print("FAIL", path, f"missing, {completed} frames completed", flush=True)
                continue
            if args.resume_every and write % args.resume_every == 0:
                check_resume(args, path, reference, totals)
            pending.append((path, completed))
            if completed > frame:
                break
        check_files(args, pending, totals)
        print(f"after frame {frame}:", " ".join(f"{k}={v}" for k, v in totals.items()), flush=True)
    print(" ".join(f"{k}={v}" for k, v in totals.items()), flush=True)
    return 1 if totals["failed"] or totals["resumed"] != totals["resume_identical"] else 0


if __name__ == "__main__":
    sys.exit(main())
