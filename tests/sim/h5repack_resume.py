#!/usr/bin/python3
"""A run repacked and resumed keeps its 3D view consistent with its frames.

Usage: h5repack_resume.py --bin DIR --out DIR

h5repack copies the virtual datasets of the MDAnalysis view (/particles/trajectory) as plain
ones, and crashes inside HDF5 with other recipes (-f NONE, a filter or layout for one dataset).
`gran-analyze repack` must complete every common recipe, with the view still virtual; plain
h5repack must keep working with the recipes it completes (docs/formats.md). For each, a 6-frame
run is repacked, checked (the view virtual, and the filter or chunk asked for in place),
resumed to 10 frames, and then must have: every view dataset virtual, with as many frames as
the primary group and its x and y equal to the primary's; MDAnalysis reading 10 frames; and
every other dataset bit for bit the uninterrupted 10-frame run's. Exits 1 if any check failed.
"""
import argparse
import os
import shutil
import subprocess
import sys
import warnings

import h5py
import numpy as np

warnings.filterwarnings("ignore")
import MDAnalysis  # noqa: E402  (after the warning filter)

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "hostile"))
from kill_sim import same_data  # noqa: E402

N = 200
POSITION = "/particles/disks/position/value"
VELOCITY = "/particles/disks/velocity/value"
H5REPACK_RECIPES = (["-f", "GZIP=9"], ["-f", "SHUF"], ["-L"],
                    ["-f", "GZIP=1", "-l", f"{POSITION}:CHUNK=1x{N}x2"])
# gran-analyze repack: each with what its result must show, as (dataset, property, value).
REPACK_RECIPES = (
    (["-f", "NONE"], (POSITION, "compression", None)),
    (["-f", f"{POSITION}:GZIP=9"], (POSITION, "compression_opts", 9)),
    (["-l", f"{VELOCITY}:CHUNK=2x{N // 2}x2"], (VELOCITY, "chunks", (2, N // 2, 2))),
    (["-f", "SHUF", "-f", "GZIP=9"], (VELOCITY, "compression_opts", 9)),
    (["-L"], None),
    ([], None),
)


def sim(bin_dir, *args):
    return subprocess.run([os.path.join(bin_dir, "gran-sim"), *args, "-q"], capture_output=True,
                          text=True, timeout=300)


def check_view(path, frames):
    """Failures of the view of `path` against its primary group, with `frames` frames."""
    failures = []
    with h5py.File(path, "r") as f:
        for name, primary, columns in (("position", "position", 2), ("velocity", "velocity", 2)):
            view = f[f"particles/trajectory/{name}/value"]
            data = f[f"particles/disks/{primary}/value"][()]
            if not view.is_virtual:
                failures.append(f"{view.name} is not virtual")
            if view.shape[0] != frames or len(data) != frames:
                failures.append(f"{view.name}: {view.shape[0]} frames, primary {len(data)}, "
                                f"expected {frames}")
            elif not np.array_equal(view[()][:, :, :columns], data):
                failures.append(f"{view.name} differs from the primary data")
        box = f["particles/trajectory/box/edges/value"]
        if not box.is_virtual or box.shape[0] != frames:
            failures.append(f"{box.name}: virtual {box.is_virtual}, {box.shape[0]} frames")
    u = MDAnalysis.Universe(path, format="H5MD", topology_format="MINIMAL", n_atoms=N,
                            convert_units=False)
    if u.trajectory.n_frames != frames:
        failures.append(f"MDAnalysis reads {u.trajectory.n_frames} frames, expected {frames}")
    u.trajectory.close()  # its HDF5 lock would keep a resume from opening the file
    return failures


def check_repacked(path, frames, expect):
    """Failures of a file gran-analyze repack wrote: its view, and the property asked for."""
    failures = check_view(path, frames)
    if expect is not None:
        dataset, prop, value = expect
        with h5py.File(path, "r") as f:
            found = getattr(f[dataset], prop)
        if found != value:
            failures.append(f"{dataset}.{prop} is {found}, expected {value}")
    return failures


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin", required=True)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    run = ["--particles", str(N), "--seed", "4", "--collision-log", "all"]
    short, whole = os.path.join(args.out, "short.h5md"), os.path.join(args.out, "whole.h5md")
    for path, frames in ((short, 6), (whole, 10)):
        if os.path.exists(path):
            os.remove(path)
        done = sim(args.bin, *run, "--frames", str(frames), "-o", path)
        if done.returncode != 0:
            print(f"gran-sim: exit {done.returncode}: {done.stderr}")
            return 1
    failed = False
    analyze = os.path.join(args.bin, "gran-analyze")
    cases = [(["h5repack", *r, short], False, None) for r in H5REPACK_RECIPES]
    cases += [([analyze, "repack", short, "--", *r], True, expect) for r, expect in REPACK_RECIPES]
    for argv, ours, expect in cases:
        shown = " ".join(["gran-analyze repack" if ours else "h5repack",
                          *argv[argv.index("--") + 1 if ours else 1:-1 if not ours else None]])
        packed = os.path.join(args.out, "packed" + "".join(c for c in shown if c.isalnum()) + ".h5md")
        if os.path.exists(packed):
            os.remove(packed)
        argv = [*argv, packed] if not ours else [*argv[:3], "-o", packed, *argv[3:]]
        repack = subprocess.run(argv, capture_output=True, text=True, timeout=300)
        failures = []
        if repack.returncode != 0:
            failures.append(f"exit {repack.returncode}: {repack.stderr[-300:]}")
        if not failures and ours:
            failures += check_repacked(packed, 6, expect)
        if not failures:
            resumed = sim(args.bin, "--resume", packed, "--frames", "10")
            if resumed.returncode != 0:
                failures.append(f"resume: exit {resumed.returncode}: {resumed.stderr[-300:]}")
            else:
                failures += check_view(packed, 10)
                differ = same_data(whole, packed)
                if differ:
                    failures.append(f"differs from the uninterrupted run: {differ[:5]}")
        print(shown + ": " + ("; ".join(failures) or "ok"), flush=True)
        failed = failed or bool(failures)
        if not failures:
            os.remove(packed)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
