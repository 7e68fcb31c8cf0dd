#!/usr/bin/python3
"""Straightforward numpy/scipy velocity correlation, for comparison with corr_bench (which runs
this script on the same frame). Pairs from scipy.spatial.cKDTree (periodic boxsize), minimum
image, projections onto k and p, np.bincount per bin.

Usage: corr_bench_numpy.py FRAME.f64 L R_MAX   (FRAME.f64: float64 rows x, y, vx, vy)

The full-box correlation (r_max = L/2) would need every pair (about 5e9 for N = 112768, some
80 GB of pair indices), so it is measured at R_MAX and extrapolated by the pair count.
"""
import resource
import sys
import time

import numpy as np
from scipy.spatial import cKDTree


def correlate(pos, vel, box, r_max, dr):
    tree = cKDTree(pos, boxsize=box)
    pairs = tree.query_pairs(r_max, output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    d = pos[j] - pos[i]
    d -= box * np.round(d / box)
    r = np.hypot(d[:, 0], d[:, 1])
    k = d / r[:, None]
    p = np.stack([-k[:, 1], k[:, 0]], axis=1)
    par = np.einsum("ij,ij->i", vel[i], k) * np.einsum("ij,ij->i", vel[j], k)
    perp = np.einsum("ij,ij->i", vel[i], p) * np.einsum("ij,ij->i", vel[j], p)
    bins = int(np.ceil(r_max / dr))
    b = np.minimum((r / dr).astype(np.int64), bins - 1)
    counts = np.bincount(b, minlength=bins)
    return (np.bincount(b, par, bins) / np.maximum(counts, 1),
            np.bincount(b, perp, bins) / np.maximum(counts, 1), len(i))


def main(argv):
    data = np.fromfile(argv[0], dtype=np.float64).reshape(-1, 4)
    box, r_max = float(argv[1]), float(argv[2])
    pos = np.mod(data[:, :2], box)
    vel = data[:, 2:] - data[:, 2:].mean(axis=0)
    n = len(pos)
    start = time.perf_counter()
    cpu_start = time.process_time()
    _, _, npairs = correlate(pos, vel, box, r_max, 0.5)
    seconds = time.perf_counter() - start
    cpu = time.process_time() - cpu_start
    full_pairs = n * (n - 1) / 2 * np.pi / 4  # pairs within L/2 in an L x L box
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"numpy/scipy cKDTree: r_max = {r_max:.1f} sigma: {seconds:.3f} s/frame wall, "
          f"{cpu:.3f} s CPU, "
          f"{npairs:.3g} pairs, {cpu / npairs * 1e9:.1f} ns/pair (CPU), peak RSS {peak:.0f} MiB")
    print(f"numpy/scipy cKDTree: full box (r_max = L/2) extrapolated by pair count "
          f"({full_pairs:.3g} pairs): {cpu / npairs * full_pairs:.0f} s CPU/frame, "
          f"~{full_pairs * 16 / 2**30:.0f} GiB of pair indices (not run)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
