"""gran-convert: a trajectory of another program as gran's H5MD, for gran-analyze.

Reads GSD (HOOMD-blue, through the gsd package), H5MD gran reads (LAMMPS `dump h5md`,
MDAnalysis' H5MDWriter, ...) and any format MDAnalysis reads with velocities (e.g. a LAMMPS
dump with vx vy vz columns), told apart by content (GSD, HDF5) and else by MDAnalysis from
the extension or --format. Writes through gran's own trajectory writer, with the provenance
under /parameters/convert/. Exit status: 0 done, 2 usage (bad option, missing input), 3 an
input that does not hold what gran needs (message names the file and frame or dataset).
"""

import argparse
import dataclasses
import difflib
import errno
import math
import os
import shlex
import sys

import numpy as np

from . import _gran, _gsd
from ._gran import FormatError, Frame

PROGRAM = "gran-convert"
USAGE, BAD_DATA = 2, 3  # formats/include/gran/formats/exit_code.hpp


class UsageError(Exception):
    """A bad command line: exit status 2."""


def _parser():
    p = argparse.ArgumentParser(
        prog=PROGRAM, allow_abbrev=False,
        description="Convert a trajectory (GSD, foreign H5MD, or any format MDAnalysis reads "
                    "with velocities) into gran's H5MD, which gran-analyze reads. Units: the "
                    "source's length unit is taken as sigma, its velocity unit as v0 and its "
                    "time unit as sigma/v0 (no conversion); HOOMD's box centred at 0 is "
                    "shifted to [0, L).",
        epilog="Exit status: 0 done, 2 usage error or missing input, 3 an input gran cannot "
               "use (triclinic or 3-D box, no velocities, ...).")
    p.add_argument("input", metavar="IN", help="the trajectory to convert")
    p.add_argument("-o", "--output", metavar="OUT.h5md", required=True,
                   help="gran trajectory to write (.h5md, a new file unless --overwrite)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace an existing output (never one a gran-sim is writing)")
    p.add_argument("--diameter", type=float, metavar="D",
                   help="particle diameter, sigma (default: the source's, if it records one "
                        "diameter for every particle, else 1)")
    p.add_argument("--time-step", type=float, metavar="DT",
                   help="simulated time per step of the source, sigma/v0, for sources that "
                        "store steps instead of times (GSD, LAMMPS dump): frame time = step x "
                        "DT (default 1)")
    p.add_argument("--format", metavar="FMT",
                   help="MDAnalysis format name of IN (e.g. LAMMPSDUMP) when its extension "
                        "does not say it")
    p.add_argument("--topology", metavar="FILE",
                   help="topology file for MDAnalysis formats that need one (e.g. a LAMMPS "
                        "data file for a DCD)")
    return p


def _positive(value, option, unit):
    if value is not None and not (math.isfinite(value) and value > 0):
        raise UsageError(f"{option}: expected a positive number in {unit}, found {value}")


@dataclasses.dataclass
class _Source:
    """Frames of IN as gran.Frame objects, with what the output header needs."""

    frames: object  # an iterator of gran.Frame
    n_frames: int
    n_particles: int
    diameter: float  # sigma
    format: str  # what IN is, for /parameters/convert/source_format
    image_counters: bool  # whether IN gives the frames' periodic image counters


def _gsd_source(path, time_step):
    traj = _gsd.GSDTrajectory(path, 1.0 if time_step is None else time_step)
    return _Source(iter(traj), traj.n_frames, traj.n_particles, traj.diameter,
                   f"GSD, hoomd schema, written by {traj.creator}", traj.has_images)


def _h5md_source(path, time_step):
    if time_step is not None:
        raise UsageError(f"--time-step: only for sources that store steps instead of times; "
                         f"{path} is H5MD, which stores times")
    traj = _gran.Trajectory(path)
    if not traj.has_velocities:
        raise FormatError(f"{path}: {traj.particles_group}/velocity: expected velocities, "
                          "found none (gran's analyses need them)")
    return _Source(iter(traj), traj.n_frames, traj.n_particles, traj.diameter,
                   f"H5MD, written by {traj.creator or 'an unnamed program'}", traj.has_images)


def _mdanalysis_frames(path, universe, time_step):
    """gran.Frame per MDAnalysis timestep: a rectangular box, one constant z, velocities."""
    z0 = None
    for ts in universe.trajectory:
        where = f"{path}: frame {ts.frame}"
        if ts.dimensions is None:
            raise FormatError(f"{where}: box: expected periodic box edges, found none")
        lx, ly, _, *angles = (float(x) for x in ts.dimensions)
        if any(abs(a - 90.0) > 1e-6 for a in angles):
            raise FormatError(f"{where}: box: expected a rectangular box (angles 90 degrees), "
                              f"found a triclinic one (angles {angles}); gran reads "
                              "rectangular 2-D boxes only")
        if not ts.has_velocities:
            raise FormatError(f"{where}: velocities: expected velocities, found none "
                              "(MDAnalysis reads a LAMMPS dump's from its vx vy vz columns)")
        positions = ts.positions.astype(np.float64)
        z = positions[:, 2]
        z0 = z[0] if z0 is None else z0
        if np.any(z != z0):
            raise FormatError(f"{where}: positions: expected a 2-D system (one z for every "
                              f"particle and frame), found z from {z.min()} to {z.max()}")
        # A step count with --time-step gives the time: MDAnalysis readers of formats that store
        # only steps make up a time from a default dt in some versions (LAMMPS dumps in 2.9).
        if time_step is not None:
            if "step" not in ts.data:
                raise UsageError(f"--time-step: {path} stores no step numbers that it could "
                                 "turn into times")
            time = float(ts.data["step"]) * time_step
        elif "time" in ts.data:
            time = float(ts.time)
        else:
            time = float(ts.data.get("step", ts.frame))
        columns = [_gsd.wrapped(positions[:, a], length, np.zeros(len(z), np.int64))
                   for a, length in enumerate((lx, ly))]
        yield Frame(int(ts.data.get("step", ts.frame)), time, [lx, ly],
                    np.column_stack([x for x, _ in columns]),
                    ts.velocities.astype(np.float64)[:, :2],
                    np.column_stack([n for _, n in columns]))


def _mdanalysis_source(path, time_step, format_name, topology):
    import warnings

    kwargs = {"convert_units": False}
    if format_name:
        kwargs["format"] = format_name
    try:
        with warnings.catch_warnings():
            # MDAnalysis' import-time deprecations and its guesses about masses and dt.
            warnings.simplefilter("ignore")
            import MDAnalysis

            if topology:
                universe = MDAnalysis.Universe(topology, path, **kwargs)
            else:
                universe = MDAnalysis.Universe(path, **kwargs)
    except Exception as error:  # noqa: BLE001 (MDAnalysis' readers raise many kinds)
        first_line = str(error).strip().splitlines()[0] if str(error).strip() else repr(error)
        raise FormatError(f"{path}: expected a trajectory MDAnalysis reads "
                          f"(give --format, or --topology for formats that need one), found: "
                          f"{first_line}") from None
    name = type(universe.trajectory).__name__
    return _Source(_mdanalysis_frames(path, universe, time_step), universe.trajectory.n_frames,
                   universe.atoms.n_atoms, 1.0,
                   f"{getattr(universe.trajectory, 'format', name)} (MDAnalysis "
                   f"{MDAnalysis.__version__}, {name})", False)  # MDAnalysis gives no image counters


def _open_source(args):
    path = args.input
    if not os.path.exists(path):
        raise UsageError(f"IN: {path}: no such file")
    with open(path, "rb") as f:
        magic = f.read(8)
    if magic == _gsd.GSD_MAGIC:
        source = _gsd_source(path, args.time_step)
    elif magic == b"\x89HDF\r\n\x1a\n":
        source = _h5md_source(path, args.time_step)
    else:
        source = _mdanalysis_source(path, args.time_step, args.format, args.topology)
    if source.n_frames == 0:
        raise FormatError(f"{path}: expected at least one frame, found none")
    return source


def convert(args, command_line):
    """Write args.output from args.input; raises UsageError, FormatError or ValueError."""
    _positive(args.diameter, "--diameter", "sigma")
    _positive(args.time_step, "--time-step", "sigma/v0")
    output = os.path.abspath(args.output)
    if not output.endswith(".h5md"):
        raise UsageError(f"-o: expected a file name ending in .h5md, found '{args.output}'")
    if os.path.abspath(args.input) == output:
        raise UsageError(f"-o: {args.output} is the input file")
    if not os.path.isdir(os.path.dirname(output)):
        raise UsageError(f"-o: {args.output}: the directory does not exist")
    try:
        lock = _gran._OutputLock(output)
    except _gran._OutputBusy as busy:
        raise UsageError(f"-o: {args.output}: a gran-sim is writing it ({busy}); convert to "
                         "another name") from None
    try:
        if os.path.lexists(output) and not args.overwrite:
            raise UsageError(f"-o: {args.output}: the file exists; --overwrite replaces it")
        return _write(args, output, command_line)
    finally:
        lock.release()


def _write(args, output, command_line):
    source = _open_source(args)
    diameter = source.diameter if args.diameter is None else args.diameter
    parameters = {
        "particles": source.n_particles,
        "command_line": command_line,
        "convert/source_file": os.path.abspath(args.input),
        "convert/source_format": source.format,
        "convert/converter": f"{PROGRAM} {_gran._build}",
        "diameter": diameter,
    }
    if args.time_step is not None:
        parameters["convert/time_step"] = args.time_step
    # Written under a temporary name and renamed when complete: a failed conversion leaves no
    # file under OUT (the writer itself keeps every completed frame, for gran-sim).
    temporary = f"{output}.tmp-{os.getpid()}"
    writer = None
    try:
        writer = _gran._TrajectoryWriter(temporary, source.n_particles, diameter, parameters,
                                         PROGRAM, image_counters=source.image_counters)
        for frame in source.frames:
            writer.write_frame(frame)
        frames = writer.frames_written
        writer.close()
        # What the source holds may still be outside what gran reads (a box that changes, a
        # packing fraction above 1): the file gets its name only if validate passes it.
        problems = _gran._validate(temporary)
        if problems:
            where, what = problems[0]
            raise FormatError(f"{args.input}: converted, the file fails validation at {where}: "
                              f"{what} ({len(problems)} problem(s))")
        os.replace(temporary, output)
    except BaseException:
        if writer is not None:
            del writer  # closes the file before it is removed
        for leftover in (temporary, temporary + ".partial"):
            if os.path.exists(leftover):
                os.remove(leftover)
        raise
    return frames, source


def _misspelt_option(parser, argv):
    """The first --option of argv that the parser does not know, named with the nearest one
    (as gran-analyze does), or None."""
    known = [o for action in parser._actions for o in action.option_strings]
    for word in argv:
        if word == "--":
            break
        name = word.split("=", 1)[0]
        if name.startswith("--") and len(name) > 2 and name not in known:
            close = difflib.get_close_matches(name, known, n=1)
            return f"unknown option {name}" + (f"; did you mean {close[0]}?" if close else "")
    return None


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    parser = _parser()
    misspelt = _misspelt_option(parser, argv)
    if misspelt:
        print(f"{PROGRAM}: error: {misspelt}", file=sys.stderr)
        return USAGE
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:
        return USAGE if exit_.code else 0
    command_line = shlex.join([PROGRAM, *argv])
    try:
        frames, source = convert(args, command_line)
    except UsageError as error:
        print(f"{PROGRAM}: error: {error}", file=sys.stderr)
        return USAGE
    except (FormatError, ValueError, TypeError) as error:
        print(f"{PROGRAM}: error: {error}", file=sys.stderr)
        return BAD_DATA
    except FileNotFoundError as error:
        print(f"{PROGRAM}: error: {error.filename}: {os.strerror(errno.ENOENT)}", file=sys.stderr)
        return USAGE
    print(f"{PROGRAM}: wrote {args.output} ({frames} frames, N = {source.n_particles}) from "
          f"{args.input} ({source.format})")
    return 0


if __name__ == "__main__":  # python3 -m gran.convert, where gran-convert is not installed
    sys.exit(main())
