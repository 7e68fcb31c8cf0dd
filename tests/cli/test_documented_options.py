"""Every option the documentation names exists for the command it is attributed to.

Read: the `--help` of every gran program in GRAN_BIN (gran-*), of each gran-analyze subcommand
and each gran-plot figure (found from the help texts, so a new command is covered without
editing this file), README.md and docs/*.md. A command's accepted options are the first
option of each line of its option table (what CLI11 and argparse print); programs without one
(the benchmarks) and third-party tools accept what their help text names.

A help text may name its own command's options anywhere; any other option it names is
attributed as in a page. In a page an option belongs to the command named nearest on the
same line (before it, else after it; in a code block the line is the whole command line,
continuations included), else to the last command of the enclosing code block, else to the
innermost heading that names one. An option no command claims must be accepted by some gran
command. Short options (-o) count only in code (a code block or a `span`) on a line that
names a command; elsewhere a dash and a letter is too often something else (a formula's -b).
Third-party tools are checked against their own help: h5repack -f and snakemake --cores
must exist there."""
import functools
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

BIN = Path(os.environ["GRAN_BIN"])
SOURCE = Path(os.environ["GRAN_SOURCE"])
PAGES = ["README.md"] + sorted(str(p.relative_to(SOURCE)) for p in (SOURCE / "docs").glob("*.md"))

# Third-party tools the pages name, and the commands whose output is their help text.
TOOLS = {
    "snakemake": [["snakemake", "--help"]],
    "h5repack": [["h5repack", "--help"]],
    "h5dump": [["h5dump", "--help"]],
    "cmake": [["cmake", "--help"], ["cmake", "--build"], ["cmake", "--install"]],
    "ctest": [["ctest", "--help"]],
    "pip": [[sys.executable, "-m", "pip", "install", "--help"]],
    "python3 -m venv": [[sys.executable, "-m", "venv", "--help"]],
    "python3 -m pytest": [[sys.executable, "-m", "pytest", "--help"]],
    "python3": [[sys.executable, "--help"]],
    "apt-get": [["apt-get", "--help"]],
}
ANY = "*"  # `gran-analyze COMMAND`, `gran-plot FIGURE`: some subcommand of the program
LONG = re.compile(r"(?<![\w-])--[a-zA-Z][\w-]*")
SHORT = re.compile(r"(?<![\w-])-[a-zA-Z](?![\w-])")
TABLE_LINE = re.compile(r"^ {2}(?:(-[a-zA-Z])(?: [A-Z_]+)?, ?)?(--[a-zA-Z][\w-]*)?", re.M)


def output(command):
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    except FileNotFoundError:
        pytest.fail(f"{command[0]}: not installed, so its documented options cannot be checked "
                    "(.ci/install-deps installs it)")
    return done.stdout + done.stderr


class Commands:
    """gran's programs (executables in bin) and the third-party tools, with their help."""

    def __init__(self, bin_dir, tools):
        self.bin = Path(bin_dir)
        self.tools = tools
        self.programs = sorted(p.name for p in self.bin.iterdir()
                               if p.is_file() and os.access(p, os.X_OK))
        self._help = {}

    def help(self, target):
        if target not in self._help:
            name, sub = target
            if name in self.tools:
                text = "\n".join(output(c) for c in self.tools[name])
            else:
                text = output([str(self.bin / name)] + ([sub] if sub else []) + ["--help"])
            self._help[target] = text
        return self._help[target]

    def subcommands(self, program):
        """CLI11's `Subcommands:` table, or gran-plot's `Figures:` line."""
        if program in self.tools:
            return []
        text = self.help((program, None))
        table = re.search(r"^subcommands:\n((?:  .*\n?)*)", text, re.M | re.I)
        if table:
            return re.findall(r"^  (\w[\w-]*)\s", table.group(1), re.M)
        figures = re.search(r"^Figures: (.*)$", text, re.M)
        return [f.strip() for f in figures.group(1).split(",")] if figures else []

    def accepted(self, target):
        text = self.help(target)
        if target[0] in self.tools:
            return set(LONG.findall(text)) | set(SHORT.findall(text))
        table = {o for m in TABLE_LINE.finditer(text) for o in m.groups() if o}
        return table or set(LONG.findall(text)) | set(SHORT.findall(text))

    def accepts(self, target, option):
        name, sub = target
        if sub == ANY:
            return any(option in self.accepted((name, s)) for s in self.subcommands(name))
        return option in self.accepted(target)

    def gran_targets(self):
        for program in self.programs:
            if program.startswith("gran-"):
                yield program, None
                for sub in self.subcommands(program):
                    yield program, sub

    @functools.cached_property
    def mention_pattern(self):
        """A command's name, and the word after it (a subcommand, or a placeholder)."""
        names = sorted(list(self.tools) + self.programs, key=len, reverse=True)
        return re.compile(r"(?<![\w.-])(" + "|".join(map(re.escape, names)) +
                          r")(?![\w-])(?:[ `]+([\w-]+))?")

    def mentions(self, text):
        """(start, end, target) for every command named in text (end: of its name)."""
        found = []
        for m in self.mention_pattern.finditer(text):
            name, word = m.group(1), m.group(2)
            subs = self.subcommands(name)
            if not subs:
                target = (name, None)
            elif word in subs:
                target = (name, word)
            elif word and word.isupper():
                target = (name, ANY)  # a placeholder: COMMAND, FIGURE
            else:
                target = (name, None)
            found.append((m.start(), m.end(1), target))
        return found


class Unit:
    """A heading, a command line of a code block (continuations included), or a line of prose."""

    def __init__(self, lines, code, block, headings):
        self.lines = lines  # [(line number, text)]
        self.code = code
        self.block = block  # id of the code block, or None
        self.headings = headings  # enclosing headings, outermost first


SHELL_FENCES = ("", "sh", "bash", "console", "shell")


def units(text):
    """The page cut into Units; ```python and other non-shell fences are left out."""
    lines = text.splitlines()
    found, headings = [], []
    fence, block, indented, after_blank = None, 0, False, True
    k = 0

    def command_line():
        nonlocal k
        taken = [(k + 1, lines[k])]
        k += 1
        while taken[-1][1].endswith("\\") and k < len(lines):
            taken.append((k + 1, lines[k]))
            k += 1
        found.append(Unit(taken, True, block, list(headings)))

    while k < len(lines):
        line = lines[k]
        if fence is not None:
            if line.startswith("```"):
                fence = None
            elif fence in SHELL_FENCES:
                command_line()
                continue
            k += 1
            continue
        if line.startswith("```"):
            fence, block = line[3:].strip(), block + 1
        elif line.startswith("    ") and (indented or after_blank):
            block += 0 if indented else 1
            indented, after_blank = True, False
            command_line()
            continue
        elif line.strip():
            indented = False
            if line.startswith("#"):
                level = len(line) - len(line.lstrip("#"))
                headings[:] = [h for h in headings if h[0] < level]
                found.append(Unit([(k + 1, line)], False, None, list(headings)))
                headings.append((level, line))
            else:
                found.append(Unit([(k + 1, line)], False, None, list(headings)))
        after_blank = not line.strip()
        k += 1
    return found


def check_page(commands, name, text, default=None):
    """Problems of one page (or help text, with `default` its command): 'name:line: OPTION'."""
    problems = []
    block_command = {}
    for unit in units(text):
        # A command line of a code block is one line, continuations included.
        lines = [(unit.lines[0][0], " ".join(l.rstrip("\\") for _, l in unit.lines))] \
            if unit.code else unit.lines
        for number, line in lines:
            mentions = commands.mentions(line)
            named = [range(start, end) for start, end, _ in mentions]
            spans = [range(m.start(), m.end()) for m in re.finditer(r"`[^`]*`", line)]
            found = [m for m in LONG.finditer(line)]
            found += [m for m in SHORT.finditer(line)
                      if mentions and (unit.code or any(m.start() in s for s in spans))]
            for m in found:
                if any(m.start() in n for n in named):
                    continue  # part of a command's name: python3 -m venv
                if default is not None and commands.accepts(default, m.group()):
                    continue  # a help text naming its own command's option
                target = nearest(mentions, m.start())
                if target is None and unit.block is not None:
                    target = block_command.get(unit.block)
                if target is None:
                    target = heading_command(commands, unit.headings)
                if target is None:
                    target = default
                problems += problem(commands, f"{name}:{number}: {m.group()}", target, m.group(),
                                    line)
            if unit.block is not None and mentions:
                block_command[unit.block] = mentions[-1][2]
    return problems


def nearest(mentions, column):
    """The command named nearest before `column`, else the first after it."""
    before = [t for start, _, t in mentions if start < column]
    after = [t for start, _, t in mentions if start > column]
    return before[-1] if before else after[0] if after else None


def heading_command(commands, headings):
    for _, heading in reversed(headings):
        mentions = commands.mentions(heading)
        if mentions:
            return mentions[-1][2]
    return None


def problem(commands, where, target, option, line):
    if target is None:
        if any(commands.accepts(t, option) for t in commands.gran_targets()):
            return []
        return [f"{where}: no gran command accepts it ({line.strip()})"]
    if commands.accepts(target, option):
        return []
    shown = " ".join(t for t in target if t)
    return [f"{where}: `{shown}` does not accept it ({line.strip()})"]


@pytest.fixture(scope="module")
def commands():
    return Commands(BIN, TOOLS)


def test_the_commands_are_found(commands):
    assert {"gran-sim", "gran-analyze", "gran-plot"} <= set(commands.programs)
    assert {"corr", "pressure", "vortex"} <= set(commands.subcommands("gran-analyze"))
    assert {"corr", "vortex"} <= set(commands.subcommands("gran-plot"))
    assert {"--frames", "--skip", "--blocks", "-o", "--output"} <= \
        commands.accepted(("gran-analyze", "pressure"))
    assert "--blocks" not in commands.accepted(("gran-analyze", "vortex"))
    assert {"--raw", "-o"} <= commands.accepted(("gran-plot", "corr"))
    assert {"-f", "-l", "-L"} <= commands.accepted(("h5repack", None))


def test_every_option_a_help_text_names_exists(commands):
    problems = []
    for target in commands.gran_targets():
        name = " ".join(t for t in target if t) + " --help"
        problems += check_page(commands, name, commands.help(target), default=target)
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("page", PAGES)
def test_every_option_a_page_names_exists(commands, page):
    problems = check_page(commands, page, (SOURCE / page).read_text())
    assert not problems, "\n".join(problems)


MADE_UP = """## gran-analyze corr

Bins of `--dr` out to `--rmax`; `--made-up-bins` does nothing.

    gran-analyze vortex run.h5md --lag 0 --blocks 4 -o vortex.h5
    snakemake -s workflow/Snakefile --cores 2 --made-up-cores 2
    h5repack -f GZIP=9 -Q in.h5 out.h5

`gran-plot corr --raw` and `gran-sim --particles 10 --no-such-option`.
"""


def test_a_made_up_option_is_caught(commands):
    problems = check_page(commands, "made-up.md", MADE_UP)
    caught = {p.split(": ")[1] for p in problems}
    # vortex has no --blocks (the slip its --help once had); the rest are invented.
    assert caught == {"--made-up-bins", "--blocks", "--made-up-cores", "-Q", "--no-such-option"}, \
        "\n".join(problems)
    assert "`gran-analyze corr` does not accept it" in " ".join(problems), problems
    assert "`h5repack` does not accept it" in " ".join(problems), problems
