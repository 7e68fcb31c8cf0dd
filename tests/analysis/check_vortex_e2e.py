"""End-to-end check of gran-analyze vortex on real gran-sim runs at nu = 0.5, T ~ 1.05:
run0 = white-noise forcing (inelastic, paper restitution), run1 = elastic, unforced.
Usage: check_vortex_e2e.py RESULT.h5

Paper (Fig. 4): longest off-origin vector / origin = 0.2 (white noise) and 0.008 (elastic),
(N not stated for Fig. 4; about 100 frames). This test averages 40 frames of
N = 1762 with 1 sigma bins, so:
- inelastic: the ratio must exceed 0.08 (the real field, 0.15 +- 0.004 in a 100-frame trial
  run with the same settings; the threshold leaves room for the 20 % spread of T and the
  bin size, both of which change the ratio);
- elastic: the field is noise; the longest of ~440 noise vectors is ~0.01 of the origin for
  40 frames of 1762 disks (0.006 in a 100-frame trial), so the ratio must stay below 0.04;
- the inelastic ratio must be at least 5 times the elastic one (paper: 25);
- the inelastic field must have its two counter-rotating vortices, one on each side:
  upper centre at y > 0 with psi > 0, lower centre at y < 0 with psi < 0;
- the second lag (0.7 sigma/v0) of the elastic run, in mean collision times from the file's
  collision counts, must match the Enskog rate at nu = 0.5, omega = 7.010 sqrt(T) with
  T = 1.05 exactly (elastic and unforced: T stays at the initial value): 5.03 within 3 %
  (about 5e5 collisions make the measured rate good to 0.2 %; 3 % allows for finite-N and
  the elastic G being measured, not assumed).
"""
import sys

import h5py


def main(path):
    failures = []
    with h5py.File(path, "r") as f:
        lag_collisions = f["/run1/summary/lag_collision_times"][1]
        wn = {k: f["/run0/summary"][k][0] for k in f["/run0/summary"]}
        el = {k: f["/run1/summary"][k][0] for k in f["/run1/summary"]}
    print(f"white noise: ratio {wn['ratio']:.4f} +- {wn['ratio_error']:.4f}, origin speed "
          f"{wn['origin_speed']:.4f}, vortices ({wn['upper_vortex_x']:.2f}, {wn['upper_vortex_y']:.2f}) "
          f"and ({wn['lower_vortex_x']:.2f}, {wn['lower_vortex_y']:.2f})")
    print(f"elastic:     ratio {el['ratio']:.4f} +- {el['ratio_error']:.4f}, origin speed "
          f"{el['origin_speed']:.4f}")
    if not wn["ratio"] > 0.08:
        failures.append(f"white-noise ratio {wn['ratio']:.4f} not above 0.08")
    if not el["ratio"] < 0.04:
        failures.append(f"elastic ratio {el['ratio']:.4f} not below 0.04")
    if not wn["ratio"] > 5 * el["ratio"]:
        failures.append("white-noise ratio not 5 times the elastic one")
    if not (wn["upper_vortex_y"] > 0 and wn["upper_vortex_stream_function"] > 0):
        failures.append("no counter-clockwise vortex above the particle")
    if not (wn["lower_vortex_y"] < 0 and wn["lower_vortex_stream_function"] < 0):
        failures.append("no clockwise vortex below the particle")
    expected = 0.7 * 7.010 * 1.05 ** 0.5
    print(f"elastic lag 0.7 sigma/v0 = {lag_collisions:.3f} collision times (Enskog {expected:.3f})")
    if not abs(lag_collisions - expected) < 0.03 * expected:
        failures.append(f"lag in collision times {lag_collisions:.3f}, expected {expected:.3f} +- 3 %")
    for failure in failures:
        print("FAIL:", failure)
    print("vortex end-to-end:", "failed" if failures else "passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
