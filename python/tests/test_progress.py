"""compute_trajectory(..., progress=...): a line with the rate and ETA on stderr, as
gran-analyze --progress prints it, and the same results as without it."""
import re

import numpy as np
import pytest

import gran

LINE = re.compile(r"run\.h5: frame \d+ of \d+, \S+ frames/s, ETA ")


@pytest.mark.parametrize("make, column, options", [
    (lambda: gran.VelocityCorrelation(dr=1.0), "par", {}),
    (lambda: gran.StructureFactor(), "s_par", {}),
    (lambda: gran.FlowField(extent=4.0, bin=1.0), "u_x", {"lag_frames": 1}),
])
def test_progress_goes_to_stderr_and_changes_nothing(sim_run, capsys, make, column, options):
    traj = gran.open(sim_run)
    shown = make().compute_trajectory(traj, step=6, progress=0, **options)
    captured = capsys.readouterr()
    assert len(LINE.findall(captured.err)) == 10, captured.err  # frames 0, 6, ..., 54
    assert captured.out == ""
    silent = make().compute_trajectory(traj, step=6, **options)
    assert capsys.readouterr().err == ""
    assert np.array_equal(getattr(shown, column), getattr(silent, column), equal_nan=True)


@pytest.mark.parametrize("bad", [-1, float("nan"), "soon"])
def test_bad_progress_is_refused(sim_run, bad):
    with pytest.raises(ValueError, match="progress: expected True, False or a number of seconds"):
        gran.VelocityCorrelation().compute_trajectory(gran.open(sim_run), progress=bad)
