"""gran.FlowField: equal to gran-analyze vortex, equal-time and lagged."""

import numpy as np
import pytest

import gran
from conftest import table_columns

FIELDS = ["count", "pair_distribution", "u_x", "u_y", "u_x_error", "u_y_error", "mean_x",
          "mean_y", "mean_x_error", "mean_y_error", "vorticity", "stream_function"]


def test_equals_gran_analyze_vortex(sim_run, analyze):
    traj = gran.open(sim_run)
    interval = traj.times[1] - traj.times[0]
    f = analyze("vortex", "vortex", sim_run, "--extent", 6, "--bin", 1, "--frames", "0:60:3",
                "--lag", 0, "--lag", 4 * interval)
    for k, lag_frames in enumerate([0, 4]):
        cli = table_columns(f[f"run0/lag{k}"])
        ff = gran.FlowField(extent=6, bin=1).compute_trajectory(
            traj, lag=lag_frames * interval, start=0, stop=60, step=3)
        assert ff.n_frames == f[f"run0/lag{k}"].attrs["frames_used"]
        assert ff.u_x.shape == (13, 13)
        x, y = np.meshgrid(ff.x, ff.y)
        np.testing.assert_array_equal(x.ravel(), cli["x"])
        np.testing.assert_array_equal(y.ravel(), cli["y"])
        # Same kernel and frames: equal up to the rounding of the per-thread sums.
        for name in FIELDS:
            np.testing.assert_allclose(getattr(ff, name).ravel(), cli[name], rtol=1e-12,
                                       atol=1e-15, equal_nan=True, err_msg=name)
        attrs = f[f"run0/lag{k}"].attrs
        assert ff.origin_speed == pytest.approx(attrs["origin_speed"], rel=1e-12)
        assert ff.ratio == pytest.approx(attrs["ratio"], rel=1e-12)


def test_lagged_arrays_equal_frame_by_frame_feeding(sim_run):
    traj = gran.open(sim_run)
    by_trajectory = gran.FlowField(extent=4).compute_trajectory(traj, lag_frames=2, start=0,
                                                                stop=10)
    by_hand = gran.FlowField(extent=4)
    for k in range(10):
        now, later = traj[k], traj[k + 2]
        # The gas drifts: the separations follow its centre of mass, the mean of the unwrapped
        # positions (computed as gran does, so that every pair lands in the same bin).
        centres = [np.array(gran._gran._file_centre_of_mass(f, "test")) for f in (now, later)]
        np.testing.assert_allclose(centres[1] - centres[0],
                                   np.mean(later.positions + later.images * later.box, axis=0)
                                   - np.mean(now.positions + now.images * now.box, axis=0),
                                   rtol=0, atol=1e-9)
        by_hand.compute(now.box, now.positions, now.velocities, later.positions,
                        later.velocities, centres[1] - centres[0])
    np.testing.assert_array_equal(by_trajectory.u_x, by_hand.u_x)
    np.testing.assert_array_equal(by_trajectory.u_y_error, by_hand.u_y_error)
