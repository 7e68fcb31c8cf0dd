#!/usr/bin/python3
"""Checks killed trajectory files with every reader the data schema promises.

Usage: check_readers.py GRAN_ANALYZE FILE=COMPLETED ...

For each file, COMPLETED is the number of frames the writer had completed (flushed) before it
was killed. Every reader must open the file and see at least COMPLETED frames, all readers the
same number, and no frame it sees may be unfinished: h5py reads every row of every per-frame
dataset (no error, no all-zero position or velocity row, strictly increasing times); MDAnalysis
2.4.2 iterates every frame it counts and reads the last one by index (no error, no all-zero
positions; not run on a file without frames, which it cannot open); h5dump dumps the positions;
gran-analyze info reports the frame count and gran-analyze validate finds no problem. Prints
one line per file, "ok" or the first failure, and exits 1 if any failed.
"""
import re
import subprocess
import sys
import warnings

import h5py
import numpy as np

warnings.filterwarnings("ignore")
import MDAnalysis  # noqa: E402  (after the warning filter: it warns about missing topologies)

PRIMARY = "particles/disks"


def check_h5py(path, completed):
    with h5py.File(path, "r") as f:
        g = f[PRIMARY]
        frames = len(g["position/value"])
        if frames < completed:
            return f"h5py: {frames} position rows, {completed} frames completed"
        times = g["position/time"][:]
        if np.any(np.diff(times) <= 0):
            return "h5py: times not strictly increasing"
        for name in ("position/value", "velocity/value"):
            data = g[name][()]
            if len(data) == 0:
                continue
            zero = np.flatnonzero(~np.any(data.reshape(len(data), -1), axis=1))
            if zero.size:
                return f"h5py: {name} row {zero[0]} of {len(data)} is all zeros"
        for name in ("image/value", "box/edges/value", "position/step"):
            g[name][:]
        for name in f.get("observables", {}):
            f["observables"][name]["value"][:]
        if "checkpoint/state" in f:
            f["checkpoint/state"][:]
        if "events/collisions" in f:
            for column in f["events/collisions"].values():
                column[:]
    return None


def check_mdanalysis(path, completed, n, frames):
    u = MDAnalysis.Universe(path, format="H5MD", topology_format="MINIMAL", n_atoms=n,
                            convert_units=False)
    counted = u.trajectory.n_frames
    if counted < completed or counted != frames:
        return f"MDAnalysis: {counted} frames, {completed} completed, gran reads {frames}"
    iterated = 0
    for ts in u.trajectory:
        iterated += 1
        if not np.any(ts.positions):
            return f"MDAnalysis: frame {ts.frame} is all zeros"
    if iterated != counted:
        return f"MDAnalysis: iterated {iterated} of its {counted} frames"
    last = u.trajectory[-1]
    if last.frame != counted - 1 or not np.any(last.positions):
        return f"MDAnalysis: trajectory[-1] is frame {last.frame} of {counted}"
    return None


def check_h5dump(path):
    run = subprocess.run(["h5dump", "-d", f"/{PRIMARY}/position/value", "-o", "/dev/null", path],
                         capture_output=True, text=True, timeout=120)
    if run.returncode != 0:
        return "h5dump: exit %d: %s" % (run.returncode, run.stderr.strip()[:200])
    return None


def gran_frames(gran_analyze, path):
    """(frames gran-analyze info reports, None) or (None, the failure)."""
    run = subprocess.run([gran_analyze, "info", path], capture_output=True, text=True,
                         timeout=120)
    if run.returncode != 0:
        return None, "gran: exit %d: %s" % (run.returncode, run.stderr.strip()[:200])
    match = re.search(r"^\s*frames:\s*(\d+)", run.stdout, re.M)  # not "resumed: from frame K"
    if not match:
        return None, "gran: no frame count in: " + run.stdout[:200]
    return int(match.group(1)), None


def check_validate(gran_analyze, path):
    run = subprocess.run([gran_analyze, "validate", path], capture_output=True, text=True,
                         timeout=300)
    if run.returncode != 0:
        output = (run.stdout + run.stderr).strip().replace("\n", " | ")
        return "validate: exit %d: %s" % (run.returncode, output[:300])
    return None


def check(gran_analyze, path, completed):
    try:
        with h5py.File(path, "r") as f:
            n = f[PRIMARY]["position/value"].shape[1]
        frames, failure = gran_frames(gran_analyze, path)
        if failure:
            return failure
        if frames < completed:
            return f"gran: {frames} frames, {completed} completed"
        # MDAnalysis reads frame 0 when it opens a trajectory, so it refuses one with no frame
        # (a writer killed before its first frame): nothing completed is lost there.
        for check_one in (lambda: check_h5py(path, completed),
                          lambda: check_mdanalysis(path, completed, n, frames)
                          if frames > 0 or completed > 0 else None,
                          lambda: check_h5dump(path),
                          lambda: check_validate(gran_analyze, path)):
            result = check_one()
            if result:
                return result
    except Exception as error:  # any exception of any reader is a failure to report
        return f"{type(error).__name__}: {error}"[:300]
    return None


def main():
    gran_analyze = sys.argv[1]
    failed = 0
    for argument in sys.argv[2:]:
        path, completed = argument.rsplit("=", 1)
        result = check(gran_analyze, path, int(completed))
        print(path, result or "ok", flush=True)
        failed += result is not None
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
