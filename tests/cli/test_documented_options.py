"""Every option the documentation names exists for the command it is attributed to.

Read: the `--help` of every gran program in GRAN_BIN (gran-*), of each gran-analyze subcommand
and each gran-plot figure (found from the help texts, so a new command is covered without
editing this file), README.md and docs/*.md. A command's accepted options are the first
option of each line of its option table (what CLI11 and argparse print); programs without one
(the benchmarks) and third-party tools accept what their help text names.

A help text may name its own command's options anywhere, and a row of its subcommand table
those of that subcommand; any other option it names is attributed as in a page. In a page an
option belongs to the command named nearest on the same line (before it, else after it; in a
code block the line is the whole command line, continuations included), else to the last
command of the enclosing code block, else to the innermost heading that names one. In the
prose of a page a command is named in code (`gran-sim --resume`, or `snapshot` under a
gran-analyze heading); a bare word is a noun ("a gran-sim parameter"). A heading naming a
program without its subcommand (## gran-plot) gives its options to the subcommands named in
code in the section's latest paragraph (not a list item) that names any (one of them must
accept it), else to any subcommand. Placeholders: `gran-plot FIGURE` is some figure,
`gran-analyze <analysis>` every trajectory analysis (a subcommand with --ensemble). Options
after ` -- ` of a command that passes them on (gran-analyze repack) are the receiving tool's
(h5repack). An option no command claims must be accepted by some gran command. Short options
(-o) count only in code (a code block or a `span`) on a line that names a command; elsewhere a
dash and a letter is too often something else (a formula's -b). Third-party tools are checked
against their own help: h5repack -f and snakemake --cores must exist there."""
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
# Commands that pass the options after ` -- ` on to another tool.
PASS_ON = {("gran-analyze", "repack"): ("h5repack", None)}
ANY = "*"  # `gran-analyze COMMAND`, `gran-plot FIGURE`: some subcommand of the program
EVERY = "<>"  # `gran-analyze <analysis>`: every trajectory analysis (subcommands with --ensemble)
HELP = {"-h", "--help"}
LONG = re.compile(r"(?<![\w-])--[a-zA-Z][\w-]*")
SHORT = re.compile(r"(?<![\w-])-[a-zA-Z](?![\w-])")
# A line of an option table: CLI11's `  -o,--output TEXT`, argparse's `  -o OUT, --output OUT`.
TABLE_LINE = re.compile(
    r"^ {2}(?:(-[a-zA-Z])(?: (?:\{[^}]*\}|[^\s,]+))?(?:, ?|(?= |$)))?(--[a-zA-Z][\w-]*)?", re.M)
SEPARATOR = re.compile(r"(?<!\S)--(?!\S)")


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
        if sub == EVERY:
            analyses = [s for s in self.subcommands(name)
                        if "--ensemble" in self.accepted((name, s))]
            return bool(analyses) and all(option in self.accepted((name, s)) for s in analyses)
        if isinstance(sub, tuple):  # one of these subcommands
            return any(option in self.accepted((name, s)) for s in sub)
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
                          r")(?![\w-])(?:[ `]+(<[\w-]+>|[\w-]+))?")

    def mentions(self, text, spans=None, program=None):
        """(start, end, target) for every command named in text (end: of its name). With the
        code `spans` of prose only names in code count, and a span that starts with a
        subcommand of `program` names that subcommand."""
        prose = spans is not None
        found = []
        for m in self.mention_pattern.finditer(text):
            if prose and not any(m.start() in s for s in spans):
                continue
            name, word = m.group(1), m.group(2)
            subs = self.subcommands(name)
            if not subs:
                target = (name, None)
            elif word in subs:
                target = (name, word)
            elif word and word.startswith("<"):
                target = (name, EVERY)  # a placeholder: <analysis>
            elif word and word.isupper():
                target = (name, ANY)  # a placeholder: COMMAND, FIGURE
            else:
                target = (name, None)
            found.append((m.start(), m.end(1), target))
        if prose and program:
            for span in spans:
                word = re.match(r"`?([\w-]+)", text[span.start:span.stop])
                if word and word.group(1) in self.subcommands(program):
                    found.append((span.start, span.start + word.end(), (program, word.group(1))))
        return sorted(found, key=lambda f: f[0])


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


def code_spans(line, open_at_start):
    """The `code` spans of a line of prose (one may go on from the line before or to the next),
    and whether one is open at its end."""
    ticks = [k for k, c in enumerate(line) if c == "`"]
    if open_at_start:
        ticks.insert(0, -1)
    spans = [range(max(a, 0), b + 1) for a, b in zip(ticks[::2], ticks[1::2])]
    if len(ticks) % 2:
        spans.append(range(ticks[-1], len(line)))
    return spans, len(ticks) % 2 == 1


def check_page(commands, name, text, default=None):
    """Problems of one page (or help text, with `default` its command): 'name:line: OPTION'."""
    problems = []
    block_command = {}
    rows = subcommand_rows(commands, text, default) if default is not None else {}
    recent, last_line = [], None  # subcommands named in the section's latest paragraph naming any
    in_span = False
    for unit in units(text):
        # A command line of a code block is one line, continuations included.
        lines = [(unit.lines[0][0], " ".join(l.rstrip("\\") for _, l in unit.lines))] \
            if unit.code else unit.lines
        heading = heading_command(commands, unit.headings)
        prose = default is None and not unit.code
        if not unit.code and unit.lines[0][1].startswith("#"):
            recent = []
        new_paragraph = last_line is None or unit.lines[0][0] != last_line + 1
        last_line = None if unit.code else unit.lines[-1][0]
        for number, line in lines:
            own = rows.get(number, default)
            spans, in_span = code_spans(line, in_span and not new_paragraph)
            mentions = commands.mentions(line, spans if prose else None,
                                         heading[0] if prose and heading else None)
            named = [range(start, end) for start, end, _ in mentions]
            found = [m for m in LONG.finditer(line)]
            found += [m for m in SHORT.finditer(line)
                      if mentions and (unit.code or any(m.start() in s for s in spans))]
            if prose and heading and not re.match(r"[-*] | ", line):  # not a list of options
                subs = [t[1] for _, _, t in mentions
                        if t[0] == heading[0] and t[1] in commands.subcommands(t[0])]
                if subs:
                    recent = subs if new_paragraph else recent + subs
                    new_paragraph = False
            for m in found:
                if any(m.start() in n for n in named):
                    continue  # part of a command's name: python3 -m venv
                if own is not None and commands.accepts(own, m.group()):
                    continue  # a help text naming its own command's option
                start, target = nearest(mentions, m.start())
                if target in PASS_ON and SEPARATOR.search(line, start, m.start()):
                    target = PASS_ON[target]  # repack FILE -o OUT -- -f GZIP=9: h5repack's -f
                if target is None and unit.block is not None:
                    target = block_command.get(unit.block)
                if target is None and heading is not None:
                    target = section_command(commands, heading, recent, m.group())
                if target is None:
                    target = own
                problems += problem(commands, f"{name}:{number}: {m.group()}", target, m.group(),
                                    line)
            if unit.block is not None and mentions:
                block_command[unit.block] = mentions[-1][2]
    return problems


def subcommand_rows(commands, text, program):
    """{line number: (program, subcommand)} for the rows of a help text's subcommand table,
    continuation lines included."""
    rows, current, table = {}, None, False
    for number, line in enumerate(text.splitlines(), 1):
        if re.match(r"subcommands:", line, re.I):
            table = True
        elif table and line.startswith("  "):
            word = re.match(r"  ([\w-]+)\s", line)
            if word and word.group(1) in commands.subcommands(program[0]):
                current = (program[0], word.group(1))
            if current:
                rows[number] = current
        else:
            table, current = False, None
    return rows


def section_command(commands, heading, recent, option):
    """A heading's command; of a program with subcommands named alone, the subcommands named
    in the section's latest paragraph naming any, else any subcommand."""
    program, sub = heading
    if sub is not None or not commands.subcommands(program) or \
            commands.accepts(heading, option):
        return heading
    return (program, tuple(recent) if recent else ANY)


def nearest(mentions, column):
    """(start, target) of the command named nearest before `column`, else the first after it."""
    before = [(start, t) for start, _, t in mentions if start < column]
    after = [(start, t) for start, _, t in mentions if start > column]
    return before[-1] if before else after[0] if after else (None, None)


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
    name, sub = target
    shown = {None: name, ANY: f"{name} (any subcommand)", EVERY: f"{name} (every subcommand)"}.get(
        sub, f"{name} {'|'.join(sub) if isinstance(sub, tuple) else sub}")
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
    assert {"-o", "--output", "--diameter"} <= commands.accepted(("gran-convert", None))  # argparse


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


MADE_UP_ATTRIBUTED = """## gran-analyze movie

Its first frame matches `snapshot --frame 0 --made-up-frame 1` at the same `--width`.

    gran-analyze repack run.h5md -o small.h5md -- -f GZIP=9 -Q

`gran-analyze <analysis> ... -o OUT.csv`, and `gran-analyze <analysis> ... --blocks 5`.

## gran-plot

`gran-plot pressure` draws G against L.

- `--x KEY` plots against a gran-sim parameter; `--raw` and `--made-up-axis` do not exist.
"""


def test_a_made_up_option_is_caught_where_options_are_passed_on_or_shared(commands):
    problems = check_page(commands, "made-up.md", MADE_UP_ATTRIBUTED)
    caught = {p.split(": ")[1]: p for p in problems}
    # snapshot's --frame, h5repack's -f, -o of every analysis and pressure's --x exist; --blocks
    # is not an option of every analysis (vortex), --raw is corr's, not pressure's.
    assert set(caught) == {"--made-up-frame", "-Q", "--blocks", "--raw", "--made-up-axis"}, \
        "\n".join(problems)
    assert "`gran-analyze snapshot` does not accept" in caught["--made-up-frame"]
    assert "`h5repack` does not accept" in caught["-Q"]
    assert "`gran-plot pressure` does not accept" in caught["--raw"]


def test_a_subcommand_table_row_is_checked_against_its_subcommand(commands):
    text = ("Subcommands:\n"
            "  movie    Draw frames as snapshot does (the same --color and --width,\n"
            "           and --made-up-fps).\n"
            "  corr     Correlations binned by --dr, no --color.\n")
    problems = check_page(commands, "gran-analyze --help", text, default=("gran-analyze", None))
    assert [p.split(" (")[0] for p in problems] == [
        "gran-analyze --help:3: --made-up-fps: `gran-analyze movie` does not accept it",
        "gran-analyze --help:4: --color: `gran-analyze corr` does not accept it"], problems
