#!/usr/bin/python3
"""The fluctuating-hydrodynamics check of a white-noise driven gas, one row per box.

Usage: driven_check.py STRUCTURE.h5 STRUCTURE_FIT.tsv CURRENTS.h5 --k-max K -o CHECK.tsv

Linearised hydrodynamics with the bath's kicks as a momentum noise that is independent from
particle to particle (docs/physics.md, 10c) predicts

    S_perp(k) - T = Q / (2 nu k^2),   i.e.   B_predicted = Q / (2 nu T)

for the amplitude B of S_perp(k)/T = 1 + B / k^2 (structure_fit.py), with Q the energy the bath
injects per particle and unit time and nu the kinematic shear viscosity. Q comes from the
runs' `interval_energy_injected` and `interval_duration` observables over the frames the
structure analysis used, T from the structure table, nu from the decay of the transverse
current (gran-analyze currents): the weighted mean of nu(k) over the shells with k <= K whose
fit saw the decay (fit_stop 0, 1 or 3), its error widened by sqrt(chi^2/dof) where that exceeds 1.
The columns are defined in data-schema/results/currents.md ("Driven check"); the report reads
the table back (read_table).

Units: k 1/sigma, nu sigma v0, T m v0^2, Q m v0^3 / sigma, B 1/sigma^2."""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results import gran_module, read_tsv, write_tsv  # noqa: E402

COLUMNS = ["run", "L", "N", "seeds", "T", "Q", "Q_error", "nu", "nu_error", "nu_shells", "nu_k_min",
           "nu_k_max", "B_predicted", "B_predicted_error", "B", "B_error", "B_ratio", "B_ratio_error",
           "nu_implied", "nu_implied_error", "status"]
PREDICTED = ["B_predicted", "B_predicted_error", "B_ratio", "B_ratio_error", "nu_implied", "nu_implied_error"]
RESOLVED_STOPS = (0, 1, 3)  # fit_stop: below e^-2, below twice its error, --fit-until (not: max lag, no fit)
BLOCKS = 10  # blocks of intervals for the error of Q


def attr(obj, name):
    value = obj.attrs[name]
    if isinstance(value, bytes):
        return value.decode()
    return value.item() if hasattr(value, "item") else value


def heating_rate(paths, first, last, particles):
    """(Q, error) over the intervals that end at frames first + 1 .. last of every file: the energy
    injected per particle and unit time, its error from the scatter of BLOCKS blocks per file."""
    import numpy as np

    energy, duration = [], []
    for path in paths:
        trajectory = gran_module().open(path)
        energy.append(np.asarray(trajectory.observable("interval_energy_injected"))[first + 1:last + 1])
        duration.append(np.asarray(trajectory.observable("interval_duration"))[first + 1:last + 1])
    total = sum(float(e.sum()) for e in energy) / (particles * sum(float(d.sum()) for d in duration))
    blocks = [float(eb.sum() / (particles * db.sum()))
              for e, d in zip(energy, duration)
              for eb, db in zip(np.array_split(e, BLOCKS), np.array_split(d, BLOCKS)) if db.sum() > 0]
    error = float(np.std(blocks, ddof=1) / math.sqrt(len(blocks))) if len(blocks) > 1 else math.nan
    return total, error


def mean_viscosity(table, k_max):
    """(nu, error, shells, k_min, k_max) from a run<i>/viscosity table: the weighted mean of nu(k)
    over the shells with k <= k_max whose decay the fit resolved."""
    import numpy as np

    k, nu, error, stop = (table[c][()] for c in ("k", "nu", "nu_error", "fit_stop"))
    use = (k <= k_max) & np.isin(stop, RESOLVED_STOPS) & np.isfinite(nu) & np.isfinite(error) & (error > 0)
    if not use.any():
        return math.nan, math.nan, 0, math.nan, math.nan
    weight = 1.0 / error[use] ** 2
    mean = float(np.sum(weight * nu[use]) / np.sum(weight))
    mean_error = 1.0 / math.sqrt(float(np.sum(weight)))
    shells = int(use.sum())
    if shells > 1:  # the shells scatter beyond their errors: the Particle Data Group's scale factor
        chi2_per_dof = float(np.sum(weight * (nu[use] - mean) ** 2)) / (shells - 1)
        mean_error *= math.sqrt(max(1.0, chi2_per_dof))
    return mean, mean_error, shells, float(k[use].min()), float(k[use].max())


def implied_viscosity(Q, Q_error, T, B, B_error):
    """The viscosity for which the prediction gives the measured B: (nu, error)."""
    implied = Q / (2.0 * B * T)
    return implied, implied * math.hypot(Q_error / Q, B_error / B)


def predicted_amplitude(Q, Q_error, T, nu, nu_error, B, B_error):
    """The predicted B, its error, and the measured B's ratio to it with its error."""
    predicted = Q / (2.0 * nu * T)
    predicted_error = predicted * math.hypot(Q_error / Q, nu_error / nu)
    ratio = B / predicted
    return predicted, predicted_error, ratio, ratio * math.hypot(B_error / B, predicted_error / predicted)


def read_kind(f, path, expected):
    kind = attr(f["gran_result"], "kind") if "gran_result" in f and "kind" in f["gran_result"].attrs else None
    if kind != expected:
        raise SystemExit(f"driven_check: error: {path}: /gran_result: expected kind '{expected}', found {kind!r}")


def check_files(structure_path, fit_path, currents_path, k_max, root="."):
    """One row per run<i> of the structure result, matched to the fit row and currents table of
    the same run<i> (the workflow gives both analyses the same runs in the same order)."""
    import h5py

    from structure_fit import read_table

    fits = {row["run"]: row for row in read_table(fit_path)}
    rows = []
    with h5py.File(structure_path, "r") as s, h5py.File(currents_path, "r") as c:
        read_kind(s, structure_path, "structure")
        read_kind(c, currents_path, "currents")
        runs = sorted((n for n in s if n.startswith("run") and "structure" in s[n]), key=lambda n: int(n[3:]))
        for name in runs:
            table = s[f"{name}/structure"]
            if f"{name}/viscosity" not in c:
                raise SystemExit(f"driven_check: error: {currents_path}: /{name}/viscosity: missing, but "
                                 f"{structure_path} has /{name}/structure (give both analyses the same runs)")
            viscosity = c[f"{name}/viscosity"]
            sources = [os.path.join(root, p) for p in attr(table, "source_file").split()]
            currents_sources = [os.path.join(root, p) for p in attr(c[f"{name}/currents"], "source_file").split()]
            if sorted(map(os.path.realpath, sources)) != sorted(map(os.path.realpath, currents_sources)):
                raise SystemExit(f"driven_check: error: /{name}: the structure table is of {sources}, the "
                                 f"currents table of {attr(c[f'{name}/currents'], 'source_file')}")
            if name not in fits:
                raise SystemExit(f"driven_check: error: {fit_path}: no row for {name}")
            N, T = int(attr(table, "particles")), float(attr(table, "temperature"))
            Q, Q_error = heating_rate(sources, int(attr(table, "first_frame")),
                                      int(attr(table, "last_frame")), N)
            nu, nu_error, shells, nu_k_min, nu_k_max = mean_viscosity(viscosity, k_max)
            row = {"run": name, "L": float(attr(table, "box_x")), "N": N,
                   "seeds": int(attr(table, "seeds")) if "seeds" in table.attrs else 1, "T": T, "Q": Q,
                   "Q_error": Q_error, "nu": nu, "nu_error": nu_error, "nu_shells": shells,
                   "nu_k_min": nu_k_min, "nu_k_max": nu_k_max, "B": fits[name]["B"],
                   "B_error": fits[name]["B_error"], **{col: math.nan for col in PREDICTED}}
            if not Q > 0:
                row["status"] = "no energy injected (not a driven run)"
            elif not (math.isfinite(row["B"]) and row["B"] > 0):
                row["status"] = "no positive B"
            else:
                row["nu_implied"], row["nu_implied_error"] = implied_viscosity(Q, Q_error, T, row["B"], row["B_error"])
                if shells == 0:
                    row["status"] = f"no shell with k <= {k_max:g} whose current decay the fit resolved"
                else:
                    (row["B_predicted"], row["B_predicted_error"], row["B_ratio"],
                     row["B_ratio_error"]) = predicted_amplitude(Q, Q_error, T, nu, nu_error, row["B"], row["B_error"])
                    row["status"] = "ok"
            rows.append(row)
    return rows


def write_table(rows, path):
    write_tsv(rows, path, COLUMNS)


def read_table(path):
    return read_tsv(path, integers=("N", "seeds", "nu_shells"))


def main(argv):
    parser = argparse.ArgumentParser(prog="driven_check.py", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("structure", help="gran-analyze structure result file (.h5)")
    parser.add_argument("fit", help="its Ornstein-Zernike fit table (structure_fit.py, .tsv)")
    parser.add_argument("currents", help="gran-analyze currents result file of the same runs (.h5)")
    parser.add_argument("--k-max", type=float, required=True,
                        help="largest k [1/sigma] of the shells whose nu(k) is averaged (the fit's k range)")
    parser.add_argument("-o", "--output", required=True, help="check table (.tsv)")
    args = parser.parse_args(argv)
    if not args.k_max > 0:
        parser.error(f"--k-max {args.k_max:g}: expected a positive wave number")
    for path in (args.structure, args.fit, args.currents):
        if not os.path.isfile(path):
            raise SystemExit(f"driven_check: error: {path}: no such file")
    try:
        rows = check_files(args.structure, args.fit, args.currents, args.k_max)
    except OSError as e:
        raise SystemExit(f"driven_check: error: cannot read an input ({e})")
    write_table(rows, args.output)
    for r in rows:
        print(f"{r['run']}: L = {r['L']:.4g}, Q = {r['Q']:.4g}, T = {r['T']:.4g}, nu = {r['nu']:.4g} +- "
              f"{r['nu_error']:.2g} ({r['nu_shells']} shells), B predicted {r['B_predicted']:.4g} +- "
              f"{r['B_predicted_error']:.2g}, measured {r['B']:.4g} +- {r['B_error']:.2g}, ratio "
              f"{r['B_ratio']:.3g} +- {r['B_ratio_error']:.2g}, nu implied {r['nu_implied']:.4g} ({r['status']})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
