"""The workflow's driven check (workflow/scripts/driven_check.py) end to end, where linear
fluctuating hydrodynamics holds: a white-noise gas of constant e = 0.9 at T = 1 (N = 1762,
L = 52.6, 1000 sigma/v0), run by gran-sim and analysed by gran-analyze structure and currents.

The predicted B = Q / (2 nu T) must equal the measured one within 3 of the ratio's standard
errors (block errors of B, nu and Q; about 6 % here, and 3 errors is the usual bound for a
fixed-seed check of a statistical prediction), and the error must stay below 15 %, so that a
check that cannot tell a factor of 1.5 passes nowhere. Also: the check's refusals name the file."""
import csv
import os
import subprocess
import sys

import pytest

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPTS = os.path.join(SRC, "workflow", "scripts")
BIN = os.environ["GRAN_BIN"]


def run(*args):
    done = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    assert done.returncode == 0, f"{args}: exit {done.returncode}\n{done.stderr}"
    return done


def script(name, *args):
    return subprocess.run([sys.executable, os.path.join(SCRIPTS, name), *map(str, args)],
                          capture_output=True, text=True)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    d = tmp_path_factory.mktemp("driven")
    gas = d / "gas.h5md"
    run(os.path.join(BIN, "gran-sim"), "--particles", 1762, "--packing", 0.5, "--restitution",
        "constant", "--epsilon", 0.9, "--forcing", "white-noise", "--target-temperature", 1,
        "--initial-temperature", 1, "--equilibrate", 500, "--frames", 1000, "--frame-interval", 1,
        "--collision-log", "none", "--seed", 5, "--quiet", "-o", gas)
    run(os.path.join(BIN, "gran-analyze"), "structure", gas, "-q", "-o", d / "structure.h5")
    run(os.path.join(BIN, "gran-analyze"), "currents", gas, "--max-lag", 60, "-q", "-o",
        d / "currents.h5")
    fit = script("structure_fit.py", d / "structure.h5", "--k-max", 0.5, "-o", d / "fit.tsv")
    assert fit.returncode == 0, fit.stderr
    return d


def test_prediction_holds_for_a_nearly_elastic_gas(study):
    out = study / "check.tsv"
    done = script("driven_check.py", study / "structure.h5", study / "fit.tsv",
                  study / "currents.h5", "--k-max", 0.5, "-o", out)
    assert done.returncode == 0, done.stderr
    with open(out) as f:
        (row,) = list(csv.DictReader(f, delimiter="\t"))
    assert row["status"] == "ok", row
    ratio, error = float(row["B_ratio"]), float(row["B_ratio_error"])
    assert 0 < error < 0.15, row
    assert abs(ratio - 1) < 3 * error, row
    # The heating rate from the bath's bookkeeping: two kicks of dv per collision, dv^2 / 2 each.
    assert float(row["Q"]) > 0 and int(row["nu_shells"]) >= 3, row


def test_mismatched_inputs_are_refused_naming_the_file(study, tmp_path):
    done = script("driven_check.py", study / "currents.h5", study / "fit.tsv",
                  study / "currents.h5", "--k-max", 0.5, "-o", tmp_path / "x.tsv")
    assert done.returncode != 0 and "expected kind 'structure'" in done.stderr, done.stderr
    done = script("driven_check.py", study / "structure.h5", study / "fit.tsv",
                  study / "missing.h5", "--k-max", 0.5, "-o", tmp_path / "x.tsv")
    assert done.returncode != 0 and "missing.h5: no such file" in done.stderr, done.stderr
    assert not (tmp_path / "x.tsv").exists()
