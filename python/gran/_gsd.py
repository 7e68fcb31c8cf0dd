"""GSD files (HOOMD-blue's format) read through the gsd package, as gran trajectories.

HOOMD's box is centred at 0, gran's is [0, L): positions are shifted by L/2 and wrapped, and
image counters (particles/image) move with them, so that unwrapped positions are unchanged.
Read: particles/position, particles/velocity, particles/image, particles/diameter,
configuration/box and configuration/step. Refused, naming the file and the frame: a
triclinic box (xy, xz or yz not 0), a 3-D system (some z != 0), velocities not
stored, a particle count that changes, particles of different diameters, steps that do not
increase. GSD stores no times (frame time = step x time_step), observables or collisions.
"""

import errno
import operator
import os

import numpy as np

from ._gran import FormatError, Frame

GSD_MAGIC = bytes.fromhex("df65df65df65df65")  # the first 8 bytes of every GSD file


def is_gsd(path):
    """Whether `path` starts as a GSD file does."""
    with open(path, "rb") as f:
        return f.read(len(GSD_MAGIC)) == GSD_MAGIC


def wrapped(x, length, image):
    """x wrapped into [0, L) and the image counter moved by the same number of boxes (the rule
    of gran's H5MD reader, so that a file it reads back keeps these values)."""
    x = x.copy()
    shift = np.floor(x / length)
    x -= shift * length
    x[x >= length] = 0.0  # a tiny negative x that rounded up to L
    return x, image + shift.astype(np.int64)


def _open_for_reading(fl, path):
    """gsd.fl.open in read mode: gsd 3 (Debian 13) spells it "r", gsd 2 (Debian 12) "rb", and
    each refuses the other's spelling with ValueError."""
    try:
        return fl.open(name=path, mode="r")
    except ValueError:
        return fl.open(name=path, mode="rb")


class GSDTrajectory:
    """A GSD file opened with gran.open(path) (or gran.open(path, time_step=DT)).

    The same interface as gran.Trajectory where GSD has the data: traj[k] is a gran.Frame
    (positions in [0, L), sigma; velocities, v0; images; time = step x time_step, sigma/v0),
    traj[start:stop:step] a list of frames, iteration, len(traj), n_frames, n_particles, box,
    box_is_constant, times, diameter, has_velocities, has_images, creator, warnings. Units: the file's
    length unit is taken as sigma, its velocity unit as v0. GSD files hold no observables and
    no collision log: observable() and collisions() raise gran.FormatError saying so.
    """

    particles_group = "particles"
    schema_version = ""  # not a gran file
    n_collisions = 0
    observable_names = []
    has_velocities = True  # refused at open otherwise

    def __init__(self, path, time_step=1.0):
        try:
            import gsd.fl
        except ImportError:
            raise ImportError("reading GSD files needs the gsd package (Debian: python3-gsd)") \
                from None

        self.path = os.fspath(path)
        if not os.path.exists(self.path):
            raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), self.path)
        time_step = float(time_step)
        if not (np.isfinite(time_step) and time_step > 0):
            raise ValueError(f"time_step: expected a positive time per step in sigma/v0, found "
                             f"{time_step}")
        try:
            self._file = _open_for_reading(gsd.fl, self.path)
        except RuntimeError as error:
            raise FormatError(f"{self.path}: expected a GSD file, found that gsd cannot read "
                              f"it ({error})") from None
        if self._file.schema != "hoomd":
            raise FormatError(f"{self.path}: expected a GSD file of the hoomd schema, found "
                              f"schema '{self._file.schema}'")
        self.n_frames = self._file.nframes
        if self.n_frames == 0:
            raise FormatError(f"{self.path}: expected at least one frame, found none")
        self.time_step = time_step
        self.creator = f"{self._file.application} (GSD {'.'.join(map(str, self._file.gsd_version))})"
        self._boxes = [self._box(k) for k in range(self.n_frames)]
        self.n_particles = int(self._chunk(0, "particles/N", [0])[0])
        for k in range(1, self.n_frames):
            n = int(self._chunk(k, "particles/N", [self.n_particles])[0])
            if n != self.n_particles:
                raise self._error(k, "particles/N", f"expected {self.n_particles} particles as "
                                  f"in frame 0, found {n}")
        self._check_velocities()
        self._check_diameters()
        self.has_images = self._file.chunk_exists(frame=0, name="particles/image")
        steps = np.array([int(self._chunk(k, "configuration/step", [0])[0])
                          for k in range(self.n_frames)], dtype=np.int64)
        for k in np.flatnonzero(np.diff(steps) <= 0):
            raise self._error(k + 1, "configuration/step", f"expected steps that increase, "
                              f"found {steps[k + 1]} after {steps[k]}")
        self._steps = steps
        self.times = steps * time_step
        self.times.flags.writeable = False
        self.file_dimension = 2 if all(box[2] == 0 for box in self._boxes) else 3
        self.warnings = []
        if self.file_dimension == 3:
            self.warnings.append(f"{self.path}: a 3-D box with every z = 0 (quasi-2D): z and "
                                 "vz dropped")
        self.box = self._boxes[0][:2].copy()
        self.box.flags.writeable = False
        self.box_is_constant = all(np.array_equal(box[:2], self.box) for box in self._boxes)
        self[0]  # frame 0 is checked at open (a 3-D system is refused here)

    def _error(self, frame, chunk, text):
        return FormatError(f"{self.path}: frame {frame}: {chunk}: {text}")

    def _chunk(self, frame, name, default=None):
        """Chunk `name` as of `frame`: frame's own, else frame 0's (GSD's rule for data that
        did not change), else `default`."""
        for k in (frame, 0):
            if self._file.chunk_exists(frame=k, name=name):
                return self._file.read_chunk(frame=k, name=name)
        return None if default is None else np.asarray(default)

    def _box(self, frame):
        box = self._chunk(frame, "configuration/box", [1, 1, 1, 0, 0, 0]).astype(np.float64)
        lx, ly, lz, xy, xz, yz = box
        if xy != 0 or xz != 0 or yz != 0:
            raise self._error(frame, "configuration/box", f"expected a rectangular box "
                              f"(xy = xz = yz = 0), found a triclinic one (xy = {xy}, "
                              f"xz = {xz}, yz = {yz}); gran reads rectangular 2-D boxes only")
        if not (lx > 0 and ly > 0 and np.isfinite(lx) and np.isfinite(ly)):
            raise self._error(frame, "configuration/box", f"expected positive box edges, "
                              f"found Lx = {lx}, Ly = {ly}")
        return box

    def _check_velocities(self):
        name = "particles/velocity"
        hint = ("HOOMD's GSD writer stores them with dynamic=['property', 'momentum'] "
                "(gran needs velocities)")
        if not self._file.chunk_exists(frame=0, name=name):
            raise self._error(0, name, f"expected velocities, found none; {hint}")
        if self.n_frames > 1 and not any(self._file.chunk_exists(frame=k, name=name)
                                         for k in range(1, self.n_frames)):
            raise self._error(1, name, "expected velocities in the frames after frame 0, found "
                              f"them only in frame 0 (so every frame would read frame 0's); "
                              f"{hint}")

    def _check_diameters(self):
        diameters = self._chunk(0, "particles/diameter", [1.0])
        if np.any(diameters != diameters.flat[0]):
            raise self._error(0, "particles/diameter", f"expected one diameter for every "
                              f"particle (gran's disks are alike), found {diameters.min()} to "
                              f"{diameters.max()}")
        self.diameter = float(diameters.flat[0])

    def _frame(self, k):
        box = self._boxes[k]
        position = self._chunk(k, "particles/position").astype(np.float64)
        velocity = self._chunk(k, "particles/velocity").astype(np.float64)
        # Without particles/image in the file the counters are unknown, not zero: the frames then
        # have none (the analyses that follow the centre of mass refuse a drifting gas).
        image = (self._chunk(k, "particles/image") if self.has_images
                 else np.zeros((self.n_particles, 3), np.int32))
        if np.any(position[:, 2] != 0):
            raise self._error(k, "particles/position", f"expected a 2-D system (every z = 0), "
                              f"found a 3-D one (Lz = {box[2]}, |z| up to "
                              f"{np.abs(position[:, 2]).max()})")
        # HOOMD's box is [-L/2, L/2): shift to gran's [0, L).
        columns = [wrapped(position[:, a] + 0.5 * box[a], box[a], image[:, a]) for a in range(2)]
        positions = np.column_stack([x for x, _ in columns])
        images = np.column_stack([n for _, n in columns])
        return Frame(int(self._steps[k]), float(self.times[k]), box[:2], positions,
                     velocity[:, :2], images if self.has_images else None)

    def __len__(self):
        return self.n_frames

    def __getitem__(self, k):
        if isinstance(k, slice):
            return [self._frame(j) for j in range(*k.indices(self.n_frames))]
        k = operator.index(k)
        j = k + self.n_frames if k < 0 else k
        if not 0 <= j < self.n_frames:
            raise IndexError(f"{self.path}: frame {k} out of range for {self.n_frames} frames")
        return self._frame(j)

    def __iter__(self):
        return (self._frame(k) for k in range(self.n_frames))

    @property
    def parameters(self):
        """{}: GSD files store no run parameters."""
        return {}

    def observable(self, name):
        raise FormatError(f"{self.path}: observable '{name}': GSD files hold no observables "
                          "(gran-sim's H5MD files do)")

    def collisions(self, start=0, stop=None):
        raise FormatError(f"{self.path}: GSD files hold no collision log (gran-sim's H5MD files "
                          "do, with --collision-log)")

    def __repr__(self):
        return f"<gran.GSDTrajectory '{self.path}' N={self.n_particles} frames={self.n_frames}>"
