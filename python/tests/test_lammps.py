"""Debian's LAMMPS (lmp) on a 2D granular gas, read by gran two ways:

* a text dump read by MDAnalysis and analysed through gran.mda agrees with its H5MD conversion
  (written by MDAnalysis' H5MDWriter) analysed through gran.open;
* where lmp has the H5MD package (Debian 13's lammps; Debian 12's has not, and those tests are
  skipped), the file LAMMPS writes with `dump h5md` holds, as gran.open and gran-analyze read
  it, the numbers of a full-precision text dump of the same run, and an analysis of it agrees
  with the same analysis of the text dump through gran.mda.
"""

import os
import shutil
import subprocess

import numpy as np
import pytest

import gran
from conftest import run

# A 2D granular gas: 400 disks of diameter 1 on a square lattice at number density 0.5,
# Hookean contacts with normal damping (inelastic), 3000 steps of 1e-3. The dumps (a frame
# every 100 steps: 31 frames, t = 0 .. 3) go between the physics and the run.
LAMMPS_PHYSICS = """
units lj
dimension 2
atom_style sphere
boundary p p p
lattice sq 0.5
region box block 0 20 0 20 -0.5 0.5
create_box 1 box
create_atoms 1 box
set type 1 diameter 1.0
set type 1 density 1.2732395
velocity all create 1.0 4928459 dist gaussian mom yes
pair_style gran/hooke 2000.0 NULL 50.0 NULL 0.5 0
pair_coeff * *
comm_modify vel yes
neighbor 0.3 bin
fix 1 all nve/sphere disc
fix 2 all enforce2d
timestep 0.001
"""
TIMESTEP, FRAMES, PARTICLES = 0.001, 31, 400
LAMMPS_RUN = "run 3000\n"

TEXT_DUMP = """
dump text all custom 100 gas.lammpstrj id type x y z vx vy vz
dump_modify text sort id
"""
# The same run dumped twice: LAMMPS's H5MD file, and a text dump with 17 significant digits
# (so that its numbers are the doubles LAMMPS held) and the image counters.
H5MD_AND_TEXT_DUMPS = """
dump text all custom 100 gas.lammpstrj id type x y z vx vy vz ix iy iz
dump_modify text sort id format float %.17g
dump h5md all h5md 100 gas.h5 position velocity image box yes
"""


@pytest.fixture(scope="module")
def lmp():
    path = shutil.which("lmp")
    assert path, "Debian's lammps package provides lmp (.ci/install-deps installs it)"
    return path


def lammps_help(lmp):
    """("LAMMPS <version date>", the names in the "Installed packages:" section) of `lmp -h`."""
    result = subprocess.run([lmp, "-h"], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = result.stdout.splitlines()
    # "Large-scale Atomic/Molecular Massively Parallel Simulator - 4 Feb 2025"
    version = next(("LAMMPS " + line.split(" - ", 1)[1].strip() for line in lines
                    if "Massively Parallel Simulator - " in line), "LAMMPS, version unknown")
    packages = set()
    if "Installed packages:" in lines:
        # The header, a blank line, then the names over several lines up to a blank line.
        body = lines[lines.index("Installed packages:") + 1:]
        while body and not body[0].strip():
            body.pop(0)
        for line in body:
            if not line.strip():
                break
            packages.update(line.split())
    return version, packages


def run_lammps(lmp, directory, dumps):
    """Runs the gas with `dumps` in a new `directory`; returns it."""
    os.makedirs(directory)
    with open(os.path.join(directory, "in.gas"), "w") as out:
        out.write(LAMMPS_PHYSICS + dumps + LAMMPS_RUN)
    result = subprocess.run([lmp, "-in", "in.gas", "-log", "none", "-screen", "none"],
                            cwd=directory, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    return directory


@pytest.fixture(scope="module")
def lammps_dump(lmp, scratch):
    directory = run_lammps(lmp, os.path.join(scratch, "lammps"), TEXT_DUMP)
    return os.path.join(directory, "gas.lammpstrj")


@pytest.fixture(scope="module")
def lammps_h5md(lmp, scratch):
    """(the H5MD file, the text dump) that one lmp run wrote."""
    version, packages = lammps_help(lmp)
    if "H5MD" not in packages:
        pytest.skip(f"{lmp} ({version}) lacks the LAMMPS H5MD package (`dump h5md`): "
                    "not among the installed packages of `lmp -h`")
    directory = run_lammps(lmp, os.path.join(scratch, "lammps-h5md"), H5MD_AND_TEXT_DUMPS)
    return os.path.join(directory, "gas.h5"), os.path.join(directory, "gas.lammpstrj")


def read_text_dump(path):
    """The frames of a LAMMPS custom dump: (steps, boxes [F][3][2] (lo, hi), and a dict of
    [F][N] arrays, one per column)."""
    with open(path) as text:
        lines = text.read().splitlines()
    steps, boxes, frames = [], [], []
    k = 0
    while k < len(lines):
        assert lines[k] == "ITEM: TIMESTEP", (path, k, lines[k])
        steps.append(int(lines[k + 1]))
        n = int(lines[k + 3])
        boxes.append([[float(v) for v in lines[k + 5 + a].split()] for a in range(3)])
        columns = lines[k + 8].split()[2:]
        frames.append([[float(v) for v in line.split()] for line in lines[k + 9:k + 9 + n]])
        k += 9 + n
    values = np.array(frames)
    return (np.array(steps), np.array(boxes),
            {name: values[:, :, c] for c, name in enumerate(columns)})


def test_dump_through_mda_equals_its_h5md_conversion_through_gran(lammps_dump):
    import MDAnalysis as mda

    import gran.mda

    u = mda.Universe(lammps_dump, topology_format="LAMMPSDUMP", format="LAMMPSDUMP")
    assert len(u.trajectory) == FRAMES and len(u.atoms) == PARTICLES
    converted = lammps_dump.replace(".lammpstrj", ".h5md")
    # The dump carries no units (LAMMPS lj units), so the file is written without them.
    with mda.Writer(converted, n_atoms=len(u.atoms), format="H5MD", positions=True,
                    velocities=True, convert_units=False) as writer:
        for _ in u.trajectory:
            writer.write(u.atoms)

    through_mda = gran.mda.VelocityCorrelation(u.atoms, dr=0.5).run(start=1).results
    traj = gran.open(converted)
    assert traj.n_frames == FRAMES and traj.file_dimension == 3
    through_file = gran.VelocityCorrelation(dr=0.5).compute_trajectory(traj, start=1)
    # The same float32 numbers reach the kernel both ways (the dump's text parsed by
    # MDAnalysis, stored as float32 in the H5MD file), so the results agree to rounding.
    for name in ("r", "pairs", "par", "perp", "par_over_T", "par_over_T_error", "perp_over_T"):
        np.testing.assert_allclose(getattr(through_mda, name), getattr(through_file, name),
                                   rtol=1e-12, atol=0, equal_nan=True, err_msg=name)
    assert through_mda.temperature == pytest.approx(through_file.temperature, rel=1e-12)
    # A real signal: contact correlations of an inelastic gas are positive and resolved.
    assert np.isfinite(through_mda.par_over_T).sum() > 20

    field_mda = gran.mda.FlowField(u.atoms, extent=4, lag_frames=2).run(start=1).results
    field_file = gran.FlowField(extent=4).compute_trajectory(traj, lag_frames=2, start=1)
    np.testing.assert_allclose(field_mda.u_x, field_file.u_x, rtol=1e-12, atol=1e-15)
    assert field_mda.n_frames == field_file.n_frames == 28


def test_lammps_h5md_holds_the_text_dump_of_the_same_run(lammps_h5md):
    h5, text = lammps_h5md
    steps, bounds, columns = read_text_dump(text)
    assert steps.shape == (FRAMES,) and columns["id"].shape == (FRAMES, PARTICLES)
    ids = np.tile(np.arange(1, PARTICLES + 1), (FRAMES, 1))
    np.testing.assert_array_equal(columns["id"], ids)  # sorted: row i is atom i + 1

    traj = gran.open(h5)
    # LAMMPS writes a 2D file for `dimension 2` (box@dimension 2, [F][N][2] values), so no
    # z is dropped; it records no diameter (gran takes 1, which is this gas's).
    assert (traj.n_frames, traj.n_particles, traj.file_dimension) == (FRAMES, PARTICLES, 2)
    assert traj.particles_group == "/particles/all" and traj.schema_version == ""
    assert traj.creator.startswith("lammps ") and traj.diameter == 1.0
    assert traj.has_velocities and traj.parameters == {} and traj.n_collisions == 0
    assert traj.warnings == []
    # LAMMPS's time is step * dt, in double precision.
    np.testing.assert_allclose(traj.times, steps * TIMESTEP, rtol=1e-15, atol=0)
    edges = bounds[:, :2, 1] - bounds[:, :2, 0]
    np.testing.assert_array_equal(traj.box, edges[0])
    assert traj.box_is_constant and np.all(edges == edges[0])

    # %.17g round-trips a double, so the text holds exactly the file's numbers: gran returns
    # them unchanged, but for positions a little outside [0, L) (LAMMPS re-wraps only when it
    # rebuilds neighbour lists), which it wraps, moving the image counters with them.
    wrapped_some = 0
    for k, frame in enumerate(traj):
        assert frame.step == steps[k] and frame.time == traj.times[k]
        np.testing.assert_array_equal(frame.box, edges[k])
        x = np.stack([columns["x"][k], columns["y"][k]], axis=1)
        image = np.stack([columns["ix"][k], columns["iy"][k]], axis=1).astype(np.int32)
        shift = np.floor(x / edges[k])
        expected = x - shift * edges[k]
        expected[expected >= edges[k]] = 0.0
        wrapped_some += int(np.count_nonzero(shift))
        np.testing.assert_array_equal(frame.positions, expected, err_msg=f"frame {k}")
        np.testing.assert_array_equal(frame.images, image + shift.astype(np.int32),
                                      err_msg=f"frame {k}")
        v = np.stack([columns["vx"][k], columns["vy"][k]], axis=1)
        np.testing.assert_array_equal(frame.velocities, v, err_msg=f"frame {k}")
        assert np.all(columns["z"][k] == 0) and np.all(columns["vz"][k] == 0)
    assert wrapped_some > 0  # the wrapping was exercised


def test_gran_analyze_reads_lammps_h5md(lammps_h5md, gran_bin):
    h5, _ = lammps_h5md
    analyze = os.path.join(gran_bin, "gran-analyze")
    info = run(analyze, "info", h5).stdout
    for line in ("format:       H5MD 1.0, foreign file (no gran module)",
                 "producer:     lammps ",
                 f"particles:    N = {PARTICLES} in /particles/all (dimension 2), diameter 1 ",
                 f"frames:       {FRAMES}, t = 0 .. 3 sigma/v0",
                 "content:      positions, velocities, image counters",
                 "collisions:   not logged"):
        assert line in info, info
    assert "warning:" not in info, info
    # Foreign H5MD gets the reader's checks (every frame read), not data-schema/'s.
    validate = run(analyze, "validate", h5).stdout
    assert validate == f"{h5}: ok (foreign H5MD without the gran module: read checks only)\n"


def test_lammps_h5md_through_gran_equals_text_dump_through_mda(lammps_h5md):
    import MDAnalysis as mda

    import gran.mda

    h5, text = lammps_h5md
    # method="exact": every pair at its own separation, so rounding the inputs moves the
    # results by about as much. (The default method bins pairs beyond 6 sigma by their FFT
    # grid offset; this box, 20 sqrt(2) sigma on a 120-cell grid, puts whole grid offsets
    # (3m, 3m) exactly on the bin edges r = m, where the last bit of L decides the bin, and
    # MDAnalysis' float32 box moves a few per cent of those pairs.)
    kwargs = dict(dr=0.5, method="exact")
    through_file = gran.VelocityCorrelation(**kwargs).compute_trajectory(gran.open(h5), start=1)

    # The text's doubles fed to the same kernel give the same numbers to the last bit.
    _, bounds, columns = read_text_dump(text)
    from_text = gran.VelocityCorrelation(**kwargs)
    for k in range(1, FRAMES):
        from_text.compute(bounds[k, :2, 1] - bounds[k, :2, 0],
                          np.stack([columns["x"][k], columns["y"][k]], axis=1),
                          np.stack([columns["vx"][k], columns["vy"][k]], axis=1))
    for name in ("pairs", "par", "perp", "par_over_T", "par_over_T_error", "perp_over_T"):
        np.testing.assert_array_equal(getattr(from_text, name), getattr(through_file, name),
                                      err_msg=name)

    u = mda.Universe(text, topology_format="LAMMPSDUMP", format="LAMMPSDUMP")
    assert len(u.trajectory) == FRAMES and len(u.atoms) == PARTICLES
    # Frame 0 is the lattice of spacing sqrt(2), whose diagonal pair distances (2, 4, ...) sit
    # on bin edges: skipped, as in the test above.
    analysis = gran.mda.VelocityCorrelation(u.atoms, **kwargs).run(start=1)
    through_mda = analysis.results
    assert analysis.n_frames == through_file.n_frames == FRAMES - 1
    # MDAnalysis rounds the text to float32 (positions, velocities and box), a relative change
    # of at most 2^-24 = 6e-8: up to 1e-6 sigma in a position near L = 28.3, so ~1e-6 sigma in
    # a pair separation and ~1e-6 / r in its direction, and 6e-8 in a velocity. So
    # * T (a mean of 12000 squared velocities) moves by less than 1.2e-7 relative (seen 3e-10);
    # * a pair within ~1e-6 sigma of a bin edge may change bins: of the 1.9 million
    #   pair-frames about two are expected to (three do, at r = 10, 11.5 and 12.5), each moving
    #   `pairs` (per frame) by 1/30 in two bins; allowed 0.1, three pairs into one bin;
    # * a correlation moves by < 1e-6 T from the directions and by (v1par v2par - mean) / M
    #   for each pair that changes bins, M >= 1.7e4 pair-frames per bin for r >= 1 sigma:
    #   ~1e-5 T for a product of 0.2 T. Seen: up to 8e-6 (T); allowed: 1e-4 T, or 1e-4 for the
    #   dimensionless over_T columns, far below the signal (0.43 at contact).
    # The run is deterministic (fixed seed, one process), so these are the same pairs each time.
    T = through_file.temperature
    assert through_mda.temperature == pytest.approx(T, rel=1.2e-7)
    # The same bins, but the last, clipped at rmax = L / 2 (MDAnalysis' float32 L).
    np.testing.assert_array_equal(through_mda.r[:-1], through_file.r[:-1])
    assert through_mda.r[-1] == pytest.approx(through_file.r[-1], rel=1.2e-7)
    np.testing.assert_allclose(through_mda.pairs, through_file.pairs, rtol=0, atol=0.1)
    for name, scale in (("par", T), ("perp", T), ("par_error", T), ("perp_error", T),
                        ("par_over_T", 1.0), ("perp_over_T", 1.0), ("par_over_T_error", 1.0),
                        ("perp_over_T_error", 1.0)):
        np.testing.assert_allclose(getattr(through_mda, name), getattr(through_file, name),
                                   rtol=0, atol=1e-4 * scale, equal_nan=True, err_msg=name)
    # A real signal, far above that tolerance: inelastic contacts correlate velocities.
    assert np.nanmax(through_file.par_over_T) > 0.1
    assert np.isfinite(through_file.par_over_T).sum() > 20
