"""workflow/scripts/sweep_fit.py: the sweep's power law, its chi^2, and the K at which the ratio
reaches the reference, from the fit and by local interpolation. Synthetic points with known
answers; no programs."""
import math
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "workflow", "scripts"))
import sweep_fit  # noqa: E402

KS = [1, 2, 4, 8, 16]


def test_an_exact_power_law():
    ratios = [0.05 * k ** -0.7 for k in KS]
    errors = [0.01 * r for r in ratios]
    fit = sweep_fit.fit_power_law(KS, ratios, errors)
    assert fit["slope"] == pytest.approx(-0.7, rel=1e-12)
    assert fit["chi2"] == pytest.approx(0.0, abs=1e-18)
    assert fit["dof"] == 3
    k, _ = sweep_fit.fit_crossing(fit, 0.008)
    assert k == pytest.approx((0.05 / 0.008) ** (1 / 0.7), rel=1e-12)
    local = sweep_fit.local_crossing(KS, ratios, errors, 0.008)
    assert local[0] == pytest.approx(k, rel=1e-12) and local[2:] == (8, 16)


@pytest.mark.parametrize("seed", range(20))
def test_chi2_and_errors_of_noisy_power_laws(seed):
    # Points drawn from the law with 2 % errors: chi^2 follows its distribution with 3 degrees
    # of freedom, so its probability must not be tiny (below 1e-4 happens once in 1e4 draws),
    # and the fitted crossing lies within 4 of its errors of the truth (6e-5 per draw).
    rng = np.random.default_rng(seed)
    truth = [0.05 * k ** -0.7 for k in KS]
    errors = [0.02 * r for r in truth]
    ratios = [r + e * rng.standard_normal() for r, e in zip(truth, errors)]
    fit = sweep_fit.fit_power_law(KS, ratios, errors)
    assert fit["probability"] > 1e-4
    k, k_error = sweep_fit.fit_crossing(fit, 0.008)
    assert abs(k - (0.05 / 0.008) ** (1 / 0.7)) < 4 * k_error


def test_the_boltzmann_sweep_is_not_one_power_law():
    # The five ratios of the Boltzmann sweep (K = 1 ... 16 re-drawn particles, errors about
    # 2e-4): one power law gives K^-0.697 but misses K = 16 by about 8 errors, so chi^2/dof is
    # far above 1 and the local crossing, between K = 8 and 16, is near 12 rather than 15.6.
    ratios = [0.0535, 0.0350, 0.0210, 0.0119, 0.0063]
    errors = [0.0002] * 5
    fit = sweep_fit.fit_power_law(KS, ratios, errors)
    assert fit["slope"] == pytest.approx(-0.697, abs=0.01)
    assert fit["chi2"] / fit["dof"] > 10
    assert fit["probability"] < sweep_fit.POOR_FIT_PROBABILITY
    k, k_error, below, above = sweep_fit.local_crossing(KS, ratios, errors, 0.008)
    assert (below, above) == (8, 16)
    assert 11 < k < 13
    # d log K from the two points' 2-3 % errors: a few per cent of K
    assert 0.01 * k < k_error < 0.1 * k


def test_no_bracket():
    assert sweep_fit.local_crossing(KS, [0.05, 0.04, 0.03, 0.02, 0.01], [0.001] * 5, 0.008) is None
    assert sweep_fit.fit_power_law([4, 4], [0.1, 0.1], [0.01, 0.01]) is None
