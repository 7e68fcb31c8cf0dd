"""Array inputs of the compute objects: dtypes, memory orders, z dropped, no copy of
C-contiguous float64, the GIL released, and the documented errors."""

import re

import numpy as np
import pytest

import gran
from gran import _gran

BOX = 20.0


def frame(n=300, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(0, BOX, (n, 2)), rng.normal(size=(n, 2))


def par_of(positions, velocities, box=BOX):
    return gran.VelocityCorrelation(dr=0.5).compute(box, positions, velocities).par


def test_layouts_and_dtypes_give_the_same_result():
    p, v = frame()
    p32, v32 = p.astype(np.float32), v.astype(np.float32)
    reference = par_of(p32.astype(np.float64), v32.astype(np.float64))
    np.testing.assert_array_equal(par_of(p32, v32), reference)
    np.testing.assert_array_equal(par_of(np.asfortranarray(p32), np.asfortranarray(v32)),
                                  reference)
    with3 = np.zeros((len(p), 3), dtype=np.float32)
    with3[:, :2] = p32
    with3[:, 2] = 7.0  # z is dropped
    vel3 = np.ones((len(v), 3), dtype=np.float64)
    vel3[:, :2] = v32
    np.testing.assert_array_equal(par_of(with3, vel3, [BOX, BOX, 3.0]), reference)
    strided = np.zeros((len(p), 4))
    strided[:, ::2] = p32
    np.testing.assert_array_equal(par_of(strided[:, ::2], v32), reference)


def test_c_contiguous_float64_is_not_copied():
    p, v = frame()
    vc = gran.VelocityCorrelation()
    before = _gran._debug_counters()["input_copies"]
    vc.compute(BOX, p, v)
    assert _gran._debug_counters()["input_copies"] == before
    vc.compute(BOX, p.astype(np.float32), v)
    assert _gran._debug_counters()["input_copies"] == before + 1
    vc.compute(BOX, np.asfortranarray(p), np.asfortranarray(v))
    assert _gran._debug_counters()["input_copies"] == before + 3


def test_compute_releases_the_gil():
    p, v = frame()
    for compute in (gran.VelocityCorrelation(), gran.FlowField(extent=3.0)):
        before = _gran._debug_counters()
        compute.compute(BOX, p, v)
        after = _gran._debug_counters()
        assert after["calls_without_gil"] == before["calls_without_gil"] + 1
        assert after["calls_with_gil"] == before["calls_with_gil"]


def test_results_are_read_only_and_reset_clears():
    p, v = frame()
    vc = gran.VelocityCorrelation().compute(BOX, p, v)
    with pytest.raises(ValueError):
        vc.par[0] = 1.0
    first = vc.par.copy()
    vc.compute(BOX, *frame(seed=1))
    assert vc.n_frames == 2 and not np.array_equal(vc.par, first, equal_nan=True)
    vc.reset()
    assert vc.n_frames == 0
    with pytest.raises(RuntimeError, match="compute"):
        vc.par
    np.testing.assert_array_equal(vc.compute(BOX, p, v).par, first)


@pytest.mark.parametrize("positions, velocities, name", [
    (np.zeros((10, 4)), np.zeros((10, 2)), "positions"),
    (np.zeros(10), np.zeros((10, 2)), "positions"),
    (np.zeros((10, 2)), np.zeros((9, 2)), "velocities"),
    (np.zeros((10, 2)), np.zeros((10, 2, 1)), "velocities"),
    (np.full((10, 2), np.nan), np.zeros((10, 2)), "positions"),
    (np.zeros((10, 2)), np.array([[np.inf, 0.0]] * 10), "velocities"),
])
def test_bad_arrays_raise_value_error_naming_the_argument(positions, velocities, name):
    for compute in (gran.VelocityCorrelation(), gran.FlowField(extent=3.0)):
        with pytest.raises(ValueError, match=f"^{name}: "):
            compute.compute(BOX, positions, velocities)


def test_bad_boxes_and_parameters_name_the_keyword():
    p, v = frame()
    with pytest.raises(ValueError, match="^box: "):
        gran.VelocityCorrelation().compute([BOX, -1.0], p, v)
    with pytest.raises(ValueError, match="^box: "):
        gran.VelocityCorrelation().compute(np.ones((2, 2)), p, v)
    with pytest.raises(ValueError, match="^dr: "):
        gran.VelocityCorrelation(dr=0.0)
    with pytest.raises(ValueError, match="^method: "):
        gran.VelocityCorrelation(method="fast")
    with pytest.raises(ValueError, match="^rmax: "):
        gran.VelocityCorrelation(rmax=BOX).compute(BOX, p, v)
    with pytest.raises(ValueError, match="^bin "):
        gran.FlowField(extent=1.0, bin=2.0)
    with pytest.raises(ValueError, match="^extent "):
        gran.FlowField(extent=9.0).compute(BOX, p, v)
    with pytest.raises(ValueError, match="later_positions, later_velocities"):
        gran.FlowField(extent=3.0).compute(BOX, p, v, later_positions=p)
    with pytest.raises(TypeError, match="^positions: "):
        gran.VelocityCorrelation().compute(BOX, p.astype(complex), v)


def test_compute_trajectory_refusals_name_the_file(sim_run):
    """A parameter the file's box cannot satisfy: the error names the file, then the keyword,
    as gran-analyze's does."""
    traj = gran.open(sim_run)
    half_box = traj[0].box[0] / 2
    for analysis in (gran.VelocityCorrelation(rmax=2 * half_box),
                     gran.StructureFactor(kmax=1e5),
                     gran.FlowField(extent=half_box)):
        with pytest.raises(ValueError, match=f"^{re.escape(sim_run)}: (rmax|kmax|extent)"):
            analysis.compute_trajectory(traj, start=0, stop=2)
