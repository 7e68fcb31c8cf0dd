"""Sections shared by the paper report (report.py) and the sweep report (sweep_report.py):
the figures, shown inline with a caption each, the run times and the analysis times, the
caveat on error bars from few blocks, and how a number and its error are written."""
import glob
import math
import os

from results import benchmark_seconds, calibration_times, run_times

# What each gran-plot figure (by its command) and gran-analyze snapshot shows.
CAPTIONS = {
    "corr": "velocity correlations <v1par v2par>/T and <v1perp v2perp>/T against the separation r "
            "(gran-plot corr)",
    "pressure": "G against the box size L, log2 axis labelled at every box, with the fits of G = a + b "
                "log2(L/L0) (fit ranges that select the same boxes are one line, named by each) and the "
                "paper's (gran-plot pressure)",
    "collisions": "distribution of collision velocities v_c/sqrt(T) against the elastic molecular-chaos "
                  "curve (gran-plot collisions)",
    "vortex": "the average flow field around a particle moving along +x (gran-plot vortex); + marks a "
              "vortex centre only where the circulation of u around it has the sense of its half and is "
              "at least 4 times its block error, so pure noise (the elastic field) shows none",
    "structure": "velocity structure factors S_par(k)/T and S_perp(k)/T (gran-plot structure)",
    "currents": "transverse current correlations C_perp(k, t)/C_perp(k, 0) of the smallest shells with the "
                "fitted exp(-nu k^2 t), and the shear viscosity nu(k) against k (gran-plot currents)",
    "snapshot": "a frame of the run, the disks coloured by their velocity (gran-analyze snapshot, --color)",
    "sweep": "T, Z, G, the flow-field ratio, S_perp/T at the smallest k and its fitted amplitude B against "
             "the swept option, one standard error; dashed: elastic hard disks (and S_perp/T = 1)",
}


def figures_section(config, paths):
    """## Figures: every figure of `paths` (figures/NAME.png) as an image relative to the report,
    captioned by what it shows."""
    lines = ["## Figures", ""]
    for path in paths:
        name = os.path.splitext(os.path.basename(path))[0]
        command = (config["figures"].get(name) or config["analyses"].get(name) or {}).get("command", name)
        caption = f"{name}: {CAPTIONS[command]}" if command in CAPTIONS else name
        lines += [f"![{caption}]({path})", ""]
    return lines


def run_times_section(runs):
    """## Run times: wall time and collision rate of every run and calibration trial."""
    rows = run_times(runs) + calibration_times()
    timed = [r[3] for r in rows if r[3] is not None]
    lines = ["## Run times", "",
             f"gran-sim wall time per run on this machine ({os.cpu_count()} cores; Snakemake runs jobs "
             f"side by side up to its --cores), {sum(timed) / 60:.1f} min summed over runs. Collisions "
             "include equilibration. Runs from benchmarks/runs/, calibration trials from "
             "calibration/*/trials.tsv; a run continued after an interruption (resumed) is not "
             "timed, its benchmark having timed only the last attempt.", "",
             "| run | N | collisions | wall time (s) | collisions/s |", "|---|---|---|---|---|"]
    for name, n, collisions, seconds in rows:
        wall = f"{seconds:.1f}" if seconds is not None else "-"
        rate = f"{collisions / seconds:.3g}" if seconds else "-"
        lines.append(f"| {name} | {n} | {collisions:.3g} | {wall} | {rate} |")
    return lines + [""]


def analysis_times_section(config):
    """## Analysis times: wall time of every gran-analyze job (benchmarks/analyses/), an analysis
    run as parts summed over its parts and its merge."""
    lines = ["## Analysis times", "",
             "gran-analyze wall time per analysis on this machine (benchmarks/analyses/; an analysis split "
             "into parts: the sum over its part jobs and the merge, which ran side by side).", "",
             "| analysis | command | runs | wall time (s) |", "|---|---|---|---|"]
    for name, analysis in config["analyses"].items():
        parts = sorted(glob.glob(os.path.join("benchmarks", "analyses", name, "part*.tsv")))
        times = [benchmark_seconds(path) for path in parts + [os.path.join("benchmarks", "analyses", name + ".tsv")]]
        timed = [t for t in times if t is not None]
        wall = f"{sum(timed):.1f}" if timed else "-"
        lines.append(f"| {name} | {analysis['command']} | {', '.join(analysis['runs'])} | {wall} |")
    return lines + [""]


def fmt(value, error=None, digits=4):
    """A value with its error to the error's second significant digit ("1.2004 ± 0.0046"); without
    a finite, positive error, the value to `digits` significant digits; "-" for no value."""
    if not math.isfinite(value):
        return "-"
    if error is None or not math.isfinite(error) or error <= 0:
        return f"{value:.{digits}g}"
    decimals = max(0, 1 - math.floor(math.log10(error)))
    return f"{value:.{decimals}f} ± {error:.{decimals}f}"


def few_blocks_caveat(runs):
    """The uncertainty of the error bars of boxes whose errors rest on fewer than 10 blocks."""
    if "blocks" not in runs:
        return ""
    seeds = runs["seeds"] if "seeds" in runs else [1] * len(runs["blocks"])
    few = [(box, int(b) * int(s)) for box, b, s in zip(runs["L"], runs["blocks"], seeds) if int(b) * int(s) < 10]
    if not few:
        return ""
    listed = ", ".join(f"L = {box:.1f} ({k} blocks, {100 / math.sqrt(2 * (k - 1)):.0f} %)" for box, k in few)
    return (" An error from K blocks is itself uncertain by 1/sqrt(2 (K - 1)), so these error bars are "
            f"rough: {listed}; the result file's run<i>/blocking table shows the errors at every block length.")
