#!/usr/bin/python3
"""Plain numpy direct sum of the velocity structure factors, the reference structure_bench
runs on the same frame. For every half-plane wave vector k = 2 pi (nx/Lx, ny/Ly) with
0 < |k| < K_MAX
(edges as gran places them): F = sum_j v_j exp(i k.r_j) (chunks of wave vectors, one N x chunk phase
matrix each), projected on k and across it, binned by |k| with bin width DK; k and -k both
counted, as in gran/analysis/structure_factor.hpp.

Usage: structure_bench_numpy.py FRAME.f64 LX LY DK K_MAX OUT.txt
  FRAME.f64: float64 rows x, y, vx, vy (velocities used as given)
  OUT.txt: line 1 "wall_seconds cpu_seconds wave_vectors", then one "par perp count" per bin
"""
import sys
import time

import numpy as np


def edge_scaled(k):
    # As gran: a wave vector on a bin edge (or on k_max) counts as above it.
    return k * (1 + 1e-9)


def half_plane(lx, ly, k_max):
    qx, qy = 2 * np.pi / lx, 2 * np.pi / ly
    nx = np.arange(-int(k_max / qx) - 1, int(k_max / qx) + 2)
    ny = np.arange(0, int(k_max / qy) + 2)
    gx, gy = np.meshgrid(nx, ny, indexing="ij")
    gx, gy = gx.ravel(), gy.ravel()
    keep = (gy > 0) | ((gy == 0) & (gx > 0))
    k = np.stack([gx[keep] * qx, gy[keep] * qy], axis=1)
    return k[edge_scaled(np.hypot(k[:, 0], k[:, 1])) < k_max]


def structure(pos, vel, k, n, chunk=64):
    par = np.empty(len(k))
    perp = np.empty(len(k))
    for start in range(0, len(k), chunk):
        kk = k[start:start + chunk]
        phase = np.exp(1j * (pos @ kk.T))            # N x chunk
        f = phase.T @ vel                           # chunk x 2 (F_x, F_y)
        norm = np.hypot(kk[:, 0], kk[:, 1])
        u = kk / norm[:, None]
        par[start:start + chunk] = np.abs(f[:, 0] * u[:, 0] + f[:, 1] * u[:, 1]) ** 2 / n
        perp[start:start + chunk] = np.abs(f[:, 1] * u[:, 0] - f[:, 0] * u[:, 1]) ** 2 / n
    return par, perp


def main(argv):
    data = np.fromfile(argv[0], dtype=np.float64).reshape(-1, 4)
    lx, ly, dk, k_max = (float(a) for a in argv[1:5])
    pos, vel = data[:, :2], data[:, 2:]
    start, cpu_start = time.perf_counter(), time.process_time()
    k = half_plane(lx, ly, k_max)
    par, perp = structure(pos, vel, k, len(pos))
    bins = int(np.ceil(k_max / dk - 1e-9))
    b = (edge_scaled(np.hypot(k[:, 0], k[:, 1])) / dk).astype(np.int64)
    sums = [2 * np.bincount(b, w, bins) for w in (par, perp, np.ones(len(k)))]
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    with open(argv[5], "w") as out:
        out.write(f"{wall!r} {cpu!r} {len(k)}\n")
        for row in zip(*sums):
            out.write(" ".join(repr(float(x)) for x in row) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
