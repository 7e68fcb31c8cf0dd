"""gran-plot structure: velocity structure factors vs wave number, one curve per run.

Input: gran-analyze structure result files (.h5). Every table run<k>/structure of every file is
one curve, labelled by its box size and N or by the gran-sim parameters that differ between the
inputs (--label). Left panel S_par(k)/T, right panel S_perp(k)/T, with their block errors; the
line at 1 is elastic disks in equilibrium (data-schema/results/structure.md). Bins without wave
vectors are left out.
"""

from ._common import figure_parser, label_panels, run_tables_for_figure, save_figure

MARKERS = ["+", "^", "*", "s", "o", "x", "D", "v"]


def main(argv):
    parser = figure_parser("structure", __doc__, curves=True)
    parser.add_argument("--kmax", type=float, default=None,
                        help="largest k drawn [1/sigma] (default: every bin)")
    parser.add_argument("--logx", action="store_true", help="logarithmic k axis")
    parser.add_argument("--logy", action="store_true", help="logarithmic S/T axis")
    parser.add_argument("--no-errors", action="store_true", help="omit the error bars")
    args = parser.parse_args(argv)
    if args.kmax is not None and not args.kmax > 0:
        parser.error(f"--kmax {args.kmax:g}: expected a positive wave number")
    runs = run_tables_for_figure("structure", args, "structure",
                                 lambda a: f"L = {a['box_x']:.4g} σ, N = {int(a['particles'])}")

    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharex=True)
    for n, run in enumerate(runs):
        c = run["columns"]
        k = c["k"]
        keep = (c["wave_vectors"] > 0) & np.isfinite(k)
        if args.kmax is not None:
            keep &= k <= args.kmax
        for ax, which in zip(axes, ("par", "perp")):
            y = c[f"s_{which}_over_T"][keep]
            err = c[f"s_{which}_over_T_error"][keep]
            ax.errorbar(k[keep], y, yerr=None if args.no_errors else np.where(np.isfinite(err), err, 0.0),
                        marker=MARKERS[n % len(MARKERS)], markersize=4, linestyle="-", linewidth=0.6,
                        capsize=0, label=run["label"])
    label_panels(axes, r"$k\ [1/\sigma]$", [r"$S_{\parallel}(k) / T$", r"$S_{\perp}(k) / T$"], 1.0,
                 logx=args.logx, logy=args.logy)
    save_figure("structure", fig, args.output, "Velocity structure factors",
                f"{len(runs)} curve(s)")
    return 0
