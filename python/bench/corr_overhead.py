#!/usr/bin/python3
"""Overhead of the Python binding over the C++ kernel on corr_bench's N = 112768 frame.

Usage:
  PYTHONPATH=build/release/python python3 python/bench/corr_overhead.py [--bin BUILD/bin]
      [--rounds K]
runs BUILD/bin/corr_bench --skip-exact-full, which builds its benchmark frame (N = 112768,
L = 420.8 sigma, nu = 0.5), prints its own figures and hands the frame to this script
(corr_bench --script, as raw float64 x y vx vy rows). Here, on that frame, rounds alternate
between
  C++:    VelocityCorrelation::accumulate on a formats::Frame, timed in C++
          (gran._gran._CorrelationKernelTimer),
  Python: gran.VelocityCorrelation.compute(box, positions, velocities) on numpy arrays,
          timed with time.perf_counter around the call,
both with the gran-analyze corr defaults (dr = 0.5, r_max = L/2, method auto), each warmed by
one untimed frame. Prints seconds per frame of both and the overhead (Python / C++ - 1) of
every round, their median, and the ratio of the two medians. Because the host's noise between
two calls is larger than the binding's cost, it also prints the overhead within each Python
call: the call's time against the kernel's own time inside it (timed in C++, read from
gran._gran._debug_counters()), which both see the same load. Asserts nothing.
"""

import os
import statistics
import subprocess
import sys
import time

import numpy as np


def measure(frame_path, box, rounds):
    import gran
    from gran import _gran

    data = np.fromfile(frame_path, dtype=np.float64).reshape(-1, 4)
    positions = np.ascontiguousarray(data[:, :2])
    velocities = np.ascontiguousarray(data[:, 2:])
    vc = gran.VelocityCorrelation(dr=0.5)
    timer = _gran._CorrelationKernelTimer(vc, box, positions, velocities)
    vc.compute(box, positions, velocities)  # warm-up: FFT plans and buffers, as timer.time()
    timer.time()
    print(f"binding overhead: N = {len(positions)}, L = {box}, dr = 0.5, r_max = L/2, "
          f"method {vc.method_used}, {rounds} alternating rounds")
    cpp, py, overhead, inside = [], [], [], []
    for k in range(rounds):
        order = ("cpp", "py") if k % 2 == 0 else ("py", "cpp")
        times = {}
        for which in order:
            if which == "cpp":
                times["cpp"] = timer.time()
            else:
                start = time.perf_counter()
                vc.compute(box, positions, velocities)
                times["py"] = time.perf_counter() - start
                kernel = _gran._debug_counters()["last_kernel_seconds"]
                inside.append(times["py"] / kernel - 1.0)
        cpp.append(times["cpp"])
        py.append(times["py"])
        overhead.append(times["py"] / times["cpp"] - 1.0)
        print(f"  round {k}: C++ {times['cpp']:.4f} s, Python {times['py']:.4f} s, "
              f"overhead {100 * overhead[-1]:+.2f} %; within the Python call "
              f"{100 * inside[-1]:+.3f} %")
    print(f"median: C++ {statistics.median(cpp):.4f} s/frame, Python "
          f"{statistics.median(py):.4f} s/frame; median of the per-round overheads "
          f"{100 * statistics.median(overhead):+.2f} %, ratio of the medians "
          f"{100 * (statistics.median(py) / statistics.median(cpp) - 1):+.2f} %; within the "
          f"Python calls: median {100 * statistics.median(inside):+.3f} %, "
          f"largest {100 * max(inside):+.3f} %")
    return 0


def main(argv):
    if len(argv) >= 2 and not argv[0].startswith("--"):
        # Called by corr_bench --script: FRAME BOX R_SMALL.
        rounds = int(os.environ.get("GRAN_OVERHEAD_ROUNDS", "8"))
        return measure(argv[0], float(argv[1]), rounds)
    bin_dir, rounds = "build/release/bin", "8"
    for option, value in zip(argv[::2], argv[1::2]):
        if option == "--bin":
            bin_dir = value
        elif option == "--rounds":
            rounds = value
        else:
            sys.exit(f"corr_overhead.py: unknown option {option}")
    env = dict(os.environ, GRAN_OVERHEAD_ROUNDS=rounds)
    command = [os.path.join(bin_dir, "corr_bench"), "--skip-exact-full", "--python",
               sys.executable, "--script", os.path.abspath(__file__)]
    print(" ".join(command), flush=True)
    return subprocess.run(command, env=env).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
