#!/usr/bin/python3
"""Files exchanged between two builds of gran (Debian 12 with HDF5 1.10, Debian 13 with 1.14).

Each platform writes a trajectory (`write`), then reads every platform's trajectory (`read`):
what gran's reader returns (positions, velocities, images, box, observables, the collision log,
parameters) and what gran-analyze computes from it. `compare` then holds the two platforms'
readings of the same files to each other: the read data bit for bit, the results to 1e-12
(relative): the kernels are the same code, and 1e-12 leaves room for a compiler's different
but exact-to-rounding ordering of a sum.

    exchange.py write BIN DIR          # gran-sim from BIN writes DIR/traj.h5md
    exchange.py read BIN OUT FILE...   # readings of each FILE into OUT/<stem>/
    exchange.py compare A B            # A/<stem>/ against B/<stem>/; exit 1 on a difference

`read` imports gran from PYTHONPATH (the build tree's python/ directory).
"""

import json
import os
import subprocess
import sys

import numpy as np

RESULT_RTOL = 1e-12

# gran-analyze commands run on every file, with their options (result files in HDF5).
ANALYSES = {
    "corr": ["--rmax", "8"],
    "collisions": [],
    "pressure": ["--skip", "1", "--blocks", "4"],
    "vortex": ["--extent", "6", "--lag", "0", "1"],
    "structure": [],
}


def write(bin_dir, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, "traj.h5md")
    if os.path.exists(path):
        os.remove(path)
    subprocess.run([os.path.join(bin_dir, "gran-sim"), "--particles", "400", "--packing", "0.4",
                    "--forcing", "white-noise", "--kick", "0.1", "--equilibrate", "20",
                    "--frames", "24", "--frame-interval", "0.25", "--collision-log", "all",
                    "--seed", "11", "--quiet", "-o", path], check=True)


def read_trajectory(path):
    """Everything gran's reader returns for `path`, as arrays (parameters as JSON text)."""
    import gran

    traj = gran.open(path)
    arrays = {
        "positions": np.stack([traj[k].positions for k in range(traj.n_frames)]),
        "velocities": np.stack([traj[k].velocities for k in range(traj.n_frames)]),
        "images": np.stack([traj[k].images for k in range(traj.n_frames)]),
        "box": np.stack([traj[k].box for k in range(traj.n_frames)]),
        "times": np.asarray(traj.times),
    }
    for name in traj.observable_names:
        arrays["observable/" + name] = np.asarray(traj.observable(name))
    for name, column in traj.collisions().items():
        arrays["collisions/" + name] = np.asarray(column)
    parameters = {key: repr(value) for key, value in traj.parameters.items()}
    arrays["parameters"] = np.array(json.dumps(parameters, sort_keys=True))
    return arrays


def read_result(path):
    """Every dataset of a result file, by path."""
    import h5py

    arrays = {}

    def visit(name, item):
        if isinstance(item, h5py.Dataset) and item.dtype.kind in "fiu":
            arrays[name] = item[()]

    with h5py.File(path, "r") as f:
        f.visititems(visit)
    return arrays


def read(bin_dir, out_dir, files):
    for path in files:
        stem = os.path.basename(os.path.dirname(os.path.abspath(path)))
        target = os.path.join(out_dir, stem)
        os.makedirs(target, exist_ok=True)
        np.savez(os.path.join(target, "trajectory.npz"), **read_trajectory(path))
        for command, options in ANALYSES.items():
            result = os.path.join(target, command + ".h5")
            if os.path.exists(result):
                os.remove(result)
            subprocess.run([os.path.join(bin_dir, "gran-analyze"), command, path, *options,
                            "-o", result], check=True, stdout=subprocess.DEVNULL)
            np.savez(os.path.join(target, command + ".npz"), **read_result(result))


def compare(a_dir, b_dir):
    passed = failed = 0
    for stem in sorted(os.listdir(a_dir)):
        for name in ["trajectory", *ANALYSES]:
            a = np.load(os.path.join(a_dir, stem, name + ".npz"))
            b = np.load(os.path.join(b_dir, stem, name + ".npz"))
            problems = sorted(set(a.files) ^ set(b.files))
            for key in sorted(set(a.files) & set(b.files)):
                x, y = a[key], b[key]
                if name == "trajectory":
                    same = x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes()
                else:
                    same = x.shape == y.shape and np.allclose(x, y, rtol=RESULT_RTOL, atol=0,
                                                              equal_nan=True)
                if not same:
                    problems.append(key)
            where = f"{stem}/{name}"
            if problems:
                failed += 1
                print(f"DIFFERS {where}: {', '.join(problems)}")
            else:
                passed += 1
                print(f"same    {where} ({len(a.files)} arrays)")
    print(f"exchange: {passed} passed, {failed} failed")
    return 1 if failed or not passed else 0


def main(argv):
    if len(argv) >= 3 and argv[0] == "write":
        return write(argv[1], argv[2]) or 0
    if len(argv) >= 4 and argv[0] == "read":
        return read(argv[1], argv[2], argv[3:]) or 0
    if len(argv) == 3 and argv[0] == "compare":
        return compare(argv[1], argv[2])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
