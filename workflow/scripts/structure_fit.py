#!/usr/bin/python3
"""Ornstein-Zernike fits of the transverse velocity structure factor, one per box.

Usage: structure_fit.py RESULT.h5 --k-max K -o FIT.tsv

Fits S_perp(k)/T = 1 + A / (1 + (k xi)^2) = 1 + B / (k^2 + kappa^2) (B = A / xi^2,
kappa = 1 / xi) to every run<i>/structure table of a gran-analyze structure result file over
the bins with k <= K (all non-empty bins from 2 pi / L up), weighted by their block errors
(scipy.optimize.curve_fit, absolute errors, widened by sqrt(chi^2/dof) when that exceeds 1),
and writes one row per table (COLUMNS; data-schema/results/structure.md, "Ornstein-Zernike
fit"). The report reads the table back (read_table) and tests whether xi and B depend on L
(versus_box).

Units: k and kappa 1/sigma, xi and L sigma, A dimensionless, B 1/sigma^2."""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results import read_tsv, write_tsv  # noqa: E402

COLUMNS = ["run", "L", "N", "seeds", "k_min", "k_max", "points", "B", "B_error", "kappa2", "kappa2_error",
           "A", "A_error", "xi", "xi_error", "xi_lower", "chi2", "dof", "chi2_per_dof", "status"]
RESOLVED = 2.0  # kappa^2 this many standard errors above 0 resolves xi; below, xi has a lower bound


def lorentzian(k, b, kappa2):
    """1 + B / (k^2 + kappa^2): the Ornstein-Zernike form with B = A / xi^2, kappa = 1 / xi, which
    stays well-conditioned when xi is beyond the box (kappa^2 -> 0, the pure 1 + B / k^2)."""
    return 1.0 + b / (k ** 2 + kappa2)


def fit_bins(k, y, error, k_max):
    """The fit of S_perp/T to the bins with k <= k_max and a finite, positive error.

    Returns a dict of the COLUMNS from k_min to status."""
    import numpy as np
    from scipy.optimize import curve_fit

    use = np.isfinite(k) & np.isfinite(y) & np.isfinite(error) & (error > 0) & (k <= k_max)
    k, y, error = k[use], y[use], error[use]
    row = {"k_min": float(k.min()) if k.size else math.nan, "k_max": float(k.max()) if k.size else math.nan,
           "points": int(k.size), **{c: math.nan for c in COLUMNS[COLUMNS.index("B"):COLUMNS.index("dof")]},
           "dof": int(k.size) - 2, "chi2_per_dof": math.nan}
    if k.size < 3:
        return {**row, "status": f"too few bins ({k.size}) below k = {k_max:g}"}
    # Start from 1/k^2 through the first bin, saturating at the first bin's k.
    start = (max(y[0] - 1.0, 1e-3) * 2 * k[0] ** 2, k[0] ** 2)
    try:
        (b, kappa2), cov = curve_fit(lorentzian, k, y, p0=start, sigma=error, absolute_sigma=True,
                                     bounds=([-np.inf, 0.0], [np.inf, np.inf]), maxfev=20000)
    except (RuntimeError, ValueError) as e:
        return {**row, "status": f"no fit ({e})"}
    chi2 = float(np.sum(((y - lorentzian(k, b, kappa2)) / error) ** 2))
    # A misfit beyond the bins' errors (chi^2/dof > 1) widens the parameters' errors by
    # sqrt(chi^2/dof), the Particle Data Group's scale factor, so that the tests of L-dependence
    # do not read the form's misfit as a difference between boxes.
    cov = cov * max(1.0, chi2 / row["dof"]) if row["dof"] > 0 else cov
    b_error, kappa2_error = (float(x) for x in np.sqrt(np.diag(cov)))
    row.update(B=float(b), B_error=b_error, kappa2=float(kappa2), kappa2_error=kappa2_error, chi2=chi2,
               chi2_per_dof=chi2 / row["dof"])
    if not kappa2 > RESOLVED * kappa2_error:
        return {**row, "xi_lower": float(1.0 / math.sqrt(kappa2 + RESOLVED * kappa2_error)),
                "status": "xi unresolved"}
    a = b / kappa2
    # Error propagation through A = B / kappa^2, xi = kappa^-1, with the fit's covariance.
    grad = np.array([1.0 / kappa2, -b / kappa2 ** 2])
    return {**row, "A": float(a), "A_error": float(math.sqrt(grad @ cov @ grad)),
            "xi": float(kappa2 ** -0.5), "xi_error": float(0.5 * kappa2_error * kappa2 ** -1.5), "status": "ok"}


def fit_file(path, k_max):
    """One fit row per run<i>/structure table of a structure result file, in run order."""
    import h5py

    rows = []
    with h5py.File(path, "r") as f:
        kind = f["gran_result"].attrs.get("kind") if "gran_result" in f else None
        if isinstance(kind, bytes):
            kind = kind.decode()
        if kind != "structure":
            raise SystemExit(f"structure_fit: error: {path}: /gran_result: expected kind 'structure', "
                             f"found {kind!r}")
        runs = sorted((name for name in f if name.startswith("run") and "structure" in f[name]),
                      key=lambda name: int(name[3:]))
        if not runs:
            raise SystemExit(f"structure_fit: error: {path}: no run<i>/structure table")
        for name in runs:
            table = f[name]["structure"]
            attrs = table.attrs
            for needed in ("k", "s_perp_over_T", "s_perp_over_T_error"):
                if needed not in table:
                    raise SystemExit(f"structure_fit: error: {path}: /{name}/structure/{needed}: expected a column")
            fit = fit_bins(table["k"][()], table["s_perp_over_T"][()], table["s_perp_over_T_error"][()], k_max)
            rows.append({"run": name, "L": float(attrs["box_x"]), "N": int(attrs["particles"]),
                         "seeds": int(attrs["seeds"]) if "seeds" in attrs else 1, **fit})
    return rows


def write_table(rows, path):
    write_tsv(rows, path, COLUMNS)


def read_table(path):
    return read_tsv(path, integers=("N", "seeds", "points", "dof"))


def versus_box(rows, column):
    """Whether a fitted column ("xi" or "B") depends on L, over the rows where it has a finite,
    positive error ("xi": status ok; "B": every fit).

    Returns {"boxes", "mean", "mean_error", "chi2", "dof", "p"} for the hypothesis of one value
    for every box (weighted mean, chi^2 test), plus "slope", "slope_error" of the weighted
    straight line column = c + slope ln(L/sigma) (NaN with fewer than 3 boxes); None with fewer
    than 2 boxes."""
    import numpy as np
    from scipy.stats import chi2 as chi2_distribution

    usable = [r for r in rows if math.isfinite(r[column]) and math.isfinite(r[column + "_error"])
              and r[column + "_error"] > 0]
    if len(usable) < 2:
        return None
    value = np.array([r[column] for r in usable])
    error = np.array([r[column + "_error"] for r in usable])
    weight = 1.0 / error ** 2
    mean = float(np.sum(weight * value) / np.sum(weight))
    chi2 = float(np.sum(weight * (value - mean) ** 2))
    dof = len(usable) - 1
    out = {"boxes": len(usable), "mean": mean, "mean_error": float(1.0 / math.sqrt(np.sum(weight))),
           "chi2": chi2, "dof": dof, "p": float(chi2_distribution.sf(chi2, dof)),
           "slope": math.nan, "slope_error": math.nan}
    if len(usable) >= 3:
        (slope, _), cov = np.polyfit(np.log([r["L"] for r in usable]), value, 1, w=1.0 / error, cov="unscaled")
        out["slope"], out["slope_error"] = float(slope), float(math.sqrt(cov[0, 0]))
    return out


def independent_of_box(test):
    """The verdict of versus_box: one value fits (p >= 0.05) and the slope is below 2 errors."""
    return test["p"] >= 0.05 and not abs(test["slope"]) >= 2 * test["slope_error"]


def main(argv):
    parser = argparse.ArgumentParser(prog="structure_fit.py", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("result", help="gran-analyze structure result file (.h5)")
    parser.add_argument("--k-max", type=float, required=True, help="largest k of the fit [1/sigma]")
    parser.add_argument("-o", "--output", required=True, help="fit table (.tsv)")
    args = parser.parse_args(argv)
    if not args.k_max > 0:
        parser.error(f"--k-max {args.k_max:g}: expected a positive wave number")
    try:
        rows = fit_file(args.result, args.k_max)
    except OSError as e:
        raise SystemExit(f"structure_fit: error: {args.result}: cannot read ({e})")
    write_table(rows, args.output)
    for r in rows:
        print(f"{r['run']}: L = {r['L']:.4g}, B = {r['B']:.4g} +- {r['B_error']:.2g}, A = {r['A']:.4g} +- "
              f"{r['A_error']:.2g}, xi = {r['xi']:.4g} +- {r['xi_error']:.2g} (lower bound {r['xi_lower']:.4g}), "
              f"chi2/dof = {r['chi2_per_dof']:.3g} ({r['status']})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
