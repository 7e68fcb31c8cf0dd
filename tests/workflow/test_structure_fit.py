"""workflow/scripts/structure_fit.py: the Ornstein-Zernike fit and the tests of L-dependence.

Run with pytest; argument-free. Synthetic S_perp/T bins are drawn from the form with Gaussian
noise of known errors, so the fitted parameters must land within their errors of the truth."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

SCRIPTS = os.path.join(os.path.dirname(__file__), "..", "..", "workflow", "scripts")
sys.path.insert(0, SCRIPTS)
import structure_fit  # noqa: E402


def synthetic(box, b, kappa2, relative_error, rng):
    """Bins k = 2 pi n / L, n = 1 .. ; S/T from the form plus noise of relative_error."""
    k = 2 * math.pi * np.arange(1, int(box)) / box
    truth = structure_fit.lorentzian(k, b, kappa2)
    error = relative_error * truth
    return k, truth + error * rng.standard_normal(k.size), error


@pytest.mark.parametrize("seed", range(5))
def test_recovers_a_resolved_xi(seed):
    # xi = 10 sigma in a box of 200 sigma: 1/xi^2 = 0.01 is far above its error.
    # Tolerance: 4 standard errors (a 4-sigma miss has probability 6e-5 per parameter).
    rng = np.random.default_rng(seed)
    k, y, error = synthetic(200.0, 0.5, 0.01, 0.02, rng)
    row = structure_fit.fit_bins(k, y, error, 0.5)
    assert row["status"] == "ok"
    assert row["points"] == int(0.5 * 200 / (2 * math.pi))
    assert abs(row["xi"] - 10.0) < 4 * row["xi_error"]
    assert abs(row["A"] - 50.0) < 4 * row["A_error"]
    assert abs(row["B"] - 0.5) < 4 * row["B_error"]
    # chi^2/dof of a correct model with correct errors: mean 1, sd sqrt(2/dof) = 0.3 here.
    assert 0.1 < row["chi2_per_dof"] < 2.5


def test_pure_inverse_square_leaves_xi_unresolved():
    # kappa^2 = 0 (xi infinite): the fit must say so and bound xi from below, above the box's
    # reach 1/k_min (the lower bound is a 2-sigma bound on kappa^2, so it is below the truth).
    rng = np.random.default_rng(7)
    k, y, error = synthetic(50.0, 0.5, 0.0, 0.02, rng)
    row = structure_fit.fit_bins(k, y, error, 0.5)
    assert row["status"] == "xi unresolved"
    assert math.isnan(row["xi"]) and math.isnan(row["A"])
    assert row["xi_lower"] > 1.0 / k[0]
    assert abs(row["B"] - 0.5) < 4 * row["B_error"]


def test_a_misfit_widens_the_errors():
    # The same data with errors understated 3x: the same parameters, chi^2 9x larger, and
    # errors that the sqrt(chi^2/dof) scale factor brings back to those of the honest fit
    # (exactly when that fit's chi^2/dof c is 1; in general by sqrt(c) / sqrt(max(1, c))).
    rng = np.random.default_rng(3)
    k, y, error = synthetic(200.0, 0.5, 0.01, 0.03, rng)
    honest = structure_fit.fit_bins(k, y, error, 0.5)
    understated = structure_fit.fit_bins(k, y, error / 3, 0.5)
    c = honest["chi2_per_dof"]
    assert understated["chi2_per_dof"] == pytest.approx(9 * c, rel=1e-3)
    assert understated["xi"] == pytest.approx(honest["xi"], rel=1e-3)
    assert understated["xi_error"] == pytest.approx(honest["xi_error"] * math.sqrt(c / max(1.0, c)), rel=1e-2)


def test_too_few_bins():
    row = structure_fit.fit_bins(np.array([0.1, 0.2, 0.9]), np.array([20.0, 5.0, 1.0]),
                                 np.array([1.0, 0.5, 0.1]), 0.5)
    assert row["status"].startswith("too few bins (2)")
    assert math.isnan(row["B"])


def rows(values, errors, boxes=(50.0, 100.0, 200.0, 400.0)):
    return [{"L": box, "xi": v, "xi_error": e} for box, v, e in zip(boxes, values, errors)]


def test_versus_box_one_value():
    test = structure_fit.versus_box(rows([10.0, 10.5, 9.8, 10.1], [0.5] * 4), "xi")
    assert test["mean"] == pytest.approx(10.1, abs=1e-12)
    assert test["dof"] == 3
    assert structure_fit.independent_of_box(test)


def test_versus_box_a_trend():
    # xi = 3 ln L with errors 0.2: the slope is resolved by tens of errors.
    boxes = (50.0, 100.0, 200.0, 400.0)
    test = structure_fit.versus_box(rows([3 * math.log(b) for b in boxes], [0.2] * 4), "xi")
    assert test["slope"] == pytest.approx(3.0, rel=1e-9)
    assert test["slope_error"] < 0.2
    assert not structure_fit.independent_of_box(test)


def test_versus_box_needs_two_boxes():
    assert structure_fit.versus_box(rows([10.0, math.nan], [0.5, math.nan]), "xi") is None


def test_table_round_trip(tmp_path):
    rng = np.random.default_rng(1)
    k, y, error = synthetic(100.0, 0.5, 0.01, 0.02, rng)
    written = [{"run": "run0", "L": 100.0, "N": 6366, "seeds": 1, **structure_fit.fit_bins(k, y, error, 0.5)}]
    path = tmp_path / "fit.tsv"
    structure_fit.write_table(written, path)
    read = structure_fit.read_table(path)
    assert read[0]["status"] == "ok" and read[0]["N"] == 6366
    assert read[0]["xi"] == pytest.approx(written[0]["xi"], rel=1e-5)


def test_command_line_refuses_other_results(tmp_path):
    h5py = pytest.importorskip("h5py")
    path = tmp_path / "corr.h5"
    with h5py.File(path, "w") as f:
        f.create_group("gran_result").attrs["kind"] = "corr"
    out = subprocess.run([sys.executable, os.path.join(SCRIPTS, "structure_fit.py"), str(path), "--k-max",
                          "0.5", "-o", str(tmp_path / "fit.tsv")], capture_output=True, text=True)
    assert out.returncode != 0
    assert "corr.h5: /gran_result: expected kind 'structure', found 'corr'" in out.stderr
