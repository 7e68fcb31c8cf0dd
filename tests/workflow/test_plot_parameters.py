"""gran-plot's parameter labels and axes on a real sweep, and its figure fixes on synthetic data.

The sweep is the one workflow.sweep_report leaves in $GRAN_SWEEP_DIR (tiny-restitution-sweep.yaml:
constant e = 0.7, 0.85, 0.95, two seeds each, one L). Checked: gran-plot corr labels the curves by
epsilon (and the calibrated kick), not by their common L; --label KEY, its short form, and an
unknown KEY (exit 2 naming the stored keys); pressure --x epsilon and the automatic choice of
epsilon when every run has one L; trajectories found from another directory. Synthetic: Fig. 2
draws fit ranges that select the same boxes once, named by both, and labels every box on its
log2 axis; the vortex figure marks a centre on a real vortex and none on pure noise."""
import os
import subprocess
import sys

import numpy as np
import pytest

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PLOT = os.path.join(SRC, "analysis", "plot")
sys.path.insert(0, PLOT)

from gran_plot import _common, _parameters, pressure, vortex  # noqa: E402

SWEEP = os.environ.get("GRAN_SWEEP_DIR", "")


def gran_plot(*args, cwd):
    return subprocess.run([sys.executable, os.path.join(PLOT, "gran-plot"), *args], cwd=cwd,
                          capture_output=True, text=True)


def corr_labels(result, key=None):
    runs = _common.read_run_tables("corr", [result], "corr", "correlation", lambda a: f"L = {a['box_x']:.4g}")
    _parameters.relabel("corr", runs, key)
    return [run["label"] for run in runs]


@pytest.fixture
def sweep():
    assert os.path.isdir(SWEEP), f"GRAN_SWEEP_DIR={SWEEP!r}: no sweep study (made by workflow.sweep_report)"
    return SWEEP


def test_curves_labelled_by_the_parameter_that_differs(sweep, monkeypatch):
    monkeypatch.chdir(sweep)
    labels = corr_labels("results/corr.h5")
    assert [label.split(",")[0] for label in labels] == ["epsilon = 0.7", "epsilon = 0.85", "epsilon = 0.95"]
    assert all(", kick = " in label for label in labels)  # calibrated per e, so it differs too


def test_label_key_and_its_last_part(sweep, monkeypatch):
    monkeypatch.chdir(sweep)
    assert corr_labels("results/corr.h5", "restitution/epsilon") == corr_labels("results/corr.h5", "epsilon") == [
        "epsilon = 0.7", "epsilon = 0.85", "epsilon = 0.95"]
    assert corr_labels("results/corr.h5", "packing") == ["packing_fraction = 0.5"] * 3  # gran-sim --packing


def test_unknown_label_key_lists_the_keys(sweep, tmp_path):
    done = gran_plot("corr", "results/corr.h5", "--label", "epsilonn", "-o", str(tmp_path / "c.png"), cwd=sweep)
    assert done.returncode == 2, done.stderr
    assert "--label epsilonn: not a stored parameter" in done.stderr
    assert "restitution/epsilon" in done.stderr and "forcing/kick" in done.stderr


def test_pressure_against_a_parameter(sweep, tmp_path):
    done = gran_plot("pressure", "results/pressure.h5", "--x", "epsilon", "--y", "Z", "-o", str(tmp_path / "z.png"),
                     cwd=sweep)
    assert done.returncode == 0, done.stderr
    assert "3 runs against restitution/epsilon" in done.stdout
    bad = gran_plot("pressure", "results/pressure.h5", "--x", "nothing", "-o", str(tmp_path / "b.png"), cwd=sweep)
    assert bad.returncode == 2 and "--x nothing: not a stored parameter" in bad.stderr


def test_pressure_of_one_box_chooses_the_differing_parameter(sweep, tmp_path):
    # Run from elsewhere: the trajectories are found one directory above the result file.
    done = gran_plot("pressure", os.path.join(sweep, "results", "pressure.h5"), "-o", str(tmp_path / "g.png"),
                     cwd=str(tmp_path))
    assert done.returncode == 0, done.stderr
    assert "plotted against restitution/epsilon" in done.stderr  # not forcing/kick, set to hold T
    assert "against restitution/epsilon" in done.stdout


def test_same_boxes_are_one_fit():
    fits = [("all", 1.3, -0.02, 52.0, 52.6, 210.4, 3.0), ("largest=3", 1.3, -0.02, 52.0, 52.6, 210.4, 3.0),
            ("smallest=2", 1.31, -0.03, 52.0, 52.6, 105.2, 2.0)]
    assert [(labels, runs) for labels, _, _, _, runs in pressure.distinct_fits(fits)] == [
        (["all", "largest=3"], 3), (["smallest=2"], 2)]


def test_every_box_is_labelled():
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    boxes = [52.6, 105.2, 210.4, 420.8]
    pressure.box_axis(ax, boxes, 40.0, 500.0)
    fig.canvas.draw()
    assert [t.get_text() for t in ax.get_xticklabels()] == ["52.6", "105.2", "210.4", "420.8"]
    plt.close(fig)


def field(u_x, u_y, error):
    side = u_x.shape[0]
    k = np.arange(side) - side // 2
    x, y = np.meshgrid(k.astype(float), k.astype(float))
    return {"x": x, "y": y, "u_x": u_x, "u_y": u_y, "u_x_error": np.full_like(u_x, error),
            "u_y_error": np.full_like(u_x, error)}


def test_vortex_centre_significance():
    side = 11
    k = np.arange(side) - side // 2
    x, y = np.meshgrid(k.astype(float), k.astype(float))
    # A counter-clockwise vortex centred on (0, 3): u = 0.1 (-(y - 3), x) exp(-r^2 / 4).
    weight = 0.1 * np.exp(-(x**2 + (y - 3) ** 2) / 4)
    vortex_field = field(-(y - 3) * weight, x * weight, 0.002)
    assert vortex.circulation_significance(vortex_field, 1.0, 0.0, 3.0) > vortex.SIGNIFICANCE
    assert vortex.circulation_significance(vortex_field, 1.0, 0.0, -3.0) < vortex.SIGNIFICANCE  # no vortex there
    # Pure noise of that error, 100 fields x 81 interior bins: the significance of independent
    # Gaussian noise has standard deviation 1 (the propagated error is right): 10 % tolerance,
    # about 4 standard errors of a spread from ~900 independent loops (neighbouring loops share
    # bins). Above the threshold: P(|z| >= 4) = 6.3e-5, 0.5 bins expected; 8 or more would be a
    # Poisson fluctuation of 1e-7.
    rng = np.random.default_rng(7)
    values = []
    for _ in range(100):
        noise = field(rng.normal(0, 0.002, (side, side)), rng.normal(0, 0.002, (side, side)), 0.002)
        values += [vortex.circulation_significance(noise, 1.0, cx, cy) for cx in k[1:-1] for cy in k[1:-1]]
    assert abs(np.std(values) - 1.0) < 0.1
    assert np.sum(np.abs(values) >= vortex.SIGNIFICANCE) < 8
    assert vortex.circulation_significance(vortex_field, 1.0, 0.0, 5.0) == 0.0  # the loop leaves the grid
