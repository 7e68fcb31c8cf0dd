"""Rule simulate_POINT: one gran-sim run that survives an interruption.

    simulate.py --output runs/P/seedS.h5md --unfinished unfinished/runs/P/seedS.h5md \
                --log logs/runs/P/seedS.log -- GRAN_SIM_OPTIONS...

gran-sim writes the run to the --unfinished file, which is no output of the rule, so Snakemake
never removes it. A run that is stopped (Ctrl-C, SIGTERM from SLURM at the job's time limit or
from scancel, a killed machine) keeps every finished frame there, and the next attempt - the
next invocation of the workflow, or the SLURM profile's resubmission - continues it with
`gran-sim --resume FILE GRAN_SIM_OPTIONS`, which is bit for bit the uninterrupted run. Once
gran-sim has finished, the file is renamed to --output; a job that continued an earlier attempt
first ends its log with results.CONTINUED_RUN, as its benchmark timed only its own part.

The options are given with --resume too, so gran-sim checks that the unfinished file is a run
of this configuration (a longer stop extends it). When it refuses the file (exit 2: the config
changed since; exit 3: the file cannot be read), the run starts afresh with --overwrite: the
old file is replaced only once the new run's frame 0 is complete.

A lock (FILE.job-lock, held for the whole job: the choice between resuming and starting
afresh, the run, the rename) keeps two jobs from writing one file: a job of an earlier
invocation that is still running (its snakemake was killed, or its SLURM job is still running)
makes this one fail with a message naming it. SIGINT, SIGTERM and SIGHUP reaching this script are
passed on to gran-sim, which stops after closing its file cleanly; gran-sim also gets SIGTERM
if this script dies. The exit status is gran-sim's (128 + signal after a signal)."""
import argparse
import ctypes
import errno
import fcntl
import os
import signal
import socket
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results import CONTINUED_RUN  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--output", required=True, help="the rule's output, made when the run is complete")
parser.add_argument("--unfinished", required=True, help="the file gran-sim writes until then")
parser.add_argument("--log", required=True)
parser.add_argument("options", nargs=argparse.REMAINDER, help="gran-sim's options after --")
args = parser.parse_args()
options = args.options[1:] if args.options[:1] == ["--"] else args.options

# Exit codes of gran-sim (sim/app/gran_sim.cpp) that mean "this file is not a run of these options".
REFUSED = {2: "the configuration differs from the one the file was started with",
           3: "the file cannot be read"}
FORWARD = {signal.SIGINT: signal.SIGINT, signal.SIGTERM: signal.SIGTERM, signal.SIGHUP: signal.SIGTERM}

for path in (args.output, args.unfinished, args.log):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
log = open(args.log, "w")


def say(line):
    log.write(f"gran workflow: {line}\n")
    log.flush()


def fail(line, code=1):
    say(line)
    print(f"gran workflow: {line}", file=sys.stderr)
    sys.exit(code)


lock_path = args.unfinished + ".job-lock"
lock = open(lock_path, "a+")
try:
    fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
except OSError as error:
    if error.errno not in (errno.EAGAIN, errno.EACCES):
        raise
    lock.seek(0)
    holder = lock.read().strip() or "a process"
    fail(f"{args.unfinished} is being written by another job ({holder}), left running by an earlier "
         "invocation of the workflow; wait for it to end or stop it, then invoke snakemake again")
lock.seek(0)
lock.truncate()
lock.write(f"pid {os.getpid()} on {socket.gethostname()}\n")
lock.flush()

child = None
stop_signal = None


def on_signal(number, frame):
    global stop_signal
    stop_signal = number
    if child is not None and child.poll() is None:
        child.send_signal(FORWARD[number])


for number in FORWARD:
    signal.signal(number, on_signal)


def start_child(parent=os.getpid()):
    """In gran-sim's process before it starts: the signals unblocked, and SIGTERM (so that it
    stops cleanly) when this script dies, e.g. killed by its job."""
    signal.pthread_sigmask(signal.SIG_UNBLOCK, FORWARD)
    PR_SET_PDEATHSIG = 1
    ctypes.CDLL(None).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
    if os.getppid() != parent:  # died before the prctl
        os._exit(128 + signal.SIGTERM)


def gran_sim(words):
    """Runs gran-sim with `words`; its exit status, 128 + signal if a signal stopped it or
    arrived before it started."""
    global child
    command = ["gran-sim", *words]
    signal.pthread_sigmask(signal.SIG_BLOCK, FORWARD)  # a signal now is forwarded once child is set
    try:
        if stop_signal is not None:
            return 128 + stop_signal
        say("running " + " ".join(command))
        try:
            child = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, preexec_fn=start_child)
        except FileNotFoundError:
            fail("gran-sim: not found on PATH", 127)
    finally:
        signal.pthread_sigmask(signal.SIG_UNBLOCK, FORWARD)
    code = child.wait()
    child = None
    return 128 - code if code < 0 else code


continued = os.path.exists(args.unfinished)
if continued:
    say(f"continuing {args.unfinished} (an earlier attempt stopped) from its last complete frame")
    code = gran_sim(["--resume", args.unfinished, *options])
    if code in REFUSED:
        say(f"{args.unfinished} cannot be continued: {REFUSED[code]} (gran-sim exit {code}, above); "
            "starting the run afresh")
        continued = False
        code = gran_sim([*options, "--overwrite", "-o", args.unfinished])
else:
    code = gran_sim([*options, "-o", args.unfinished])

if code == 0:
    if continued:
        say(CONTINUED_RUN)
    os.replace(args.unfinished, args.output)
    os.remove(lock_path)
    sys.exit(0)
if os.path.exists(args.unfinished):
    say(f"{args.unfinished} keeps the finished frames; the next invocation of the workflow continues it")
sys.exit(code)
