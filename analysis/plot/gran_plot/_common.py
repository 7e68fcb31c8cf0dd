"""Shared helpers for gran-plot figure modules."""
import sys

import matplotlib

matplotlib.use("Agg")  # files only; no display needed


def fail(figure, message, code=3):
    """Print `gran-plot FIGURE: error: message` and return the exit code to pass back."""
    print(f"gran-plot {figure}: error: {message}", file=sys.stderr)
    return code


def open_result(figure, path, kind):
    """Open a gran-analyze result file and check that it holds `kind` results.

    Returns the open h5py.File; raises SystemExit with a clear message otherwise."""
    import h5py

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
