"""What gran-sim, gran-analyze and gran-plot say about a typo, a missing file or a bad key.

Every subcommand is found from `gran-analyze --help`, so a new one is covered without editing
this file."""
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

BIN = Path(os.environ["GRAN_BIN"])
PLOT = os.environ["GRAN_PLOT"]
USAGE, BAD_DATA = 2, 3


def run(*args, cwd=None):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, cwd=cwd,
                          timeout=120)


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    root = Path(os.environ.get("GRAN_TEST_TMP", tmp_path_factory.mktemp("cli")))
    root.mkdir(parents=True, exist_ok=True)
    traj = root / "run.h5md"
    done = run(BIN / "gran-sim", "--particles", 64, "--frames", 4, "--frame-interval", 0.5,
               "--seed", 3, "--quiet", "--overwrite", "-o", traj)
    assert done.returncode == 0, done.stderr
    return root, traj


def subcommands():
    text = run(BIN / "gran-analyze", "--help").stdout
    names = re.findall(r"^\s{2}(\w+)\s", text.split("SUBCOMMANDS:")[-1], re.M)
    assert {"corr", "info", "validate", "vortex"} <= set(names), text
    return names


@pytest.mark.parametrize("typed, meant", [("--rmx", "--rmax"), ("-O", "-o"), ("--Frames", "--frames")])
def test_analyze_names_the_misspelt_option(work, typed, meant):
    root, traj = work
    done = run(BIN / "gran-analyze", "corr", traj, typed, "10", "-o", root / "c.h5")
    assert done.returncode == USAGE
    assert f"unknown option {typed} of corr; did you mean {meant}?" in done.stderr, done.stderr
    assert "does not exist" not in done.stderr


def test_sim_names_the_misspelt_option(work):
    root, _ = work
    done = run(BIN / "gran-sim", "--particles", 64, "--frams", 10, "-o", root / "x.h5md")
    assert done.returncode == USAGE
    assert "unknown option --frams; did you mean --frames?" in done.stderr, done.stderr
    assert not (root / "x.h5md").exists()


def test_value_that_looks_like_an_option_is_not_refused(work):
    root, traj = work
    done = run(BIN / "gran-analyze", "corr", traj, "--frames", "-3:", "--rmax", 3, "-o",
               root / "c.h5")
    assert done.returncode == 0, done.stderr


def test_missing_file_is_one_exit_code_everywhere(work):
    root, _ = work
    missing = root / "no-such-run.h5md"
    for name in subcommands():
        done = run(BIN / "gran-analyze", name, missing, "-o", root / f"{name}.h5")
        if name in ("info", "validate"):  # no -o
            done = run(BIN / "gran-analyze", name, missing)
        assert done.returncode == USAGE, (name, done.stderr)
        assert f"{missing}: no such file" in done.stderr, (name, done.stderr)
    done = run(BIN / "gran-sim", "--resume", missing)
    assert done.returncode == USAGE and f"{missing}: no such file" in done.stderr, done.stderr
    done = run(sys.executable, PLOT, "corr", missing, "-o", root / "f.png")
    assert done.returncode == USAGE and f"{missing}: no such file" in done.stderr, done.stderr


def test_existing_but_unreadable_file_is_bad_data(work):
    root, _ = work
    junk = root / "junk.h5md"
    junk.write_text("not HDF5\n")
    done = run(BIN / "gran-analyze", "info", junk)
    assert done.returncode == BAD_DATA, done.stderr


def test_plot_names_the_misspelt_option(work):
    root, _ = work
    done = run(sys.executable, PLOT, "corr", root / "c.h5", "--rw", "-o", root / "f.png")
    assert done.returncode == USAGE
    assert "unknown option --rw; did you mean --raw?" in done.stderr, done.stderr


def test_every_program_prints_one_version():
    # The build tree's gran-plot (bin/gran-plot, beside bin/gran-sim) reads the version of the
    # gran package built beside it, python/; no PYTHONPATH needed.
    versions = {name: run(BIN / name, "--version") for name in ("gran-sim", "gran-analyze",
                                                                 "gran-plot")}
    for name, done in versions.items():
        assert done.returncode == 0, f"{name}: {done.stderr}"
    texts = {done.stdout.strip() for done in versions.values()}
    assert len(texts) == 1 and re.fullmatch(r"\d+\.\d+\.\d+ \(\S+\)", texts.pop()), versions


def write_config(root, text):
    path = root / "run.toml"
    path.write_text(text)
    return path


def test_config_unknown_key_is_named_with_the_nearest_option(work):
    root, _ = work
    config = write_config(root, "particles = 64\npakcing = 0.3\nframes = 2\n")
    done = run(BIN / "gran-sim", "--config", config, "--overwrite", "-o", root / "k.h5md")
    assert done.returncode == USAGE
    assert f"--config {config}: unknown key 'pakcing'; did you mean packing?" in done.stderr
    assert not (root / "k.h5md").exists()


def test_config_section_is_refused(work):
    root, _ = work
    config = write_config(root, "[run]\nparticles = 64\n")
    done = run(BIN / "gran-sim", "--config", config, "--overwrite", "-o", root / "k.h5md")
    assert done.returncode == USAGE and "no sections" in done.stderr, done.stderr


def test_config_underscore_spelling_is_the_dashed_option(work):
    """target_temperature = T (TOML's usual spelling) sets --target-temperature: the run is the
    same file, bit for bit in its frames, as the one given the option on the command line."""
    root, _ = work
    common = ["--particles", 64, "--frames", 2, "--frame-interval", 0.5, "--seed", 5,
              "--forcing", "white-noise", "--quiet", "--overwrite"]
    config = write_config(root, "target_temperature = 2.0\ninitial_temperature = 2.0\n")
    by_key = run(BIN / "gran-sim", *common, "--config", config, "-o", root / "key.h5md")
    assert by_key.returncode == 0, by_key.stderr
    by_option = run(BIN / "gran-sim", *common, "--target-temperature", 2.0,
                    "--initial-temperature", 2.0, "-o", root / "opt.h5md")
    assert by_option.returncode == 0, by_option.stderr
    diff = run("h5diff", root / "key.h5md", root / "opt.h5md", "/particles/disks/position/value")
    assert diff.returncode == 0, diff.stdout + diff.stderr


def limited_memory():
    """A 4 GB address space for the child, as `ulimit -v 4000000` (a cluster job's limit)."""
    import resource
    resource.setrlimit(resource.RLIMIT_AS, (4_000_000 * 1024, 4_000_000 * 1024))


@pytest.mark.parametrize("args, option", [
    (["corr", "--dr", "1e-4", "--method", "fft"], "--dr"),
    (["structure", "--kmax", "1e3"], "--kmax"),
    (["vortex", "--extent", "5", "--bin", "0.0025"], "--extent / --bin"),
])
def test_work_too_big_for_memory_is_refused_before_it_starts(work, args, option):
    root, _ = work
    traj = root / "n400.h5md"  # L = 25 sigma: room for the vortex grid's extent
    (root / "big.h5").unlink(missing_ok=True)
    if not traj.exists():
        made = run(BIN / "gran-sim", "--particles", 400, "--frames", 3, "--frame-interval", 0.5,
                   "--seed", 3, "--quiet", "--overwrite", "-o", traj)
        assert made.returncode == 0, made.stderr
    done = subprocess.run([str(BIN / "gran-analyze"), args[0], str(traj), *args[1:], "-o",
                           str(root / "big.h5")], capture_output=True, text=True, timeout=120,
                          preexec_fn=limited_memory)
    assert done.returncode == USAGE, done.stderr
    assert f"{option}" in done.stderr and "this process may allocate (ulimit -v)" in done.stderr, \
        done.stderr
    assert "bad_alloc" not in done.stderr
    assert not (root / "big.h5").exists()


def test_more_blocks_than_frames_is_said(work):
    root, traj = work
    done = run(BIN / "gran-analyze", "corr", traj, "--blocks", 1000000000, "-o", root / "b.h5")
    assert done.returncode == 0, done.stderr
    assert "--blocks 1000000000 is more than the frames hold; 4 block(s)" in done.stdout, done.stdout


@pytest.mark.parametrize("given, model", [
    (["--epsilon", "0.5"], "elastic"), (["--beta", "0.5"], "constant"), (["--v0", "2"], "elastic"),
    (["--kick", "1"], None), (["--bath-temperature", "2"], None),
    (["--redraw-probability", "0.5"], None),
    (["--redraw-probability", "0.5", "--forcing", "boltzmann", "--bath-temperature", "1"], None),
])
def test_a_setting_the_run_does_not_use_is_refused(work, given, model):
    """An option that the chosen restitution model or bath ignores is refused, naming it."""
    root, _ = work
    args = ["--particles", 64, "--frames", 2, "--quiet", "--overwrite", "-o", root / "u.h5md"]
    if model:
        args += ["--restitution", model]
    done = run(BIN / "gran-sim", *args, *given)
    assert done.returncode == USAGE, done.stderr
    assert f"{given[0]}: not used by" in done.stderr, done.stderr



ACCELERATED = ["--particles", 64, "--frames", 2, "--frame-interval", 0.5, "--seed", 5,
               "--forcing", "accelerated", "--acceleration", 1, "--quiet", "--overwrite"]


@pytest.mark.parametrize("value", ["0", "-0.5", "1.5", "nan", "inf"])
def test_redraw_probability_outside_zero_to_one_is_refused(work, value):
    """0 < P <= 1 or exit 2 naming --redraw-probability, on the command line and in --config."""
    root, _ = work
    out = root / "p.h5md"
    out.unlink(missing_ok=True)
    done = run(BIN / "gran-sim", *ACCELERATED, "--redraw-probability", value, "-o", out)
    assert done.returncode == USAGE and "--redraw-probability" in done.stderr, done.stderr
    config = write_config(root, f"redraw_probability = {value}\n")
    done = run(BIN / "gran-sim", *ACCELERATED, "--config", config, "-o", out)
    assert done.returncode == USAGE and "--redraw-probability" in done.stderr, done.stderr
    assert not out.exists()


def test_redraw_probability_one_is_the_run_without_the_option(work):
    """P = 1 draws no extra random number: the frames are those of a run without the option."""
    root, _ = work
    without = run(BIN / "gran-sim", *ACCELERATED, "-o", root / "p_default.h5md")
    assert without.returncode == 0, without.stderr
    given = run(BIN / "gran-sim", *ACCELERATED, "--redraw-probability", 1, "-o", root / "p_one.h5md")
    assert given.returncode == 0, given.stderr
    for dataset in ("/particles/disks/position/value", "/particles/disks/velocity/value",
                    "/checkpoint/state"):
        diff = run("h5diff", root / "p_default.h5md", root / "p_one.h5md", dataset)
        assert diff.returncode == 0, dataset + ": " + diff.stdout + diff.stderr

@pytest.mark.parametrize("args, said", [
    (["--", "-f", "BOGUS"], "h5repack -f BOGUS: expected to repack the file, found exit 1"),
    (["--", "-S", "FSM_AGGR"], "repack sets the free-space strategy itself"),
    (["--", "-i", "other.h5"], "the input and output are repack's own FILE and -o"),
    # h5repack would write any file named there, without --overwrite or a lock
    (["--", "-f", "GZIP=1", "run.h5md", "victim.h5md"], "expected options only"),
])
def test_repack_refuses_what_it_cannot_do(work, args, said):
    root, traj = work
    out = root / "packed.h5md"
    out.unlink(missing_ok=True)
    done = run(BIN / "gran-analyze", "repack", traj, "-o", out, *args)
    assert done.returncode == USAGE and said in done.stderr, done.stderr
    assert not out.exists() and not Path(f"{out}.partial").exists()
    assert not Path(f"{out}.unpacked.partial").exists()


def test_repack_keeps_what_exists(work):
    root, traj = work
    done = run(BIN / "gran-analyze", "repack", traj, "-o", traj)
    assert done.returncode == USAGE and "found the input itself" in done.stderr, done.stderr
    out = root / "kept.h5md"
    out.write_text("a user's file\n")
    done = run(BIN / "gran-analyze", "repack", traj, "-o", out, "--", "-f", "NONE")
    assert done.returncode == USAGE and "--overwrite replaces it" in done.stderr, done.stderr
    assert out.read_text() == "a user's file\n"
    done = run(BIN / "gran-analyze", "repack", traj, "-o", out, "--overwrite", "--", "-f", "NONE")
    assert done.returncode == 0, done.stderr
    assert run(BIN / "gran-analyze", "validate", out).returncode == 0


def test_repack_waits_for_a_running_writer(work):
    root, _ = work
    running = root / "running.h5md"
    lock = Path(f"{running}.lock")
    # The scratch directory outlives a run: a file left by an earlier one would be taken for
    # this writer's (and an earlier repack's output would be refused as existing).
    for stale in (running, lock, root / "busy.h5md"):
        stale.unlink(missing_ok=True)
    sim = subprocess.Popen([str(BIN / "gran-sim"), "--particles", "400", "--frames", "100000",
                            "--seed", "5", "--quiet", "--overwrite", "-o", str(running)],
                           stderr=subprocess.DEVNULL)
    try:
        for _ in range(600):  # the lock is taken before equilibration; the file after frame 0
            if lock.exists() and running.exists():
                break
            subprocess.run(["sleep", "0.05"])
        done = run(BIN / "gran-analyze", "repack", running, "-o", root / "busy.h5md")
        assert done.returncode == USAGE, done.stderr
        assert f"is writing it and holds its lock {running}.lock" in done.stderr, done.stderr
        assert not (root / "busy.h5md").exists()
    finally:
        sim.terminate()
        sim.wait(timeout=60)


def test_repack_says_a_resume_cannot_append_to_a_fixed_size_series(work):
    root, traj = work
    out = root / "compact.h5md"
    out.unlink(missing_ok=True)
    done = run(BIN / "gran-analyze", "repack", traj, "-o", out, "--",
               "-l", "/particles/disks/position/value:COMPA")
    assert done.returncode == 0, done.stderr
    assert "/particles/disks/position/value is not extendible" in done.stdout, done.stdout


def test_repack_stopped_leaves_no_copy_and_no_h5repack(work):
    root, _ = work
    big = root / "big.h5md"
    if not big.exists():
        made = run(BIN / "gran-sim", "--particles", 12000, "--frames", 40, "--frame-interval",
                   0.02, "--seed", 4, "--quiet", "-o", big)
        assert made.returncode == 0, made.stderr
    out = root / "stopped.h5md"
    copy, partial = Path(f"{out}.unpacked.partial"), Path(f"{out}.partial")
    repack = subprocess.Popen([str(BIN / "gran-analyze"), "repack", str(big), "-o", str(out),
                               "--quiet", "--", "-f", "SHUF", "-f", "GZIP=9"],
                              stderr=subprocess.PIPE, text=True)
    while not partial.exists() and repack.poll() is None:  # h5repack has started writing
        subprocess.run(["sleep", "0.01"])
    repack.terminate()
    assert repack.wait(timeout=60) == 143, repack.stderr.read()
    # h5repack's death signal is delivered asynchronously: wait for it, with a generous bound.
    deadline = time.monotonic() + 30
    while processes_naming(out) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not processes_naming(out), processes_naming(out)
    assert not copy.exists() and not partial.exists() and not out.exists()


def processes_naming(path):
    """The pids whose command line mentions path (empty where /proc is absent)."""
    found = []
    for proc in Path("/proc").glob("[0-9]*"):
        try:  # any process on the host may exit between the listing and the read
            if str(path).encode() in (proc / "cmdline").read_bytes():
                found.append(int(proc.name))
        except (FileNotFoundError, ProcessLookupError, PermissionError):
            pass
    return found
