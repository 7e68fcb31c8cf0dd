"""workflow/profiles/slurm/status.py against what scontrol and squeue print, with fake clients
on PATH: the states Snakemake must hear as success, running and failed."""
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

STATUS = Path(__file__).resolve().parents[2] / "workflow" / "profiles" / "slurm" / "status.py"


def status(tmp_path, scontrol, squeue=""):
    for name, text in (("scontrol", scontrol), ("squeue", squeue)):
        fake = tmp_path / name
        fake.write_text(f"#!/bin/sh\nprintf '%s\\n' '{text}'\n")
        fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    env = dict(os.environ, PATH=f"{tmp_path}:{os.environ['PATH']}")
    done = subprocess.run([sys.executable, str(STATUS), "42"], capture_output=True, text=True,
                          env=env, timeout=60)
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


@pytest.mark.parametrize("fields, said", [
    ("JobState=COMPLETED ExitCode=0:0", "success"),
    # the script ended by itself after its limit, before SLURM's check stopped it (seen on the
    # suite's one-node cluster: a 75 s job with --time=1)
    ("JobState=TIMEOUT ExitCode=0:0", "success"),
    ("JobState=TIMEOUT ExitCode=0:15", "failed"),     # stopped by SLURM at its limit
    ("JobState=TIMEOUT ExitCode=143:0", "failed"),    # gran-sim closed its file on SIGTERM
    ("JobState=RUNNING ExitCode=0:0", "running"),
    ("JobState=COMPLETING ExitCode=0:0", "running"),
    ("JobState=FAILED ExitCode=1:0", "failed"),
])
def test_scontrol_states(tmp_path, fields, said):
    assert status(tmp_path, f"JobId=42 JobName=gran-simulate {fields} RunTime=00:01:15") == said


def test_a_job_only_squeue_knows(tmp_path):
    assert status(tmp_path, "", "RUNNING") == "running"
