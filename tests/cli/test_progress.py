"""The progress line of gran-sim and of every gran-analyze command that reads frames or
collisions (--progress SECONDS, --quiet), and gran-sim --estimate.

Progress goes to stderr only: stdout and the files written are the same with and without it.
The estimate writes no file, and its file size is that of the real run within the tolerance
docs/simulator.md states."""
import math
import os
import re
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest

BIN = Path(os.environ["GRAN_BIN"])
USAGE = 2
SIM_LINE = re.compile(r"^gran-sim: frame \d+/\d+, t = \S+, \S+ collisions/s, ETA ", re.M)


def run(*args):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    root = Path(os.environ.get("GRAN_TEST_TMP", tmp_path_factory.mktemp("cli"))) / "progress"
    root.mkdir(parents=True, exist_ok=True)
    return root


SIM = ["--particles", 200, "--frames", 12, "--frame-interval", 0.5, "--equilibrate", 20,
       "--forcing", "white-noise", "--kick", 1, "--seed", 5, "--collision-log", "all"]


@pytest.fixture(scope="module")
def trajectory(work):
    path = work / "run.h5md"
    done = run(BIN / "gran-sim", *SIM, "--quiet", "--overwrite", "-o", path)
    assert done.returncode == 0, done.stderr
    return path


def same_datasets(a, b, skip=()):
    """Every dataset and attribute of HDF5 files a and b is equal, apart from the groups
    `skip` (e.g. the provenance, which holds the command line)."""
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        names = []
        fa.visit(names.append)
        other = []
        fb.visit(other.append)
        assert sorted(names) == sorted(other)
        for name in names:
            if any(name == s or name.startswith(s + "/") for s in skip):
                continue
            x, y = fa[name], fb[name]
            assert sorted(x.attrs) == sorted(y.attrs), name
            for key in x.attrs:
                assert np.array_equal(x.attrs[key], y.attrs[key]), f"{name} @{key}"
            if isinstance(x, h5py.Dataset):
                assert np.array_equal(x[()], y[()], equal_nan=x.dtype.kind == "f"), name


def test_sim_progress_changes_no_byte_of_the_run(work):
    shown = run(BIN / "gran-sim", *SIM, "--progress", 0, "--overwrite", "-o", work / "a.h5md")
    quiet = run(BIN / "gran-sim", *SIM, "--quiet", "--overwrite", "-o", work / "b.h5md")
    assert shown.returncode == quiet.returncode == 0, shown.stderr + quiet.stderr
    assert SIM_LINE.search(shown.stderr), shown.stderr
    assert "equilibrating: " in shown.stderr and "ETA" in shown.stderr
    assert quiet.stderr == "" and shown.stdout == quiet.stdout == ""
    # /parameters holds the command line, which differs.
    same_datasets(work / "a.h5md", work / "b.h5md", skip=("parameters",))


@pytest.mark.parametrize("value", ["-1", "nan", "inf", "soon"])
def test_bad_progress_is_refused(work, trajectory, value):
    done = run(BIN / "gran-sim", *SIM, "--progress", value, "-o", work / "never.h5md")
    assert done.returncode == USAGE
    assert f"--progress: expected a number of seconds >= 0" in done.stderr, done.stderr
    assert not (work / "never.h5md").exists()
    done = run(BIN / "gran-analyze", "corr", trajectory, "--progress", value, "-o",
               work / "never.h5")
    assert done.returncode == USAGE
    assert "--progress: expected a number of seconds >= 0" in done.stderr, done.stderr
    assert not (work / "never.h5").exists()


# Each command that reads frames or collisions, with what its line counts.
ANALYSES = {
    "corr": ([], "frame"),
    "structure": ([], "frame"),
    # a direct sum reports within each frame too: one frame of a large k disc can take minutes
    "structure --method direct": (["--method", "direct", "--kmax", 12], "particle"),
    "vortex": (["--extent", 4, "--bin", 1, "--lag", 0, 1], "frame"),
    "collisions": ([], "collision"),
    "pressure": (["--skip", 1, "--blocks", 3], "file"),
}


@pytest.mark.parametrize("command", sorted(ANALYSES))
def test_analysis_progress_changes_nothing_else(work, trajectory, command):
    options, unit = ANALYSES[command]
    out = work / f"{command.replace(' ', '')}.h5"
    command = command.split()[0]
    shown = run(BIN / "gran-analyze", command, trajectory, *options, "--progress", 0, "-o", out)
    assert shown.returncode == 0, shown.stderr
    line = re.compile(rf"\b{unit} \d+ of \d+, \S+ {unit}s/s, ETA ")
    assert line.search(shown.stderr), shown.stderr
    first = out.with_name(out.stem + "-shown.h5")
    out.rename(first)
    quiet = run(BIN / "gran-analyze", command, trajectory, *options, "--quiet", "-o", out)
    assert quiet.returncode == 0, quiet.stderr
    assert not line.search(quiet.stderr) and "ETA" not in quiet.stderr, quiet.stderr
    assert shown.stdout == quiet.stdout
    same_datasets(first, out, skip=("gran_result/provenance",))


def test_validate_progress(trajectory):
    shown = run(BIN / "gran-analyze", "validate", trajectory, "--progress", 0)
    assert shown.returncode == 0, shown.stderr
    assert re.search(r": frame \d+ of 12, \S+ frames/s, ETA ", shown.stderr), shown.stderr
    assert re.search(r": collision \d+ of \d+, \S+ collisions/s, ETA ", shown.stderr)
    quiet = run(BIN / "gran-analyze", "validate", trajectory, "--quiet")
    assert quiet.stderr == "" and quiet.stdout == shown.stdout


def estimated_bytes(text, setting):
    """The file size `gran-sim --estimate` gives for --collision-log `setting`, in bytes."""
    found = re.search(rf"file with --collision-log {setting}(?: = \d+)?: about (\S+) (\w?B)", text)
    assert found, text
    scale = {"B": 1, "kB": 1e3, "MB": 1e6, "GB": 1e9}[found.group(2)]
    return float(found.group(1)) * scale


@pytest.mark.parametrize("log", ["none", "all"])
def test_estimate_writes_nothing_and_sizes_the_file(work, log):
    # Big enough that the frames and the log, not HDF5's own metadata, make most of the file.
    options = ["--particles", 1762, "--frames", 30, "--frame-interval", 0.5, "--equilibrate", 20,
               "--forcing", "white-noise", "--kick", 1, "--seed", 9, "--collision-log", log]
    out = work / f"estimated-{log}.h5md"
    out.unlink(missing_ok=True)
    estimate = run(BIN / "gran-sim", *options, "--estimate", "-o", out)
    assert estimate.returncode == 0, estimate.stderr
    assert sorted(p.name for p in work.glob(f"estimated-{log}*")) == []
    assert f"file with --collision-log {log}" in estimate.stdout and "(this run)" in estimate.stdout
    done = run(BIN / "gran-sim", *options, "--quiet", "-o", out)
    assert done.returncode == 0, done.stderr
    # docs/simulator.md states 4 % (frames sized from one compressed sample frame, HDF5's own
    # metadata from a layout measured on HDF5 1.10); 5 % leaves room for other HDF5 and zlib
    # versions' metadata and deflate output, which this check must not mistake for a bug.
    assert estimated_bytes(estimate.stdout, log) == pytest.approx(out.stat().st_size, rel=0.05)
    # The trial covered this short run: its collisions are the run's, to the 3 digits shown.
    assert "the whole run" in estimate.stdout
    collisions = float(re.search(r"about (\S+) since frame 0", estimate.stdout).group(1))
    real = float(re.search(r"(\d+) collisions since frame 0", run(
        BIN / "gran-sim", *options, "--overwrite", "-o", out).stderr).group(1))
    assert collisions == pytest.approx(real, rel=5e-3)


def test_estimate_refuses_what_the_run_refuses(work):
    done = run(BIN / "gran-sim", "--particles", 200, "--packing", 0.95, "--estimate")
    assert done.returncode == USAGE and "--packing" in done.stderr
    done = run(BIN / "gran-sim", "--resume", work / "a.h5md", "--estimate")
    assert done.returncode == USAGE and "--estimate" in done.stderr


def test_a_vast_interval_means_no_line(work, trajectory):
    # 1e10 s used to overflow the clock's count and print a line at every update.
    shown = run(BIN / "gran-analyze", "corr", trajectory, "--progress", "1e10", "-o",
                work / "vast.h5")
    assert shown.returncode == 0, shown.stderr
    assert "ETA" not in shown.stderr, shown.stderr


def test_closed_stderr_does_not_become_the_lock_file(work):
    out = work / "closed-stderr.h5md"
    sim = subprocess.Popen(["bash", "-c", f'exec 2>&-; exec "{BIN / "gran-sim"}" --particles 400 '
                            f'--frames 100000 --seed 2 --progress 0 --overwrite -o "{out}"'])
    lock = Path(f"{out}.lock")
    try:
        for _ in range(500):
            if out.exists():
                break
            subprocess.run(["sleep", "0.02"])
        subprocess.run(["sleep", "0.3"])
        assert re.fullmatch(r"\d+ \S+\n?", lock.read_text()), lock.read_text()
    finally:
        sim.terminate()
        sim.wait(timeout=60)
