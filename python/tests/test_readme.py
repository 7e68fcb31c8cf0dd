"""The documentation's examples run as written: the README's quick start, pasted into a fresh
shell at the top of a clone after a build, and the worked example of docs/python.md on a
gran-sim run."""

import os
import re
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")


def code_blocks(page, language):
    with open(os.path.join(ROOT, page)) as text:
        return re.findall(rf"```{language}\n(.*?)```", text.read(), re.S)


def test_quick_start_runs_in_a_fresh_shell(gran_bin, scratch):
    # A stand-in for the clone: build/release is this build, as after .ci/demo; python3 is
    # the interpreter running the tests (Debian's, which sees numpy).
    clone = os.path.join(scratch, "clone")
    os.makedirs(os.path.join(clone, "build"))
    os.symlink(os.path.dirname(os.path.abspath(gran_bin)), os.path.join(clone, "build", "release"))
    tools = os.path.join(scratch, "tools")
    os.makedirs(tools)
    os.symlink(sys.executable, os.path.join(tools, "python3"))
    script = code_blocks("README.md", "sh")[0]
    env = {"PATH": f"{tools}:/usr/bin:/bin", "HOME": scratch}  # nothing of gran on PATH yet
    done = subprocess.run(["bash", "-e", "-c", script], cwd=clone, env=env, capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    made = os.path.join(clone, "quickstart")
    for name in ("run.h5md", "corr.h5", "coll.h5", "pressure.csv", "vortex.h5", "snapshot.png",
                 "fig1.png"):
        assert os.path.getsize(os.path.join(made, name)) > 0, name
    # The last line prints N, the frame count and the box: the paper's smallest box.
    assert re.search(r"^1762 100 \[52\.6\d* 52\.6\d*\]$", done.stdout, re.M), done.stdout


def test_python_worked_example_runs(sim_run, capsys):
    example = code_blocks("docs/python.md", "python")[0]
    exec(compile(example.replace('"run.h5md"', repr(sim_run)), "docs/python.md", "exec"), {})
    printed = capsys.readouterr().out
    # Hard disks of diameter 1 never overlap: the first bin holding pairs is [1, 1.5).
    assert "<v1par v2par>/T at r = 1.25 sigma: " in printed, printed
    assert re.search(r"G = \d\.\d{4} \+- \d\.\d{4}", printed), printed
