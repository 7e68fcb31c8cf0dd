"""What the Python interface refuses, renames and reports as the command line does: extreme
numbers that would crash a kernel, dtypes the docs exclude, a file without a collision log,
unconverged pressure errors, empty structure-factor bins, slices of a trajectory, the CLI's
option names and its lags in sigma/v0."""

import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

import gran
from conftest import run

BOX = 20.0
SETUP = """
import numpy as np, gran
rng = np.random.default_rng(0)
pos = rng.uniform(0, 20, (300, 2)); vel = rng.normal(size=(300, 2))
"""


def frame(n=300, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(0, BOX, (n, 2)), rng.normal(size=(n, 2))


# Numbers the trajectory reader refuses in a file: given as arrays they used to reach the
# kernels, which overflowed a cell index (segmentation fault) or asked for a vast allocation.
# Each case runs in its own interpreter, so that a crash fails the case instead of the session.
@pytest.mark.parametrize("call, argument", [
    ("gran.VelocityCorrelation().compute(1e-300, pos, vel)", "box"),
    ("gran.VelocityCorrelation().compute(1e-200, pos, vel)", "box"),
    ("gran.VelocityCorrelation().compute([1e-300, 20.0], pos, vel)", "box"),
    ("gran.VelocityCorrelation().compute(20.0, pos * 1e20, vel)", "positions"),
    ("gran.VelocityCorrelation().compute(20.0, pos * 1e300, vel)", "positions"),
    ("gran.VelocityCorrelation(method='fft').compute(20.0, pos * 1e20, vel)", "positions"),
    ("gran.VelocityCorrelation().compute(20.0, pos, vel * 1e300)", "velocities"),
    ("gran.FlowField(extent=3).compute(20.0, pos * 1e300, vel)", "positions"),
    ("gran.FlowField(extent=3).compute(20.0, pos, vel, pos * 1e300, vel)", "later_positions"),
    ("gran.FlowField(extent=3).compute(20.0, pos, vel, pos, vel * 1e200)", "later_velocities"),
    ("gran.StructureFactor().compute(20.0, pos * 1e300, vel)", "positions"),
    ("gran.StructureFactor().compute(1e-300, pos, vel)", "box"),
    ("gran._gran._CorrelationKernelTimer(gran.VelocityCorrelation(), 20.0, pos * 1e300, vel)",
     "positions"),
])
def test_extreme_values_raise_value_error_naming_the_argument(call, argument):
    code = SETUP + f"""
try:
    {call}
except ValueError as e:
    print("ValueError:", e)
"""
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, f"{call}: exit {result.returncode}\n{result.stderr}"
    assert result.stdout.startswith(f"ValueError: {argument}: "), result.stdout


def test_vast_dilute_boxes_are_analysed():
    """Exact pairs and the flow field in boxes of 1e9 and 1e12 sigma (a dilute gas, positions
    in one corner): the cell lists have at most 2 sqrt(N) cells a side instead of L / rmax
    (1e8, which used to exhaust memory, or an int overflow); every pair is still found."""
    p, v = frame()
    small = gran.VelocityCorrelation(rmax=9, method="exact").compute(BOX, p, v)
    for box in (1e9, 1e12):
        vast = gran.VelocityCorrelation(rmax=9, method="exact").compute(box, p, v)
        # The pairs within 9 sigma, as in the periodic box of 20 but without the images.
        assert 0 < vast.pairs.sum() < small.pairs.sum()
        field = gran.FlowField(extent=3).compute(box, p, v)
        assert field.count.sum() > 0


@pytest.mark.parametrize("dtype", [np.int64, np.int32, np.float16, np.complex128, bool])
def test_coordinates_other_than_float32_and_float64_are_refused(dtype):
    p, v = frame()
    for compute in (gran.VelocityCorrelation(), gran.FlowField(extent=3.0),
                    gran.StructureFactor()):
        with pytest.raises(TypeError, match="^positions: expected float32 or float64 values, "
                                            "found dtype"):
            compute.compute(BOX, p.astype(dtype), v)
        with pytest.raises(TypeError, match="^velocities: expected float32 or float64"):
            compute.compute(BOX, p, v.astype(dtype))
    with pytest.raises(TypeError, match="^later_positions: expected float32 or float64"):
        gran.FlowField(extent=3.0).compute(BOX, p, v, p.astype(dtype), v)


def test_box_may_be_an_integer_but_not_float16():
    p, v = frame()
    as_int = gran.VelocityCorrelation().compute(20, p, v).par
    np.testing.assert_array_equal(as_int, gran.VelocityCorrelation().compute(20.0, p, v).par)
    with pytest.raises(TypeError, match="^box: expected float32, float64 or integer"):
        gran.VelocityCorrelation().compute(np.float16(20), p, v)


def test_collisions_without_a_log_raise_format_error(formats_fixtures, sim_run):
    path = os.path.join(formats_fixtures, "foreign_lammps.h5md")
    with pytest.raises(gran.FormatError,
                       match=f"^{path}: /events/collisions: expected a collision log, found none"):
        gran.open(path).collisions()
    log = gran.open(sim_run).collisions(0, 5)
    assert len(log["time"]) == 5 and np.all(np.diff(log["time"]) >= 0)


def test_trajectory_slices_are_lists_of_frames(sim_run):
    traj = gran.open(sim_run)
    first = traj[0:3]
    assert isinstance(first, list) and len(first) == 3
    for k, f in enumerate(first):
        assert f.time == traj.times[k]
        np.testing.assert_array_equal(f.positions, traj[k].positions)
    assert [f.time for f in traj[::-20]] == list(traj.times[::-20])
    assert [f.time for f in traj[-2:]] == list(traj.times[-2:])
    assert traj[5:2] == []
    with pytest.raises(ValueError):
        traj[::0]


def test_structure_factor_has_no_empty_bins():
    p, v = frame()
    sf = gran.StructureFactor().compute(BOX, p, v)
    assert np.all(np.isfinite(sf.k)) and np.all(sf.wave_vectors > 0)
    assert sf.k_lower[0] == pytest.approx(2 * np.pi / BOX)
    # A dk of a quarter of 2 pi / L leaves the three bins below 2 pi / L out as well.
    fine = gran.StructureFactor(dk=np.pi / (2 * BOX), kmax=1.0).compute(BOX, p, v)
    assert fine.k_lower[0] == pytest.approx(2 * np.pi / BOX)
    assert np.all(fine.wave_vectors > 0) and np.all(np.isfinite(fine.s_perp))


@pytest.mark.parametrize("make, old, new, value", [
    (gran.VelocityCorrelation, "r_max", "rmax", 6.0),
    (gran.StructureFactor, "k_max", "kmax", 2.0),
    (gran.CollisionVelocities, "x_max", "xmax", 5.0),
])
def test_old_keyword_spellings_are_deprecated_and_mean_the_same(make, old, new, value):
    with pytest.warns(DeprecationWarning, match=f"{old} is deprecated, spell it {new}"):
        renamed = make(**{old: value})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert getattr(make(**{new: value}), new) == value
    assert getattr(renamed, new) == value
    with pytest.warns(DeprecationWarning):
        assert getattr(renamed, old) == value
    with pytest.raises(TypeError, match=f"{old} and {new} are the same parameter"):
        make(**{old: value, new: value})
    with pytest.raises(TypeError, match="unexpected keyword argument 'r_maks'"):
        make(r_maks=value)


def test_mda_classes_take_the_cli_names(sim_run):
    import MDAnalysis as mda

    import gran.mda
    u = mda.Universe(sim_run, format="H5MD", topology_format="MINIMAL", n_atoms=500,
                     convert_units=False)
    vc = gran.mda.VelocityCorrelation(u.atoms, rmax=5.0).run(stop=2)
    assert vc.results.r_upper[-1] == 5.0
    with pytest.warns(DeprecationWarning, match="r_max is deprecated"):
        old = gran.mda.VelocityCorrelation(u.atoms, r_max=5.0).run(stop=2)
    np.testing.assert_array_equal(old.results.par, vc.results.par)
    sf = gran.mda.StructureFactor(u.atoms, kmax=1.0).run(stop=2)
    assert sf.results.k_upper[-1] == 1.0
    with pytest.raises(TypeError, match="lag_frames: expected a whole number of frames"):
        gran.mda.FlowField(u.atoms, lag_frames=1.5)
    # MDAnalysis' AnalysisBase takes and ignores any keyword; gran.mda refuses what it does
    # not know (lag= in sigma/v0 is gran.FlowField.compute_trajectory's, not this class's).
    for make, keyword in ((gran.mda.FlowField, "lag"), (gran.mda.VelocityCorrelation, "r_maks"),
                          (gran.mda.StructureFactor, "k_maks")):
        with pytest.raises(TypeError, match=f"unexpected keyword argument '{keyword}'"):
            make(u.atoms, **{keyword: 1.0})
    gran.mda.FlowField(u.atoms, extent=3, verbose=False).run(stop=1)


def test_flow_field_lag_in_time_follows_the_cli(sim_run, analyze):
    """lag= is --lag: sigma/v0, rounded to whole frame intervals (0.7 intervals is 1 frame),
    with the lag used reported; lag_frames= counts frames."""
    traj = gran.open(sim_run)
    interval = traj.times[1] - traj.times[0]
    f = analyze("vortex-lag", "vortex", sim_run, "--extent", 4, "--frames", "0:40",
                "--lag", 0.7 * interval, "--lag", 2 * interval)
    for k, lag_frames in enumerate([1, 2]):
        attrs = f[f"run0/lag{k}"].attrs
        by_time = gran.FlowField(extent=4).compute_trajectory(
            traj, lag=attrs["lag_requested"], start=0, stop=40)
        by_frames = gran.FlowField(extent=4).compute_trajectory(
            traj, lag_frames=lag_frames, start=0, stop=40)
        assert attrs["lag_frames"] == by_time.lag_frames == by_frames.lag_frames == lag_frames
        assert by_time.lag_time == by_frames.lag_time == attrs["lag_time"]
        np.testing.assert_array_equal(by_time.u_x.ravel(), f[f"run0/lag{k}"]["u_x"])
        np.testing.assert_array_equal(by_frames.u_x, by_time.u_x)
    ff = gran.FlowField(extent=4)
    with pytest.raises(TypeError):
        ff.compute_trajectory(traj, 2)  # a bare number: frames or sigma/v0? Named only.
    with pytest.raises(TypeError, match="lag .* or lag_frames, not both"):
        ff.compute_trajectory(traj, lag=1.0, lag_frames=2)
    with pytest.raises(ValueError, match="^lag: expected lags >= 0 in sigma/v0, found -1"):
        ff.compute_trajectory(traj, lag=-1.0)
    with pytest.raises(TypeError, match="^lag_frames: expected a whole number of frames"):
        ff.compute_trajectory(traj, lag_frames=0.5)
    with pytest.raises(ValueError, match="no selected origin frame has a frame 100 frames"):
        ff.compute_trajectory(traj, lag_frames=100)
    assert ff.n_frames == 0 and ff.lag_frames is None
    # One lag per FlowField: a second call at another lag would mix two fields.
    ff.compute_trajectory(traj, lag_frames=1, stop=3)
    with pytest.raises(ValueError, match="holds origins at a lag of 1 frames, found 2"):
        ff.compute_trajectory(traj, lag_frames=2, stop=3)
    ff.compute_trajectory(traj, lag=interval, start=3, stop=5)
    assert ff.n_frames == 5
    ff.reset()
    assert ff.lag_frames is None
    assert ff.compute_trajectory(traj, lag_frames=2, stop=3).n_frames == 3


def test_pressure_warns_as_the_cli_prints(sim_run, gran_bin, scratch):
    """Errors that have not converged with the block length: gran-analyze prints a warning,
    gran.pressure raises the same text as an ErrorsNotConvergedWarning (this deterministic
    run's T, Z, G and G_u errors from 5 blocks of 4.5 sigma/v0 have not converged)."""
    printed = run(os.path.join(gran_bin, "gran-analyze"), "pressure", sim_run, "--skip", 5,
                  "--blocks", 5, "-o", os.path.join(scratch, "pressure-warning.csv")).stdout
    lines = [line.strip() for line in printed.splitlines() if line.strip().startswith("warning")]
    assert lines and "have not converged" in lines[0]
    assert issubclass(gran.ErrorsNotConvergedWarning, Warning)
    with pytest.warns(gran.ErrorsNotConvergedWarning) as caught:
        tables = gran.pressure(sim_run, skip=5.0, blocks=5)
    assert [str(w.message) for w in caught] == [f"gran-analyze pressure: {t}" for t in lines]
    assert tables["runs"]["errors_converged"][0] == 0


def test_pressure_options_as_the_cli(sim_run, analyze):
    f = analyze("pressure-auto", "pressure", sim_run, "--skip", 5, "--blocks", "auto")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gran.ErrorsNotConvergedWarning)
        auto = gran.pressure(sim_run, skip=5.0, blocks="auto")
        np.testing.assert_array_equal(auto["runs"]["G"], f["runs"]["G"])
        np.testing.assert_array_equal(auto["runs"]["blocks"], f["runs"]["blocks"])
        # 0 used to mean auto silently; the CLI accepts 2 to 1000 or auto.
        for blocks in (0, 1, 1001, "many", True):
            with pytest.raises(ValueError, match="^blocks: expected 2 to 1000 or 'auto'"):
                gran.pressure(sim_run, blocks=blocks)
        # --fit-range and --l0 need --fit; they used to be ignored without fit.
        with pytest.raises(ValueError, match="^fit_range, l0: need fit=True"):
            gran.pressure(sim_run, fit_range="all")
        with pytest.raises(ValueError, match="^fit_range, l0: need fit=True"):
            gran.pressure(sim_run, l0=10.0)
        with pytest.warns(DeprecationWarning, match="fit_ranges is deprecated"):
            with pytest.raises(ValueError, match="^fit: all 2 runs have the same L .* range "
                                                 "'largest=2'"):
                gran.pressure([sim_run, sim_run], skip=5.0, fit=True, fit_ranges=["largest=2"])


def test_messages_name_the_keyword():
    p, v = frame()
    with pytest.raises(ValueError, match="^extent / bin: at most 2000 bins"):
        gran.FlowField(extent=3, bin=1e-300)
    with pytest.raises(ValueError, match="^dr: 0.5 makes more than 1e7 bins"):
        gran.VelocityCorrelation().compute(1e8, p, v)  # rmax defaults to half the box
