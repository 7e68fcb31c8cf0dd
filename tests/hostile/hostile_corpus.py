#!/usr/bin/python3
"""Runs every gran command on a corpus of damaged and impossible trajectory files.

Usage: hostile_corpus.py --bin DIR --out DIR [--python DIR] [--random K] [--seed S]

The corpus: the originals (three small gran-sim runs - collision log of every collision, none,
every 3rd; three sizes, seeds and heat baths - and an MDAnalysis H5MDWriter copy of the first),
K random damages spread evenly over the originals and the damage kinds (byte flips inside and
outside the first 64 KiB, truncations, zeroed blocks) and hand-made impossible files made from
the first original (positions outside the box, a box too small for the disks, negative mass,
huge diameter, all disks at one point, velocities of 1e308, every step 0, packing_fraction 5,
frame_interval 0, boxes of 1e-20 and 1e-300, a box of 1e15 at frame 1, every time 0, a NaN and a
1e300 position, a temperature of 0 and one below 0, interval durations of 0, a NaN observable,
a NaN /parameters/box, the particle arrays cut to 1 and 2 disks, a collision naming disk N, a
temperature changed without its checksum, a zeroed page of collision rows, a group's
link info claiming dense storage, bad link records in dense groups listed by name and by creation order, a global heap
collection whose walk cannot advance, string IDs naming heap objects that do not exist, a
damaged selection rank in the mapping block of the MDAnalysis view). Every command
of COMMANDS (each gran-analyze subcommand, corr and structure with both methods, vortex with a
lag, pressure with its transient detected and with --skip 0; gran-sim --resume on a copy; with
--python DIR, the Python module built there reading every frame and running each of its
analyses) runs on each file under a timeout. A run fails the test if it ends by a signal (or
gran-analyze reports that its command process did), times out, reports an internal error,
prints an HDF5 diagnostic stack, or exits non-zero with an error line that does not name the
file and an HDF5 path or parameter. Each hand-made file must be refused by every command
that reads what it damages (the time-0 file only by the commands that need times, and
accepted by the others). Prints the totals, writes every refusal to OUT/refusals.txt; exits 1
on any failure.
"""
import argparse
import os
import random
import re
import shutil
import subprocess
import sys
import zlib

import h5py
import numpy as np

TIMEOUT = 30  # seconds; a healthy run on these small files takes well under one
P = "particles/disks"
FILE, COPY = "{file}", "{copy}"  # placeholders in COMMANDS: the corpus file, its scratch copy
FRAMES = 48  # of each original: enough intervals for pressure's transient detection (40)

# name: (program, arguments, reads every frame, needs frame times). Outputs go to the scratch
# directory the commands run in.
COMMANDS = {
    "info": ("gran-analyze", ["info", FILE], False, False),
    "validate": ("gran-analyze", ["validate", FILE], True, False),
    "corr": ("gran-analyze", ["corr", FILE, "-o", "out.csv"], True, False),
    "corr-fft": ("gran-analyze", ["corr", FILE, "-o", "out.csv", "--method", "fft"], True, False),
    "structure": ("gran-analyze", ["structure", FILE, "-o", "out.csv"], True, False),
    "structure-gridded": ("gran-analyze", ["structure", FILE, "-o", "out.csv", "--method",
                                           "gridded"], True, False),
    "collisions": ("gran-analyze", ["collisions", FILE, "-o", "out.csv"], False, False),
    "pressure": ("gran-analyze", ["pressure", FILE, "-o", "out.csv"], False, True),
    "pressure-skip": ("gran-analyze", ["pressure", FILE, "-o", "out.csv", "--skip", "0"], False,
                      True),
    "vortex": ("gran-analyze", ["vortex", FILE, "-o", "out.csv", "--extent", "3"], True, False),
    "vortex-lag": ("gran-analyze", ["vortex", FILE, "-o", "out.csv", "--extent", "3", "--lag",
                                    "1"], True, True),
    "snapshot": ("gran-analyze", ["snapshot", FILE, "-o", "out.svg"], False, False),
    "movie": ("gran-analyze", ["movie", FILE, "--width", "64", "-o", "out.gif"], True, False),
    "resume": ("gran-sim", ["--resume", COPY, "--frames", str(FRAMES + 2), "-q"], True, False),
    "python": ("python", [FILE], True, True),
}

# The Python module on one file: every frame read, then each analysis on its own, so that a
# refusal by one does not hide a crash in the next. Each refusal is one line "what: error:
# message"; an exception that is not a refusal of the input is an internal error. Exit 1 if
# anything was refused.
PYTHON_CHECK = """
import sys
sys.path.insert(0, sys.argv[1])
import gran
path = sys.argv[2]
try:
    traj = gran.open(path)
except Exception as error:
    sys.exit(f"gran.open: error: {error}")
def frames():
    for frame in traj:
        frame.positions, frame.velocities, frame.box, frame.time
refused = False
for what, run in [
        ("frames", frames),
        ("VelocityCorrelation", lambda: gran.VelocityCorrelation().compute_trajectory(traj)),
        ("StructureFactor", lambda: gran.StructureFactor().compute_trajectory(traj)),
        ("FlowField", lambda: gran.FlowField(extent=3).compute_trajectory(traj, lag_frames=1)),
        ("CollisionVelocities", lambda: gran.CollisionVelocities().compute(traj)),
        ("pressure", lambda: gran.pressure(path, skip=0.0))]:
    try:
        run()
    except (ValueError, OSError) as error:
        print(f"{what}: error: {error}", file=sys.stderr)
        refused = True
    except Exception as error:
        print(f"{what}: internal error: {type(error).__name__}: {error}", file=sys.stderr)
        refused = True
sys.exit(1 if refused else 0)
"""


def make_originals(args, corpus):
    """{name: path} of the undamaged files."""
    sim = os.path.join(args.bin, "gran-sim")
    runs = {
        "log-all": ["--particles", "64", "--packing", "0.3", "--collision-log", "all",
                    "--seed", "5"],
        "log-none": ["--particles", "100", "--packing", "0.2", "--collision-log", "none",
                     "--forcing", "white-noise", "--kick", "0.3", "--seed", "6"],
        "log-every-3": ["--particles", "80", "--packing", "0.6", "--collision-log", "3",
                        "--forcing", "boltzmann", "--bath-temperature", "1", "--seed", "7"],
    }
    originals = {}
    for name, options in runs.items():
        path = os.path.join(corpus, f"original-{name}.h5md")
        subprocess.run([sim, *options, "--frames", str(FRAMES), "--frame-interval", "0.25",
                        "--equilibrate", "1", "-q", "-o", path], check=True)
        originals[name] = path
    path = os.path.join(corpus, "original-mdanalysis.h5md")
    mdanalysis_copy(originals["log-all"], path)
    originals["mdanalysis"] = path
    return originals


def mdanalysis_copy(source, path):
    """Every frame of `source` written by MDAnalysis' H5MDWriter (float32, 3D, 3x3 box)."""
    import warnings
    warnings.simplefilter("ignore")  # MDAnalysis warns about the minimal topology
    import MDAnalysis
    with h5py.File(source, "r") as f:
        n = f[P + "/position/value"].shape[1]
    u = MDAnalysis.Universe(source, format="H5MD", topology_format="MINIMAL", n_atoms=n,
                            convert_units=False)
    with MDAnalysis.Writer(path, n_atoms=n, positions=True, velocities=True, forces=False,
                           convert_units=False) as w:
        for _ in u.trajectory:
            w.write(u.atoms)


def damaged(originals, out, rng, count):
    sources = [(name, open(path, "rb").read()) for name, path in originals.items()]
    files = []
    for k in range(count):
        kind = k % 4
        source, data = sources[(k // 4) % len(sources)]
        b = bytearray(data)
        if kind == 0:  # byte flips in the first 64 KiB (superblock, object headers, indices)
            for _ in range(rng.randint(1, 4)):
                b[rng.randrange(min(len(b), 65536))] ^= 1 << rng.randrange(8)
            name = "flip-head"
        elif kind == 1:  # byte flips anywhere after 64 KiB (chunks, later metadata)
            for _ in range(rng.randint(1, 4)):
                b[rng.randrange(min(65536, len(b) - 1), len(b))] ^= 1 << rng.randrange(8)
            name = "flip-tail"
        elif kind == 2:
            b = b[:rng.randrange(len(b))]
            name = "truncated"
        else:
            start = rng.randrange(len(b))
            size = rng.choice([64, 512, 4096])
            b[start:start + size] = bytes(len(b[start:start + size]))
            name = "zeroed"
        path = os.path.join(out, f"{name}-{source}-{k}.h5md")
        open(path, "wb").write(bytes(b))
        files.append(path)
    return files


# Which commands must refuse each hand-made file. Defects the reader finds at open: every
# command. Defects inside one frame: the commands that read every frame (the others never see
# it). Every time 0: the commands that need times; every other command must accept it.
PER_FRAME_CASES = {"outside-box", "one-point", "fast", "position-nan", "position-1e300"}
# Defects in the collision log: the commands that read it.
COLLISION_CASES = {"pair-past-n": {"validate", "collisions", "python"}}


def reseal(f):
    """Recomputes /checksums/frame (data-schema/on-disk.md, "Checksums") after a change made
    through h5py, so that a hand-made case tests the check it is made for, not the checksum."""
    if "checksums/frame" not in f:
        return
    sums = f["checksums/frame"][()]
    g = f[P]
    names = []
    group = f["observables"]  # held: the iteration needs the group open
    group.id.links.iterate(lambda n: names.append(n.decode()), idx_type=h5py.h5.INDEX_CRT_ORDER)
    observables = [f["observables"][n]["value"][()] for n in names]
    columns = [f["events/collisions"][c][()] for c in ("time", "pair", "approach_speed",
               "relative_speed", "restitution", "impulse")] if "events/collisions" in f else []
    for k in range(len(sums)):
        crc = zlib.crc32(g["position/step"][k:k + 1].astype("<i8").tobytes())
        crc = zlib.crc32(g["position/time"][k:k + 1].astype("<f8").tobytes(), crc)
        crc = zlib.crc32(g["box/edges/value"][k].astype("<f8").tobytes(), crc)
        crc = zlib.crc32(np.array([o[k] for o in observables], "<f8").tobytes(), crc)
        sums[k, 0] = crc
        crc = zlib.crc32(g["position/value"][k].astype("<f8").tobytes())
        crc = zlib.crc32(g["velocity/value"][k].astype("<f8").tobytes(), crc)
        sums[k, 1] = zlib.crc32(g["image/value"][k].astype("<i4").tobytes(), crc)
        first, last = (sums[k - 1, 2] if k else 0), sums[k, 2]
        crc = 0
        for column in columns:
            crc = zlib.crc32(column[first:last].tobytes(), crc)
        sums[k, 3] = crc
    f["checksums/frame"][...] = sums


def cut_particles(keep):
    """The particle arrays cut to the first `keep` disks (the stored run still says 64, and
    the collision log names disks past `keep`)."""
    def change(f):
        g = f[P]
        for name in ("position/value", "velocity/value", "image/value"):
            data = g[name][()][:, :keep]
            dtype = g[name].dtype
            del g[name]
            g.create_dataset(name, data=data, dtype=dtype, maxshape=(None,) + data.shape[1:],
                             chunks=(1, keep, 2), compression="gzip", shuffle=True)
        for name in ("mass", "diameter", "radius", "species"):
            data = g[name][()][:keep]
            del g[name]
            g[name] = data
        reseal(f)
    return change


def hand_made(original, out, command_names):
    """{path: (the commands that must refuse it, whether the others must accept it)}."""
    def variant(name, change):
        path = os.path.join(out, f"made-{name}.h5md")
        shutil.copyfile(original, path)
        with h5py.File(path, "r+") as f:
            change(f)
        return path

    def set_all(dataset, value):
        dataset[...] = np.full(dataset.shape, value, dtype=dataset.dtype)

    def replace_parameter(f, key, value):
        del f["parameters"][key]
        f["parameters"][key] = value

    def refusers(column):
        return {name for name in command_names if COMMANDS[name][column]}

    def sealed(change):
        def apply(f):
            change(f)
            reseal(f)
        return apply

    cases = {
        "outside-box": lambda f: f[P + "/position/value"].__setitem__((2, 3, 0), 1e6),
        "position-nan": sealed(lambda f: f[P + "/position/value"].__setitem__((1, 3, 0),
                                                                               np.nan)),
        "position-1e300": sealed(lambda f: f[P + "/position/value"].__setitem__((1, 3, 1),
                                                                                 1e300)),
        "temperature-zero": sealed(lambda f: set_all(f["observables/temperature/value"], 0.0)),
        "temperature-negative": sealed(
            lambda f: f["observables/temperature/value"].__setitem__(2, -1.0)),
        "duration-zero": sealed(lambda f: set_all(f["observables/interval_duration/value"], 0.0)),
        "observable-nan": sealed(
            lambda f: f["observables/kinetic_energy/value"].__setitem__(3, np.nan)),
        "box-parameter-nan": lambda f: replace_parameter(f, "box", np.nan),
        "cut-to-1": cut_particles(1),
        "cut-to-2": cut_particles(2),
        "pair-past-n": sealed(lambda f: f["events/collisions/pair"].__setitem__(4, (1, 64))),
        "unsealed-temperature": lambda f: f["observables/temperature/value"].__setitem__(
            5, 1.25),
        "box-too-small": lambda f: set_all(f[P + "/box/edges/value"], 0.1),
        "negative-mass": lambda f: f[P + "/mass"].__setitem__(0, -1.0),
        "huge-diameter": lambda f: set_all(f[P + "/diameter"], 1e6),
        "one-point": lambda f: set_all(f[P + "/position/value"], 1.0),
        "fast": lambda f: f[P + "/velocity/value"].__setitem__((1, 0, 0), 1e308),
        "steps-zero": lambda f: set_all(f[P + "/position/step"], 0),
        "packing-5": lambda f: replace_parameter(f, "packing_fraction", 5.0),
        "interval-0": lambda f: replace_parameter(f, "frame_interval", 0.0),
        "box-1e-20": lambda f: set_all(f[P + "/box/edges/value"], 1e-20),
        "box-1e-300": lambda f: set_all(f[P + "/box/edges/value"], 1e-300),
        "box-grows": lambda f: f[P + "/box/edges/value"].__setitem__(1, (1e15, 1e15)),
    }
    made = {variant(name, change): (refusers(2) if name in PER_FRAME_CASES
                                    else COLLISION_CASES.get(name, set(command_names)), False)
            for name, change in cases.items()}
    made.update({raw_variant(original, out, name, change):
                 (RAW_REFUSERS.get(name, set(command_names)), False)
                 for name, change in RAW_CASES.items()})
    made[variant("time-zero", sealed(lambda f: set_all(f[P + "/position/time"], 0.0)))] = (
        refusers(3), True)
    return made


def dense_link_info(data, f):
    """The link info message of /observables/temperature (version 0, creation order tracked
    and indexed, its three links in the group's header, so three undefined addresses follow)
    with the top byte of its fractal heap address changed: HDF5 1.10 then takes the links to be
    stored densely and reads a B-tree at the undefined address (a crash in its metadata
    accumulator)."""
    start = h5py.h5o.get_info(f["observables/temperature"].id).addr
    found = re.compile(rb"\x00\x03.{8}\xff{24}", re.DOTALL).search(data, start, start + 256)
    if not found:
        sys.exit("no link info message in the header of /observables/temperature")
    data[found.start() + 2 + 8 + 7] = 0xfb
    return data


def bad_link_record(name):
    """A change giving the record of link `name` in its group's fractal heap (version 1, flags,
    creation order and character set if the flags say so, one-byte name length, name) version
    7: listing the group's links in name or creation order then fails part way, and HDF5 1.10
    frees entries of its table of the links that it never set."""
    def change(data, f):
        at = data.find(bytes([len(name)]) + name.encode())
        for order, charset in ((0, 0), (0, 1), (8, 0), (8, 1)):
            version = at - 2 - order - charset
            flags = data[version + 1]
            if at > 0 and data[version] == 1 and flags & 3 == 0 and \
                    bool(flags & 4) == bool(order) and bool(flags & 16) == bool(charset):
                data[version] = 7
                return data
        sys.exit(f"no link record of {name} in the file")
    return change


def heap_objects(data):
    """(collection address, object address, index, size) of every object of every global heap
    collection in the file's bytes (the free space, index 0, included), in order."""
    for found in re.finditer(rb"GCOL\x01\x00\x00\x00", bytes(data)):
        start = found.start()
        end = start + int.from_bytes(data[start + 8:start + 16], "little")
        at = start + 16
        while at + 16 <= end:
            index = int.from_bytes(data[at:at + 2], "little")
            size = int.from_bytes(data[at + 8:at + 16], "little")
            yield start, at, index, size
            if index == 0 or size == 0:
                break
            at += 16 + (size + 7) // 8 * 8


def zero_step_heap_object(data, f):
    """The free-space object (index 0) of every global heap collection (where the run record's
    strings live) given size 0: HDF5 1.10 steps through a collection by each object's size, so
    its walk never advances (a hang found by a zeroed block)."""
    free_space = [at for _, at, index, _ in heap_objects(data) if index == 0]
    if not free_space:
        sys.exit("no global heap collection with free space in the file")
    for at in free_space:
        data[at + 8:at + 16] = bytes(8)
    return data


def heap_index_out_of_range(data, f):
    """Every stored variable-length string ID (length, collection address, object index) given
    an object index its collection does not have: HDF5 1.10 (and with it h5py) indexes its table
    of the collection's objects unchecked, a segmentation fault."""
    damaged = 0
    for collection, _, index, size in list(heap_objects(data)):
        if index == 0 or size == 0:
            continue
        stored = size.to_bytes(4, "little") + collection.to_bytes(8, "little") + \
            index.to_bytes(4, "little")
        for ref in re.finditer(re.escape(stored), bytes(data)):
            data[ref.start() + 12:ref.start() + 16] = (70000 + index).to_bytes(4, "little")
            damaged += 1
    if not damaged:
        sys.exit("no variable-length string in the file")
    return data


def view_selection_rank(data, f):
    """The rank of the first selection in the mapping block of the MDAnalysis view's virtual
    datasets (a version-2 regular hyperslab: type 2, version 2, flags 1, length, rank) set to
    200: HDF5 1.10 decodes it into arrays of 32 before it checks the block's checksum, and
    glibc aborts the process (h5py's too). Only commands that open the view read it."""
    found = re.compile(rb"\x02\x00\x00\x00\x02\x00\x00\x00\x01.{4}\x03\x00\x00\x00",
                       re.DOTALL).search(bytes(data))
    if not found:
        sys.exit("no regular hyperslab selection of rank 3 in the file")
    data[found.start() + 13] = 200
    return data


def zeroed_collision_page(data, f):
    """The 4 KiB page holding the start of a collision column's first chunk set to zeros, where
    the part of the page before that chunk is the unused tail of the previous column's chunk:
    the page's logged rows read back as zeros without an error (the chunk is uncompressed),
    values that pass every range check; the frame checksums catch it."""
    names = ("time", "pair", "approach_speed", "relative_speed", "restitution", "impulse")
    columns = [f["events/collisions"][name] for name in names]
    for before, column in zip(columns[1:], columns[2:]):
        previous, info = before.id.get_chunk_info(0), column.id.get_chunk_info(0)
        page = info.byte_offset // 4096 * 4096
        if previous.byte_offset + previous.size == info.byte_offset and \
                page >= previous.byte_offset + 8 * len(before) and \
                page + 4096 <= info.byte_offset + info.size:
            data[page:page + 4096] = bytes(4096)
            return data
    sys.exit("no collision column chunk starts in a page it shares only with unused rows")


# Damages below h5py, in HDF5's own structures: name -> change(bytes of the file, the open file).
RAW_CASES = {"zeroed-collision-page": zeroed_collision_page,"dense-link-info": dense_link_info,
             "view-selection-rank": view_selection_rank,
             "zero-step-heap-object": zero_step_heap_object,
             "heap-index-out-of-range": heap_index_out_of_range,
             "bad-link-record": bad_link_record("packing_fraction"),
             "bad-ordered-link-record": bad_link_record("temperature")}


# The commands that must refuse a raw case, where not every command reads what it damages.
RAW_REFUSERS = {"view-selection-rank": {"validate"},
                "zeroed-collision-page": {"validate", "collisions", "python"}}


def raw_variant(original, out, name, change):
    path = os.path.join(out, f"made-{name}.h5md")
    with h5py.File(original, "r") as f:
        data = change(bytearray(open(original, "rb").read()), f)
    open(path, "wb").write(bytes(data))
    return path


def command_lines(args, path, copy):
    """{name: argv} of every command on `path` (`copy` for the commands that change it)."""
    programs = {"gran-analyze": [os.path.join(args.bin, "gran-analyze")],
                "gran-sim": [os.path.join(args.bin, "gran-sim")],
                "python": [sys.executable, "-c", PYTHON_CHECK, args.python]}
    return {name: programs[program] + [a.replace(FILE, path).replace(COPY, copy) for a in rest]
            for name, (program, rest, _, _) in COMMANDS.items()
            if program != "python" or args.python}


def error_lines_name_file_and_object(stderr, path):
    """Every error line names the file and, after it, an HDF5 path (/group/dataset, @attribute)
    or a parameter (--option, or keyword: / keyword value: as in "extent 3: ...")."""
    errors = [line for line in stderr.splitlines() if "error: " in line]
    named = re.compile(re.escape(path) + r": (/|--|@|[a-z_]+(:| [-+.0-9e]+:) )")
    return bool(errors) and all(named.search(line) for line in errors)


def judge(name, run, shown, expectation):
    """The kind of failure of one finished run (a key of the totals), or None."""
    if run.returncode < 0:
        return "signals"
    if "stopped with signal" in run.stderr:  # gran-analyze's supervisor caught a fault
        return "caught_faults"
    if "internal error" in run.stderr:
        return "internal_errors"
    if "HDF5-DIAG" in run.stderr:
        return "hdf5_stacks"
    if run.returncode != 0 and not error_lines_name_file_and_object(run.stderr, shown):
        return "unnamed_errors"
    if expectation:
        refusers, others_accept = expectation
        if name in refusers and run.returncode == 0:
            return "accepted_impossible"
        if others_accept and name not in refusers and run.returncode != 0:
            return "refused_possible"
    return None


def run_all(args, files, scratch, totals, failures, refusals):
    for done, path in enumerate(files["all"]):
        if done and done % 100 == 0:
            print(f"progress files={done} " + " ".join(f"{k}={v}" for k, v in totals.items()),
                  flush=True)
        copy = os.path.join(scratch, "resume.h5md")
        for name, command in command_lines(args, path, copy).items():
            shown = copy if COPY in COMMANDS[name][1] else path
            if shown == copy:
                shutil.copyfile(path, copy)
            totals["runs"] += 1
            try:
                # A damaged string of the file may reach the output as bytes that are not UTF-8.
                run = subprocess.run(command, capture_output=True, text=True, timeout=TIMEOUT,
                                     cwd=scratch, errors="backslashreplace")
            except subprocess.TimeoutExpired:
                failures.append(f"{name} {path}: timeout after {TIMEOUT} s")
                totals["timeouts"] += 1
                continue
            totals["exit_0" if run.returncode == 0 else "refused"] += 1
            if run.returncode != 0:
                refusals.write(f"{name} exit {run.returncode}: {run.stderr.strip()}\n")
            problem = judge(name, run, shown, files["made"].get(path))
            if problem:
                totals[problem] += 1
                failures.append(f"{name} {path}: {problem}: exit {run.returncode}: "
                                f"{run.stderr.strip()[:400]}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--python", help="directory holding the built gran Python package")
    parser.add_argument("--random", type=int, default=40)
    parser.add_argument("--seed", type=int, default=21)
    args = parser.parse_args()
    args.bin, args.out = os.path.abspath(args.bin), os.path.abspath(args.out)
    if args.python:
        args.python = os.path.abspath(args.python)
    if os.path.isdir(args.out):
        shutil.rmtree(args.out)
    corpus = os.path.join(args.out, "corpus")
    scratch = os.path.join(args.out, "scratch")
    os.makedirs(corpus)
    os.makedirs(scratch)
    originals = make_originals(args, corpus)
    rng = random.Random(args.seed)
    made = hand_made(originals["log-all"], corpus, command_lines(args, "", "").keys())
    files = {"made": made,
             "all": list(originals.values()) + list(made) +
                    damaged(originals, corpus, rng, args.random)}
    totals = {k: 0 for k in ("runs", "exit_0", "refused", "signals", "caught_faults", "timeouts",
                             "internal_errors", "hdf5_stacks", "unnamed_errors",
                             "accepted_impossible", "refused_possible")}
    failures = []
    with open(os.path.join(args.out, "refusals.txt"), "w") as refusals:
        run_all(args, files, scratch, totals, failures, refusals)
    for line in failures:
        print("FAIL", line)
    print(f"files={len(files['all'])} " + " ".join(f"{k}={v}" for k, v in totals.items()))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
