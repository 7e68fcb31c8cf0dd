"""Every analysis through every interface that has it, on the same frames: gran-analyze (the
command line), the array API (gran.*) and gran.mda (MDAnalysis), on a gran-sim run and on a
LAMMPS dump, for several frame selections (start, stop, step) and the flow field's lags 0, 1
and 2 frames.

ANALYSES is the table of interfaces; test_every_analysis_is_compared holds it to what the
package and gran-analyze offer, so that an analysis added to any interface without a
comparison here fails the suite.

Tolerance: the interfaces call the same C++ kernels with the same numbers in the same order
(the array API and gran.mda through the same binding, gran-analyze through the same compute
objects), so they agree to the last bit in practice; asserted to 1e-12 relative (1e-15
absolute for values at 0), which leaves room for nothing but summation order. The numbers must
be the same: MDAnalysis holds coordinates, velocities and the box as float32, so on a gran
file (float64) gran.mda is compared with the array API fed the Universe's float32 arrays, and
the float64 file with gran-analyze; on the LAMMPS dump, whose text MDAnalysis reads as float32
and whose H5MD conversion (MDAnalysis' H5MDWriter) stores those float32 numbers, all three
are compared directly.
"""

import inspect
import os
import re
import subprocess
import warnings

import h5py
import MDAnalysis as mda
import numpy as np
import pytest
from MDAnalysis.analysis.base import AnalysisBase

import gran
import gran.mda
from conftest import driven_run, run
from test_lammps import TEXT_DUMP, lmp, run_lammps  # noqa: F401 (lmp is a fixture)

RTOL, ATOL = 1e-12, 1e-15

# name: (gran-analyze subcommand, array API name in gran, gran.mda class or None). Analyses of
# a file's collision log or observables have no gran.mda class: a Universe carries neither.
ANALYSES = {
    "corr": ("corr", "VelocityCorrelation", "VelocityCorrelation"),
    "structure": ("structure", "StructureFactor", "StructureFactor"),
    "currents": ("currents", "CurrentCorrelation", None),
    "vortex": ("vortex", "FlowField", "FlowField"),
    "collisions": ("collisions", "CollisionVelocities", None),
    "pressure": ("pressure", "pressure", None),
}
# What the interfaces offer besides analyses.
NOT_ANALYSES_CLI = {"info", "validate",  # a file's summary and its schema check
                    "snapshot", "movie",  # an image of one frame, a movie of frames
                    "repack",             # h5repack keeping the view virtual
                    "merge"}              # joins partial results of the analyses
NOT_ANALYSES_PYTHON = {"open", "Trajectory", "GSDTrajectory", "Frame", "FormatError",
                       "block_average", "Table", "ErrorsNotConvergedWarning"}

CORR_COLUMNS = ["r", "r_lower", "r_upper", "pairs", "par", "par_error", "perp", "perp_error",
                "par_over_T", "par_over_T_error", "perp_over_T", "perp_over_T_error"]
STRUCTURE_COLUMNS = ["k", "k_lower", "k_upper", "wave_vectors", "s_par", "s_par_error",
                     "s_perp", "s_perp_error", "s_par_over_T", "s_par_over_T_error",
                     "s_perp_over_T", "s_perp_over_T_error"]
FLOW_FIELDS = ["count", "pair_distribution", "u_x", "u_y", "u_x_error", "u_y_error", "mean_x",
               "mean_y", "mean_x_error", "mean_y_error", "vorticity", "stream_function"]
FLOW_SCALARS = ["origin_speed", "origin_speed_error", "ratio", "ratio_error"]
LAGS = (0, 1, 2)

# Frame selections (start, stop, step) per data set: everything, and a strided window.
GRAN_SELECTIONS = [(None, None, None), (2, 20, 3)]
LAMMPS_SELECTIONS = [(1, None, None), (2, 29, 3)]

largest = {}  # analysis -> largest relative difference seen


@pytest.fixture(scope="module", autouse=True)
def print_largest_differences():
    """After the module's tests: the largest relative difference per analysis (shown with
    pytest -s)."""
    yield
    for analysis, difference in largest.items():
        print(f"\n{analysis}: largest relative difference between interfaces {difference:.3g}")


def agree(analysis, got, want, what):
    """assert_allclose at the stated tolerance, recording the largest relative difference."""
    got = np.asarray(got, dtype=np.float64)
    want = np.asarray(want, dtype=np.float64)
    assert got.shape == want.shape, what
    np.testing.assert_array_equal(np.isnan(got), np.isnan(want), err_msg=what)
    both = ~np.isnan(want)
    if both.any():
        difference = np.abs(got[both] - want[both]) / np.maximum(np.abs(want[both]), ATOL)
        largest[analysis] = max(largest.get(analysis, 0.0), float(difference.max()))
    np.testing.assert_allclose(got, want, rtol=RTOL, atol=ATOL, equal_nan=True, err_msg=what)


def frames_option(start, stop, step):
    """--frames for a Python slice (None fields empty)."""
    return ":".join("" if v is None else str(v) for v in (start, stop, step))


def run_options(start, stop, step):
    return {k: v for k, v in (("start", start), ("stop", stop), ("step", step)) if v is not None}


@pytest.fixture(scope="module")
def cli(gran_bin, scratch):
    """cli(name, *args) -> the open result file of gran-analyze *args -o <scratch>/<name>.h5."""
    opened = []

    def call(name, *args):
        out = os.path.join(scratch, f"cross-{name}.h5")
        run(os.path.join(gran_bin, "gran-analyze"), *args, "-o", out)
        opened.append(h5py.File(out, "r"))
        return opened[-1]

    yield call
    for f in opened:
        f.close()


@pytest.fixture(scope="module")
def short_run(gran_bin, scratch):
    """A gran-sim run of 24 frames (MDAnalysis reads gran's 3D view at about 40 ms a frame, so
    the session's 60-frame run would take most of this module's time), N = 300, every
    collision logged."""
    return driven_run(gran_bin, os.path.join(scratch, "cross.h5"), 300, 24, 11)


@pytest.fixture(scope="module")
def gran_universe(short_run):
    """The gran-sim run as MDAnalysis reads it (its 3D view, float32)."""
    return mda.Universe(short_run, format="H5MD", topology_format="MINIMAL",
                        n_atoms=gran.open(short_run).n_particles, convert_units=False)


@pytest.fixture(scope="module")
def lammps(lmp, scratch):  # noqa: F811 (the fixture of test_lammps)
    """(the text dump as a Universe, its H5MD conversion's path)."""
    directory = run_lammps(lmp, os.path.join(scratch, "lammps-cross"), TEXT_DUMP)
    dump = os.path.join(directory, "gas.lammpstrj")
    u = mda.Universe(dump, topology_format="LAMMPSDUMP", format="LAMMPSDUMP")
    converted = os.path.join(directory, "gas.h5md")
    with mda.Writer(converted, n_atoms=len(u.atoms), format="H5MD", positions=True,
                    velocities=True, convert_units=False) as writer:
        for _ in u.trajectory:
            writer.write(u.atoms)
    return u, converted


def universe_frames(u):
    """Every frame of a Universe as the float32 (box, positions, velocities) gran.mda feeds."""
    out = []
    for ts in u.trajectory:
        out.append((np.array(ts.dimensions[:2], dtype=np.float64), u.atoms.positions.copy(),
                    u.atoms.velocities.copy()))
    return out


def selected(n_frames, start, stop, step):
    return range(*slice(start, stop, step).indices(n_frames))


def mda_agrees_with_fed(kind, through_mda, fed, universe, selection, names, frames_used):
    """gran.mda's results equal the array API's `fed` the Universe's own (float32) frames of
    `selection`, one compute() each."""
    frames = universe_frames(universe)
    for k in selected(len(frames), *selection):
        fed.compute(*frames[k])
    assert through_mda.n_frames == fed.n_frames == frames_used
    for name in names + ["temperature", "temperature_error"]:
        agree(kind, getattr(through_mda.results, name), getattr(fed, name),
              f"gran.mda against the array API: {name}")


# --- the registry --------------------------------------------------------------------------

def test_every_analysis_is_compared(gran_bin):
    """Every gran.mda analysis, every analysis of the gran package and every gran-analyze
    subcommand that analyses appears in ANALYSES, and every entry names what exists."""
    mda_classes = {name for name, obj in vars(gran.mda).items()
                   if inspect.isclass(obj) and issubclass(obj, AnalysisBase)
                   and obj.__module__ == gran.mda.__name__ and not name.startswith("_")}
    assert mda_classes == {m for _, _, m in ANALYSES.values() if m}, mda_classes
    python = set(gran.__all__) - NOT_ANALYSES_PYTHON
    assert python == {a for _, a, _ in ANALYSES.values()}, python
    help_text = subprocess.run([os.path.join(gran_bin, "gran-analyze"), "--help"],
                               capture_output=True, text=True, check=True).stdout
    subcommands = set(re.findall(r"^  (\w+)  ", help_text.split("Subcommands:")[1], re.M))
    assert subcommands - NOT_ANALYSES_CLI == {c for c, _, _ in ANALYSES.values()}, subcommands


# --- corr ----------------------------------------------------------------------------------

def corr_cli(cli, path, selection, tag):
    f = cli(f"corr-{tag}", "corr", path, "--dr", 0.5, "--frames", frames_option(*selection))
    table = f["run0/correlation"]
    return {name: np.asarray(table[name]) for name in CORR_COLUMNS}, dict(table.attrs)


def corr_agree(kernel, n_frames, columns, attrs, what):
    for name in CORR_COLUMNS:
        agree("corr", getattr(kernel, name), columns[name], f"{what}: {name}")
    agree("corr", kernel.temperature, attrs["temperature"], f"{what}: temperature")
    assert n_frames == attrs["frames_used"], what


@pytest.mark.parametrize("selection", GRAN_SELECTIONS)
def test_corr_gran_file(short_run, gran_universe, cli, selection):
    columns, attrs = corr_cli(cli, short_run, selection, f"gran-{selection[0]}")
    array = gran.VelocityCorrelation(dr=0.5).compute_trajectory(gran.open(short_run),
                                                                **run_options(*selection))
    corr_agree(array, array.n_frames, columns, attrs, "array API against gran-analyze corr")
    through_mda = gran.mda.VelocityCorrelation(gran_universe.atoms, dr=0.5).run(
        **run_options(*selection))
    mda_agrees_with_fed("corr", through_mda, gran.VelocityCorrelation(dr=0.5), gran_universe,
                        selection, CORR_COLUMNS, attrs["frames_used"])


@pytest.mark.parametrize("selection", LAMMPS_SELECTIONS)
def test_corr_lammps(lammps, cli, selection):
    u, converted = lammps
    columns, attrs = corr_cli(cli, converted, selection, f"lammps-{selection[0]}")
    array = gran.VelocityCorrelation(dr=0.5).compute_trajectory(gran.open(converted),
                                                                **run_options(*selection))
    corr_agree(array, array.n_frames, columns, attrs, "array API against gran-analyze corr")
    through_mda = gran.mda.VelocityCorrelation(u.atoms, dr=0.5).run(**run_options(*selection))
    corr_agree(through_mda.results, through_mda.n_frames, columns, attrs,
               "gran.mda against gran-analyze corr")


# --- structure -----------------------------------------------------------------------------

def structure_cli(cli, path, selection, tag):
    f = cli(f"structure-{tag}", "structure", path, "--frames", frames_option(*selection))
    table = f["run0/structure"]
    return {name: np.asarray(table[name]) for name in STRUCTURE_COLUMNS}, dict(table.attrs)


def structure_agree(kernel, columns, attrs, what):
    for name in STRUCTURE_COLUMNS:
        agree("structure", getattr(kernel, name), columns[name], f"{what}: {name}")
    agree("structure", kernel.temperature, attrs["temperature"], f"{what}: temperature")
    # No bin without a wave vector, in either.
    assert np.all(np.isfinite(columns["k"])) and np.all(columns["wave_vectors"] > 0), what


@pytest.mark.parametrize("selection", GRAN_SELECTIONS)
def test_structure_gran_file(short_run, gran_universe, cli, selection):
    columns, attrs = structure_cli(cli, short_run, selection, f"gran-{selection[0]}")
    array = gran.StructureFactor().compute_trajectory(gran.open(short_run),
                                                      **run_options(*selection))
    structure_agree(array, columns, attrs, "array API against gran-analyze structure")
    assert array.n_frames == attrs["frames_used"]
    through_mda = gran.mda.StructureFactor(gran_universe.atoms).run(**run_options(*selection))
    mda_agrees_with_fed("structure", through_mda, gran.StructureFactor(), gran_universe,
                        selection, STRUCTURE_COLUMNS, attrs["frames_used"])


@pytest.mark.parametrize("selection", LAMMPS_SELECTIONS)
def test_structure_lammps(lammps, cli, selection):
    u, converted = lammps
    columns, attrs = structure_cli(cli, converted, selection, f"lammps-{selection[0]}")
    array = gran.StructureFactor().compute_trajectory(gran.open(converted),
                                                      **run_options(*selection))
    structure_agree(array, columns, attrs, "array API against gran-analyze structure")
    through_mda = gran.mda.StructureFactor(u.atoms).run(**run_options(*selection))
    assert through_mda.n_frames == attrs["frames_used"]
    structure_agree(through_mda.results, columns, attrs, "gran.mda against gran-analyze")


# --- currents ------------------------------------------------------------------------------

@pytest.mark.parametrize("selection", GRAN_SELECTIONS)
def test_currents_gran_file(short_run, cli, scratch, selection):
    """gran.CurrentCorrelation against gran-analyze currents (no gran.mda class: a Universe's
    frame times are not checked for the equal spacing the lags need)."""
    from test_current_correlation import assert_equals_result

    f = cli(f"currents-gran-{selection[0]}", "currents", short_run, "--max-lag", 2,
            "--frames", frames_option(*selection))
    f.close()
    array = gran.CurrentCorrelation(max_lag=2.0).compute_trajectory(gran.open(short_run),
                                                                    **run_options(*selection))
    assert_equals_result(array, os.path.join(scratch, f"cross-currents-gran-{selection[0]}.h5"),
                         rtol=RTOL)


# --- vortex (flow field) -------------------------------------------------------------------

def vortex_cli(cli, path, selection, tag, *extra):
    """The tables of one gran-analyze vortex call with --lag 0, 1 and 2 frame intervals."""
    times = gran.open(path).times
    interval = (times[-1] - times[0]) / (len(times) - 1)
    lags = [str(lag * interval) for lag in LAGS]
    f = cli(f"vortex-{tag}", "vortex", path, "--extent", 4, "--bin", 1, "--frames",
            frames_option(*selection), "--lag", *lags, *extra)
    out = []
    for k, lag in enumerate(LAGS):
        table = f[f"run0/lag{k}"]
        assert table.attrs["lag_frames"] == lag
        out.append(({name: np.asarray(table[name]) for name in FLOW_FIELDS}, dict(table.attrs)))
    return out


def flow_agree(field, columns, attrs, what):
    for name in FLOW_FIELDS:
        agree("vortex", np.ravel(field[name]), columns[name], f"{what}: {name}")
    for name in FLOW_SCALARS:
        agree("vortex", field[name], attrs[name], f"{what}: {name}")
    assert field["n_frames"] == attrs["frames_used"], what


def array_field(kernel):
    return {name: getattr(kernel, name) for name in FLOW_FIELDS + FLOW_SCALARS + ["n_frames"]}


def mda_field(analysis):
    return {name: getattr(analysis.results, name)
            for name in FLOW_FIELDS + FLOW_SCALARS + ["n_frames"]}


@pytest.mark.parametrize("selection", GRAN_SELECTIONS)
def test_vortex_gran_file(short_run, gran_universe, cli, selection):
    tables = vortex_cli(cli, short_run, selection, f"gran-{selection[0]}")
    lab_tables = vortex_cli(cli, short_run, selection, f"gran-lab-{selection[0]}", "--lab-frame")
    traj = gran.open(short_run)
    frames = universe_frames(gran_universe)
    for lag, (columns, attrs), (lab_columns, lab_attrs) in zip(LAGS, tables, lab_tables):
        what = f"lag {lag} frames"
        by_frames = gran.FlowField(extent=4).compute_trajectory(
            traj, lag_frames=lag, **run_options(*selection))
        flow_agree(array_field(by_frames), columns, attrs, f"{what}: array API, lag_frames")
        by_time = gran.FlowField(extent=4).compute_trajectory(
            traj, lag=attrs["lag_requested"], **run_options(*selection))
        flow_agree(array_field(by_time), columns, attrs, f"{what}: array API, lag")
        assert (by_time.lag_frames, by_time.lag_time) == (lag, attrs["lag_time"])
        # The lab frame, which gran.mda is compared in below (its float32 frames, fed by hand).
        lab = gran.FlowField(extent=4, lab_frame=True).compute_trajectory(
            traj, lag_frames=lag, **run_options(*selection))
        flow_agree(array_field(lab), lab_columns, lab_attrs, f"{what}: array API, lab frame")

        # The gas drifts (white noise): a lagged field in the centre of mass's frame needs the
        # image counters, which MDAnalysis does not give, so gran.mda refuses it and is compared
        # in the lab frame.
        if lag:
            with pytest.raises(ValueError, match="image counters"):
                gran.mda.FlowField(gran_universe.atoms, extent=4, lag_frames=lag).run(
                    **run_options(*selection))
        through_mda = gran.mda.FlowField(gran_universe.atoms, extent=4, lag_frames=lag,
                                         lab_frame=True).run(**run_options(*selection))
        fed = gran.FlowField(extent=4, lab_frame=True)
        for k in selected(len(frames), *selection):
            if k + lag < len(frames):
                box, p, v = frames[k]
                later = frames[k + lag]
                fed.compute(box, p, v, *(later[1:] if lag else (None, None)))
        # Every selected origin with a lagged frame: F - lag of F frames without a selection.
        assert through_mda.results.n_frames == fed.n_frames == attrs["frames_used"], what
        for name in FLOW_FIELDS + FLOW_SCALARS:
            agree("vortex", getattr(through_mda.results, name), getattr(fed, name),
                  f"{what}: gran.mda against the array API: {name}")


@pytest.mark.parametrize("selection", LAMMPS_SELECTIONS)
def test_vortex_lammps(lammps, cli, selection):
    u, converted = lammps
    tables = vortex_cli(cli, converted, selection, f"lammps-{selection[0]}")
    traj = gran.open(converted)
    for lag, (columns, attrs) in zip(LAGS, tables):
        what = f"lag {lag} frames"
        array = gran.FlowField(extent=4).compute_trajectory(traj, lag_frames=lag,
                                                            **run_options(*selection))
        flow_agree(array_field(array), columns, attrs, f"{what}: array API")
        through_mda = gran.mda.FlowField(u.atoms, extent=4, lag_frames=lag).run(
            **run_options(*selection))
        flow_agree(mda_field(through_mda), columns, attrs, f"{what}: gran.mda")


def test_mda_flow_field_lag_uses_every_origin(gran_universe, short_run):
    """Without a selection MDAnalysis reads frame after frame: after the lagged frame, the
    iteration must continue from the origin's successor (it used to continue from the lagged
    frame's, so that only every (lag+1)-th frame was an origin)."""
    n = len(gran_universe.trajectory)
    analysis = gran.mda.FlowField(gran_universe.atoms, extent=4, lag_frames=2, lab_frame=True).run()
    assert analysis.results.n_frames == n - 2


# --- collisions and pressure: gran-analyze and the array API -------------------------------

def test_collisions(short_run, cli, lammps, gran_bin):
    f = cli("collisions", "collisions", short_run, "--bin-width", 0.2, "--blocks", 8)
    table = f["run0/collisions"]
    cv = gran.CollisionVelocities(bin_width=0.2, blocks=8).compute(short_run)
    for name in table:
        agree("collisions", getattr(cv, name), np.asarray(table[name]), name)
    for name in ("temperature", "vc2_over_T", "vc2_over_T_error", "hellinger_u"):
        agree("collisions", getattr(cv, name), table.attrs[name], name)
    # A file without a collision log: both refuse it, naming the dataset.
    _, converted = lammps
    refused = subprocess.run([os.path.join(gran_bin, "gran-analyze"), "collisions", converted,
                              "-o", converted + ".collisions.h5"], capture_output=True, text=True)
    assert refused.returncode == 3 and "/events/collisions: expected a collision log" in \
        refused.stderr
    with pytest.raises(gran.FormatError, match="/events/collisions: expected a collision log"):
        gran.CollisionVelocities().compute(converted)
    with pytest.raises(gran.FormatError, match="/events/collisions: expected a collision log"):
        gran.open(converted).collisions()


@pytest.mark.parametrize("blocks", [5, "auto"])
def test_pressure(short_run, cli, gran_bin, scratch, blocks):
    f = cli(f"pressure-{blocks}", "pressure", short_run, "--skip", 5, "--blocks", blocks)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        tables = gran.pressure(short_run, skip=5.0, blocks=blocks)
    for name, table in tables.items():
        for column in table:
            agree("pressure", table[column], np.asarray(f[name][column]), f"{name}/{column}")
    # The warnings gran-analyze prints, word for word, as Python warnings.
    printed = run(os.path.join(gran_bin, "gran-analyze"), "pressure", short_run, "--skip", 5,
                  "--blocks", blocks, "-o",
                  os.path.join(scratch, f"cross-pressure-{blocks}.csv")).stdout
    expected = [line.strip() for line in printed.splitlines()
                if line.strip().startswith("warning:")]
    assert [str(w.message) for w in caught if w.category is gran.ErrorsNotConvergedWarning] == \
        [f"gran-analyze pressure: {line}" for line in expected]
