"""gran: analyses of driven two-dimensional granular gases, from Python.

Reading trajectories:
    traj = gran.open("run.h5")            # gran, LAMMPS, MDAnalysis-written or quasi-2D H5MD
    frame = traj[-1]                       # frame.box, .positions, .velocities, .time

Compute objects (in the manner of freud: compute() adds one frame, results are read-only
numpy arrays with block-average error bars, reset() starts again):
    gran.VelocityCorrelation   <v1par v2par>(r), <v1perp v2perp>(r)   (gran-analyze corr)
    gran.FlowField             co-moving velocity field, time lags   (gran-analyze vortex)
    gran.StructureFactor       S_par(k), S_perp(k)                   (velocity structure factors)
    gran.CollisionVelocities   collision-velocity distributions      (gran-analyze collisions)
    gran.pressure(paths)       P, T, Z, G, ... per run and fits       (gran-analyze pressure)

The C++ kernels are those of gran-analyze; results equal its result files. MDAnalysis
Universes: gran.mda. Units are gran's reduced units throughout: lengths in sigma (the
particle diameter), velocities in v0, times in sigma/v0, mass m = 1, temperatures in m v0^2.
"""

import contextlib
import errno
import os

from . import _gran
from ._gran import FormatError, Frame, Trajectory, block_average
from ._tables import Table

__version__ = _gran.__version__
__all__ = ["open", "Trajectory", "Frame", "FormatError", "VelocityCorrelation", "FlowField",
           "StructureFactor", "CollisionVelocities", "pressure", "block_average", "Table"]


def open(path):  # noqa: A001 - the module-level name users expect (gran.open)
    """Open a trajectory file (H5MD) and return a gran.Trajectory.

    Raises FileNotFoundError if `path` does not exist and gran.FormatError (a ValueError)
    naming the file and dataset if it is not a trajectory gran can read.
    """
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), path)
    return Trajectory(path)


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
    if frame.velocities is None:
        raise FormatError(f"{traj.path}: {traj.particles_group}/velocity: expected velocities, "
                          "found none")
    return frame.velocities


class VelocityCorrelation(_gran.VelocityCorrelation):
    __doc__ = _gran.VelocityCorrelation.__doc__

    def compute_trajectory(self, traj, start=None, stop=None, step=None):
        """Add the frames traj[start:stop:step] of a gran.Trajectory (as gran-analyze corr
        --frames start:stop:step). Returns self."""
        with _naming_the_file(traj):
            for k in _selected(traj, start, stop, step):
                frame = traj[k]
                self.compute(frame.box, frame.positions, _velocities(frame, traj))
        return self


class FlowField(_gran.FlowField):
    __doc__ = _gran.FlowField.__doc__

    def compute_trajectory(self, traj, lag_frames=0, start=None, stop=None, step=None):
        """Add every origin frame k of traj[start:stop:step] with its lagged frame
        k + lag_frames (origins without one are skipped), as gran-analyze vortex --frames
        start:stop:step does with --lag lag_frames * (frame interval). The lag in time is
        traj.times[k + lag_frames] - traj.times[k], sigma/v0. Returns self."""
        if lag_frames < 0:
            raise ValueError(f"lag_frames: expected >= 0, found {lag_frames}")
        cache = {}

        def frame(k):
            if k not in cache:
                cache[k] = traj[k]
            return cache[k]

        with _naming_the_file(traj):
            for k in _selected(traj, start, stop, step):
                later = k + lag_frames
                if later >= traj.n_frames:
                    continue
                now, then = frame(k), frame(later)
                if lag_frames == 0:
                    self.compute(now.box, now.positions, _velocities(now, traj))
                else:
                    self.compute(now.box, now.positions, _velocities(now, traj),
                                 then.positions, _velocities(then, traj))
                for old in [j for j in cache if j <= k]:
                    del cache[old]
        return self


class StructureFactor(_gran.StructureFactor):
    __doc__ = _gran.StructureFactor.__doc__

    def compute_trajectory(self, traj, start=None, stop=None, step=None):
        """Add the frames traj[start:stop:step] of a gran.Trajectory. Returns self."""
        with _naming_the_file(traj):
            for k in _selected(traj, start, stop, step):
                frame = traj[k]
                self.compute(frame.box, frame.positions, _velocities(frame, traj))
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
    x_max : float
        Upper edge of the last bin in x (default 8).
    blocks : int
        Time blocks for the error bars (default 10, as gran-analyze collisions --blocks).

    Results (after compute): arrays x, x_lower, x_upper (bin centre and edges in v/sqrt(T)),
    p_vc, p_vc_error, p_vc_elastic, p_u, p_u_error, p_u_elastic (probability densities in x,
    dimensionless); scalars temperature, temperature_error (m v0^2), vc2_over_T,
    vc2_over_T_error (<v_c^2>/T, elastic 6), u2_over_T, u2_over_T_error (<u^2>/T, elastic 4),
    vc_over_sqrtT, vc_over_sqrtT_error (<v_c>/sqrt(T), elastic 4/sqrt(pi)), hellinger_vc,
    hellinger_u (Hellinger distance from the elastic curve, 0..1), overflow_vc, overflow_u
    (fraction beyond x_max), collisions_used. `table` is the whole gran.Table.
    """

    _columns = ("x", "x_lower", "x_upper", "p_vc", "p_vc_error", "p_vc_elastic", "p_u",
                "p_u_error", "p_u_elastic")
    _scalars = ("temperature", "temperature_error", "vc2_over_T", "vc2_over_T_error",
                "u2_over_T", "u2_over_T_error", "vc_over_sqrtT", "vc_over_sqrtT_error",
                "hellinger_vc", "hellinger_u", "overflow_vc", "overflow_u", "collisions_used")

    def __init__(self, bin_width=0.1, x_max=8.0, blocks=10):
        if blocks < 1:
            raise ValueError(f"blocks: expected at least 1, found {blocks}")
        _gran._check_collision_parameters(bin_width, x_max)
        self.bin_width, self.x_max, self.blocks = bin_width, x_max, blocks
        self._table = None

    def compute(self, traj):
        """Analyse the collision log of `traj` (a gran.Trajectory or a path). Raises
        gran.FormatError if the file has no collision log (the message says how to record
        one with gran-sim) or lacks the observables T needs. Returns self."""
        path = traj.path if isinstance(traj, Trajectory) else os.fspath(traj)
        if not os.path.exists(path):
            raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), path)
        self._table = Table(_gran._collisions_table(path, self.bin_width, self.x_max,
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


def pressure(paths, fit=False, skip=None, blocks=10, fit_ranges=None, l0=None):
    """Pressure, temperature, Z, e_eff, G, omega and G_omega per run, as gran-analyze pressure.

    Parameters
    ----------
    paths : path or list of paths
        gran trajectory files (their per-interval observables are used).
    fit : bool
        Also fit G = a + b log2(L / L0) over the runs.
    skip : float or None
        Time discarded from the start of each run, sigma/v0; None: automatic transient
        detection (as without --skip).
    blocks : int
        Blocks per run for the error bars (default 10, >= 2).
    fit_ranges : list of str or None
        Fit range specifications as for --fit-range (default ["all"]).
    l0 : float or None
        Reference box edge L0, sigma; None: the smallest L among the runs.

    Returns a dict {table name: gran.Table} with the tables of the result file:
    "runs" (one row per file: L, N, nu, T, P, Z, e_eff, G, G_u, omega, G_omega and errors;
    units in table.units), "run<k>/blocks" and "run<k>/blocking" per run, and "fit" with
    fit=True. Raises gran.FormatError for a file lacking what is needed and ValueError for
    options the files cannot satisfy.
    """
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    paths = [os.fspath(p) for p in paths]
    for p in paths:
        if not os.path.exists(p):
            raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), p)
    tables = _gran._pressure(paths, skip, blocks, fit, list(fit_ranges or []), l0)
    return {name: Table(data) for name, data in tables.items()}
