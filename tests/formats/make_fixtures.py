#!/usr/bin/python3
"""Test fixtures for gran::formats, made at test time (ctest fixture setup).

Usage: make_fixtures.py OUT_DIR GRAN_SAMPLE H5DUMP H5REPACK

GRAN_SAMPLE is a complete trajectory written by our TrajectoryWriter (tests/formats/
crash_writer.cpp). This script writes into OUT_DIR:
  foreign_*.h5md   layouts written by others (LAMMPS `dump h5md`, MDAnalysis' own H5MDWriter,
                   quasi-2D with a fixed 3x3 box, fixed-interval step/time) + foreign_*.txt with
                   the values they hold (the C++ reader must return exactly these);
  bad_*.h5md       inputs the reader must refuse (the C++ test checks file and dataset named);
  compat_*.h5md    gran files stamped with an older schema / a newer minor version (accepted);
  mda_*.txt        what MDAnalysis reads from GRAN_SAMPLE and from its h5repack copy:
                   times, boxes, positions, velocities and minimum-image distances.
It also checks that h5dump and h5repack accept GRAN_SAMPLE. Exit status non-zero on failure.

Text format of the .txt files: first line "F N", then per frame one line "t Lx Ly" followed by
N lines "x y vx vy" (foreign) or, for mda_*.txt, "t Lx Ly Lz" then N lines "x y z vx vy vz" then
N lines of N minimum-image distances. Values are printed with 17 significant digits.
"""

import os
import shutil
import subprocess
import sys
import warnings

import h5py
import numpy as np

warnings.simplefilter("ignore")


def fixed_string(value):
    """A fixed-length, null-padded ASCII string (as LAMMPS writes them)."""
    return np.bytes_(value)


def write_truth(path, times, boxes, positions, velocities):
    with open(path, "w") as out:
        out.write(f"{positions.shape[0]} {positions.shape[1]}\n")
        for k in range(positions.shape[0]):
            out.write(f"{float(times[k])!r} {float(boxes[k][0])!r} {float(boxes[k][1])!r}\n")
            for i in range(positions.shape[1]):
                x, y = (float(v) for v in positions[k, i, :2])
                vx, vy = (float(v) for v in velocities[k, i, :2])
                out.write(f"{x!r} {y!r} {vx!r} {vy!r}\n")


def element(group, name, value, step, time, own_sampling=True, link_from=None):
    """A time-dependent element; step/time are hard links to `link_from` when given."""
    g = group.create_group(name)
    g["value"] = value
    if link_from is None:
        g["step"] = step
        g["time"] = time
    else:
        g["step"] = link_from["step"]
        g["time"] = link_from["time"]
    return g


def lammps_like(out_dir, rng):
    """LAMMPS `dump h5md`: H5MD 1.0, fixed-length strings, group `all`, dimension 2,
    time-dependent [F][2] edges, per-element step/time, positions around the box centre."""
    F, N, L = 4, 6, 8.0
    times = np.arange(F) * 0.25
    steps = np.arange(F, dtype=np.int64) * 100
    pos = rng.uniform(-L / 2, L / 2, (F, N, 2))
    vel = rng.normal(size=(F, N, 2))
    image = rng.integers(-2, 3, (F, N, 2)).astype(np.int32)
    path = os.path.join(out_dir, "foreign_lammps.h5md")
    with h5py.File(path, "w") as f:
        h5md = f.create_group("h5md")
        h5md.attrs["version"] = np.array([1, 0], dtype=np.int32)
        h5md.create_group("author").attrs["name"] = fixed_string("lammps user")
        creator = h5md.create_group("creator")
        creator.attrs["name"] = fixed_string("lammps")
        creator.attrs["version"] = fixed_string("2Aug2023")
        g = f.create_group("particles/all")
        box = g.create_group("box")
        box.attrs["dimension"] = np.int32(2)
        box.attrs["boundary"] = np.array([b"periodic", b"periodic"], dtype="S8")
        element(box, "edges", np.full((F, 2), L), steps, times)
        element(g, "position", pos, steps, times)
        element(g, "velocity", vel, steps, times)
        element(g, "force", rng.normal(size=(F, N, 2)), steps, times)
        element(g, "image", image, steps, times)
        f.create_group("observables")
        f.create_group("parameters")
    # The reader wraps positions into [0, L) and moves the image counters with them.
    wrapped = pos - L * np.floor(pos / L)
    write_truth(os.path.join(out_dir, "foreign_lammps.txt"), times, np.full((F, 2), L), wrapped,
                vel)


def mdanalysis_written(out_dir, rng):
    """MDAnalysis' own H5MDWriter: group `trajectory`, dimension 3 with constant z, float32
    positions, velocities, time and 3x3 box."""
    import MDAnalysis as mda
    from MDAnalysis.coordinates.memory import MemoryReader

    F, N = 3, 5
    xy = rng.uniform(0.0, 10.0, (F, N, 2))
    pos = np.concatenate([xy, np.full((F, N, 1), 0.5)], axis=2).astype(np.float32)
    vel = np.concatenate([rng.normal(size=(F, N, 2)), np.zeros((F, N, 1))], axis=2).astype(
        np.float32)
    dims = np.tile(np.array([10.0, 9.0, 1.0, 90.0, 90.0, 90.0], dtype=np.float32), (F, 1))
    u = mda.Universe.empty(N, trajectory=False)
    u.load_new(pos, format=MemoryReader, velocities=vel, dimensions=dims, dt=0.5)
    path = os.path.join(out_dir, "foreign_mdanalysis.h5md")
    with mda.Writer(path, n_atoms=N, velocities=True, positions=True, forces=False,
                    convert_units=False) as w:
        for _ in u.trajectory:
            w.write(u.atoms)
    with h5py.File(path, "r") as f:
        times = f["particles/trajectory/position/time"][:]
        pos_file = f["particles/trajectory/position/value"][:]
        vel_file = f["particles/trajectory/velocity/value"][:]
    assert pos_file.dtype == np.float32 and times.dtype == np.float32
    write_truth(os.path.join(out_dir, "foreign_mdanalysis.txt"), times,
                np.tile([10.0, 9.0], (F, 1)), pos_file, vel_file)


def quasi2d_fixed_matrix(out_dir, rng):
    """H5MD 1.1, variable-length strings, group `atoms`, dimension 3 (z constant = -1.5),
    fixed 3x3 box matrix, shared step/time by hard links, no image."""
    F, N = 3, 4
    times = np.array([0.0, 0.1, 0.35])
    steps = np.array([0, 1, 2], dtype=np.int64)
    pos = np.concatenate([rng.uniform(0, 5.0, (F, N, 2)), np.full((F, N, 1), -1.5)], axis=2)
    vel = np.concatenate([rng.normal(size=(F, N, 2)), np.zeros((F, N, 1))], axis=2)
    path = os.path.join(out_dir, "foreign_quasi2d.h5md")
    with h5py.File(path, "w") as f:
        h5md = f.create_group("h5md")
        h5md.attrs["version"] = np.array([1, 1], dtype=np.int32)
        h5md.create_group("author").attrs["name"] = "someone"
        creator = h5md.create_group("creator")
        creator.attrs["name"] = "hand-made"
        creator.attrs["version"] = "0"
        g = f.create_group("particles/atoms")
        box = g.create_group("box")
        box.attrs["dimension"] = 3
        box.attrs["boundary"] = ["periodic", "periodic", "none"]
        box["edges"] = np.diag([5.0, 6.0, 2.0])
        p = element(g, "position", pos, steps, times)
        element(g, "velocity", vel, None, None, link_from=p)
        g["diameter"] = np.full(N, 0.8)
    write_truth(os.path.join(out_dir, "foreign_quasi2d.txt"), times, np.tile([5.0, 6.0], (F, 1)),
                pos, vel)


def scalar_time(out_dir, rng):
    """Fixed-interval sampling (scalar step and time with an offset), fixed vector edges."""
    F, N = 4, 3
    pos = rng.uniform(0, 3.0, (F, N, 2))
    vel = rng.normal(size=(F, N, 2))
    path = os.path.join(out_dir, "foreign_scalar_time.h5md")
    with h5py.File(path, "w") as f:
        f.create_group("h5md").attrs["version"] = np.array([1, 1], dtype=np.int32)
        g = f.create_group("particles/gas")
        box = g.create_group("box")
        box.attrs["dimension"] = 2
        box.attrs["boundary"] = ["periodic", "periodic"]
        box["edges"] = np.array([3.0, 3.0])
        for name, value in (("position", pos), ("velocity", vel)):
            e = g.create_group(name)
            e["value"] = value
            e["step"] = np.int64(10)
            e["step"].attrs["offset"] = np.int64(5)
            e["time"] = 0.5
            e["time"].attrs["offset"] = 2.0
    write_truth(os.path.join(out_dir, "foreign_scalar_time.txt"), 2.0 + 0.5 * np.arange(F),
                np.tile([3.0, 3.0], (F, 1)), pos, vel)


def two_groups(out_dir, rng):
    """Two particles groups: the first in name order has dimension 3, the second dimension 2;
    the reader must prefer the 2D one."""
    F, N = 2, 3
    path = os.path.join(out_dir, "foreign_two_groups.h5md")
    with h5py.File(path, "w") as f:
        f.create_group("h5md").attrs["version"] = np.array([1, 1], dtype=np.int32)
        for name, dim in (("a_solvent3d", 3), ("b_disks2d", 2)):
            g = f.create_group(f"particles/{name}")
            box = g.create_group("box")
            box.attrs["dimension"] = dim
            box.attrs["boundary"] = ["periodic"] * dim
            box["edges"] = np.full(dim, 4.0)
            element(g, "position", rng.uniform(0, 4.0, (F, N, dim)), np.arange(F), np.arange(F) * 1.0)


def check_attributes(sample):
    """Round trip of the attributes the C++ reader has no accessor for."""
    with h5py.File(sample, "r") as f:
        value = f["observables/kinetic_energy/value"]
        assert value.attrs["gran_unit"] == "m v0^2", dict(value.attrs)
        assert value.attrs["description"] == "total kinetic energy", dict(value.attrs)
        assert "unit" not in value.attrs
        assert list(f["h5md"].attrs["version"]) == [1, 1]
        assert list(f["h5md/modules/gran"].attrs["version"]) == [1, 6]
        assert f["particles/disks/box"].attrs["dimension"] == 2
        assert list(f["particles/disks/box"].attrs["boundary"]) == ["periodic", "periodic"]
        assert list(f["particles"]) == ["trajectory", "disks"]
        assert f["particles/trajectory/position/value"].is_virtual
        assert f["particles/disks/position/value"].compression == "gzip"
        assert f["particles/disks/position/value"].shuffle
        assert f["particles/disks/position/value"].chunks[0] == 1


def bad_inputs(out_dir, sample):
    """Copies of the gran sample, each broken in one way."""
    def copy(name):
        path = os.path.join(out_dir, f"bad_{name}.h5md")
        shutil.copyfile(sample, path)
        return path

    with open(os.path.join(out_dir, "bad_not_hdf5.h5md"), "w") as out:
        out.write("time x y\n0 1 2\n")
    data = open(sample, "rb").read()
    with open(os.path.join(out_dir, "bad_truncated.h5md"), "wb") as out:
        out.write(data[: len(data) // 2])
    with h5py.File(copy("missing_velocity"), "a") as f:
        del f["particles/disks/velocity"]
    with h5py.File(copy("wrong_shape"), "a") as f:
        value = f["particles/disks/position/value"][:]
        del f["particles/disks/position/value"]
        f["particles/disks/position/value"] = np.concatenate(
            [value, np.zeros(value.shape[:2] + (1,))], axis=2)
    with h5py.File(copy("n_changing"), "a") as f:
        value = f["particles/disks/velocity/value"][:]
        del f["particles/disks/velocity/value"]
        f["particles/disks/velocity/value"] = np.concatenate(
            [value, np.zeros((value.shape[0], 1, 2))], axis=1)
    with h5py.File(copy("nan"), "a") as f:
        f["particles/disks/position/value"][1, 2, 0] = np.nan
    with h5py.File(copy("inf"), "a") as f:
        f["particles/disks/velocity/value"][2, 0, 1] = np.inf
    with h5py.File(copy("non_monotonic_time"), "a") as f:
        f["particles/disks/position/time"][2] = 0.0
    with h5py.File(copy("newer_schema"), "a") as f:
        f["h5md/modules/gran"].attrs["version"] = np.array([2, 0], dtype=np.int32)
    with h5py.File(copy("h5md_version"), "a") as f:
        f["h5md"].attrs["version"] = np.array([2, 0], dtype=np.int32)
    for name, version in (("compat_older_schema", [0, 9]), ("compat_newer_minor", [1, 7])):
        path = os.path.join(out_dir, f"{name}.h5md")
        shutil.copyfile(sample, path)
        with h5py.File(path, "a") as f:
            f["h5md/modules/gran"].attrs["version"] = np.array(version, dtype=np.int32)
    with h5py.File(copy("wrong_dtype"), "a") as f:
        value = f["particles/disks/position/value"][:]
        del f["particles/disks/position/value"]
        f["particles/disks/position/value"] = value.astype(np.int64)


def mdanalysis_readback(out_dir, sample, name):
    """What MDAnalysis reads from a gran file through the /particles/trajectory view."""
    import MDAnalysis as mda
    from MDAnalysis.lib.distances import distance_array

    with h5py.File(sample, "r") as f:
        n = f["particles/disks/position/value"].shape[1]
    u = mda.Universe(sample, n_atoms=n, convert_units=False)
    with open(os.path.join(out_dir, name), "w") as out:
        out.write(f"{len(u.trajectory)} {n}\n")
        for ts in u.trajectory:
            box = ts.dimensions
            out.write(f"{float(ts.time)!r} {float(box[0])!r} {float(box[1])!r} "
                      f"{float(box[2])!r}\n")
            assert list(box[3:]) == [90.0, 90.0, 90.0], box
            for r, v in zip(ts.positions, ts.velocities):
                out.write(" ".join(repr(float(x)) for x in (*r, *v)) + "\n")
            d = distance_array(ts.positions, ts.positions, box=box)
            for row in d:
                out.write(" ".join(repr(float(x)) for x in row) + "\n")


def main(argv):
    out_dir, sample, h5dump, h5repack = argv[1:5]
    os.makedirs(out_dir, exist_ok=True)
    rng = np.random.default_rng(20261212)
    lammps_like(out_dir, rng)
    mdanalysis_written(out_dir, rng)
    quasi2d_fixed_matrix(out_dir, rng)
    scalar_time(out_dir, rng)
    two_groups(out_dir, rng)
    check_attributes(sample)
    bad_inputs(out_dir, sample)

    # h5dump and h5repack accept our files; MDAnalysis reads the view before and after.
    subprocess.run([h5dump, "-H", sample], check=True, stdout=subprocess.DEVNULL)
    subprocess.run([h5dump, sample], check=True, stdout=subprocess.DEVNULL)
    repacked = os.path.join(out_dir, "repacked.h5md")
    if os.path.exists(repacked):
        os.remove(repacked)
    subprocess.run([h5repack, sample, repacked], check=True)
    mdanalysis_readback(out_dir, sample, "mda_sample.txt")
    mdanalysis_readback(out_dir, repacked, "mda_repacked.txt")
    # A trajectory named *.h5 needs the format spelled out (MDAnalysis picks readers by suffix).
    import MDAnalysis as mda
    plain = os.path.join(out_dir, "sample_copy.h5")
    shutil.copyfile(sample, plain)
    with h5py.File(sample, "r") as f:
        frames, n = f["particles/disks/position/value"].shape[:2]
    u = mda.Universe(plain, format="H5MD", topology_format="MINIMAL", n_atoms=n,
                     convert_units=False)
    assert len(u.trajectory) == frames, (len(u.trajectory), frames)
    print("fixtures written to", out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
