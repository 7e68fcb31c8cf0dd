"""GSD files (HOOMD-blue) through gran.open, and gran-convert into gran's H5MD.

The GSD files are written here with the gsd package: float32 positions in HOOMD's box centred
at 0 (some exactly on its lower edge, some with image counters), float32 velocities, steps.
gran.open on the GSD and on its conversion give the same frames; gran-analyze corr on the
conversion gives what gran.VelocityCorrelation gives on the GSD frames; gran-analyze validate
passes the conversion; bad files are refused naming the file and the frame. A LAMMPS text
dump converted through MDAnalysis holds the numbers MDAnalysis reads from it.
"""

import glob
import os
import subprocess
import time

import gsd.hoomd
import h5py
import MDAnalysis as mda
import numpy as np
import pytest

import gran
from test_lammps import TEXT_DUMP, TIMESTEP, run_lammps, lmp  # noqa: F401 (lmp: a fixture)

N, L, FRAMES, STEPS_PER_FRAME, TIME_STEP = 300, 20.0, 8, 50, 0.01
# gsd 3 (Debian 13) names a frame Frame and spells the modes "w", "r"; gsd 2.7 (Debian 12)
# has Snapshot and "wb", "rb", and each refuses the other's modes with ValueError.
GSDFrame = getattr(gsd.hoomd, "Frame", None) or gsd.hoomd.Snapshot


def open_gsd(path, mode):
    try:
        return gsd.hoomd.open(path, mode)
    except ValueError:
        return gsd.hoomd.open(path, mode + "b")


def write_gsd(path, frames=FRAMES, box=(L, L, 0, 0, 0, 0), z=0.0, velocities=True, seed=3,
              velocity_frames=None):
    """A HOOMD-schema GSD file of N disks; positions uniform in [-L/2, L/2); `velocity_frames`:
    the frames that store velocities (default every frame when `velocities`)."""
    rng = np.random.default_rng(seed)
    with open_gsd(path, "w") as f:
        for k in range(frames):
            s = GSDFrame()
            s.configuration.step = STEPS_PER_FRAME * k
            s.configuration.box = list(box)
            s.configuration.dimensions = 2 if box[2] == 0 else 3
            s.particles.N = N
            p = np.full((N, 3), z, np.float32)
            p[:, :2] = rng.uniform(-box[0] / 2, box[0] / 2, (N, 2))
            p[0, :2] = [-box[0] / 2, -box[1] / 2]  # on the lower edge: x + L/2 = 0 exactly
            p[1, :2] = np.nextafter(np.float32(box[0] / 2), np.float32(0))  # just below L/2
            s.particles.position = p
            image = np.zeros((N, 3), np.int32)
            image[:, :2] = rng.integers(-2, 3, (N, 2))
            s.particles.image = image
            if velocities and (velocity_frames is None or k in velocity_frames):
                v = np.zeros((N, 3), np.float32)
                v[:, :2] = rng.normal(size=(N, 2))
                s.particles.velocity = v
            f.append(s)
    return path


@pytest.fixture(scope="module")
def gsd_file(scratch):
    return write_gsd(os.path.join(scratch, "hoomd.gsd"))


def convert(gran_bin, *args):
    return subprocess.run([os.path.join(gran_bin, "gran-convert"), *map(str, args)],
                          capture_output=True, text=True)


@pytest.fixture(scope="module")
def converted(gran_bin, gsd_file, scratch):
    out = os.path.join(scratch, "hoomd.h5md")
    result = convert(gran_bin, gsd_file, "-o", out, "--time-step", TIME_STEP)
    assert result.returncode == 0, result.stderr
    assert f"wrote {out} ({FRAMES} frames, N = {N})" in result.stdout
    return out


def test_gsd_frames_are_shifted_into_the_gran_box(gsd_file):
    traj = gran.open(gsd_file, time_step=TIME_STEP)
    assert isinstance(traj, gran.GSDTrajectory)
    assert (traj.n_frames, traj.n_particles, len(traj)) == (FRAMES, N, FRAMES)
    np.testing.assert_array_equal(traj.box, [L, L])
    np.testing.assert_array_equal(traj.times, np.arange(FRAMES) * STEPS_PER_FRAME * TIME_STEP)
    assert traj.has_velocities and traj.file_dimension == 2 and traj.diameter == 1.0
    with open_gsd(gsd_file, "r") as f:
        for k, (frame, snapshot) in enumerate(zip(traj, f)):
            p = snapshot.particles.position[:, :2].astype(np.float64)
            assert frame.step == STEPS_PER_FRAME * k
            assert np.all((frame.positions >= 0) & (frame.positions < L))
            # Shifted by L/2 and wrapped; the unwrapped position r + image L moves by L/2 only.
            shifted = np.mod(p + L / 2, L)
            np.testing.assert_allclose(frame.positions, np.where(shifted >= L, 0, shifted),
                                       rtol=0, atol=1e-12)
            unwrapped = p + snapshot.particles.image[:, :2] * L
            np.testing.assert_allclose(frame.positions + frame.images * L - L / 2, unwrapped,
                                       rtol=0, atol=1e-12)
            np.testing.assert_array_equal(frame.velocities, snapshot.particles.velocity[:, :2])
    assert traj[0].positions[0].tolist() == [0.0, 0.0]  # -L/2 lands on 0, not on L
    assert len(traj[2:7:2]) == 3 and traj[-1].step == traj[FRAMES - 1].step


def test_open_gsd_equals_open_converted(gsd_file, converted):
    source, copy = gran.open(gsd_file, time_step=TIME_STEP), gran.open(converted)
    assert isinstance(copy, gran.Trajectory)
    assert (copy.n_frames, copy.n_particles) == (source.n_frames, source.n_particles)
    np.testing.assert_array_equal(copy.times, source.times)
    for k in range(source.n_frames):
        a, b = source[k], copy[k]
        np.testing.assert_allclose(b.positions, a.positions, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(b.velocities, a.velocities)
        np.testing.assert_array_equal(b.images, a.images)
        np.testing.assert_array_equal(b.box, a.box)
        assert (b.step, b.time) == (a.step, a.time)
    parameters = copy.parameters
    assert parameters["convert/source_file"] == os.path.abspath(gsd_file)
    assert parameters["convert/source_format"].startswith("GSD, hoomd schema")
    assert parameters["convert/converter"].startswith(f"gran-convert {gran.__version__} (")
    assert parameters["convert/time_step"] == TIME_STEP
    assert parameters["particles"] == N and copy.creator.startswith("gran-convert")


def test_corr_of_converted_equals_python_on_gsd_frames(gran_bin, gsd_file, converted, scratch):
    out = os.path.join(scratch, "hoomd-corr.h5")
    result = subprocess.run([os.path.join(gran_bin, "gran-analyze"), "corr", converted,
                             "--dr", "0.5", "--blocks", "4", "-o", out],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    python = gran.VelocityCorrelation(dr=0.5, blocks=4).compute_trajectory(
        gran.open(gsd_file, time_step=TIME_STEP))
    with h5py.File(out, "r") as f:
        table = f["run0/correlation"]
        assert table.attrs["frames_used"] == FRAMES == python.n_frames
        # The same kernel on the same frames: equal but for the order of floating-point sums.
        for name in ("r", "pairs", "par", "par_error", "perp", "perp_error", "par_over_T",
                     "perp_over_T"):
            np.testing.assert_allclose(getattr(python, name), table[name][()], rtol=1e-12,
                                       atol=1e-15, equal_nan=True, err_msg=name)
        np.testing.assert_allclose(python.temperature, table.attrs["temperature"], rtol=1e-12)


def test_validate_passes_the_converted_file(gran_bin, converted):
    result = subprocess.run([os.path.join(gran_bin, "gran-analyze"), "validate", converted],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert f"{converted}: ok" in result.stdout


@pytest.mark.parametrize("name, kwargs, refusal", [
    ("triclinic", {"box": (L, L, 0, 0.5, 0, 0)},
     "frame 0: configuration/box: expected a rectangular box (xy = xz = yz = 0), found a "
     "triclinic one (xy = 0.5"),
    ("three-d", {"box": (L, L, L, 0, 0, 0), "z": 1.5},
     "frame 0: particles/position: expected a 2-D system (every z = 0), found a 3-D one"),
    ("no-velocities", {"velocities": False},
     "frame 0: particles/velocity: expected velocities, found none; HOOMD's GSD writer stores "
     "them with dynamic=['property', 'momentum']"),
    ("velocities-once", {"velocity_frames": {0}},
     "frame 1: particles/velocity: expected velocities in the frames after frame 0, found them "
     "only in frame 0"),
])
def test_bad_gsd_files_are_refused_naming_file_and_frame(gran_bin, scratch, name, kwargs,
                                                         refusal):
    path = write_gsd(os.path.join(scratch, f"bad-{name}.gsd"), frames=3, **kwargs)
    with pytest.raises(gran.FormatError) as error:
        gran.open(path)
    assert f"{path}: {refusal}" in str(error.value)
    out = os.path.join(scratch, f"bad-{name}.h5md")
    result = convert(gran_bin, path, "-o", out)
    assert result.returncode == 3, result.stderr  # bad data, as gran-analyze's exit status 3
    assert f"gran-convert: error: {path}: {refusal}" in result.stderr
    assert not [f for f in os.listdir(scratch) if f.startswith(f"bad-{name}.h5md")]


def test_a_3d_box_with_every_z_zero_is_read_as_2d(scratch):
    path = write_gsd(os.path.join(scratch, "quasi2d.gsd"), frames=2, box=(L, L, L, 0, 0, 0))
    traj = gran.open(path)
    assert traj.file_dimension == 3 and "z and vz dropped" in traj.warnings[0]
    assert traj[1].positions.shape == (N, 2)


def test_gran_convert_usage_errors_exit_2(gran_bin, gsd_file, converted, scratch):
    out = os.path.join(scratch, "usage.h5md")
    for args, message in [
        (["missing.gsd", "-o", out], "IN: missing.gsd: no such file"),
        ([gsd_file, "-o", out, "--diameter", "-1"],
         "--diameter: expected a positive number in sigma, found -1.0"),
        ([gsd_file, "-o", out, "--time-step", "0"],
         "--time-step: expected a positive number in sigma/v0, found 0.0"),
        ([gsd_file, "-o", os.path.join(scratch, "out.h5")],
         "-o: expected a file name ending in .h5md"),
        ([converted, "-o", out, "--time-step", "0.5"],
         f"--time-step: only for sources that store steps instead of times; {converted} is "
         "H5MD"),
        ([gsd_file, "-o", out, "--diamter", "2"],
         "unknown option --diamter; did you mean --diameter?"),
        ([gsd_file, "-o", out, "--diam", "2"], "unknown option --diam; did you mean --diameter?"),
        ([gsd_file], "the following arguments are required: -o/--output"),
    ]:
        result = convert(gran_bin, *args)
        assert result.returncode == 2, (args, result.stderr)
        assert message in result.stderr, (args, result.stderr)
        assert not os.path.exists(out)
    help_text = convert(gran_bin, "--help").stdout
    for unit in ("sigma", "sigma/v0", "v0"):
        assert unit in help_text


def test_gsd_has_no_observables_or_collisions(gsd_file):
    traj = gran.open(gsd_file)
    assert traj.observable_names == [] and traj.n_collisions == 0 and traj.parameters == {}
    with pytest.raises(gran.FormatError, match="GSD files hold no observables"):
        traj.observable("temperature")
    with pytest.raises(gran.FormatError, match="GSD files hold no collision log"):
        traj.collisions()
    with pytest.raises(gran.FormatError, match=f"{gsd_file}: a GSD file holds no collision log"):
        gran.CollisionVelocities().compute(traj)
    with pytest.raises(gran.FormatError, match=f"{gsd_file}: a GSD file holds no observables"):
        gran.pressure(gsd_file)
    with pytest.raises(ValueError, match="convert the GSD file with gran-convert"):
        gran.FlowField(extent=3).compute_trajectory(traj, lag_frames=1)


def test_time_step_is_only_for_gsd(converted):
    with pytest.raises(ValueError, match="time_step: only for GSD files"):
        gran.open(converted, time_step=0.5)


def test_lammps_dump_converted_through_mdanalysis(lmp, gran_bin, scratch):  # noqa: F811
    directory = run_lammps(lmp, os.path.join(scratch, "lammps-convert"), TEXT_DUMP)
    dump = os.path.join(directory, "gas.lammpstrj")
    out = os.path.join(directory, "gas-converted.h5md")
    result = convert(gran_bin, dump, "-o", out, "--time-step", TIMESTEP, "--format",
                     "LAMMPSDUMP")
    assert result.returncode == 0, result.stderr
    u = mda.Universe(dump, topology_format="LAMMPSDUMP", format="LAMMPSDUMP",
                     convert_units=False)
    traj = gran.open(out)
    assert traj.n_frames == u.trajectory.n_frames and traj.n_particles == len(u.atoms)
    assert traj.parameters["convert/source_format"].startswith("LAMMPSDUMP (MDAnalysis")
    for ts, frame in zip(u.trajectory, traj):
        box = ts.dimensions[:2].astype(np.float64)
        np.testing.assert_array_equal(frame.box, box)
        np.testing.assert_allclose(frame.positions, np.mod(ts.positions[:, :2], box), rtol=0,
                                   atol=1e-12)
        np.testing.assert_array_equal(frame.velocities, ts.velocities[:, :2])
        assert frame.time == pytest.approx(ts.data["step"] * TIMESTEP, rel=1e-15)
        # MDAnalysis gives no image counters: the file marks them unknown, so it has none.
        assert frame.images is None


def test_gsd_without_images_converts_to_a_file_without_them(gran_bin, scratch, converted):
    """A GSD file without particles/image has no image counters, and neither has its
    conversion (the writer's zeros are marked unknown): nothing unwraps with made-up ones."""
    with_images, without = (os.path.join(scratch, name) for name in ("img.gsd", "noimg.gsd"))
    write_gsd(with_images)
    with open_gsd(with_images, "r") as f, open_gsd(without, "w") as g:
        for snapshot in f:
            snapshot.particles.image = None
            g.append(snapshot)
    assert gran.open(without, time_step=TIME_STEP)[0].images is None
    out = os.path.join(scratch, "noimg.h5md")
    result = convert(gran_bin, without, "-o", out, "--time-step", TIME_STEP)
    assert result.returncode == 0, result.stderr
    assert gran.open(out)[0].images is None
    assert gran.open(converted)[0].images is not None


def test_convert_keeps_an_existing_file_and_a_running_writers(gran_bin, gsd_file, scratch):
    out = os.path.join(scratch, "kept.h5md")
    with open(out, "w") as f:
        f.write("a user's file\n")
    result = convert(gran_bin, gsd_file, "-o", out)
    assert result.returncode == 2 and "--overwrite replaces it" in result.stderr, result.stderr
    assert open(out).read() == "a user's file\n"
    assert convert(gran_bin, gsd_file, "-o", out, "--overwrite").returncode == 0
    running = os.path.join(scratch, "running.h5md")
    sim = subprocess.Popen([os.path.join(gran_bin, "gran-sim"), "--particles", "400", "--frames",
                            "100000", "--seed", "5", "--quiet", "-o", running],
                           stderr=subprocess.DEVNULL)
    try:
        while not os.path.exists(running + ".lock"):
            time.sleep(0.02)
        result = convert(gran_bin, gsd_file, "-o", running, "--overwrite")
        assert result.returncode == 2 and "a gran-sim is writing it" in result.stderr, \
            result.stderr
    finally:
        sim.terminate()
        sim.wait(timeout=60)
    assert gran.open(running).n_particles == 400  # the run's own file, not the conversion


def test_convert_refuses_what_gran_cannot_read(gran_bin, scratch):
    # A packing fraction above 1: the converted file would fail validation.
    path = write_gsd(os.path.join(scratch, "too-dense.gsd"), frames=2)
    out = os.path.join(scratch, "too-dense.h5md")
    result = convert(gran_bin, path, "-o", out, "--diameter", 100)
    assert result.returncode == 3 and "fails validation" in result.stderr, result.stderr
    assert not os.path.exists(out) and not glob.glob(out + ".tmp-*")


def test_convert_names_a_file_no_reader_reads(gran_bin, scratch):
    path = os.path.join(scratch, "not-really.gsd")
    with open(path, "w") as f:
        f.write("not a trajectory\n")
    result = convert(gran_bin, path, "-o", os.path.join(scratch, "not-really.h5md"))
    assert result.returncode == 3, result.stderr
    assert "Traceback" not in result.stderr and path in result.stderr, result.stderr
