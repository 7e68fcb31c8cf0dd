"""Paper Fig. 2: G as a function of the box size L (log2 axis), with the fit lines.

Input: result files of `gran-analyze pressure` (.h5). Draws every run's G +- error, each fit
stored in /fit (one line per fit range), the paper's two fits (L0 = 52 sigma: dotted, all four
boxes, G = 1.3 - 0.04 log2(L/L0); solid grey, three largest, G = 1.295 - 0.038 log2(L/L0)) and
the G of elastic hard disks at each packing fraction nu of the runs (/runs/G_elastic; files
older than schema 1.3 hold only the nu = 0.5 value, drawn when every run is at nu = 0.5). Fit
ranges that select the same boxes (`all` and `largest=3` of a three-box study) are one fit,
drawn once and named by both. The log2 L axis is labelled at every box.

--x KEY plots G (or, with --y, Z or T) against a gran-sim parameter of the runs instead, read
from the trajectories the result names (/runs @source_<i>; looked for as stored, beside the
result file, and one directory up), with the elastic hard-disk value at each run's packing.
Runs that all share one L are plotted against the parameter that differs between them without
--x.
"""

import sys

from gran_plot._common import bad_figure_output, fail, figure_parser, open_result, save_figure

FIGURE = "pressure"
QUANTITIES = {"G": "G (virial)", "Z": "Z (virial)", "T": "T"}
PAPER_L0 = 52.0
PAPER_FITS = (("paper, all four boxes", 1.3, -0.04, ":"),
              ("paper, three largest", 1.295, -0.038, "-"))


def elastic_references(path, table):
    """{nu: G of elastic hard disks} for the runs of one /runs table."""
    nus = table["nu"][()] if "nu" in table else []
    if "G_elastic" in table:
        return {round(float(nu), 4): float(g) for nu, g in zip(nus, table["G_elastic"][()])
                if g == g}
    old = table.attrs.get("elastic_G_reference")  # schema < 1.3: the nu = 0.5 value only
    if old is not None and len(nus) and all(abs(nu - 0.5) < 5e-4 for nu in nus):
        return {0.5: float(old)}
    return {}


def read(paths):
    """Rows {L, G, G_error, ..., result, source} of the /runs tables, fits (label, a, b, L0,
    Lmin, Lmax, runs) and the elastic references {nu: G} from the result files."""
    import numpy as np

    rows, fits, elastic = [], [], {}
    for path in paths:
        with open_result(FIGURE, path, "pressure") as f:
            if "runs" not in f:
                raise SystemExit(fail(FIGURE, f"{path}: /runs: expected the runs table, found none"))
            table = f["runs"]
            for name in ("L", "G", "G_error"):
                if name not in table:
                    raise SystemExit(fail(FIGURE, f"{path}: /runs/{name}: expected a column, found none"))
            count = len(table["L"])
            columns = {name: table[name][()] if name in table else np.full(count, np.nan) for name in
                       ("L", "G", "G_error", "G_omega", "G_omega_error", "Z", "Z_error", "T", "T_error",
                        "G_elastic", "Z_elastic")}
            for i in range(count):
                source = table.attrs.get(f"source_{i}", "")
                rows.append({**{name: float(column[i]) for name, column in columns.items()}, "result": path,
                             "source": source.decode() if isinstance(source, bytes) else str(source)})
            elastic.update(elastic_references(path, table))
            if "fit" in f:
                fit = f["fit"]
                for s in range(len(fit["a"])):
                    label = fit.attrs.get(f"range_{s}", str(s))
                    if isinstance(label, bytes):
                        label = label.decode()
                    fits.append((label, fit["a"][s], fit["b"][s], fit["L0"][s],
                                 fit["L_min"][s], fit["L_max"][s], fit["runs"][s]))
    if not rows:
        raise SystemExit(fail(FIGURE, "no runs in the input files"))
    return rows, fits, elastic


def distinct_fits(fits):
    """The fits with one entry per set of runs: fit ranges that select the same boxes (e.g.
    `all` and `largest=3` of a three-box study) are the same fit, drawn once and named by
    every range."""
    merged = {}
    for label, a, b, l0, lmin, lmax, runs in fits:
        key = (lmin, lmax, runs, l0)
        if key in merged:
            merged[key][0].append(label)
        else:
            merged[key] = ([label], a, b, l0, int(runs))
    return list(merged.values())


def box_axis(ax, boxes, low, high):
    """The log2 L axis, labelled at every box of the study."""
    from matplotlib.ticker import FixedLocator, NullLocator

    ticks = sorted(set(round(b, 1) for b in boxes))
    ax.set_xscale("log", base=2)
    ax.xaxis.set_major_locator(FixedLocator(ticks))
    ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xticklabels([f"{t:.4g}" for t in ticks])
    ax.set_xlim(low, high)
    ax.set_xlabel(r"$L/\sigma$ (log$_2$ axis)")


def against_box(ax, rows, fits, elastic, args):
    """Fig. 2: G (or Z, T) against the box size, with the fits and references."""
    import numpy as np

    boxes = np.array([r["L"] for r in rows])
    low, high = min(boxes.min(), PAPER_L0) / 1.2, boxes.max() * 1.2
    ax.errorbar(boxes, [r[args.y] for r in rows], yerr=[r[args.y + "_error"] for r in rows], fmt="o",
                color="C0", capsize=3, label=QUANTITIES[args.y])
    if args.g_omega:
        ax.errorbar(boxes, [r["G_omega"] for r in rows], yerr=[r["G_omega_error"] for r in rows], fmt="s",
                    mfc="none", color="C0", capsize=3, label="G_omega (collision rate)")
    line = np.geomspace(low, high, 100)
    if args.y == "G":
        for k, (labels, a, b, l0, runs) in enumerate(distinct_fits(fits)):
            same = f" (the same {runs} boxes)" if len(labels) > 1 else ""
            ax.plot(line, a + b * np.log2(line / l0), color=f"C{k + 1}",
                    label=f"fit {' = '.join(labels)}{same}: {a:.3f} {'-' if b < 0 else '+'} {abs(b):.3f} "
                          f"log2(L/{l0:.3g})")
        if not args.no_paper:
            for label, a, b, style in PAPER_FITS:
                ax.plot(line, a + b * np.log2(line / PAPER_L0), style, color="0.45", label=label)
        for nu, g_elastic in sorted(elastic.items()):
            ax.axhline(g_elastic, color="k", linestyle="--", linewidth=0.8,
                       label=f"elastic hard disks, nu = {nu:g}: G = {g_elastic:.4f}")
    box_axis(ax, boxes, low, high)


def against_parameter(ax, rows, key, args):
    """G, Z or T against a gran-sim parameter of the runs, with the elastic value of each run's
    packing for G and Z."""
    from . import _parameters

    sets = [_parameters.read(FIGURE, r["result"], r["source"]) for r in rows]
    key = _parameters.resolve(FIGURE, "--x", key, sets)
    xs = [p.get(key) for p in sets]
    if not all(isinstance(x, (int, float)) for x in xs):
        raise SystemExit(fail(FIGURE, f"--x {key}: not a number in every input ({', '.join(map(str, xs))})", 2))
    order = sorted(range(len(rows)), key=lambda i: xs[i])
    ax.errorbar([xs[i] for i in order], [rows[i][args.y] for i in order],
                yerr=[rows[i][args.y + "_error"] for i in order], fmt="o-", linewidth=0.8, color="C0",
                capsize=3, label=QUANTITIES[args.y])
    if args.y in ("G", "Z"):
        reference = [rows[i][args.y + "_elastic"] for i in order]
        if all(v == v for v in reference):
            ax.plot([xs[i] for i in order], reference, "k--", linewidth=0.8,
                    label="elastic hard disks at each run's nu")
    ax.set_xlabel(_parameters.short([key])[0] + f" ({key})")
    return key


def main(argv):
    parser = figure_parser("pressure", __doc__)
    parser.add_argument("--x", metavar="KEY", default=None,
                        help="plot against this gran-sim parameter of the runs (a /parameters key such as "
                             "restitution/epsilon, or its last part, epsilon) instead of L; default: L, or "
                             "the one parameter that differs between runs that share one L")
    parser.add_argument("--y", choices=sorted(QUANTITIES), default="G",
                        help="G = P/(n T) - 1 (default), Z = P/(n T) or the temperature T [m v0^2]")
    parser.add_argument("--no-paper", action="store_true", help="leave out the paper's fit lines")
    parser.add_argument("--g-omega", action="store_true",
                        help="also draw G_omega, the estimate from the collision rate (open symbols)")
    parser.add_argument("--title", default=None, help="figure title")
    args = parser.parse_args(argv)
    bad = bad_figure_output(FIGURE, args.output)
    if bad is not None:
        return bad

    import matplotlib.pyplot as plt

    from . import _parameters

    rows, fits, elastic = read(args.results)
    x = args.x
    if x is None and len(rows) > 1 and len({round(r["L"], 6) for r in rows}) == 1:
        sets = [_parameters.read(FIGURE, r["result"], r["source"], required=False) for r in rows]
        keys = _parameters.differing(sets) if None not in sets else []
        if keys:
            x = keys[0]
            others = f"; also differing: {', '.join(keys[1:])}" if keys[1:] else ""
            print(f"gran-plot pressure: note: the runs share L = {rows[0]['L']:.4g}; plotted against {x} "
                  f"(--x chooses{others})", file=sys.stderr)
    fig, ax = plt.subplots(figsize=(5.0, 3.8))
    if x is None:
        against_box(ax, rows, fits, elastic, args)
        what = f"{len(rows)} runs, {len(fits)} fits"
    else:
        what = f"{len(rows)} runs against {against_parameter(ax, rows, x, args)}"
    ax.set_ylabel({"G": r"$G(\nu)$", "Z": r"$Z = P/(nT)$", "T": r"$T\ [m v_0^2]$"}[args.y])
    if args.title:
        ax.set_title(args.title)
    ax.legend(fontsize=7, loc="best")
    save_figure("pressure", fig, args.output, what=what)
    return 0
