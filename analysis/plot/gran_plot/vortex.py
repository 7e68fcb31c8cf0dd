"""gran-plot vortex: the average flow field around a particle (paper Figs. 4 and 5).

One panel per result file (e.g. white noise, accelerated, Boltzmann, elastic), each from a
`gran-analyze vortex` result: the eq. 6 field u in the co-moving frame (the central particle
at the origin moving along +x). As in the paper, the origin vector is suppressed and each
field is scaled separately so its longest remaining vector is one bin long; the title gives
that vector's length relative to the (suppressed) origin value. --closeup X0 X1 Y0 Y1 adds a
second row with that region enlarged and rescaled (Fig. 5), boxed in the first row. Optional
colour underlay: vorticity or stream function.

Vortex centres: gran-analyze gives one per half (the extremum of the stream function psi for
y > 0 and for y < 0); a centre is marked (+) only where it stands out of the field's noise: the
circulation of u around it, the loop through the centres of the 8 bins around the centre's bin
(trapezoid rule, corners weighted 1/2), has the sense of its half (counter-clockwise above,
clockwise below) and is at least SIGNIFICANCE = 4 times its error, propagated from the bins'
block errors u_x_error, u_y_error as if the bins were independent. The centre is the extremum of
psi over the half, which picks out the noise where there is no flow, and the error comes from
about 10 blocks, hence 4 rather than 2 or 3 standard errors. A centre whose loop leaves the grid
is not marked. The elastic (equilibrium) field at lag 0 is pure noise and shows none.

Usage: gran-plot vortex RESULT.h5... -o OUT.png [--run run0 ...] [--lag 0] [--labels A B ...]
       [--closeup X0 X1 Y0 Y1] [--background none|vorticity|stream_function]

Panels: one per (file, run). --run takes one group for every file or one per file; without
--run, a single file contributes every run it holds (e.g. the four runs of Fig. 4 analyzed by
one `gran-analyze vortex` call) and several files their run0.
"""

from gran_plot._common import bad_figure_output, fail, figure_parser, open_result, save_figure

FIGURE = "vortex"
SIGNIFICANCE = 4.0  # |circulation| / its error for a marked vortex centre (module docstring)


def parse(argv):
    p = figure_parser("vortex", __doc__)
    p.add_argument("--run", nargs="+", help="table group(s): one for all files or one per file")
    p.add_argument("--lag", type=int, default=0, help="lag table index: lag0, lag1, ... (default 0)")
    p.add_argument("--labels", nargs="+", help="panel titles, one per file (default: file names)")
    p.add_argument("--closeup", nargs=4, type=float, metavar=("X0", "X1", "Y0", "Y1"),
                   help="region (sigma) to enlarge in a second row, like the paper's Fig. 5")
    p.add_argument("--background", choices=["none", "vorticity", "stream_function"],
                   default="none", help="colour map under the arrows (default none)")
    return p.parse_args(argv)


def panel_runs(args):
    """(file, run) per panel, or an exit code for a bad --run."""
    if args.run is None:
        if len(args.results) == 1:
            with open_result(FIGURE, args.results[0], "vortex") as f:
                runs = sorted((k for k in f if k.startswith("run")), key=lambda k: int(k[3:]))
            return [(args.results[0], run) for run in runs]
        return [(path, "run0") for path in args.results]
    if len(args.run) == 1:
        return [(path, args.run[0]) for path in args.results]
    if len(args.run) != len(args.results):
        return fail(FIGURE, f"--run: expected 1 or {len(args.results)} groups, found {len(args.run)}", 2)
    return list(zip(args.results, args.run))


def load(path, run, lag):
    import numpy as np

    with open_result(FIGURE, path, "vortex") as f:
        name = f"/{run}/lag{lag}"
        if name not in f:
            raise SystemExit(fail(FIGURE, f"{path}: {name}: expected a vortex field table, found nothing"))
        g = f[name]
        data = {key: np.asarray(g[key][...]) for key in
                ("x", "y", "u_x", "u_y", "u_x_error", "u_y_error", "vorticity", "stream_function")}
        attrs = {key: g.attrs[key] for key in g.attrs}
        summary = f.get(f"/{run}/summary")
        found = []
        if summary is not None:
            for half, sense in (("upper", 1.0), ("lower", -1.0)):
                cx = summary[f"{half}_vortex_x"][lag]
                cy = summary[f"{half}_vortex_y"][lag]
                if np.isfinite(cx) and np.isfinite(cy):
                    found.append((cx, cy, sense))
    side = int(attrs["grid_side"])
    for key in data:
        data[key] = data[key].reshape(side, side)  # [iy][ix]
    centres = [(cx, cy) for cx, cy, sense in found
               if sense * circulation_significance(data, float(attrs["bin"]), cx, cy) >= SIGNIFICANCE]
    return data, attrs, centres


def circulation_significance(data, bin_size, cx, cy):
    """Circulation of u counter-clockwise around the bin holding (cx, cy), over its error (0
    where the loop leaves the grid or an error is missing): see the module docstring."""
    import numpy as np

    side = data["u_x"].shape[0]
    ix = int(round(cx / bin_size)) + side // 2
    iy = int(round(cy / bin_size)) + side // 2
    if not (1 <= ix < side - 1 and 1 <= iy < side - 1):
        return 0.0
    wx = np.zeros((3, 3))  # weights of u_x and u_y on the 3 x 3 bins [iy][ix] around the centre
    wy = np.zeros((3, 3))
    for d, w in ((0, 0.5), (1, 1.0), (2, 0.5)):
        wx[0, d] += w   # bottom side, along +x
        wx[2, d] -= w   # top side, along -x
        wy[d, 2] += w   # right side, along +y
        wy[d, 0] -= w   # left side, along -y
    block = (slice(iy - 1, iy + 2), slice(ix - 1, ix + 2))
    ux, uy = data["u_x"][block], data["u_y"][block]
    ex, ey = data["u_x_error"][block], data["u_y_error"][block]
    circulation = bin_size * np.sum(wx * ux + wy * uy)
    error = bin_size * np.sqrt(np.sum(wx**2 * ex**2 + wy**2 * ey**2))
    return float(circulation / error) if np.isfinite(circulation) and error > 0 else 0.0


def draw(ax, data, attrs, centres, region, background):
    import numpy as np

    x, y = data["x"], data["y"]
    ux, uy = np.nan_to_num(data["u_x"]), np.nan_to_num(data["u_y"])
    bin_size = float(attrs["bin"])
    origin = (np.abs(x) < 0.5 * bin_size) & (np.abs(y) < 0.5 * bin_size)
    inside = np.ones_like(x, dtype=bool)
    if region is not None:
        x0, x1, y0, y1 = region
        inside = (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)
    show = inside & ~origin
    length = np.hypot(ux, uy)
    longest = length[show].max() if show.any() else 0.0
    scale = bin_size / longest if longest > 0 else 1.0
    if background != "none":
        field = data[background]
        limit = np.nanmax(np.abs(field[inside])) or 1.0
        mesh = ax.pcolormesh(x, y, field, cmap="RdBu_r", vmin=-limit, vmax=limit, shading="nearest")
        ax.figure.colorbar(mesh, ax=ax, shrink=0.8,
                           label="vorticity [v0/sigma]" if background == "vorticity" else "psi [v0 sigma]")
    ax.quiver(x[show], y[show], ux[show] * scale, uy[show] * scale, angles="xy",
              scale_units="xy", scale=1.0, width=0.004, headwidth=3.5, color="k")
    ax.plot([0], [0], marker="o", color="tab:red", markersize=4)  # the (suppressed) particle
    for cx, cy in centres:
        if region is None or (region[0] <= cx <= region[1] and region[2] <= cy <= region[3]):
            ax.plot([cx], [cy], marker="+", color="tab:blue", markersize=10, mew=2)
    if region is not None:
        ax.set_xlim(region[0] - 0.5 * bin_size, region[1] + 0.5 * bin_size)
        ax.set_ylim(region[2] - 0.5 * bin_size, region[3] + 0.5 * bin_size)
    ax.set_aspect("equal")
    ax.set_xlabel("x [sigma] (along the particle's velocity)")
    ax.set_ylabel("y [sigma]")
    return longest


def main(argv):
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.patches import Rectangle

    args = parse(argv)
    bad = bad_figure_output(FIGURE, args.output)
    if bad is not None:
        return bad
    if args.closeup and (args.closeup[0] >= args.closeup[1] or args.closeup[2] >= args.closeup[3]):
        return fail(FIGURE, "--closeup: expected X0 < X1 and Y0 < Y1", 2)
    pairs = panel_runs(args)
    if isinstance(pairs, int):
        return pairs
    panels = [load(path, run, args.lag) for path, run in pairs]
    if args.labels and len(args.labels) != len(panels):
        return fail(FIGURE, f"--labels: expected {len(panels)} labels, found {len(args.labels)}", 2)
    rows = 2 if args.closeup else 1
    cols = len(panels)
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 4.4 * rows), squeeze=False)
    longest_full = []
    longest_zoom = []
    for k, (data, attrs, centres) in enumerate(panels):
        label = args.labels[k] if args.labels else str(attrs["source_file"]).split("/")[-1]
        longest = draw(axes[0][k], data, attrs, centres, None, args.background)
        longest_full.append(longest)
        origin = float(attrs["origin_speed"])
        lag = float(attrs["lag_time"])
        title = f"{label}\nlongest / origin = {longest / origin:.3g}" if origin > 0 else label
        if lag > 0:
            title += f", lag {lag:.3g} sigma/v0"
        axes[0][k].set_title(title, fontsize=10)
        if args.closeup:
            x0, x1, y0, y1 = args.closeup
            axes[0][k].add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ec="tab:blue"))
            zoomed = draw(axes[1][k], data, attrs, centres, args.closeup, args.background)
            longest_zoom.append(zoomed)
            axes[1][k].set_title(f"close-up: longest = {zoomed / origin:.3g} of origin", fontsize=10)
    if args.closeup and len(longest_zoom) > 1 and min(longest_zoom) > 0:
        # The paper's Fig. 5: the inelastic close-up's longest vector is 9x the elastic one.
        fig.suptitle("close-up longest vectors relative to the first panel: " +
                     ", ".join(f"{v / longest_zoom[0]:.2g}" for v in longest_zoom), fontsize=9)
    save_figure("vortex", fig, args.output)
    return 0 if np.isfinite(longest_full).all() else 3
