"""Rule calibrate: finds the value of a forcing constant for a target temperature by short
gran-sim runs, and writes it to calibration/NAME.value (the text gran-sim is given).

kick: one white-noise run with --target-temperature; gran-sim calibrates the kick itself and
stores it as parameters/forcing/kick. search: T is taken to scale as value**slope near the
answer (accelerated: T ~ a, Boltzmann bath: T ~ T_b); the value is corrected until the steady
T is within the tolerance, at most `trials` runs. Every trial's file, value, T and wall time
are kept in calibration/NAME/ (trials.tsv), which the report quotes."""
import argparse
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study  # noqa: E402
from results import read_parameter, steady_temperature  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--name", required=True, help="the calibration's name in the config")
parser.add_argument("--spec", required=True, help="the calibration's config entry, as JSON")
parser.add_argument("--output", required=True)
parser.add_argument("--log", required=True)
args = parser.parse_args()
name = args.name
calibration = json.loads(args.spec)
trial_dir = os.path.join("calibration", name)
os.makedirs(trial_dir, exist_ok=True)
log = open(args.log, "w")


def run(option_value, trial):
    sim = dict(calibration["sim"])
    if option_value is not None:
        sim[calibration["option"]] = option_value
    path = os.path.join(trial_dir, f"trial{trial}.h5md")
    # --overwrite: a trial file is scratch, left over when an earlier calibration was stopped.
    command = ["gran-sim", *study.sim_args(sim, str), "--seed", str(calibration["seed"]),
               "--quiet", "--overwrite", "-o", path]
    log.write(" ".join(command) + "\n")
    log.flush()
    start = time.time()
    code = subprocess.call(command, stdout=log, stderr=subprocess.STDOUT)
    if code != 0:
        sys.exit(f"calibration {name}: gran-sim failed (exit {code}); see {args.log}")
    return path, time.time() - start


rows = []
if calibration["method"] == "kick":
    path, seconds = run(None, 0)
    value = float(read_parameter(path, "forcing/kick"))
    text = f"{value:.17g}"
    rows.append((0, text, steady_temperature(path), seconds, path))
else:
    value = calibration["start"]
    for trial in range(calibration["trials"]):
        text = f"{value:.6g}"
        path, seconds = run(text, trial)
        temperature = steady_temperature(path)
        rows.append((trial, text, temperature, seconds, path))
        log.write(f"{calibration['option']} {text} -> T = {temperature:.4g} (target {calibration['target']})\n")
        if abs(temperature / calibration["target"] - 1.0) < calibration["tolerance"]:
            break
        value *= (calibration["target"] / temperature) ** (1.0 / calibration["slope"])
    text = f"{value:.6g}"

with open(os.path.join(trial_dir, "trials.tsv"), "w") as f:
    f.write("trial\tvalue\tT\tseconds\tfile\n")
    for row in rows:
        f.write("%d\t%s\t%.6g\t%.2f\t%s\n" % row)
with open(args.output, "w") as f:
    f.write(text + "\n")
log.write(f"value: {text}\n")
