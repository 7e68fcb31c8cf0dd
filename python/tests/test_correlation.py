"""gran.VelocityCorrelation: equal to gran-analyze corr, the analytic shear wave, inputs."""

import numpy as np
import pytest
import scipy.special

import gran
from conftest import shear_wave_frames, table_columns

COLUMNS = ["r", "r_lower", "r_upper", "pairs", "par", "par_error", "perp", "perp_error",
           "par_over_T", "par_over_T_error", "perp_over_T", "perp_over_T_error"]


@pytest.mark.parametrize("method", ["exact", "fft"])
def test_equals_gran_analyze_corr(sim_run, analyze, method):
    f = analyze(f"corr_{method}", "corr", sim_run, "--dr", 0.5, "--frames", "10::2",
                "--method", method)
    cli = table_columns(f["run0/correlation"])
    vc = gran.VelocityCorrelation(dr=0.5, method=method)
    vc.compute_trajectory(gran.open(sim_run), start=10, step=2)
    assert vc.n_frames == f["run0/correlation"].attrs["frames_used"] == 25
    # Same kernel, same frames, same order of summation: equal to the last bits.
    for name in COLUMNS:
        np.testing.assert_allclose(getattr(vc, name), cli[name], rtol=1e-13, atol=0,
                                   equal_nan=True, err_msg=name)
    assert vc.temperature == pytest.approx(f["run0/correlation"].attrs["temperature"],
                                           rel=1e-14)
    assert vc.blocks == f["run0/correlation"].attrs["blocks"] == 10


def shear_wave_theory(r, box):
    qr = 2 * np.pi / box * r
    j0, j2 = scipy.special.jv(0, qr), scipy.special.jv(2, qr)
    return j0 + j2, j0 - j2


def check_shear_wave(r, par, par_error, perp, perp_error, box):
    """Each bin within 4.5 of its standard errors of the analytic curve: the errors come from
    20 blocks (a t distribution with 19 degrees of freedom, P(|t| > 4.5) = 2.4e-4 per bin, so
    about 1 % for the 48 values checked). The frame mean is subtracted from v: it shifts both
    functions by O(1/N) = 7e-4 (the mean of A sin over N random y), far below the errors.
    The exact method: the fft method's grid placement has its own tolerance (corr_fft_test)."""
    par_theory, perp_theory = shear_wave_theory(r, box)
    assert np.all(np.isfinite(par_error)) and np.all(par_error > 0)
    assert np.all(np.abs(par - par_theory) < 4.5 * par_error), (par - par_theory) / par_error
    assert np.all(np.abs(perp - perp_theory) < 4.5 * perp_error), (perp - perp_theory) / perp_error
    # The test must be able to fail: the curves differ from their swapped selves.
    assert np.any(np.abs(par - perp_theory) > 10 * par_error)


SHEAR = dict(frames=40, n=1500, box=48.0, amplitude=1.7, seed=3)


def test_shear_wave_array_api():
    vc = gran.VelocityCorrelation(dr=1.0, method="exact", blocks=20)
    for positions, velocities in shear_wave_frames(**SHEAR):
        vc.compute(SHEAR["box"], positions, velocities)
    assert vc.rmax == SHEAR["box"] / 2 and len(vc.r) == 24
    check_shear_wave(vc.r, vc.par_over_T, vc.par_over_T_error, vc.perp_over_T,
                     vc.perp_over_T_error, SHEAR["box"])
    assert vc.temperature == pytest.approx(SHEAR["amplitude"] ** 2 / 4, rel=0.02)


def test_shear_wave_through_mdanalysis():
    import MDAnalysis as mda
    from MDAnalysis.coordinates.memory import MemoryReader

    import gran.mda

    frames = list(shear_wave_frames(**SHEAR))
    n, box = SHEAR["n"], SHEAR["box"]
    coordinates = np.zeros((len(frames), n, 3), dtype=np.float32)
    velocities = np.zeros((len(frames), n, 3), dtype=np.float32)
    for k, (p, v) in enumerate(frames):
        coordinates[k, :, :2] = p
        velocities[k, :, :2] = v
    u = mda.Universe.empty(n, trajectory=False)
    u.load_new(coordinates, format=MemoryReader, velocities=velocities,
               dimensions=[box, box, 1.0, 90.0, 90.0, 90.0])
    analysis = gran.mda.VelocityCorrelation(u.atoms, dr=1.0, method="exact", blocks=20).run()
    res = analysis.results
    check_shear_wave(res.r, res.par_over_T, res.par_over_T_error, res.perp_over_T,
                     res.perp_over_T_error, box)
    # The same float32 numbers through the array API give the same result.
    vc = gran.VelocityCorrelation(dr=1.0, method="exact", blocks=20)
    for k in range(len(frames)):
        vc.compute(box, coordinates[k], velocities[k])
    np.testing.assert_array_equal(res.par_over_T, vc.par_over_T)
    np.testing.assert_array_equal(res.perp_over_T_error, vc.perp_over_T_error)


def test_mdanalysis_trajectory_without_velocities_is_refused():
    import MDAnalysis as mda
    from MDAnalysis.coordinates.memory import MemoryReader

    import gran.mda

    u = mda.Universe.empty(10, trajectory=False)
    u.load_new(np.random.default_rng(1).uniform(0, 5, (2, 10, 3)).astype(np.float32),
               format=MemoryReader, dimensions=[5.0, 5.0, 5.0, 90.0, 90.0, 90.0])
    with pytest.raises(ValueError, match="no velocities"):
        gran.mda.VelocityCorrelation(u.atoms).run()
