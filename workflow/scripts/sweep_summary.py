"""Rule sweep_summary: the flow-field ratio (longest off-origin vector over the origin vector,
lag 0) of each vortex analysis of a sweep against one gran-sim option, beside a reference
value: summary.tsv, summary.md and figures/flow-ratio.png.

The ratio and its error are those gran-analyze vortex reports (for a state point with several
seeds, the ensemble's). A power law ratio = c K^s is fitted by weighted least squares in
log-log (the errors turned into errors of log ratio), with its chi^2/dof, and the K at which
it reaches the reference is read off it; where one power law does not describe the points
(chi^2 probability below sweep_fit.POOR_FIT_PROBABILITY), the K comes from interpolation
between the two points that bracket the reference (sweep_fit.py)."""
import math
import os
import sys

sys.path.insert(0, snakemake.scriptdir)
from report_parts import fmt  # noqa: E402
from results import steady_temperature  # noqa: E402
import study  # noqa: E402
import sweep_fit  # noqa: E402

config = snakemake.config
report = config["report"]
parameter = report["parameter"]


def attr(obj, name):
    value = obj.attrs[name]
    return value.item() if hasattr(value, "item") else value


def lag0(path):
    """(ratio, error, seeds) of the first lag of a vortex result file."""
    import h5py
    with h5py.File(path, "r") as f:
        lags = sorted((k for k in f["run0"].keys() if k.startswith("lag")), key=lambda k: int(k[3:]))
        table = f[f"run0/{lags[0]}"]
        seeds = int(attr(table, "seeds")) if "seeds" in table.attrs else None
        return float(attr(table, "ratio")), float(attr(table, "ratio_error")), seeds


rows = []
for name, path in zip(report["analyses"], snakemake.input.results):
    point_name = config["analyses"][name]["runs"][0]
    point = config["runs"][point_name]
    files = [f"runs/{point_name}/seed{s}.h5md" for s in study.seeds(point)]
    temperatures = [steady_temperature(p) for p in files]
    mean_t = sum(temperatures) / len(temperatures)
    calibrated = {option: float(open(f"calibration/{cal}.value").read())
                  for option, cal in study.calibration_refs(point["sim"]).items()}
    ratio, error, seeds = lag0(path)
    rows.append({"analysis": name, parameter: point["sim"][parameter], "seeds": seeds or len(files),
                 **{f"{k} (calibrated)": v for k, v in calibrated.items()},
                 "T": mean_t, "ratio": ratio, "ratio_error": error})
rows.sort(key=lambda r: r[parameter])
columns = list(rows[0].keys())
with open(snakemake.output.table, "w") as f:
    f.write("\t".join(columns) + "\n")
    for row in rows:
        f.write("\t".join(f"{row[c]:.6g}" if isinstance(row[c], float) else str(row[c]) for c in columns) + "\n")

ks = [r[parameter] for r in rows]
fit = sweep_fit.fit_power_law(ks, [r["ratio"] for r in rows], [r["ratio_error"] for r in rows])

reference = report["reference"]
lines = [f"# Flow-field ratio against {parameter} ({config['study']})", "",
         f"Lag-0 ratio of the longest off-origin vector to the origin vector (gran-analyze vortex), "
         f"{report['reference_label']}: {reference:g}. T is the steady temperature (second half of each "
         "run), averaged over seeds.", "",
         "| " + " | ".join(c for c in columns if c not in ("analysis", "ratio_error")) + " |",
         "|" + "---|" * (len(columns) - 2)]
for row in rows:
    cells = []
    for c in columns:
        if c in ("analysis", "ratio_error"):
            continue
        if c == "ratio":
            cells.append(fmt(row['ratio'], row['ratio_error']))
        elif isinstance(row[c], float):
            cells.append(f"{row[c]:.4g}")
        else:
            cells.append(str(row[c]))
    lines.append("| " + " | ".join(cells) + " |")
lines.append("")
reference_k = None
if fit:
    within = lambda k: min(ks) <= k <= max(ks)  # noqa: E731
    crossing = sweep_fit.fit_crossing(fit, reference)
    chi2_text = (f"chi^2/dof = {fit['chi2']:.3g}/{fit['dof']}" +
                 (f" (probability {fit['probability']:.2g})" if fit["dof"] > 0 else ""))
    lines.append(f"Power law fitted to the ratios (weighted, log-log): ratio = {math.exp(fit['intercept']):.3g} "
                 f"{parameter}^({fmt(fit['slope'], fit['slope_error'])}), {chi2_text}.")
    if crossing:
        lines.append(f"It reaches {reference:g} at {parameter} = {fmt(*crossing)}" +
                     (" (an extrapolation beyond the sweep)." if not within(crossing[0]) else "."))
    poor = fit["dof"] > 0 and fit["probability"] < sweep_fit.POOR_FIT_PROBABILITY
    local = sweep_fit.local_crossing(ks, [r["ratio"] for r in rows], [r["ratio_error"] for r in rows],
                                     reference)
    if local:
        k, k_error, below, above = local
        lines.append(("One power law does not describe the points, so the crossing comes from the two "
                      "that bracket it: " if poor else "Interpolated between the two points that bracket it: ")
                     + f"{parameter} = {fmt(k, k_error)} (between {below:g} and {above:g}, "
                     "straight line in log-log).")
        reference_k = (k, k_error) if poor else crossing
    else:
        lines.append(f"No two neighbouring points of the sweep bracket {reference:g}" +
                     ("; the fit's crossing is the only estimate, and one power law does not describe "
                      "the points." if poor else "."))
        reference_k = None if poor else crossing
    lines.append("")
if reference_k:
    extrapolated = not min(ks) <= reference_k[0] <= max(ks)
    lines += [f"**Answer:** the ratio reaches {reference:g} at {parameter} = {fmt(*reference_k)}"
              + (" (extrapolated beyond the sweep)." if extrapolated else "."), ""]
with open(snakemake.output.summary, "w") as f:
    f.write("\n".join(lines) + "\n")

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(5, 3.6))
ax.errorbar(ks, [r["ratio"] for r in rows], yerr=[r["ratio_error"] for r in rows], fmt="o", color="C0",
            capsize=3, label="ours")
if fit:
    grid = [min(ks) * (max(ks) / min(ks)) ** (i / 50) for i in range(51)]
    ax.plot(grid, [math.exp(fit["intercept"]) * k ** fit["slope"] for k in grid], "-", color="C0", lw=1,
            alpha=0.6, label=f"fit, slope {fit['slope']:.2f}, chi²/dof {fit['chi2']:.1f}/{fit['dof']}")
if reference_k:
    ax.errorbar([reference_k[0]], [reference], xerr=[reference_k[1]], fmt="s", color="C3", capsize=3,
                label=f"{parameter} = {reference_k[0]:.3g}")
ax.axhline(reference, color="k", ls="--", lw=1, label=f"{report['reference_label']} ({reference:g})")
ax.set_xscale("log", base=2)
ax.set_yscale("log")
ax.set_xlabel(parameter)
ax.set_ylabel("flow-field ratio (lag 0)")
ax.legend(fontsize=8)
fig.tight_layout()
os.makedirs(os.path.dirname(snakemake.output.figure) or ".", exist_ok=True)
fig.savefig(snakemake.output.figure, dpi=120)
