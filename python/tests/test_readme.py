"""The worked example of the README's Python section runs as written on a gran-sim run."""

import os
import re


def test_worked_example_runs(sim_run, capsys):
    readme = os.path.join(os.path.dirname(__file__), "..", "..", "README.md")
    with open(readme) as text:
        example = re.findall(r"```python\n(.*?)```", text.read(), re.S)[0]
    exec(compile(example.replace('"run.h5md"', repr(sim_run)), "README.md", "exec"), {})
    printed = capsys.readouterr().out
    # Hard disks of diameter 1 never overlap: the first bin holding pairs is [1, 1.5).
    assert "<v1par v2par>/T at r = 1.25 sigma: " in printed, printed
    assert re.search(r"G = \d\.\d{4} \+- \d\.\d{4}", printed), printed
