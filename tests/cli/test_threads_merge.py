"""--threads and --partial / gran-analyze merge of the frame analyses.

Threads: each worker accumulates a contiguous piece of the frames (or collision blocks) into
its own compute object and the pieces are joined in frame order, so the result file must have
the same bits for 1, 2 and 3 threads, including more threads than frames. Merge: parts of
disjoint frame ranges must give the tables of one run over all their frames, bit for bit
(only the provenance differs; frame_selection is written as start:stop:step).
"""
import os
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest

BIN = Path(os.environ["GRAN_BIN"])
ANALYZE = BIN / "gran-analyze"
USAGE = 2
BAD_DATA = 3

SIM = ["--particles", 400, "--packing", 0.5, "--restitution", "paper", "--forcing", "white-noise",
       "--kick", 1, "--frames", 12, "--frame-interval", 0.5, "--equilibrate", 20,
       "--collision-log", "all"]
# Each analysis with options that make it do all its work (lags for vortex, several blocks).
ANALYSES = {
    "corr": ["--blocks", 4],
    "structure": ["--blocks", 4],
    "vortex": ["--lag", 0, 0.5, 1, "--extent", 4],
    "collisions": ["--blocks", 7],
    "currents": ["--blocks", 3, "--max-lag", 1],
}


def run(*args, check=True):
    done = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=300)
    if check:
        assert done.returncode == 0, done.stderr
    return done


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    root = Path(os.environ.get("GRAN_TEST_TMP", tmp_path_factory.mktemp("cli"))) / "threads"
    root.mkdir(parents=True, exist_ok=True)
    return root


@pytest.fixture(scope="module")
def seeds(work):
    paths = []
    for seed in (3, 4):
        path = work / f"seed{seed}.h5md"
        run(BIN / "gran-sim", *SIM, "--seed", seed, "--quiet", "--overwrite", "-o", path)
        paths.append(path)
    return paths


def contents(path):
    """{name or name@attribute: value} of a result file, without the provenance and creator."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if name.startswith("gran_result/provenance"):
                return
            for key, value in obj.attrs.items():
                if key != "creator":
                    out[f"{name}@{key}"] = value
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()]
        f.visititems(visit)
    return out


def assert_same(a, b, ignore=()):
    ca, cb = contents(a), contents(b)
    assert sorted(ca) == sorted(cb)
    for key in ca:
        if any(key.endswith("@" + i) for i in ignore):
            continue
        x, y = np.asarray(ca[key]), np.asarray(cb[key])
        assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), key


@pytest.mark.parametrize("command", ANALYSES)
@pytest.mark.parametrize("ensemble", [False, True], ids=["files", "ensemble"])
def test_threads_give_the_same_bits(work, seeds, command, ensemble):
    extra = ANALYSES[command] + (["--ensemble"] if ensemble else [])
    results = []
    for threads in (1, 2, 3):
        out = work / f"{command}-{ensemble}-t{threads}.h5"
        run(ANALYZE, command, *seeds, *extra, "--threads", threads, "-q", "-o", out)
        results.append(out)
    for other in results[1:]:
        assert_same(results[0], other)


@pytest.mark.parametrize("command", ["corr", "structure", "vortex", "currents"])
def test_more_threads_than_frames(work, seeds, command):
    results = []
    for threads in (1, 3):
        out = work / f"{command}-two-frames-t{threads}.h5"
        options = ["--max-lag", 0.5] if command == "currents" else ANALYSES[command]
        run(ANALYZE, command, seeds[0], *options, "--frames", "4:6",
            "--threads", threads, "-q", "-o", out)
        results.append(out)
    assert_same(*results)


@pytest.mark.parametrize("command", ["corr", "structure", "vortex", "currents"])
@pytest.mark.parametrize("ensemble", [False, True], ids=["files", "ensemble"])
def test_merged_parts_equal_one_run(work, seeds, command, ensemble):
    extra = ANALYSES[command] + (["--ensemble"] if ensemble else [])
    one = work / f"{command}-{ensemble}-one.h5"
    run(ANALYZE, command, *seeds, *extra, "--frames", "0:12", "-q", "-o", one)
    parts = []
    for k, frames in enumerate(["0:5", "5:9", "9:12"]):
        part = work / f"{command}-{ensemble}-part{k}.h5"
        run(ANALYZE, command, *seeds, *extra, "--frames", frames, "--partial",
            "--threads", 1 + k % 2, "-q", "-o", part)
        parts.append(part)
    merged = work / f"{command}-{ensemble}-merged.h5"
    # any order of the parts
    done = run(ANALYZE, "merge", parts[2], parts[0], parts[1], "-q", "-o", merged)
    assert "wrote" in done.stdout
    # vortex stores --frames as typed ("0:12"), a merge as start:stop:step ("0:12:1")
    assert_same(one, merged, ignore=("frame_selection",) if command == "vortex" else ())
    with h5py.File(merged, "r") as f:
        assert f["gran_result/provenance/merged_parts"][()].decode().split() == [
            str(parts[2]), str(parts[0]), str(parts[1])]


def test_merge_writes_csv(work, seeds):
    parts = []
    for k, frames in enumerate(["0:6", "6:12"]):
        part = work / f"csv-part{k}.h5"
        run(ANALYZE, "corr", seeds[0], "--frames", frames, "--partial", "-q", "-o", part)
        parts.append(part)
    out = work / "merged.csv"
    run(ANALYZE, "merge", *parts, "-q", "-o", out)
    assert out.read_text().count("\n") > 10


@pytest.fixture(scope="module")
def corr_parts(work, seeds):
    made = {}
    for name, options in {"a": ["--frames", "0:6"], "b": ["--frames", "6:12"],
                          "overlap": ["--frames", "4:8"],
                          "dr": ["--frames", "6:12", "--dr", 0.25],
                          "lab": ["--frames", "6:12", "--lab-frame"]}.items():
        part = work / f"refuse-{name}.h5"
        run(ANALYZE, "corr", seeds[0], *options, "--partial", "-q", "-o", part)
        made[name] = part
    made["structure"] = work / "refuse-structure.h5"
    run(ANALYZE, "structure", seeds[0], "--frames", "6:12", "--partial", "-q", "-o",
        made["structure"])
    made["finished"] = work / "refuse-finished.h5"
    run(ANALYZE, "corr", seeds[0], "-q", "-o", made["finished"])
    return made


@pytest.mark.parametrize("other, status, message", [
    ("overlap", USAGE, "overlap those of"),
    ("dr", USAGE, "--dr is 0.25, 0.5 in"),
    ("lab", USAGE, "--lab-frame is given, not given in"),
    ("structure", USAGE, "a partial result of structure"),
    ("finished", BAD_DATA, "found a finished result file"),
])
def test_merge_refuses(work, corr_parts, other, status, message):
    out = work / "refused.h5"
    done = run(ANALYZE, "merge", corr_parts["a"], corr_parts[other], "-o", out, check=False)
    assert done.returncode == status, done.stderr
    assert message in done.stderr
    assert str(corr_parts[other]) in done.stderr
    assert not out.exists()


def test_refused_options(work, seeds):
    out = work / "refused.h5"
    done = run(ANALYZE, "corr", seeds[0], "--threads", 0, "-o", out, check=False)
    assert done.returncode == USAGE and "--threads" in done.stderr
    done = run(ANALYZE, "corr", seeds[0], "--partial", "-o", work / "part.csv", check=False)
    assert done.returncode == USAGE and "--partial" in done.stderr
    done = run(ANALYZE, "collisions", seeds[0], "--partial", "-o", out, check=False)
    assert done.returncode == USAGE and "--partial" in done.stderr
    assert not out.exists()


def test_one_frame_split_within_it(work, seeds):
    """One origin frame on 3 threads: the flow field splits that frame's centres among the
    threads in pieces fixed by the frame, not by the thread count."""
    results = []
    for threads in (1, 3):
        out = work / f"vortex-one-frame-t{threads}.h5"
        run(ANALYZE, "vortex", seeds[0], "--lag", 0, 1, "--extent", 4, "--frames", "5:6",
            "--threads", threads, "-q", "-o", out)
        results.append(out)
    assert_same(*results)


def test_output_may_not_be_an_input(work, seeds, corr_parts):
    """An -o naming an input or a part would destroy it: refused before anything is written."""
    copy = work / "input-copy.h5"  # a trajectory may have any name
    copy.write_bytes(seeds[0].read_bytes())
    done = run(ANALYZE, "corr", copy, "-o", work / "." / copy.name, check=False)
    assert done.returncode == USAGE and "is the input" in done.stderr
    assert run(ANALYZE, "info", copy).returncode == 0
    part = work / "part-copy.h5"
    part.write_bytes(corr_parts["a"].read_bytes())
    done = run(ANALYZE, "merge", part, corr_parts["b"], "-o", part, check=False)
    assert done.returncode == USAGE and "is the input" in done.stderr


def test_merge_refuses_a_changed_file(work, seeds):
    """Parts of a file that was replaced or extended since are refused, naming the part."""
    path = work / "changing.h5md"
    path.write_bytes(seeds[0].read_bytes())
    first = work / "changing-part0.h5"
    run(ANALYZE, "corr", path, "--frames", "0:6", "--partial", "-q", "-o", first)
    path.write_bytes(seeds[1].read_bytes())  # another seed, the same frames
    second = work / "changing-part1.h5"
    run(ANALYZE, "corr", path, "--frames", "6:12", "--partial", "-q", "-o", second)
    done = run(ANALYZE, "merge", first, second, "-o", work / "changed.h5", check=False)
    assert done.returncode == USAGE and "replaced" in done.stderr and str(first) in done.stderr
    path.write_bytes(seeds[0].read_bytes())
    run(BIN / "gran-sim", "--resume", path, "--frames", 14, "--quiet")
    done = run(ANALYZE, "merge", first, second, "-o", work / "changed.h5", check=False)
    assert done.returncode == USAGE and "frames" in done.stderr


def currents_parts(work, path, name, selections):
    """One `currents --max-lag 2 --partial` part of `path` per --frames selection."""
    parts = []
    for k, frames in enumerate(selections):
        part = work / f"{name}-{k}.h5"
        run(ANALYZE, "currents", path, "--max-lag", 2, "--frames", frames, "--partial", "-q",
            "-o", part)
        parts.append(part)
    return parts


def test_currents_parts_of_one_frame(work, seeds):
    """A currents part may hold a single frame: its lags are checked on the merged frames."""
    one = work / "currents-all.h5"
    run(ANALYZE, "currents", seeds[0], "--max-lag", 2, "--frames", "0:12", "-q", "-o", one)
    parts = currents_parts(work, seeds[0], "currents-one-frame", ["0:1", "1:12"])
    merged = work / "currents-merged.h5"
    run(ANALYZE, "merge", *parts, "-q", "-o", merged)
    assert_same(one, merged)


def test_merge_refuses_a_currents_part_from_before_the_centre_of_mass(work, seeds):
    """Parts of schema 1.5 summed currents (and lagged vortex fields) without following the
    drifting centre of mass: merge refuses them, naming the part and the version."""
    parts = currents_parts(work, seeds[0], "currents-old", ["0:6", "6:12"])
    with h5py.File(parts[0], "r+") as f:
        f["gran_partial"].attrs["schema_version"] = "1.5"
    done = run(ANALYZE, "merge", *parts, "-q", "-o", work / "currents-old.h5", check=False)
    assert done.returncode == 3, done.stderr
    assert str(parts[0]) in done.stderr and "schema 1.5" in done.stderr, done.stderr
