"""Shared fixtures: a small gran-sim run (made once per session) and the gran-analyze results
on it. ctest sets GRAN_BIN (the built programs), GRAN_FORMATS_FIXTURES (the foreign-layout
files of tests/formats) and GRAN_TEST_TMP (a scratch directory)."""

import os
import shutil
import subprocess

import h5py
import numpy as np
import pytest


def _env(name):
    value = os.environ.get(name)
    if not value:
        pytest.fail(f"{name} is not set (run the Python tests through ctest)")
    return value


@pytest.fixture(scope="session")
def gran_bin():
    return _env("GRAN_BIN")


@pytest.fixture(scope="session")
def formats_fixtures():
    return _env("GRAN_FORMATS_FIXTURES")


@pytest.fixture(scope="session")
def scratch():
    path = os.path.join(_env("GRAN_TEST_TMP"), f"pytest-{os.getpid()}")
    os.makedirs(path)
    yield path
    shutil.rmtree(path, ignore_errors=True)


def run(*args):
    result = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    assert result.returncode == 0, f"{args}: exit {result.returncode}\n{result.stderr}"
    return result


def driven_run(gran_bin, path, particles, frames, seed):
    """Writes a white-noise driven gas at nu = 0.4 to `path`: frames 0.5 sigma/v0 apart, every
    collision logged. Returns path."""
    run(os.path.join(gran_bin, "gran-sim"), "--particles", particles, "--packing", 0.4,
        "--restitution", "paper", "--forcing", "white-noise", "--kick", 0.63,
        "--initial-temperature", 1.0, "--equilibrate", 20, "--frames", frames,
        "--frame-interval", 0.5, "--seed", seed, "--collision-log", "all", "--quiet", "-o", path)
    return path


@pytest.fixture(scope="session")
def sim_run(gran_bin, scratch):
    """A driven gas of N = 500 at nu = 0.4: 60 frames 0.5 sigma/v0 apart, every collision
    logged (about two seconds of gran-sim)."""
    return driven_run(gran_bin, os.path.join(scratch, "run.h5"), 500, 60, 5)


@pytest.fixture(scope="session")
def analyze(gran_bin, scratch):
    """analyze(subcommand, *args) runs gran-analyze with -o <scratch>/<name>.h5 and returns
    the open result file."""
    opened = []

    def call(name, *args):
        out = os.path.join(scratch, f"{name}.h5")
        run(os.path.join(gran_bin, "gran-analyze"), *args, "-o", out)
        f = h5py.File(out, "r")
        opened.append(f)
        return f

    yield call
    for f in opened:
        f.close()


def table_columns(group):
    return {name: np.asarray(group[name]) for name in group}


def shear_wave_frames(frames, n, box, amplitude, seed):
    """Uniform random positions with the transverse wave v = (A sin(2 pi y / L), 0)."""
    rng = np.random.default_rng(seed)
    for _ in range(frames):
        positions = rng.uniform(0.0, box, size=(n, 2))
        velocities = np.zeros((n, 2))
        velocities[:, 0] = amplitude * np.sin(2 * np.pi * positions[:, 1] / box)
        yield positions, velocities
