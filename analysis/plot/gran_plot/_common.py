"""Shared helpers for gran-plot figure modules."""
import argparse
import difflib
import sys

import matplotlib

matplotlib.use("Agg")  # files only; no display needed


class _Parser(argparse.ArgumentParser):
    """argparse, naming the nearest real option of a misspelt one, as gran-analyze does."""

    def error(self, message):
        if message.startswith("unrecognized arguments:"):
            names = [name for action in self._actions for name in action.option_strings]
            for word in message.split(":", 1)[1].split():
                close = difflib.get_close_matches(word.split("=")[0], names, n=1)
                if word.startswith("-") and close:
                    message = f"unknown option {word}; did you mean {close[0]}?"
                    break
        super().error(message)


def figure_parser(figure, doc, curves=False):
    """The argparse parser of `gran-plot FIGURE`: result files of gran-analyze FIGURE and -o;
    with `curves`, --label for figures of one curve per run."""
    parser = _Parser(prog=f"gran-plot {figure}", description=doc,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", nargs="+", help=f"gran-analyze {figure} result files (.h5)")
    parser.add_argument("-o", "--output", required=True, help="figure file (.png, .pdf or .svg)")
    if curves:
        parser.add_argument("--label", metavar="KEY", default=None,
                            help="label the curves by this gran-sim parameter of their trajectories "
                                 "(a /parameters key such as restitution/epsilon, or its last part, "
                                 "epsilon; default: the parameters that differ between the inputs, "
                                 "or the box size L when it differs)")
    return parser


def fail(figure, message, code=3):
    """Print `gran-plot FIGURE: error: message` and return the exit code to pass back."""
    print(f"gran-plot {figure}: error: {message}", file=sys.stderr)
    return code


def open_result(figure, path, kind):
    """Open a gran-analyze result file and check that it holds `kind` results.

    Returns the open h5py.File; raises SystemExit with a clear message otherwise."""
    import os

    import h5py

    if not os.path.isfile(path):  # the same code as gran-sim and gran-analyze: a bad command line
        what = "a directory, not a file" if os.path.isdir(path) else "no such file"
        raise SystemExit(fail(figure, f"{path}: {what}", 2))
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise SystemExit(fail(figure, f"{path}: cannot open as HDF5 ({e})"))
    found = f["gran_result"].attrs.get("kind") if "gran_result" in f else None
    if isinstance(found, bytes):
        found = found.decode()
    if found != kind:
        f.close()
        raise SystemExit(fail(figure, f"{path}: /gran_result: expected kind '{kind}', found {found!r}"))
    return f


FIGURE_EXTENSIONS = (".png", ".pdf", ".svg")


def bad_figure_output(figure, output):
    """The exit code for an -o that matplotlib is not asked to write here, else None."""
    if output.lower().endswith(FIGURE_EXTENSIONS):
        return None
    return fail(figure, f"-o {output}: expected a .png, .pdf or .svg file", 2)


def read_run_tables(figure, paths, kind, table, label):
    """Every run<k>/<table> group of every `kind` result file, in file then run order.

    Returns dicts with "label" (label(group attrs)), "columns" (name -> array), "result" (the
    file) and "source" (the table's @source_file); runs without the table are skipped."""
    runs = []
    for path in paths:
        with open_result(figure, path, kind) as f:
            for name in sorted(k for k in f.keys() if k != "gran_result"):
                if table not in f[name]:
                    continue
                g = f[name][table]
                source = g.attrs.get("source_file", "")
                runs.append({
                    "label": label(g.attrs),
                    "columns": {k: g[k][()] for k in g.keys()},
                    "result": path,
                    "source": source.decode() if isinstance(source, bytes) else str(source),
                })
    return runs


def run_tables_for_figure(figure, args, table, label):
    """read_run_tables for a figure of `gran-analyze FIGURE` results after checking args.output,
    each curve labelled by `label` (its box) unless args.label or its parameters say otherwise
    (_parameters.relabel).

    Raises SystemExit with the exit code (2: bad -o or --label, 3: no such table) on failure."""
    from . import _parameters

    bad = bad_figure_output(figure, args.output)
    if bad is not None:
        raise SystemExit(bad)
    runs = read_run_tables(figure, args.results, figure, table, label)
    if not runs:
        raise SystemExit(fail(figure, f"no run<k>/{table} table in " + ", ".join(args.results)))
    _parameters.relabel(figure, runs, args.label)
    return runs


def label_panels(axes, xlabel, ylabels, baseline, logx=False, logy=False):
    """Axis labels, a thin horizontal line at `baseline`, optional log axes and a legend on each
    panel of a row of curve panels (ylabels: one per panel)."""
    for ax, ylabel in zip(axes, ylabels):
        ax.axhline(baseline, color="k", linewidth=0.5)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        if logx:
            ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        ax.legend(fontsize=8)


def save_figure(figure, fig, output, title=None, what=None):
    """Give fig its title (if any), lay it out, write it to output at 150 dpi, close it and print
    `gran-plot FIGURE: wrote OUTPUT (what)`."""
    import matplotlib.pyplot as plt

    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(output, dpi=150)
    plt.close(fig)
    print(f"gran-plot {figure}: wrote {output}" + (f" ({what})" if what else ""))
