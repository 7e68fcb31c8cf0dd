"""gran-plot collisions: paper Fig. 3, distribution of collision velocities per run.

Input: gran-analyze collisions result files (.h5). Every table run<k>/collisions is one set of
points, labelled by its box size or by the gran-sim parameters that differ between the inputs
(--label), with the elastic molecular-chaos curve P(v_c/sqrt(T)) = x^2 exp(-x^2/4) / (2
sqrt(pi)) drawn as a solid line. --approach adds a second panel for the normal approach speed
u.
"""

from ._common import figure_parser, run_tables_for_figure, save_figure

MARKERS = ["+", "^", "*", "s", "o", "x", "D", "v"]


def main(argv):
    parser = figure_parser("collisions", __doc__, curves=True)
    parser.add_argument("--approach", action="store_true",
                        help="add a panel for the approach speed u")
    parser.add_argument("--logy", action="store_true", help="logarithmic probability axis")
    args = parser.parse_args(argv)
    runs = run_tables_for_figure("collisions", args, "collisions",
                                 lambda a: f"L = {a['box_x']:.4g} σ, H = {a['hellinger_vc']:.3f}")

    import matplotlib.pyplot as plt
    import numpy as np

    panels = [("vc", r"$v_c / \sqrt{T}$", lambda x: x**2 * np.exp(-x**2 / 4) / (2 * np.sqrt(np.pi)))]
    if args.approach:
        panels.append(("u", r"$u / \sqrt{T}$", lambda x: 0.5 * x * np.exp(-x**2 / 4)))
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 4), squeeze=False)
    for ax, (key, xlabel, curve) in zip(axes[0], panels):
        x_max = 0.0
        for k, run in enumerate(runs):
            c = run["columns"]
            x = c["x"]
            y = c["p_" + key]
            err = c["p_" + key + "_error"]
            x_max = max(x_max, float(c["x_upper"][-1]))
            ax.errorbar(x, y, yerr=np.where(np.isfinite(err), err, 0.0),
                        marker=MARKERS[k % len(MARKERS)], markersize=4, linestyle="none",
                        label=run["label"])
        xs = np.linspace(0.0, x_max, 400)
        ax.plot(xs, curve(xs), "k-", linewidth=1.2, label="elastic")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("probability density")
        if args.logy:
            ax.set_yscale("log")
        ax.legend(fontsize=8)
    save_figure("collisions", fig, args.output, "Collision velocities", f"{len(runs)} run(s)")
    return 0
