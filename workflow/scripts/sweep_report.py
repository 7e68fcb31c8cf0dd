"""Rule sweep_report: report.md, sweep.tsv and figures/sweep.png of a sweep of any gran-sim
option (report kind `sweep`): per state point the temperature T, Z = P/(nT), G, the
flow-field ratio, S_perp(k)/T at the box's smallest k and the amplitude B of its
Ornstein-Zernike fit, against the swept option.

The numbers are those of three analyses of the sweep's state points, each given the files of
every seed (`--ensemble` when a point has several): `pressure` (T, Z, G and the elastic
hard-disk Z and G at each point's packing), `vortex` (the lag-0 ratio of the longest
off-origin vector to the origin vector) and `structure` (S_perp/T; the fit of
scripts/structure_fit.py over k <= structure_fit_k_max). Each state's table is matched to its
state point by its first trajectory (runs/POINT/seedS.h5md). Errors are one standard error
from blocks of consecutive frames within each seed, pooled over the seeds (gran-analyze
--ensemble), so they hold the scatter between seeds.

Units: T m v0^2, B 1/sigma^2; Z, G, the ratio and S_perp/T are dimensionless."""
import os
import sys

sys.path.insert(0, snakemake.scriptdir)
from report_parts import figures_section, fmt, run_times_section  # noqa: E402
from structure_fit import fit_file  # noqa: E402

COLUMNS = ["point", "value", "seeds", "T", "T_error", "Z", "Z_error", "Z_elastic", "G", "G_error", "G_elastic",
           "ratio", "ratio_error", "S_perp_kmin", "S_perp_kmin_error", "k_min", "B", "B_error", "fit_status"]


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def point_of(source):
    """The state point of a table, from its first trajectory runs/POINT/seedS.h5md."""
    return text(source).split()[0].replace(os.sep, "/").split("/")[-2]


def swept_value(config, point, parameter):
    value = config["runs"][point]["sim"][parameter]
    if isinstance(value, dict):
        with open(f"calibration/{value['calibrated']}.value") as f:
            return float(f.read())
    return float(value)


def read_rows(config, inputs):
    """One dict of COLUMNS per state point, in order of the swept value."""
    import h5py
    import numpy as np

    report = config["report"]
    rows = {}
    with h5py.File(inputs.pressure, "r") as f:
        table = f["runs"]
        for i in range(len(table["L"])):
            point = point_of(table.attrs[f"source_{i}"])
            rows[point] = {"point": point, "value": swept_value(config, point, report["parameter"]),
                           "seeds": int(table["seeds"][i]) if "seeds" in table else 1,
                           **{c: float(table[c][i]) for c in
                              ("T", "T_error", "Z", "Z_error", "Z_elastic", "G", "G_error", "G_elastic")}}
    with h5py.File(inputs.vortex, "r") as f:
        for run in (k for k in f.keys() if k.startswith("run")):
            lag0 = f[f"{run}/lag0"]
            rows[point_of(lag0.attrs["source_file"])].update(
                ratio=float(lag0.attrs["ratio"]), ratio_error=float(lag0.attrs["ratio_error"]))
    fits = {row["run"]: row for row in fit_file(inputs.structure, report["structure_fit_k_max"])}
    with h5py.File(inputs.structure, "r") as f:
        for run in (k for k in f.keys() if k.startswith("run")):
            table = f[f"{run}/structure"]
            first = int(np.argmax(table["wave_vectors"][()] > 0))
            fit = fits[run]
            rows[point_of(table.attrs["source_file"])].update(
                S_perp_kmin=float(table["s_perp_over_T"][first]),
                S_perp_kmin_error=float(table["s_perp_over_T_error"][first]), k_min=float(table["k"][first]),
                B=fit["B"], B_error=fit["B_error"], fit_status=fit["status"])
    return sorted(rows.values(), key=lambda r: r["value"])


def write_table(rows, path):
    with open(path, "w") as f:
        f.write("\t".join(COLUMNS) + "\n")
        for row in rows:
            f.write("\t".join(f"{row[c]:.6g}" if isinstance(row[c], float) else str(row[c]) for c in COLUMNS) + "\n")


PANELS = [("T", r"$T\ [m v_0^2]$", None), ("Z", r"$Z = P/(nT)$", "Z_elastic"), ("G", r"$G$", "G_elastic"),
          ("ratio", "flow-field ratio (lag 0)", None), ("S_perp_kmin", r"$S_\perp(k_{min})/T$", None),
          ("B", r"$B\ [\sigma^{-2}]$ (Ornstein-Zernike)", None)]


def draw(rows, parameter, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    xs = [r["value"] for r in rows]
    fig, axes = plt.subplots(2, 3, figsize=(11, 6.2), sharex=True)
    for ax, (key, label, elastic) in zip(axes.flat, PANELS):
        ax.errorbar(xs, [r[key] for r in rows], yerr=[r[key + "_error"] for r in rows], fmt="o-", color="C0",
                    linewidth=0.8, capsize=3, label="ours")
        if elastic:
            ax.plot(xs, [r[elastic] for r in rows], "k--", linewidth=0.8, label="elastic hard disks")
            ax.legend(fontsize=7)
        if key == "S_perp_kmin":
            ax.axhline(1.0, color="k", linestyle="--", linewidth=0.8)
        ax.set_ylabel(label)
    for ax in axes[1]:
        ax.set_xlabel(parameter)
    fig.suptitle(f"Against {parameter}: mean of the seeds, one standard error", fontsize=10)
    fig.tight_layout()
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_report(config, inputs, rows, path):
    report = config["report"]
    parameter = report["parameter"]
    k_max = report["structure_fit_k_max"]
    lines = [f"# gran sweep report ({config['study']}): against {parameter}", "",
             f"Each row is one state point of the sweep, its seeds pooled (gran-analyze --ensemble): T, Z and G from "
             f"the pressure analysis `{report['pressure']}` (G = (Z - 1) / (1 + e_eff), paper eq. 4, data-schema/results/"
             f"pressure.md; the elastic hard-disk values at the point's packing), the flow-field ratio from the vortex "
             f"analysis `{report['vortex']}` (lag 0, longest off-origin vector over the origin vector), and from the "
             f"structure analysis `{report['structure']}` S_perp(k)/T at the box's smallest k (1 for elastic disks) "
             f"and the amplitude B of the Ornstein-Zernike fit S_perp/T = 1 + B / (k^2 + xi^-2) over k <= {k_max:g}/sigma "
             "(workflow/scripts/structure_fit.py). Errors are one standard error from blocks within each seed, "
             "pooled over the seeds. Units: sigma, v0, m. The numbers are in sweep.tsv.", "",
             f"| state point | {parameter} | seeds | T | Z (elastic) | G (elastic) | flow-field ratio | "
             "S_perp/T at k_min (k_min, 1/sigma) | B (sigma^-2) |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        fit = fmt(r["B"], r["B_error"], 3) if r["fit_status"] in ("ok", "xi unresolved") else r["fit_status"]
        lines.append(f"| {r['point']} | {r['value']:.4g} | {r['seeds']} | {fmt(r['T'], r['T_error'])} | "
                     f"{fmt(r['Z'], r['Z_error'])} ({r['Z_elastic']:.4f}) | {fmt(r['G'], r['G_error'])} "
                     f"({r['G_elastic']:.4f}) | {fmt(r['ratio'], r['ratio_error'], 3)} | "
                     f"{fmt(r['S_perp_kmin'], r['S_perp_kmin_error'], 3)} ({r['k_min']:.3g}) | {fit} |")
    lines += [""] + figures_section(config, ["figures/sweep.png"]) + run_times_section(inputs.runs)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


rows = read_rows(snakemake.config, snakemake.input)
write_table(rows, snakemake.output.table)
draw(rows, snakemake.config["report"]["parameter"], snakemake.output.figure)
write_report(snakemake.config, snakemake.input, rows, snakemake.output.report)
