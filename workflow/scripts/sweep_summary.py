"""Rule sweep_summary: the flow-field ratio (longest off-origin vector over the origin vector,
lag 0) of each vortex analysis of a sweep against one gran-sim option, beside a reference
value: summary.tsv, summary.md and figures/flow-ratio.png.

The ratio and its error are those gran-analyze vortex reports (for a state point with several
seeds, the ensemble's). A power law ratio = c K^s is fitted by weighted least squares in
log-log (the errors turned into errors of log ratio), and the K at which it reaches the
reference is read off it."""
import math
import os
import sys

sys.path.insert(0, snakemake.scriptdir)
from results import steady_temperature  # noqa: E402
import study  # noqa: E402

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

# Weighted fit of log ratio = log c + s log K.
xs = [math.log(r[parameter]) for r in rows]
ys = [math.log(r["ratio"]) for r in rows]
ws = [(r["ratio"] / r["ratio_error"]) ** 2 if r["ratio_error"] > 0 else 1.0 for r in rows]
fit = None
if len(rows) >= 2 and len(set(xs)) >= 2:
    sw = sum(ws)
    mx = sum(w * x for w, x in zip(ws, xs)) / sw
    my = sum(w * y for w, y in zip(ws, ys)) / sw
    sxx = sum(w * (x - mx) ** 2 for w, x in zip(ws, xs))
    slope = sum(w * (x - mx) * (y - my) for w, x, y in zip(ws, xs, ys)) / sxx
    intercept = my - slope * mx
    fit = (intercept, slope, math.sqrt(1.0 / sxx))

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
            cells.append(f"{row['ratio']:.4g} ± {row['ratio_error']:.2g}")
        elif isinstance(row[c], float):
            cells.append(f"{row[c]:.4g}")
        else:
            cells.append(str(row[c]))
    lines.append("| " + " | ".join(cells) + " |")
lines.append("")
if fit:
    intercept, slope, slope_error = fit
    crossing = math.exp((math.log(reference) - intercept) / slope) if slope != 0 else float("inf")
    lines += [f"Power law fitted to the ratios (weighted, log-log): ratio = {math.exp(intercept):.3g} "
              f"{parameter}^({slope:.3f} ± {slope_error:.2g}); it reaches {reference:g} at {parameter} = "
              f"{crossing:.3g}" + (" (an extrapolation beyond the sweep)." if not
                                   min(r[parameter] for r in rows) <= crossing <= max(r[parameter] for r in rows)
                                   else "."), ""]
with open(snakemake.output.summary, "w") as f:
    f.write("\n".join(lines) + "\n")

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(5, 3.6))
ks = [r[parameter] for r in rows]
ax.errorbar(ks, [r["ratio"] for r in rows], yerr=[r["ratio_error"] for r in rows], fmt="o", color="C0",
            capsize=3, label="ours")
if fit:
    grid = [min(ks) * (max(ks) / min(ks)) ** (i / 50) for i in range(51)]
    ax.plot(grid, [math.exp(fit[0]) * k ** fit[1] for k in grid], "-", color="C0", lw=1, alpha=0.6,
            label=f"fit, slope {fit[1]:.2f}")
ax.axhline(reference, color="k", ls="--", lw=1, label=f"{report['reference_label']} ({reference:g})")
ax.set_xscale("log", base=2)
ax.set_yscale("log")
ax.set_xlabel(parameter)
ax.set_ylabel("flow-field ratio (lag 0)")
ax.legend(fontsize=8)
fig.tight_layout()
os.makedirs(os.path.dirname(snakemake.output.figure) or ".", exist_ok=True)
fig.savefig(snakemake.output.figure, dpi=120)
