"""gran-analyze movie on a small gran-sim run: frame counts (ffprobe), the first movie frame
against `snapshot --frame 0`, the fixed colour range, and the refusals (bad extension, no
ffmpeg, a failing ffmpeg, SIGTERM) that must leave no file under the output name."""
import os
import signal
import stat
import subprocess
import time
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

ANALYZE = os.environ["GRAN_ANALYZE"]
RUN = Path(os.environ["GRAN_MOVIE_RUN"])  # 400 disks, 12 frames 0.5 sigma/v0 apart
WIDTH = 300  # box width, pixels: small pictures, quick to encode
USAGE = 2

# The first movie frame against the snapshot of frame 0, channel values 0-255 over the whole
# picture (mean absolute difference; 99th percentile of the absolute difference). The gif is
# the picture in at most 256 colours per frame: the flat disk colours are kept, only the
# anti-aliased edges and the colour bar's gradient move to a neighbouring palette entry, a few
# levels. The mp4 is H.264 at CRF 18 in yuv420p: colour is stored at half resolution, so the
# pixels at the edge of a coloured disk mix with the white around it (tens of levels), and
# quantisation adds a few levels on every edge. Measured: gif mean 0.0002 / 0.36 and p99 0 / 4,
# mp4 mean 1.7 / 2.6 and p99 11 / 25 for sign-vx / vx. The bounds leave room for another
# libx264 build; a movie frame of the wrong frame (disks moved by ~0.5 sigma) misses them by
# far, which the test checks too.
BOUNDS = {"gif": (1.0, 8.0), "mp4": (5.0, 40.0)}


def run(*args, env=None):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=120,
                          env=env)


def movie(out, *options, env=None):
    return run(ANALYZE, "movie", RUN, "--width", WIDTH, *options, "-o", out, env=env)


def snapshot(out, frame, color):
    done = run(ANALYZE, "snapshot", RUN, "--frame", frame, "--color", color, "--width", WIDTH,
               "-o", out)
    assert done.returncode == 0, done.stderr
    return read_png(out)


def read_png(path):
    return np.rint(matplotlib.image.imread(path)[..., :3] * 255).astype(int)


def decoded_frame(path, index, tmp_path):
    """Frame `index` of a movie, decoded by ffmpeg to PNG."""
    png = tmp_path / f"{path.stem}-{path.suffix[1:]}-{index}.png"
    done = run("ffmpeg", "-v", "error", "-y", "-i", path, "-vf", f"select=eq(n\\,{index})",
               "-frames:v", 1, png)
    assert done.returncode == 0, done.stderr
    return read_png(png)


def frame_count(path):
    done = run("ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
               "-show_entries", "stream=nb_read_frames,width,height", "-of",
               "default=noprint_wrappers=1", path)
    assert done.returncode == 0, done.stderr
    fields = dict(line.split("=") for line in done.stdout.split())
    return int(fields["nb_read_frames"]), int(fields["width"]), int(fields["height"])


def differences(movie_frame, picture):
    """Mean and 99th percentile of |movie - picture| over the picture (the mp4's padding to
    even size lies outside it)."""
    h, w, _ = picture.shape
    d = np.abs(movie_frame[:h, :w] - picture)
    return d.mean(), np.percentile(d, 99)


def leftovers(directory, name):
    return sorted(p.name for p in directory.iterdir() if p.name.startswith(name))


@pytest.mark.parametrize("ext", ["mp4", "gif"])
def test_frame_count_and_size(tmp_path, ext):
    out = tmp_path / f"run.{ext}"
    done = movie(out, "--frames", "2:12:3")  # frames 2, 5, 8, 11
    assert done.returncode == 0, done.stderr
    assert "4 frame(s) (2:12:3)" in done.stdout, done.stdout
    count, width, height = frame_count(out)
    assert count == 4
    picture = snapshot(tmp_path / "snap.png", 2, "sign-vx")
    h, w, _ = picture.shape
    if ext == "mp4":  # padded to even size for yuv420p
        assert (width, height) == (w + w % 2, h + h % 2)
    else:
        assert (width, height) == (w, h)
    assert leftovers(tmp_path, "run.") == [out.name]  # no temporary file left behind


@pytest.mark.parametrize("ext", ["mp4", "gif"])
@pytest.mark.parametrize("color", ["sign-vx", "vx"])
def test_first_frame_is_the_snapshot(tmp_path, ext, color):
    out = tmp_path / f"run.{ext}"
    done = movie(out, "--color", color, "--frames", "0:4")
    assert done.returncode == 0, done.stderr
    first = decoded_frame(out, 0, tmp_path)
    picture = snapshot(tmp_path / "frame0.png", 0, color)
    mean, p99 = differences(first, picture)
    max_mean, max_p99 = BOUNDS[ext]
    assert mean < max_mean and p99 < max_p99, (mean, p99)
    # The bounds tell frames apart: the snapshot of frame 3 is far from movie frame 0.
    other = snapshot(tmp_path / "frame3.png", 3, color)
    assert differences(first, other)[0] > 3 * max_mean
    h, w, _ = picture.shape
    if ext == "mp4" and first.shape[0] > h:
        assert first[h:, :w].min() >= 250  # the padding row is white


def test_colour_range_is_the_first_frames_over_the_movie(tmp_path):
    """The colour bar's top label (the range) is the same in every movie frame, the first
    frame's, while the snapshots of the first and last frame, each with its own range, label it
    differently. Compared by the largest channel difference in the label's rectangle: a
    different label changes whole glyph pixels (> 128 levels); the gif's palette moves the
    anti-aliased text by a few levels (measured up to 12)."""
    out = tmp_path / "range.gif"
    done = movie(out, "--color", "vx", "--frames", "0:12:11")  # frames 0 and 11
    assert done.returncode == 0, done.stderr
    assert "from frame 0" in done.stdout, done.stdout
    first, last = (decoded_frame(out, k, tmp_path) for k in (0, 1))
    own_first = snapshot(tmp_path / "s0.png", 0, "vx")
    own_last = snapshot(tmp_path / "s11.png", 11, "vx")
    # The label right of the bar's top end: the box is square (WIDTH px), the bar's panel
    # 90 px, the font 9 px, the bar from 10 % of the box height.
    label = np.s_[20:40, WIDTH + 31:WIDTH + 90]

    def apart(a, b):
        return np.abs(a[label] - b[label]).max()

    assert apart(own_first, own_last) > 128  # the frames' own ranges differ
    assert apart(first, last) < 64
    assert apart(first, own_first) < 64
    assert apart(last, own_last) > 128


def test_other_extension_is_refused(tmp_path):
    out = tmp_path / "run.avi"
    done = movie(out)
    assert done.returncode == USAGE
    assert "run.avi: expected a .mp4 or .gif file name, found extension '.avi'" in done.stderr
    assert leftovers(tmp_path, "run.") == []


def test_missing_ffmpeg_is_named(tmp_path):
    empty = tmp_path / "bin"
    empty.mkdir()
    out = tmp_path / "run.mp4"
    done = movie(out, env={**os.environ, "PATH": str(empty)})
    assert done.returncode == USAGE, done.stderr
    assert "ffmpeg: not found on PATH" in done.stderr, done.stderr
    assert leftovers(tmp_path, "run.") == []


# Stand-ins for a failing ffmpeg: one that reads part of its input, one that reads nothing (the
# movie's writes then meet a closed pipe).
FAKE_FFMPEG = {
    "fails-after-reading": "head -c 100000 >/dev/null\necho 'fake ffmpeg: encoder exploded' >&2\n"
                           "for last in \"$@\"; do :; done\necho partial > \"$last\"\nexit 1\n",
    "fails-at-once": "echo 'fake ffmpeg: encoder exploded' >&2\nexit 1\n",
}


@pytest.mark.parametrize("kind", sorted(FAKE_FFMPEG))
def test_failing_ffmpeg_shows_its_messages_and_leaves_no_file(tmp_path, kind):
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    fake = bin_dir / "ffmpeg"
    fake.write_text("#!/bin/sh\n" + FAKE_FFMPEG[kind])
    fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
    out = tmp_path / "run.mp4"
    done = movie(out, env={**os.environ, "PATH": f"{bin_dir}:{os.environ['PATH']}"})
    assert done.returncode not in (0, USAGE), done.stderr
    assert "ffmpeg failed (exit status 1)" in done.stderr, done.stderr
    assert "fake ffmpeg: encoder exploded" in done.stderr, done.stderr
    assert leftovers(tmp_path, "run.") == []  # neither run.mp4 nor its temporary name


def test_bad_options_are_named(tmp_path):
    for option, value, message in [("--fps", "0", "--fps: expected a positive frame rate"),
                                   ("--color", "red", "--color: expected one of sign-vx"),
                                   ("--frames", "5:2", "--frames 5:2")]:
        done = movie(tmp_path / "run.mp4", option, value)
        assert done.returncode == USAGE, (option, done.stderr)
        assert message in done.stderr, (option, done.stderr)
    # within snapshot's range of --width, beyond what ffmpeg encodes: refused before any work
    done = run(ANALYZE, "movie", RUN, "--width", "17000", "-o", tmp_path / "run.mp4")
    assert done.returncode == USAGE and "larger than ffmpeg encodes" in done.stderr, done.stderr
    assert leftovers(tmp_path, "run.") == []


def test_sigterm_leaves_no_file_and_no_encoder(tmp_path):
    """SIGTERM while ffmpeg writes: exit 143, ffmpeg's unfinished file removed, ffmpeg ended.
    Large pictures (2400 px) keep the encoder busy for seconds, so the signal comes mid-way."""
    out = tmp_path / "run.mp4"
    process = subprocess.Popen([ANALYZE, "movie", str(RUN), "--width", "2400", "-o", str(out)],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not leftovers(tmp_path, "run.mp4.tmp-") and time.monotonic() < deadline:
            assert process.poll() is None, "the movie ended before the signal"
            time.sleep(0.02)
        temporary = leftovers(tmp_path, "run.mp4.tmp-")
        assert temporary, "ffmpeg never opened its file"
        command = int(temporary[0].rsplit("-", 1)[1])  # the process that runs ffmpeg
        children = Path(f"/proc/{command}/task/{command}/children").read_text().split()
        process.send_signal(signal.SIGTERM)
        _, stderr = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == 128 + signal.SIGTERM, stderr
    assert leftovers(tmp_path, "run.") == []
    assert len(children) == 1
    deadline = time.monotonic() + 10
    while process_state(int(children[0])) not in (None, "Z"):
        assert time.monotonic() < deadline, "ffmpeg still runs after gran-analyze ended"
        time.sleep(0.05)


def process_state(pid):
    """The state letter of pid (R, S, Z, ...), or None once it has been reaped."""
    try:  # the process may be reaped between any two reads
        return Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return None
