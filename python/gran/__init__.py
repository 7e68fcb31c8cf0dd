"""gran: analyses of driven two-dimensional granular gases, from Python.

Reading trajectories:
    traj = gran.open("run.h5md")          # gran, LAMMPS, MDAnalysis-written or quasi-2D H5MD
    traj = gran.open("run.gsd")           # HOOMD-blue GSD (gran.GSDTrajectory)
    frame = traj[-1]                       # frame.box, .positions, .velocities, .time

Compute objects (in the manner of freud: compute() adds one frame, results are read-only
numpy arrays with block-average error bars, reset() starts again):
    gran.VelocityCorrelation   <v1par v2par>(r), <v1perp v2perp>(r)   (gran-analyze corr)
    gran.FlowField             co-moving velocity field, time lags   (gran-analyze vortex)
    gran.StructureFactor       S_par(k), S_perp(k)                   (velocity structure factors)
    gran.CurrentCorrelation    C_perp(k, t), C_par(k, t), viscosity  (gran-analyze currents)
    gran.CollisionVelocities   collision-velocity distributions      (gran-analyze collisions)
    gran.pressure(paths)       P, T, Z, G, ... per run and fits       (gran-analyze pressure)

The C++ kernels are those of gran-analyze; results equal its result files. MDAnalysis
Universes: gran.mda. Units are gran's reduced units throughout: lengths in sigma (the
particle diameter), velocities in v0, times in sigma/v0, mass m = 1, temperatures in m v0^2.
"""

import concurrent.futures
import contextlib
import errno
import math
import numbers
import operator
import os
import warnings

from . import _gran, _gsd
from ._progress import Progress as _Progress
from ._gran import FormatError, Frame, Trajectory, block_average
from ._gsd import GSDTrajectory
from ._tables import Table

__version__ = _gran.__version__
__all__ = ["open", "Trajectory", "GSDTrajectory", "Frame", "FormatError", "VelocityCorrelation", "FlowField",
           "StructureFactor", "CurrentCorrelation", "CollisionVelocities", "pressure", "block_average", "Table",
           "ErrorsNotConvergedWarning"]


_TWO_PI = 2 * math.pi  # StructureFactor's default kmax, 1/sigma (one particle diameter)
_DEFAULT_XMAX = 8.0  # CollisionVelocities' default xmax, v / sqrt(T)


class ErrorsNotConvergedWarning(UserWarning):
    """gran.pressure: error bars that have not converged with the block length (too small for
    the run's correlation time); the text is the warning gran-analyze pressure prints."""


def _whole_frames(lag_frames, hint=""):
    """lag_frames as an int >= 0, or TypeError / ValueError naming it (`hint` follows the
    TypeError's message)."""
    try:
        frames = operator.index(lag_frames)
    except TypeError:
        raise TypeError(f"lag_frames: expected a whole number of frames, found "
                        f"{lag_frames!r}{hint}") from None
    if frames < 0:
        raise ValueError(f"lag_frames: expected >= 0, found {frames}")
    return frames


def _renamed(given, old, new, value, default, analysis):
    """The value of keyword `new` when a caller may still spell it `old` (deprecated, the same
    quantity in the same unit). `given` holds the remaining keyword arguments, which must be
    empty afterwards."""
    if old in given:
        if value is not default:
            raise TypeError(f"{analysis}: {old} and {new} are the same parameter; give {new} only")
        warnings.warn(f"{analysis}: {old} is deprecated, spell it {new} (as the command line "
                      f"does); the meaning and unit are the same", DeprecationWarning,
                      stacklevel=3)
        value = given.pop(old)
    if given:
        raise TypeError(f"{analysis}: unexpected keyword argument {next(iter(given))!r}")
    return value


def open(path, *, time_step=None):  # noqa: A001 - the module-level name users expect
    """Open a trajectory file, H5MD or GSD (HOOMD-blue), told apart by their content.

    H5MD gives a gran.Trajectory. GSD gives a gran.GSDTrajectory with the same interface
    (frames, times, box, ...; no observables or collisions, which GSD does not store), read
    through the gsd package: positions shifted from HOOMD's box centred at 0 into [0, L).
    `time_step` (GSD only; default 1): simulated time per HOOMD step, sigma/v0, since GSD
    stores steps, not times (frame time = step x time_step).

    Raises FileNotFoundError if `path` does not exist and gran.FormatError (a ValueError)
    naming the file and dataset (GSD: chunk and frame) if it is not a trajectory gran can read.
    """
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), path)
    if _gsd.is_gsd(path):
        return GSDTrajectory(path, 1.0 if time_step is None else time_step)
    if time_step is not None:
        raise ValueError(f"time_step: only for GSD files, which store steps instead of times; "
                         f"{path} is not one")
    return Trajectory(path)


def _refuse_gsd(path, lacking):
    """gran.FormatError if `path` is a GSD file, which holds `lacking`."""
    if _gsd.is_gsd(path):
        raise FormatError(f"{path}: a GSD file holds {lacking}; gran-sim's H5MD files do")


def _selected(traj, start, stop, step):
    return range(*slice(start, stop, step).indices(traj.n_frames))


@contextlib.contextmanager
def _naming_the_file(traj):
    """A compute object's refusal of a frame of `traj` (a ValueError about an argument, e.g. a
    grid that does not fit the file's box) re-raised naming the file, as gran-analyze does."""
    try:
        yield
    except FormatError:
        raise  # already names the file
    except ValueError as error:
        raise ValueError(f"{traj.path}: {error}") from error


def _velocities(frame, traj):
    if frame.velocities is None:  # an H5MD file without velocities (GSD ones are refused)
        raise FormatError(f"{traj.path}: {traj.particles_group}/velocity: expected velocities, "
                          "found none")
    return frame.velocities


def _threads(threads):
    """threads= of compute_trajectory: None for the CPUs this process may use (its affinity
    mask, as gran-analyze --threads), else a whole number >= 1."""
    if threads is None:
        return len(os.sched_getaffinity(0))
    if (isinstance(threads, bool) or not isinstance(threads, numbers.Integral) or threads < 1
            or threads > 1024):
        raise ValueError(f"threads: expected a whole number 1 to 1024 or None, found {threads!r}")
    return int(threads)


def _in_pieces(compute, items, threads, add):
    """add(obj, item) for every item, on `threads` threads, each adding a contiguous piece of
    `items` to its own empty copy of `compute`; the pieces are then joined into `compute` in
    order, so the sums are those of one pass (the same bits for any number of threads). The
    C++ kernels release the GIL, the frames are read under it."""
    pieces = max(1, min(_threads(threads), len(items)))
    if not hasattr(compute, "_empty_like"):  # an object fed on one thread only
        for item in items:
            add(compute, item)
        return
    bounds = [len(items) * p // pieces for p in range(pieces + 1)]
    # Every piece, the first too, goes to its own copy, joined only when all have succeeded:
    # an error leaves `compute` as it was, for any number of threads.
    objects = [compute._empty_like() for _ in range(pieces)]

    def run(p):
        for item in items[bounds[p]:bounds[p + 1]]:
            add(objects[p], item)

    if pieces == 1:
        run(0)
    else:
        with concurrent.futures.ThreadPoolExecutor(pieces) as pool:
            for done in [pool.submit(run, p) for p in range(pieces)]:
                done.result()  # the first piece's error first
    for piece in objects:
        compute._join(piece)


def _add_frames(compute, traj, frames, progress, threads=1, with_time=False):
    """compute.compute(box, positions, velocities[, time, centre]) of every frame index in
    `frames` (with_time: the time and the centre of mass the phases follow)."""
    with _naming_the_file(traj), _Progress(progress, f"{traj.path}: ", len(frames)) as meter:
        def add(obj, k):
            frame = traj[k]
            extra = (frame.time, _centre(frame, compute, "CurrentCorrelation")) if with_time else ()
            obj.compute(frame.box, frame.positions, _velocities(frame, traj), *extra)
            meter.step()
        _in_pieces(compute, list(frames), threads, add)


def _centre(frame, compute, who):
    """The centre of mass of a frame read from a file, which a computation relative to the
    frame's mean velocity follows (None for a lab-frame one): from the image counters, or the
    origin for a frame without them whose mean velocity is zero; ValueError otherwise."""
    return None if compute.lab_frame else _gran._file_centre_of_mass(frame, who)


def _displacement(now, then, compute):
    """The centre of mass's displacement from frame `now` to `then`, sigma (None: lab frame)."""
    if compute.lab_frame:
        return None
    a, b = (_centre(f, compute, "FlowField (a lagged field)") for f in (now, then))
    return [b[0] - a[0], b[1] - a[1]]


class VelocityCorrelation(_gran.VelocityCorrelation):
    __doc__ = _gran.VelocityCorrelation.__doc__

    def __init__(self, dr=0.5, rmax=None, method="auto", lab_frame=False, blocks=10, **renamed):
        rmax = _renamed(renamed, "r_max", "rmax", rmax, None, "VelocityCorrelation")
        super().__init__(dr, rmax, method, lab_frame, blocks)

    @property
    def r_max(self):
        """Deprecated spelling of rmax."""
        warnings.warn("VelocityCorrelation.r_max is deprecated, spell it rmax",
                      DeprecationWarning, stacklevel=2)
        return self.rmax

    def compute_trajectory(self, traj, start=None, stop=None, step=None, progress=False,
                           threads=None):
        """Add the frames traj[start:stop:step] of a gran.Trajectory (as gran-analyze corr
        --frames start:stop:step). progress=True prints a line with the rate and ETA
        on sys.stderr as gran-analyze --progress does (redrawn in place on a terminal, else
        one every 10 s); progress=SECONDS sets that interval (0: a line every frame).
        threads: worker threads as gran-analyze --threads (default None: the CPUs this process
        may use; the result has the same bits for any number). Returns self."""
        _add_frames(self, traj, _selected(traj, start, stop, step), progress, threads)
        return self


class FlowField(_gran.FlowField):
    __doc__ = _gran.FlowField.__doc__

    lag_frames = None  # the lag of compute_trajectory's origins, frames (None: not used)
    lag_time = None    # the same in sigma/v0

    def reset(self):
        """Forget every frame computed so far (and the lag of compute_trajectory)."""
        super().reset()
        self.lag_frames = self.lag_time = None

    def compute_trajectory(self, traj, *, lag=None, lag_frames=None, start=None, stop=None,
                           step=None, progress=False, threads=None):
        """Add every origin frame k of traj[start:stop:step] with its lagged frame (origins
        without one are skipped), as gran-analyze vortex --frames start:stop:step --lag LAG.

        The lag is given either in time, `lag` in sigma/v0 as --lag (rounded to a whole number
        of frame intervals by --lag's rule: the frame times must be equally spaced, to 1e-6
        relative), or in frames, `lag_frames`; neither: 0, the equal-time field. The lag used
        is then `lag_frames` and `lag_time` (sigma/v0); a further call with another lag is
        refused until reset(). Every selected frame is an origin
        (gran-analyze vortex without --frames takes about 100 spread over the file). Raises
        ValueError if no selected origin has a lagged frame. progress=True prints a line with
        the rate and ETA on sys.stderr as gran-analyze --progress does (redrawn in place on a
        terminal, else one every 10 s); progress=SECONDS sets that interval (0: a line every
        origin frame). threads: worker threads over the origin frames, as gran-analyze vortex
        --threads (default None: the CPUs this process may use; the same bits for any number).
        Returns self."""
        if lag is not None and lag_frames is not None:
            raise TypeError("compute_trajectory: give lag (sigma/v0) or lag_frames, not both")
        if isinstance(traj, GSDTrajectory) and (lag or lag_frames):
            raise ValueError(f"{traj.path}: a time lag needs the frame-time checks of an H5MD "
                             "file; convert the GSD file with gran-convert first (an equal-time "
                             "field, lag 0, reads it directly)")
        if lag is not None:
            frames, time = _gran._lag_frames(traj, float(lag))
        else:
            frames = _whole_frames(0 if lag_frames is None else lag_frames,
                                   " (a lag in sigma/v0 is lag=)")
            time = 0.0
            if frames > 0 and traj.n_frames > frames:
                # The time and the equal spacing a lag in frames means, as for lag=.
                _, time = _gran._lag_frames(traj, frames * _interval(traj))
        if self.n_frames > 0 and self.lag_frames is not None and frames != self.lag_frames:
            raise ValueError(f"lag_frames: this FlowField holds origins at a lag of "
                             f"{self.lag_frames} frames, found {frames}; reset() first (one "
                             "FlowField per lag)")
        origins = [k for k in _selected(traj, start, stop, step) if k + frames < traj.n_frames]
        with _naming_the_file(traj), _Progress(progress, f"{traj.path}: ", len(origins)) as meter:
            def add(obj, k):
                now = traj[k]
                if frames == 0:
                    obj.compute(now.box, now.positions, _velocities(now, traj))
                else:
                    then = traj[k + frames]
                    obj.compute(now.box, now.positions, _velocities(now, traj),
                                then.positions, _velocities(then, traj),
                                _displacement(now, then, obj))
                meter.step()
            _in_pieces(self, origins, threads, add)
        if not origins:
            given = f"lag {lag}" if lag is not None else f"lag_frames {frames}"
            raise ValueError(f"{traj.path}: {given}: no selected origin frame has a frame "
                             f"{frames} frames later (the file has {traj.n_frames} frames)")
        self.lag_frames, self.lag_time = frames, time
        return self


def _interval(traj):
    """The mean frame interval of `traj`, sigma/v0 (the spacing --lag rounds to)."""
    times = traj.times
    return (times[-1] - times[0]) / (len(times) - 1) if len(times) > 1 else float("nan")


class StructureFactor(_gran.StructureFactor):
    __doc__ = _gran.StructureFactor.__doc__

    def __init__(self, dk=None, kmax=_TWO_PI, method="auto", lab_frame=False, blocks=10,
                 **renamed):
        kmax = _renamed(renamed, "k_max", "kmax", kmax, _TWO_PI, "StructureFactor")
        super().__init__(dk, kmax, method, lab_frame, blocks)

    @property
    def k_max(self):
        """Deprecated spelling of kmax."""
        warnings.warn("StructureFactor.k_max is deprecated, spell it kmax", DeprecationWarning,
                      stacklevel=2)
        return self.kmax

    def compute_trajectory(self, traj, start=None, stop=None, step=None, progress=False,
                           threads=None):
        """Add the frames traj[start:stop:step] of a gran.Trajectory (as gran-analyze
        structure --frames start:stop:step). progress=True prints a line with the rate and ETA
        on sys.stderr as gran-analyze --progress does (redrawn in place on a terminal, else
        one every 10 s); progress=SECONDS sets that interval (0: a line every frame).
        threads: worker threads as gran-analyze --threads (default None: the CPUs this process
        may use; the result has the same bits for any number). Returns self."""
        _add_frames(self, traj, _selected(traj, start, stop, step), progress, threads)
        return self


class CurrentCorrelation(_gran.CurrentCorrelation):
    __doc__ = _gran.CurrentCorrelation.__doc__

    def compute_trajectory(self, traj, start=None, stop=None, step=None, progress=False):
        """Add the frames traj[start:stop:step] of a gran.Trajectory with their times (as
        gran-analyze currents --frames start:stop:step). The frames must be equally spaced in
        time. progress=True prints a line with the rate and ETA on sys.stderr as gran-analyze
        --progress does (redrawn in place on a terminal, else one every 10 s); progress=SECONDS
        sets that interval (0: a line every frame). Returns self."""
        _add_frames(self, traj, _selected(traj, start, stop, step), progress, with_time=True)
        return self


class CollisionVelocities:
    """Distributions of collision velocities (paper Fig. 3) from a gran file's collision log.

    The relative speed v_c = |v1 - v2| and the normal approach speed u = (v1 - v2) . k at
    collision, scaled by sqrt(T) with T the time-weighted temperature over the same time
    window (from the file's observables), as normalised histograms of x = v / sqrt(T), with
    standard errors from `blocks` time blocks of consecutive logged collisions, the elastic
    molecular-chaos curves and the moments. The same computation as gran-analyze collisions;
    compute(traj_or_path) replaces the previous result (a file is one sample).

    Parameters
    ----------
    bin_width : float
        Histogram bin width in x = v / sqrt(T), dimensionless (default 0.1).
    xmax : float
        Upper edge of the last bin in x (default 8, as gran-analyze collisions --xmax).
    blocks : int
        Time blocks for the error bars (default 10, as gran-analyze collisions --blocks).

    Results (after compute): arrays x, x_lower, x_upper (bin centre and edges in v/sqrt(T)),
    p_vc, p_vc_error, p_vc_elastic, p_u, p_u_error, p_u_elastic (probability densities in x,
    dimensionless); scalars temperature, temperature_error (m v0^2), vc2_over_T,
    vc2_over_T_error (<v_c^2>/T, elastic 6), u2_over_T, u2_over_T_error (<u^2>/T, elastic 4),
    vc_over_sqrtT, vc_over_sqrtT_error (<v_c>/sqrt(T), elastic 4/sqrt(pi)), hellinger_vc,
    hellinger_u (Hellinger distance from the elastic curve, 0..1), overflow_vc, overflow_u
    (fraction beyond xmax), collisions_used. `table` is the whole gran.Table.
    """

    _columns = ("x", "x_lower", "x_upper", "p_vc", "p_vc_error", "p_vc_elastic", "p_u",
                "p_u_error", "p_u_elastic")
    _scalars = ("temperature", "temperature_error", "vc2_over_T", "vc2_over_T_error",
                "u2_over_T", "u2_over_T_error", "vc_over_sqrtT", "vc_over_sqrtT_error",
                "hellinger_vc", "hellinger_u", "overflow_vc", "overflow_u", "collisions_used")

    def __init__(self, bin_width=0.1, xmax=_DEFAULT_XMAX, blocks=10, **renamed):
        xmax = _renamed(renamed, "x_max", "xmax", xmax, _DEFAULT_XMAX, "CollisionVelocities")
        if blocks < 1:
            raise ValueError(f"blocks: expected at least 1, found {blocks}")
        _gran._check_collision_parameters(bin_width, xmax)
        self.bin_width, self.xmax, self.blocks = bin_width, xmax, blocks
        self._table = None

    @property
    def x_max(self):
        """Deprecated spelling of xmax."""
        warnings.warn("CollisionVelocities.x_max is deprecated, spell it xmax",
                      DeprecationWarning, stacklevel=2)
        return self.xmax

    def compute(self, traj):
        """Analyse the collision log of `traj` (a gran.Trajectory or a path). Raises
        gran.FormatError if the file has no collision log (the message says how to record
        one with gran-sim) or lacks the observables T needs. Returns self."""
        path = traj.path if isinstance(traj, (Trajectory, GSDTrajectory)) else os.fspath(traj)
        if not os.path.exists(path):
            raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), path)
        _refuse_gsd(path, "no collision log")
        self._table = Table(_gran._collisions_table(path, self.bin_width, self.xmax,
                                                    self.blocks))
        return self

    def reset(self):
        """Forget the result."""
        self._table = None

    @property
    def table(self):
        """The run0/collisions table of gran-analyze collisions, as a gran.Table."""
        if self._table is None:
            raise RuntimeError("CollisionVelocities: nothing computed yet; call compute() first")
        return self._table

    def __getattr__(self, name):
        if name in CollisionVelocities._columns:
            return self.table[name]
        if name in CollisionVelocities._scalars:
            return self.table.attributes[name]
        raise AttributeError(name)


def pressure(paths, fit=False, skip=None, blocks=10, fit_range=None, l0=None, *, start=None,
             stop=None, step=None, **renamed):
    """Pressure, temperature, Z, e_eff, G, omega and G_omega per run, as gran-analyze pressure.

    Parameters
    ----------
    paths : path or list of paths
        gran trajectory files (their per-interval observables are used).
    fit : bool
        Also fit G = a + b log2(L / L0) over the runs (--fit).
    skip : float or None
        Time discarded from the start of each run, sigma/v0 (--skip); None: automatic
        transient detection (as without --skip).
    blocks : int or "auto"
        Blocks per run for the error bars, 2 to 1000, or "auto" (--blocks; default 10).
    fit_range : str, list of str or None
        Fit range specifications, each as one --fit-range (default ["all"]); needs fit=True.
    l0 : float or None
        Reference box edge L0, sigma (--l0); None: the smallest L among the runs. Needs
        fit=True.
    start, stop, step : int or None
        The window is the frames [start:stop:step] of each file (--frames start:stop:step):
        from the first selected frame to the last, one sample per pair of consecutive
        selected frames; no transient is detected or skipped (excludes skip). All None (the
        default): the window after the transient.

    Returns a dict {table name: gran.Table} with the tables of the result file:
    "runs" (one row per file: L, N, nu, T, P, Z, e_eff, G, G_u, omega, G_omega and errors;
    units in table.units), "run<k>/blocks" and "run<k>/blocking" per run, and "fit" with
    fit=True. Error bars that have not converged with the block length (errors_converged 0)
    raise an ErrorsNotConvergedWarning with the warning gran-analyze pressure prints. Raises
    gran.FormatError for a file lacking what is needed and ValueError for options the files
    cannot satisfy.
    """
    fit_range = _renamed(renamed, "fit_ranges", "fit_range", fit_range, None, "pressure")
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    paths = [os.fspath(p) for p in paths]
    for p in paths:
        if not os.path.exists(p):
            raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), p)
        _refuse_gsd(p, "no observables (pressure needs the per-interval collision sums)")
    if isinstance(blocks, str):
        if blocks != "auto":
            raise ValueError(f"blocks: expected 2 to 1000 or 'auto', found {blocks!r}")
        blocks = 0  # the kernel's automatic choice, as --blocks auto
    else:
        if isinstance(blocks, bool) or not 2 <= operator.index(blocks) <= 1000:
            raise ValueError(f"blocks: expected 2 to 1000 or 'auto', found {blocks!r}")
    if isinstance(fit_range, str):
        fit_range = [fit_range]
    if not fit and (fit_range or l0 is not None):
        raise ValueError("fit_range, l0: need fit=True (as --fit-range and --l0 need --fit)")
    frames = None
    if (start, stop, step) != (None, None, None):
        if skip is not None:
            raise ValueError("start, stop, step: exclude skip (as --frames excludes --skip)")
        frames = ":".join("" if v is None else str(operator.index(v)) for v in (start, stop, step))
    result = _gran._pressure(paths, skip, frames, blocks, fit, list(fit_range or []), l0)
    for text in result["warnings"]:
        warnings.warn(f"gran-analyze pressure: {text}", ErrorsNotConvergedWarning, stacklevel=2)
    return {name: Table(data) for name, data in result["tables"].items()}
