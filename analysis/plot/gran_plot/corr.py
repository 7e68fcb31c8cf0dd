"""gran-plot corr: paper Fig. 1, velocity correlations vs separation, one curve per run.

Input: gran-analyze corr result files (.h5). Every table run<k>/correlation of every file is
one curve, labelled by its box size or by the gran-sim parameters that differ between the
inputs (--label). Left panel <v1par v2par>, right panel <v1perp v2perp>, divided by T unless
--raw.
"""

from ._common import figure_parser, label_panels, run_tables_for_figure, save_figure

MARKERS = ["+", "^", "*", "s", "o", "x", "D", "v"]


def main(argv):
    parser = figure_parser("corr", __doc__, curves=True)
    parser.add_argument("--raw", action="store_true", help="plot in v0^2 instead of divided by T")
    parser.add_argument("--logx", action="store_true", help="logarithmic r axis")
    parser.add_argument("--no-errors", action="store_true", help="omit the error bars")
    args = parser.parse_args(argv)
    runs = run_tables_for_figure("corr", args, "correlation",
                                 lambda a: f"L = {a['box_x']:.4g} σ")

    import matplotlib.pyplot as plt
    import numpy as np

    suffix = "" if args.raw else "_over_T"
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharex=True)
    for k, run in enumerate(runs):
        c = run["columns"]
        r = c["r"]
        for ax, which in zip(axes, ("par", "perp")):
            y = c[which + suffix]
            err = c[which + suffix + "_error"]
            # Bins that hold less than one pair per frame on average are noise, not a
            # correlation: e.g. the bin just below sigma, reached only by pairs caught in
            # contact within a rounding error.
            keep = np.isfinite(y) & (c["pairs"] >= 1.0)
            ax.errorbar(r[keep], y[keep], yerr=None if args.no_errors else np.where(
                np.isfinite(err[keep]), err[keep], 0.0), marker=MARKERS[k % len(MARKERS)],
                markersize=4, linestyle="-", linewidth=0.6, capsize=0, label=run["label"])
    names = {"par": r"$\langle v_1^{\parallel} v_2^{\parallel}\rangle$",
             "perp": r"$\langle v_1^{\perp} v_2^{\perp}\rangle$"}
    label_panels(axes, r"$r / \sigma$",
                 [names[w] + ("  [$v_0^2$]" if args.raw else r" / $T$") for w in ("par", "perp")], 0.0,
                 logx=args.logx)
    save_figure("corr", fig, args.output, "Velocity correlations vs separation",
                f"{len(runs)} curve(s)")
    return 0
