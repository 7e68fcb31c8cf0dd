"""Paper Fig. 2: G as a function of the box size L (log2 axis), with the fit lines.

Input: result files of `gran-analyze pressure` (.h5). Draws every run's G +- error, each fit
stored in /fit (one line per fit range), the paper's two fits (L0 = 52 sigma: dotted, all four
boxes, G = 1.3 - 0.04 log2(L/L0); solid grey, three largest, G = 1.295 - 0.038 log2(L/L0)) and
the G of elastic hard disks at each packing fraction nu of the runs (/runs/G_elastic; files
older than schema 1.3 hold only the nu = 0.5 value, drawn when every run is at nu = 0.5).
"""

from gran_plot._common import bad_figure_output, fail, figure_parser, open_result, save_figure

FIGURE = "pressure"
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
    """Runs (L, G, G_error, G_omega, G_omega_error), fits (label, a, b, L0, Lmin, Lmax) and the
    elastic references {nu: G} from the result files."""
    runs, fits, elastic = [], [], {}
    for path in paths:
        with open_result(FIGURE, path, "pressure") as f:
            if "runs" not in f:
                raise SystemExit(fail(FIGURE, f"{path}: /runs: expected the runs table, found none"))
            table = f["runs"]
            for name in ("L", "G", "G_error"):
                if name not in table:
                    raise SystemExit(fail(FIGURE, f"{path}: /runs/{name}: expected a column, found none"))
            g_omega = table["G_omega"][()] if "G_omega" in table else [float("nan")] * len(table["L"])
            g_omega_error = (table["G_omega_error"][()] if "G_omega_error" in table
                             else [float("nan")] * len(table["L"]))
            runs.extend(zip(table["L"][()], table["G"][()], table["G_error"][()], g_omega,
                            g_omega_error))
            elastic.update(elastic_references(path, table))
            if "fit" in f:
                fit = f["fit"]
                for s in range(len(fit["a"])):
                    label = fit.attrs.get(f"range_{s}", str(s))
                    if isinstance(label, bytes):
                        label = label.decode()
                    fits.append((label, fit["a"][s], fit["b"][s], fit["L0"][s],
                                 fit["L_min"][s], fit["L_max"][s]))
    if not runs:
        raise SystemExit(fail(FIGURE, "no runs in the input files"))
    return runs, fits, elastic


def main(argv):
    parser = figure_parser("pressure", __doc__)
    parser.add_argument("--no-paper", action="store_true", help="leave out the paper's fit lines")
    parser.add_argument("--g-omega", action="store_true",
                        help="also draw G_omega, the estimate from the collision rate (open symbols)")
    parser.add_argument("--title", default=None, help="figure title")
    args = parser.parse_args(argv)
    bad = bad_figure_output(FIGURE, args.output)
    if bad is not None:
        return bad

    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.ticker import ScalarFormatter

    runs, fits, elastic = read(args.results)
    boxes = np.array([r[0] for r in runs])
    g = np.array([r[1] for r in runs])
    g_error = np.array([r[2] for r in runs])

    fig, ax = plt.subplots(figsize=(5.0, 3.8))
    ax.errorbar(boxes, g, yerr=g_error, fmt="o", color="C0", capsize=3, label="G (virial)")
    if args.g_omega:
        ax.errorbar(boxes, [r[3] for r in runs], yerr=[r[4] for r in runs], fmt="s",
                    mfc="none", color="C0", capsize=3, label="G_omega (collision rate)")
    low, high = min(boxes.min(), PAPER_L0) / 1.2, boxes.max() * 1.2
    line = np.geomspace(low, high, 100)
    for k, (label, a, b, l0, lmin, lmax) in enumerate(fits):
        ax.plot(line, a + b * np.log2(line / l0), color=f"C{k + 1}",
                label=f"fit {label}: {a:.3f} {'-' if b < 0 else '+'} {abs(b):.3f} log2(L/{l0:.3g})")
    if not args.no_paper:
        for label, a, b, style in PAPER_FITS:
            ax.plot(line, a + b * np.log2(line / PAPER_L0), style, color="0.45", label=label)
    for nu, g_elastic in sorted(elastic.items()):
        ax.axhline(g_elastic, color="k", linestyle="--", linewidth=0.8,
                   label=f"elastic hard disks, nu = {nu:g}: G = {g_elastic:.4f}")
    ax.set_xscale("log", base=2)
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.set_xlim(low, high)
    ax.set_xlabel(r"$L/\sigma$")
    ax.set_ylabel(r"$G(\nu)$")
    if args.title:
        ax.set_title(args.title)
    ax.legend(fontsize=7, loc="best")
    save_figure("pressure", fig, args.output, what=f"{len(runs)} runs, {len(fits)} fits")
    return 0
