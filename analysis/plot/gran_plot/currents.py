"""gran-plot currents: transverse current correlations and the shear viscosity.

Input: gran-analyze currents result files (.h5). Left panel: C_perp(k, t) / C_perp(k, 0) of the
smallest --shells shells of every run (line and block-error band) with the fitted
exp(-nu k^2 t) (dashed over the fit window, dotted beyond it), up to --tmax. Right panel: the kinematic shear viscosity nu(k)
of every shell against k, with its block error. Tables and fit: data-schema/results/currents.md.
"""

from ._common import fail, figure_parser, label_panels, run_tables_for_figure, save_figure

MARKERS = ["o", "s", "^", "D", "v", "x", "+", "*"]


def main(argv):
    parser = figure_parser("currents", __doc__, curves=True)
    parser.add_argument("--shells", type=int, default=3,
                        help="smallest shells drawn in the left panel, per run (default 3)")
    parser.add_argument("--tmax", type=float, default=None,
                        help="largest lag drawn [sigma/v0] (default: 3 x the longest fit window drawn)")
    parser.add_argument("--logy", action="store_true",
                        help="logarithmic C_perp axis (points below 0 are dropped)")
    args = parser.parse_args(argv)
    if args.shells < 1:
        parser.error(f"--shells {args.shells}: expected at least 1")
    if args.tmax is not None and not args.tmax > 0:
        parser.error(f"--tmax {args.tmax:g}: expected a positive time")
    label = lambda a: f"L = {a['box_x']:.4g} σ, N = {int(a['particles'])}"  # noqa: E731
    currents = run_tables_for_figure("currents", args, "currents", label)
    viscosity = run_tables_for_figure("currents", args, "viscosity", label)
    if len(currents) != len(viscosity):
        return fail("currents", "every run<k> needs both its currents and viscosity tables")

    import matplotlib.pyplot as plt
    import numpy as np

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    line = 0
    tmax = args.tmax
    if tmax is None:
        windows = [t for fit in viscosity for t in fit["columns"]["fit_time"][:args.shells]]
        windows = [t for t in windows if np.isfinite(t)]
        tmax = 3.0 * max(windows) if windows else None
    for n, (run, fit) in enumerate(zip(currents, viscosity)):
        c, v = run["columns"], fit["columns"]
        for s in range(min(args.shells, len(v["k"]))):
            rows = c["shell"] == s
            t, y, err = c["time"][rows], c["c_perp_norm"][rows], c["c_perp_norm_error"][rows]
            keep = (y > 0 if args.logy else np.isfinite(y)) & (t <= (tmax or np.inf))
            color = colors[line % len(colors)]
            line += 1
            band = np.where(np.isfinite(err), err, 0.0)[keep]
            left.plot(t[keep], y[keep], color=color, linewidth=1.0,
                      marker=MARKERS[n % len(MARKERS)], markersize=2.5,
                      label=f"{run['label']}, k = {v['k'][s]:.3g}")
            left.fill_between(t[keep], y[keep] - band, y[keep] + band, color=color, alpha=0.25,
                              linewidth=0)
            rate, until = v["rate"][s], v["fit_time"][s]
            if np.isfinite(rate):
                end = t[keep][-1] if keep.any() else until
                inside = np.linspace(0.0, until, 50)
                beyond = np.linspace(until, max(end, until), 50)
                left.plot(inside, np.exp(-rate * inside), color="k", linewidth=0.9, linestyle="--")
                left.plot(beyond, np.exp(-rate * beyond), color="k", linewidth=0.7, linestyle=":")
        ok = np.isfinite(v["nu"])
        right.errorbar(v["k"][ok], v["nu"][ok],
                       yerr=np.where(np.isfinite(v["nu_error"][ok]), v["nu_error"][ok], 0.0),
                       marker=MARKERS[n % len(MARKERS)], markersize=4, linestyle="-",
                       linewidth=0.6, capsize=2, label=run["label"])
    label_panels([left], r"$t\ [\sigma / v_0]$", [r"$C_\perp(k, t) / C_\perp(k, 0)$"], 0.0,
                 logy=args.logy)
    right.set_xlabel(r"$k\ [1/\sigma]$")
    right.set_ylabel(r"$\nu(k)\ [\sigma v_0]$")
    right.legend(fontsize=8)
    save_figure("currents", fig, args.output, "Transverse current correlations and shear viscosity",
                f"{len(currents)} run(s)")
    return 0
