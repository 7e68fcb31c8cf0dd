"""Elastic hard disks at nu = 0.5 through gran-analyze currents: the transverse current
correlation gives Enskog's shear viscosity.

Usage: check_currents_elastic.py RESULT.h5

RESULT.h5 is gran-analyze currents on a gran-sim run of N = 256 elastic disks (L = 20 sigma),
3000 sigma/v0 in frames 0.5 sigma/v0 apart. The checks:
- equipartition: C_perp(k, 0) = T (1 - 1/N) in the smallest shell, within 4 block errors;
- the viscosity of the smallest shell (k = 2 pi / L = 0.31 / sigma) against Enskog's
  nu_E = eta_E / rho (docs/physics.md, section 10b; Henderson's contact value at the run's
  packing, scaled by sqrt(T)): within 3 block errors plus 10 % of nu_E. The 10 % covers what
  Enskog leaves out at nu = 0.5 (correlated collisions) and the finite k (the kinetic regime
  lowers nu(k) as k grows); the errors, about 2 % of nu here, leave a factor 1.25 or a wrong
  unit no room;
- the error itself below 5 % of nu (the run holds about 200 decay times of that shell).
Exits 1 with a message on failure.
"""
import math
import sys

import h5py


def enskog_nu(packing, temperature):
    """Enskog's kinematic shear viscosity of hard disks, sigma v0 (m = sigma = 1)."""
    chi = (1 - 7 * packing / 16) / (1 - packing) ** 2
    eta0 = 1.022 / 2 * math.sqrt(temperature / math.pi)
    eta = eta0 * (1 / chi + 2 * packing + (1 + 8 / math.pi) * packing ** 2 * chi)
    return eta / (4 * packing / math.pi)


def main(path):
    with h5py.File(path, "r") as f:
        fits, table = f["run0/viscosity"], f["run0/currents"]
        attrs = dict(fits.attrs)
        c0, c0_error = table["c_perp"][0], table["c_perp_error"][0]
        n = int(attrs["particles"])
    packing = math.pi * attrs["density"] / 4
    temperature = attrs["temperature"]
    nu, error = attrs["nu_k0"], attrs["nu_k0_error"]
    reference = enskog_nu(packing, temperature)
    problems = []
    expected_c0 = temperature * (1 - 1 / n)
    if abs(c0 - expected_c0) > 4 * c0_error:
        problems.append(f"C_perp(k, 0) = {c0:.4f} +- {c0_error:.4f}, expected T (1 - 1/N) = "
                        f"{expected_c0:.4f}")
    if abs(nu - reference) > 3 * error + 0.10 * reference:
        problems.append(f"nu = {nu:.4f} +- {error:.4f} at k = {attrs['k0']:.4f}, Enskog "
                        f"{reference:.4f}")
    if not error < 0.05 * nu:
        problems.append(f"error of nu {error:.4f} is not below 5 % of {nu:.4f}")
    print(f"nu = {nu:.4f} +- {error:.4f} sigma v0 at k = {attrs['k0']:.4f}; Enskog "
          f"{reference:.4f} at nu = {packing:.4f}, T = {temperature:.4f}; "
          f"{(nu - reference) / error:+.2f} errors")
    for p in problems:
        print("FAIL:", p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
