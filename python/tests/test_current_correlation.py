"""gran.CurrentCorrelation: the same numbers as gran-analyze currents on the same frames
(rtol 1e-12: one C++ computation behind both, only the HDF5 round trip between them), the
keyword names in its errors, and read-only results."""
import os

import h5py
import numpy as np
import pytest

import gran
from conftest import run

GRID = ("c_perp", "c_par", "c_perp_norm", "c_par_norm")
PER_SHELL = ("k", "wave_vectors", "rate", "rate_error", "nu", "nu_error", "eta", "eta_error",
             "chi2_dof", "fit_lags", "fit_time")


def assert_equals_result(cc, out, rtol=1e-12):
    """Every column and attribute of the gran-analyze currents result `out` (run0) equals the
    CurrentCorrelation `cc` to rtol."""
    with h5py.File(out, "r") as f:
        table, fits = f["run0/currents"], f["run0/viscosity"]
        shells, lags = len(fits["k"]), table.attrs["lag_frames"] + 1
        assert cc.c_perp.shape == (shells, lags)
        for name in GRID:
            for column in (name, name + "_error"):
                np.testing.assert_allclose(getattr(cc, column).ravel(), table[column][()],
                                           rtol=rtol, atol=0, err_msg=column)
        for name in PER_SHELL:
            np.testing.assert_allclose(getattr(cc, name), fits[name][()], rtol=rtol, atol=0,
                                       err_msg=name)
        np.testing.assert_allclose(cc.lag_time, table["time"][:lags], rtol=rtol)
        for name in ("interval", "lag_frames", "origins", "blocks", "density", "temperature",
                     "temperature_error"):
            assert getattr(cc, name) == pytest.approx(table.attrs[name], rel=rtol), name
        assert cc.nu[0] == pytest.approx(fits.attrs["nu_k0"], rel=rtol)
        assert cc.n_frames == table.attrs["frames_used"]
        stops = ("below_e2", "noise", "max_lag", "fit_until", "too_short")
        assert cc.fit_stop == [stops[int(code)] for code in fits["fit_stop"][()]]


@pytest.mark.parametrize("options, keywords, frames", [
    ([], {}, (None, None, None)),
    (["--frames", "10:50:2", "--kmax", "1.2", "--max-lag", "3", "--fit-until", "2",
      "--blocks", "4", "--lab-frame"],
     {"kmax": 1.2, "max_lag": 3.0, "fit_until": 2.0, "blocks": 4, "lab_frame": True},
     (10, 50, 2)),
])
def test_equals_the_command_line(gran_bin, sim_run, scratch, options, keywords, frames):
    out = os.path.join(scratch, f"currents-{len(options)}.h5")
    run(os.path.join(gran_bin, "gran-analyze"), "currents", sim_run, *options, "-o", out)
    cc = gran.CurrentCorrelation(**keywords).compute_trajectory(gran.open(sim_run), *frames)
    assert_equals_result(cc, out)


@pytest.mark.parametrize("kwargs, message", [
    ({"wave_vectors": 0}, "wave_vectors: expected 1 to 5000"),
    ({"wave_vectors": 4, "kmax": 1.0}, "wave_vectors, kmax: give one"),
    ({"kmax": -1.0}, "kmax: expected a positive wave number"),
    ({"max_lag": 0.0}, "max_lag: expected a positive lag"),
    ({"fit_until": -2.0}, "fit_until: expected a positive time"),
    ({"blocks": 0}, "blocks: expected at least 1"),
])
def test_bad_parameters_name_the_keyword(kwargs, message):
    with pytest.raises(ValueError, match=message):
        gran.CurrentCorrelation(**kwargs)


def test_lags_and_spacing_are_checked():
    rng = np.random.default_rng(4)
    positions = rng.uniform(0, 10, (50, 2))
    cc = gran.CurrentCorrelation(max_lag=5.0)
    with pytest.raises(RuntimeError, match="no frame computed yet"):
        cc.nu
    for t in (0.0, 1.0, 2.0):
        cc.compute(10.0, positions, rng.normal(size=(50, 2)), t, centre=(0, 0))
    with pytest.raises(ValueError, match="max_lag: 5 sigma/v0 is 3 frame intervals"):
        cc.nu
    cc.compute(10.0, positions, rng.normal(size=(50, 2)), 3.5, centre=(0, 0))
    with pytest.raises(ValueError, match="time: expected equally spaced frames"):
        cc.nu
    with pytest.raises(ValueError, match="differs from the first frame's"):
        cc.compute(11.0, positions, rng.normal(size=(50, 2)), 4.5, centre=(0, 0))


def test_results_are_read_only_and_reset():
    rng = np.random.default_rng(5)
    cc = gran.CurrentCorrelation(wave_vectors=2, max_lag=2.0)
    for t in range(12):
        cc.compute([12.0, 12.0], rng.uniform(0, 12, (80, 2)), rng.normal(size=(80, 2)), float(t),
                   centre=(0, 0))
    assert cc.n_frames == 12 and cc.lag_frames == 2 and cc.origins == 10
    with pytest.raises(ValueError):
        cc.c_perp[0, 0] = 1.0
    cc.reset()
    assert cc.n_frames == 0


def test_centre_and_displacement_follow_a_drifting_gas(sim_run):
    """Frames of a drifting gran-sim gas fed by hand with the centre of mass equal
    compute_trajectory; without it (or with it in the lab frame) compute() refuses, naming the
    argument. The same for a lagged FlowField and its displacement."""
    traj = gran.open(sim_run)
    frames = [traj[k] for k in range(12)]
    centres = [np.array(gran._gran._file_centre_of_mass(f, "test")) for f in frames]
    by_hand = gran.CurrentCorrelation(max_lag=2.0)
    for f, c in zip(frames, centres):
        by_hand.compute(f.box, f.positions, f.velocities, f.time, centre=c)
    by_file = gran.CurrentCorrelation(max_lag=2.0).compute_trajectory(traj, stop=12)
    np.testing.assert_array_equal(by_hand.c_perp, by_file.c_perp)
    f = frames[0]
    with pytest.raises(ValueError, match="centre: needed: the gas drifts"):
        gran.CurrentCorrelation().compute(f.box, f.positions, f.velocities, f.time)
    with pytest.raises(ValueError, match="centre: not used by a lab-frame"):
        gran.CurrentCorrelation(lab_frame=True).compute(f.box, f.positions, f.velocities, f.time,
                                                        centre=centres[0])
    later = frames[2]
    with pytest.raises(ValueError, match="displacement: needed: the gas drifts"):
        gran.FlowField(extent=3).compute(f.box, f.positions, f.velocities, later.positions,
                                         later.velocities)
    with pytest.raises(ValueError, match="displacement: not used by a lab-frame"):
        gran.FlowField(extent=3, lab_frame=True).compute(f.box, f.positions, f.velocities,
                                                         later.positions, later.velocities, [1, 0])
    # The mean velocity of a gas at rest vanishes: no centre is needed.
    v = f.velocities - f.velocities.mean(axis=0)
    gran.CurrentCorrelation().compute(f.box, f.positions, v, 0.0)
