"""gran.open: every layout gran-analyze reads, frames as numpy arrays, and the errors."""

import os

import h5py
import numpy as np
import pytest

import gran


def test_gran_file_matches_its_hdf5_datasets(sim_run):
    traj = gran.open(sim_run)
    with h5py.File(sim_run, "r") as f:
        group = f["particles/disks"]
        positions = np.asarray(group["position/value"])
        velocities = np.asarray(group["velocity/value"])
        times = np.asarray(group["position/time"])
    assert traj.n_particles == positions.shape[1] == 500
    assert traj.n_frames == len(traj) == positions.shape[0] == 60
    np.testing.assert_array_equal(traj.times, times)
    assert traj.parameters["particles"] == 500
    assert isinstance(traj.parameters["restitution/model"], str)
    assert traj.box.shape == (2,) and traj.box[0] > 0
    for k in (0, 17, 59):
        frame = traj[k]
        assert frame.positions.shape == (500, 2) and frame.positions.dtype == np.float64
        np.testing.assert_array_equal(frame.positions, positions[k])
        np.testing.assert_array_equal(frame.velocities, velocities[k])
        assert frame.time == times[k]
        np.testing.assert_array_equal(frame.box, traj.box)


def test_negative_indices_iteration_and_range(sim_run):
    traj = gran.open(sim_run)
    np.testing.assert_array_equal(traj[-1].positions, traj[traj.n_frames - 1].positions)
    assert traj[-traj.n_frames].time == traj[0].time
    for k in (traj.n_frames, -traj.n_frames - 1):
        with pytest.raises(IndexError):
            traj[k]
    times = [frame.time for frame in traj]
    np.testing.assert_array_equal(times, traj.times)


def test_frame_arrays_outlive_the_frame(sim_run):
    positions = gran.open(sim_run)[3].positions
    expected = gran.open(sim_run)[3].positions.copy()
    np.testing.assert_array_equal(positions, expected)


def read_truth(path):
    """The values make_fixtures.py wrote next to a foreign file (see its docstring)."""
    with open(path) as text:
        frames, n = (int(v) for v in text.readline().split())
        out = []
        for _ in range(frames):
            t, lx, ly = (float(v) for v in text.readline().split())
            rows = np.array([[float(v) for v in text.readline().split()] for _ in range(n)])
            out.append((t, np.array([lx, ly]), rows[:, :2], rows[:, 2:]))
    return out


@pytest.mark.parametrize("name", ["lammps", "mdanalysis", "quasi2d"])
def test_foreign_layouts_hold_what_their_writer_put(formats_fixtures, name):
    traj = gran.open(os.path.join(formats_fixtures, f"foreign_{name}.h5md"))
    truth = read_truth(os.path.join(formats_fixtures, f"foreign_{name}.txt"))
    assert traj.n_frames == len(truth)
    for frame, (t, box, positions, velocities) in zip(traj, truth):
        assert frame.time == t
        np.testing.assert_array_equal(frame.box, box)
        np.testing.assert_array_equal(frame.positions, positions)
        np.testing.assert_array_equal(frame.velocities, velocities)
    if name == "quasi2d":
        assert traj.file_dimension == 3


def test_missing_file_raises_file_not_found(scratch):
    missing = os.path.join(scratch, "no_such_file.h5")
    with pytest.raises(FileNotFoundError) as info:
        gran.open(missing)
    assert info.value.filename == missing


@pytest.mark.parametrize("name", ["not_hdf5", "wrong_shape", "nan", "non_monotonic_time",
                                  "wrong_dtype"])
def test_bad_files_raise_format_error_naming_file_and_dataset(formats_fixtures, name):
    path = os.path.join(formats_fixtures, f"bad_{name}.h5md")
    assert issubclass(gran.FormatError, ValueError)
    with pytest.raises(gran.FormatError) as info:
        for _ in gran.open(path):  # some files are refused at open, some at the bad frame
            pass
    assert str(info.value).startswith(path + ": /"), str(info.value)
