"""Readers of gran-sim trajectories and of the workflow's own bookkeeping files, shared by the
report, the sweep summary and the calibrations."""
import csv
import glob
import os


def read_parameter(path, key):
    import h5py
    with h5py.File(path, "r") as f:
        value = f["parameters"][key][()]
    return value.decode() if isinstance(value, bytes) else value


def steady_temperature(path):
    """Time-averaged T over the second half of a run, from its per-interval observables."""
    import h5py
    import numpy as np
    with h5py.File(path, "r") as f:
        integral = f["observables/interval_thermal_energy_integral/value"][()]
        duration = f["observables/interval_duration/value"][()]
        n = int(f["parameters/particles"][()])
    half = len(duration) // 2
    return float(np.sum(integral[half:]) / (n * np.sum(duration[half:])))


def collisions_and_particles(path):
    """(N, collisions) of a run, equilibration included."""
    import h5py
    import numpy as np
    with h5py.File(path, "r") as f:
        n = int(f["parameters/particles"][()])
        equilibrate = float(f["parameters/equilibrate"][()])
        recorded = float(np.sum(f["observables/interval_collisions/value"][:]))
    return n, equilibrate * n / 2 + recorded


def benchmark_seconds(path):
    """Wall seconds a Snakemake benchmark file recorded, None if there is none."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        row = next(csv.DictReader(f, delimiter="\t"))
    return float(row["s"])


def run_times(runs):
    """(name, N, collisions, wall seconds) of runs runs/POINT/seedS.h5md, timed by their
    benchmarks/runs/POINT/seedS.tsv."""
    rows = []
    for path in runs:
        point, seed = path.split(os.sep)[-2], os.path.basename(path)[:-len(".h5md")]
        seconds = benchmark_seconds(os.path.join("benchmarks", "runs", point, seed + ".tsv"))
        n, collisions = collisions_and_particles(path)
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
