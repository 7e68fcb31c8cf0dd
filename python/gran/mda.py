"""gran's analyses on MDAnalysis Universes: AnalysisBase subclasses over gran's kernels.

Any trajectory MDAnalysis reads (a LAMMPS dump with vx vy vz columns, H5MD, ...) can be
analysed without converting it:

    import MDAnalysis as mda
    import gran.mda
    u = mda.Universe("gas.lammpstrj", format="LAMMPSDUMP")
    vc = gran.mda.VelocityCorrelation(u.atoms, dr=0.5).run(start=10, step=2)
    vc.results.r, vc.results.par_over_T, vc.results.par_over_T_error

The box of each frame is ts.dimensions (orthorhombic only; its x and y edges are used); the
positions and velocities are the AtomGroup's, with z dropped. The numbers are used as they
come from the Universe: lengths are taken to be in sigma and velocities in v0, so a Universe
in other units gives results in those (MDAnalysis converts some formats to Angstrom and
Angstrom/ps on reading; pass convert_units=False to keep a file's own numbers).
"""

import numpy as np
from MDAnalysis.analysis.base import AnalysisBase
from MDAnalysis.exceptions import NoDataError

import gran


def _box(ts):
    dims = ts.dimensions
    if dims is None:
        raise ValueError(f"frame {ts.frame}: the trajectory has no box (ts.dimensions is None)")
    if not np.allclose(dims[3:], 90.0, atol=1e-4):
        raise ValueError(f"frame {ts.frame}: expected an orthorhombic box (angles 90), found "
                         f"angles {tuple(float(a) for a in dims[3:])}")
    return np.array([dims[0], dims[1]], dtype=np.float64)


def _velocities(atomgroup, ts):
    if not ts.has_velocities:
        raise ValueError(f"frame {ts.frame}: the trajectory has no velocities; gran.mda needs "
                         "them (e.g. a LAMMPS dump with vx vy vz columns)")
    try:
        return atomgroup.velocities
    except NoDataError as e:
        raise ValueError(f"frame {ts.frame}: the trajectory has no velocities ({e})") from e


class _GranAnalysis(AnalysisBase):
    """Feeds every selected frame of the AtomGroup to a gran compute object."""

    def __init__(self, atomgroup, compute, verbose=False, **unknown):
        # AnalysisBase would accept and ignore any other keyword (a misspelt parameter, or
        # gran.FlowField's lag= here), so only its own, verbose, is passed on.
        if unknown:
            raise TypeError(f"{type(self).__name__}: unexpected keyword argument "
                            f"{next(iter(unknown))!r}")
        super().__init__(atomgroup.universe.trajectory, verbose=verbose)
        self._ag = atomgroup
        self._kernel = compute  # not _compute: AnalysisBase has a method of that name (2.8+)

    def _prepare(self):
        self._kernel.reset()
        _velocities(self._ag, self._trajectory.ts)

    def _conclude(self):
        for name in self._result_names:
            setattr(self.results, name, getattr(self._kernel, name))


class VelocityCorrelation(_GranAnalysis):
    """gran.VelocityCorrelation over an MDAnalysis trajectory: the spatial velocity
    correlations <v1par v2par>(r) and <v1perp v2perp>(r) (paper eqs. 2-3).

    Parameters
    ----------
    atomgroup : MDAnalysis AtomGroup
        The particles; the trajectory must carry velocities and an orthorhombic box.
    dr, rmax, method, lab_frame, blocks
        As gran.VelocityCorrelation (dr and rmax in sigma, i.e. the Universe's length unit;
        rmax None: half the shorter box edge of the first frame analysed; blocks of
        consecutive analysed frames for the error bars, default 10).

    After run(start, stop, step): results.r, r_lower, r_upper (sigma), pairs (per frame),
    par, perp and their _error (velocity unit squared), par_over_T, perp_over_T and their
    _error (dimensionless), temperature, temperature_error, method_used. Raises ValueError if
    the trajectory has no velocities or no orthorhombic box.
    """

    _result_names = ("r", "r_lower", "r_upper", "pairs", "par", "par_error", "perp",
                     "perp_error", "par_over_T", "par_over_T_error", "perp_over_T",
                     "perp_over_T_error", "temperature", "temperature_error", "method_used",
                     "blocks")

    def __init__(self, atomgroup, dr=0.5, rmax=None, method="auto", lab_frame=False,
                 blocks=10, **kwargs):
        renamed = {key: kwargs.pop(key) for key in ("r_max",) if key in kwargs}
        rmax = gran._renamed(renamed, "r_max", "rmax", rmax, None, "gran.mda.VelocityCorrelation")
        super().__init__(atomgroup, gran.VelocityCorrelation(dr, rmax, method, lab_frame,
                                                             blocks), **kwargs)

    def _single_frame(self):
        self._kernel.compute(_box(self._ts), self._ag.positions,
                              _velocities(self._ag, self._ts))


class StructureFactor(_GranAnalysis):
    """gran.StructureFactor over an MDAnalysis trajectory: the velocity structure factors
    S_par(k) and S_perp(k).

    Parameters
    ----------
    atomgroup : MDAnalysis AtomGroup
        The particles; the trajectory must carry velocities and an orthorhombic box.
    dk, kmax, method, lab_frame, blocks
        As gran.StructureFactor (dk and kmax in 1/sigma, i.e. the inverse of the Universe's
        length unit; dk None: 2 pi / min(Lx, Ly) of the first frame analysed).

    After run(start, stop, step): results.k, k_lower, k_upper (1/sigma), wave_vectors (per
    frame), s_par, s_perp and their _error (velocity unit squared), s_par_over_T,
    s_perp_over_T and their _error (dimensionless), temperature, temperature_error,
    method_used, blocks. Raises ValueError if the trajectory has no velocities or no
    orthorhombic box.
    """

    _result_names = ("k", "k_lower", "k_upper", "wave_vectors", "s_par", "s_par_error",
                     "s_perp", "s_perp_error", "s_par_over_T", "s_par_over_T_error",
                     "s_perp_over_T", "s_perp_over_T_error", "temperature",
                     "temperature_error", "method_used", "blocks")

    def __init__(self, atomgroup, dk=None, kmax=gran._TWO_PI, method="auto", lab_frame=False,
                 blocks=10, **kwargs):
        renamed = {key: kwargs.pop(key) for key in ("k_max",) if key in kwargs}
        kmax = gran._renamed(renamed, "k_max", "kmax", kmax, gran._TWO_PI,
                             "gran.mda.StructureFactor")
        super().__init__(atomgroup, gran.StructureFactor(dk, kmax, method, lab_frame, blocks),
                         **kwargs)

    def _single_frame(self):
        self._kernel.compute(_box(self._ts), self._ag.positions,
                              _velocities(self._ag, self._ts))


class FlowField(_GranAnalysis):
    """gran.FlowField over an MDAnalysis trajectory: the mean velocity field around a
    particle in its co-moving frame (paper eqs. 5-7).

    Parameters
    ----------
    atomgroup : MDAnalysis AtomGroup
        The particles; the trajectory must carry velocities and an orthorhombic box.
    extent, bin, lab_frame, blocks, threads
        As gran.FlowField (extent and bin in sigma).
    lag_frames : int
        Alder-Wainwright lag in frames of the underlying trajectory: each analysed frame k is
        an origin, its neighbours are taken from frame k + lag_frames (origins without one are
        skipped). 0 (default): the equal-time field. The lag is in frames only: MDAnalysis
        gives times in its own unit (ps for most formats), not sigma/v0, so gran.FlowField's
        lag= in sigma/v0 has no counterpart here.

    After run(start, stop, step): results.x, y (bin centres, sigma), u_x, u_y and their
    _error, mean_x, mean_y, count, pair_distribution, vorticity, stream_function (arrays
    (side, side) indexed [iy, ix]), origin_speed, longest, ratio and their _error,
    upper_vortex, lower_vortex, n_frames.
    """

    _result_names = ("x", "y", "count", "pair_distribution", "u_x", "u_y", "u_x_error",
                     "u_y_error", "mean_x", "mean_y", "mean_x_error", "mean_y_error",
                     "vorticity", "stream_function", "upper_vortex", "lower_vortex",
                     "origin_speed", "origin_speed_error", "longest", "longest_error",
                     "ratio", "ratio_error", "n_frames")

    def __init__(self, atomgroup, extent=10.0, bin=1.0, lab_frame=False, blocks=10, threads=1,
                 lag_frames=0, **kwargs):
        lag = gran._whole_frames(lag_frames)
        super().__init__(atomgroup, gran.FlowField(extent, bin, lab_frame, blocks, threads),
                         **kwargs)
        self._lag = lag

    def _displacement(self, velocities, later_velocities):
        """The centre of mass's displacement between the frames, which a field relative to the
        frames' mean velocity follows. MDAnalysis gives no image counters, so only a gas at rest
        (zero mean velocity in both frames: it does not drift) is followed, with zero; any other
        is refused, as gran-analyze refuses a file without image counters."""
        if self._kernel.lab_frame:
            return None
        if gran._gran._at_rest(velocities) and gran._gran._at_rest(later_velocities):
            return [0.0, 0.0]
        raise ValueError("gran.mda.FlowField: a lagged field relative to the frames' mean velocity "
                         "follows the centre of mass, and this gas drifts (its mean velocity is not "
                         "zero), but MDAnalysis gives no periodic image counters to follow it with: "
                         "read the file with gran.open and gran.FlowField.compute_trajectory, or "
                         "give lab_frame=True")

    def _single_frame(self):
        box = _box(self._ts)
        positions = self._ag.positions
        velocities = _velocities(self._ag, self._ts)
        if self._lag == 0:
            self._kernel.compute(box, positions, velocities)
            return
        trajectory = self._trajectory
        # The origin's index, read before the seek: self._ts is the trajectory's one Timestep
        # object, which the seek below overwrites with the later frame.
        origin = self._ts.frame
        later = origin + self._lag
        if later >= trajectory.n_frames:
            return
        trajectory[later]
        try:
            later_velocities = _velocities(self._ag, trajectory.ts)
            self._kernel.compute(box, positions, velocities, self._ag.positions, later_velocities,
                                 self._displacement(velocities, later_velocities))
        finally:
            # Back to the origin, so that the iteration continues from the next frame.
            trajectory[origin]
