"""Accelerated runs stored before --redraw-probability existed (no forcing/redraw_probability,
no redraw-probability in the stored configuration) were run with P = 1: --ensemble puts such a
file and a new P = 1 run in one state and a P = 0.5 run in another, and --resume continues
the old file bit for bit."""
import os
import subprocess
from pathlib import Path

import h5py
import pytest

BIN = Path(os.environ["GRAN_BIN"])
SIM = ["--particles", 100, "--packing", 0.5, "--forcing", "accelerated", "--acceleration", 1,
       "--frame-interval", 0.5, "--equilibrate", 10, "--quiet", "--overwrite"]


def run(*args):
    done = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return done


def make_old(path):
    """`path` as gran-sim wrote accelerated runs before the option: without the key and the
    config line."""
    with h5py.File(path, "r+") as f:
        del f["parameters/forcing/redraw_probability"]
        config = f["parameters/config"][()].decode()
        lines = [line for line in config.splitlines(True) if not line.startswith("redraw")]
        assert len(lines) == len(config.splitlines(True)) - 1, config
        del f["parameters/config"]
        f["parameters/config"] = "".join(lines)


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    root = Path(os.environ.get("GRAN_TEST_TMP", tmp_path_factory.mktemp("cli"))) / "redraw"
    root.mkdir(parents=True, exist_ok=True)
    return root


def test_an_old_file_and_a_new_probability_one_run_are_one_state(work):
    files = {"old": (3, 1), "new": (4, 1), "half": (5, 0.5)}
    for name, (seed, p) in files.items():
        run(BIN / "gran-sim", *SIM, "--frames", 3, "--seed", seed, "--redraw-probability", p,
            "-o", work / f"{name}.h5md")
    make_old(work / "old.h5md")
    out = work / "ensemble.h5"
    run(BIN / "gran-analyze", "corr", *(work / f"{n}.h5md" for n in files), "--ensemble",
        "--blocks", 1, "-o", out)
    with h5py.File(out, "r") as f:
        assert sorted(k for k in f if k.startswith("run")) == ["run0", "run1"], list(f)
        assert f["run0/correlation"].attrs["seeds"] == 2
        assert f["run1/correlation"].attrs["seeds"] == 1


def test_an_old_file_resumes_bit_for_bit(work):
    run(BIN / "gran-sim", *SIM, "--frames", 4, "--seed", 8, "-o", work / "whole.h5md")
    run(BIN / "gran-sim", *SIM, "--frames", 2, "--seed", 8, "-o", work / "cut.h5md")
    make_old(work / "cut.h5md")
    run(BIN / "gran-sim", "--resume", work / "cut.h5md", "--frames", 4, "--quiet")
    for dataset in ("/particles/disks/position/value", "/checkpoint/state"):
        diff = subprocess.run(["h5diff", str(work / "whole.h5md"), str(work / "cut.h5md"), dataset],
                              capture_output=True, text=True, timeout=60)
        assert diff.returncode == 0, dataset + ": " + diff.stdout + diff.stderr
