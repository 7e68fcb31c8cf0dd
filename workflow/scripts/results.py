"""Readers of gran-sim trajectories and of the workflow's own bookkeeping files, shared by the
report, the sweep summary and the calibrations."""
import csv
import glob
import os
import shutil
import sys


# simulate.py's last line in a run's log (logs/runs/POINT/seedS.log) when the job finished a
# run that an earlier attempt had started: the job's benchmark timed only its own part, which
# is nothing at all when the earlier attempt had written every frame but was stopped before
# the file was renamed (gran-sim --resume then has nothing to do and leaves no resume record).
CONTINUED_RUN = "finished a run that an earlier attempt started; this job's benchmark timed only its part"


def write_tsv(rows, path, columns):
    """Rows (dicts with the keys `columns`) as a tab-separated table with a header line, floats
    to 6 significant digits: the workflow's fit and check tables."""
    with open(path, "w", newline="") as f:
        out = csv.DictWriter(f, columns, delimiter="\t", lineterminator="\n")
        out.writeheader()
        for row in rows:
            out.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})


def read_tsv(path, integers=(), texts=("run", "status")):
    """The rows of a write_tsv table: the `integers` columns as int, `texts` as str, every other
    column as float."""
    with open(path) as f:
        return [{k: v if k in texts else (int if k in integers else float)(v) for k, v in row.items()}
                for row in csv.DictReader(f, delimiter="\t")]


def gran_module():
    """The gran Python package: installed, or in the build tree beside the gran-analyze on PATH
    (<build>/bin/gran-analyze, <build>/python/gran)."""
    try:
        import gran
    except ImportError:
        analyze = shutil.which("gran-analyze")
        if analyze is None:
            raise
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(analyze)), "..", "python"))
        import gran
    return gran


def read_parameter(path, key):
    return gran_module().open(path).parameters[key]


def steady_temperature(path):
    """Time-averaged T over the second half of a run, from its per-interval observables."""
    traj = gran_module().open(path)
    integral = traj.observable("interval_thermal_energy_integral")
    duration = traj.observable("interval_duration")
    half = len(duration) // 2
    return float(integral[half:].sum() / (traj.n_particles * duration[half:].sum()))


def collisions_and_particles(path):
    """(N, collisions) of a run, equilibration included."""
    traj = gran_module().open(path)
    n = traj.n_particles
    equilibrate = float(traj.parameters["equilibrate"])
    return n, equilibrate * n / 2 + float(traj.observable("interval_collisions").sum())


def benchmark_seconds(path):
    """Wall seconds a Snakemake benchmark file recorded, None if there is none."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        row = next(csv.DictReader(f, delimiter="\t"))
    return float(row["s"])


def resumed(path, log):
    """Whether a run was continued after an interruption: it has /parameters/resume records, or
    its workflow log (`log`) says that its job continued an earlier attempt."""
    if os.path.exists(log):
        with open(log) as f:
            if any(line.rstrip("\n").endswith(CONTINUED_RUN) for line in f):
                return True
    return any(key.startswith("resume/") for key in gran_module().open(path).parameters)


def run_times(runs):
    """(name, N, collisions, wall seconds) of runs runs/POINT/seedS.h5md, timed by their
    benchmarks/runs/POINT/seedS.tsv. A run continued after an interruption has no time (None):
    its benchmark timed only the last attempt."""
    rows = []
    for path in runs:
        point, seed = path.split(os.sep)[-2], os.path.basename(path)[:-len(".h5md")]
        seconds = benchmark_seconds(os.path.join("benchmarks", "runs", point, seed + ".tsv"))
        n, collisions = collisions_and_particles(path)
        if resumed(path, os.path.join("logs", "runs", point, seed + ".log")):
            rows.append((f"{point} {seed} (resumed)", n, collisions, None))
        else:
            rows.append((f"{point} {seed}", n, collisions, seconds))
    return rows


def calibration_times():
    """(name, N, collisions, wall seconds) of every calibration trial (calibration/NAME/trials.tsv)."""
    rows = []
    for table in sorted(glob.glob(os.path.join("calibration", "*", "trials.tsv"))):
        name = os.path.basename(os.path.dirname(table))
        with open(table) as f:
            for row in csv.DictReader(f, delimiter="\t"):
                n, collisions = collisions_and_particles(row["file"])
                rows.append((f"calibrate {name} trial {row['trial']}", n, collisions, float(row["seconds"])))
    return rows
