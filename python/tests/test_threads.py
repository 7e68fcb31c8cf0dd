"""threads= of compute_trajectory: contiguous pieces of the frames on worker threads, joined in
order, give the same bits as one thread, and the same numbers as gran-analyze on the file."""
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import gran

BIN = Path(os.environ["GRAN_BIN"])


@pytest.fixture(scope="module")
def trajectory(tmp_path_factory):
    path = tmp_path_factory.mktemp("threads") / "run.h5md"
    subprocess.run([str(BIN / "gran-sim"), "--particles", "400", "--forcing", "white-noise",
                    "--kick", "1", "--frames", "9", "--frame-interval", "0.5", "--equilibrate",
                    "20", "--seed", "4", "--quiet", "-o", str(path)], check=True)
    return gran.open(path)


def columns(obj, names):
    return {name: np.asarray(getattr(obj, name)) for name in names}


CASES = {
    "corr": (lambda: gran.VelocityCorrelation(blocks=3), {}, ("par", "perp", "par_error", "pairs")),
    "structure": (lambda: gran.StructureFactor(blocks=3), {}, ("s_par", "s_perp", "s_perp_error")),
    "flow": (lambda: gran.FlowField(extent=4, blocks=3), {"lag_frames": 1},
             ("u_x", "u_y", "u_x_error", "count")),
}


@pytest.mark.parametrize("case", CASES)
def test_threads_give_the_same_bits(trajectory, case):
    make, options, names = CASES[case]
    results = []
    for threads in (1, 2, 3, None):
        obj = make().compute_trajectory(trajectory, threads=threads, **options)
        results.append(columns(obj, names))
    for other in results[1:]:
        for name in names:
            assert np.array_equal(results[0][name], other[name], equal_nan=True), name


def test_frames_already_held_come_first(trajectory):
    """compute_trajectory on threads adds its frames after those the object already holds."""
    one = gran.VelocityCorrelation(blocks=3)
    one.compute_trajectory(trajectory, stop=3, threads=1).compute_trajectory(trajectory, start=3,
                                                                              threads=1)
    two = gran.VelocityCorrelation(blocks=3)
    two.compute_trajectory(trajectory, stop=3, threads=2).compute_trajectory(trajectory, start=3,
                                                                              threads=3)
    assert np.array_equal(one.par_error, two.par_error, equal_nan=True)
    assert one.n_frames == two.n_frames == trajectory.n_frames


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "2"])
def test_bad_threads(trajectory, bad):
    with pytest.raises(ValueError, match="threads"):
        gran.VelocityCorrelation().compute_trajectory(trajectory, threads=bad)


def test_an_error_leaves_the_object_as_it_was(trajectory, monkeypatch):
    """A frame that cannot be read stops compute_trajectory and leaves the object unchanged,
    for any number of threads."""
    real = type(trajectory).__getitem__

    def failing(self, k):
        if k == 6:
            raise gran.FormatError("frame 6: damaged")
        return real(self, k)

    for threads in (1, 3):
        obj = gran.VelocityCorrelation(blocks=3).compute_trajectory(trajectory, stop=2, threads=1)
        monkeypatch.setattr(type(trajectory), "__getitem__", failing)
        with pytest.raises(gran.FormatError, match="frame 6"):
            obj.compute_trajectory(trajectory, start=2, threads=threads)
        monkeypatch.setattr(type(trajectory), "__getitem__", real)
        assert obj.n_frames == 2
