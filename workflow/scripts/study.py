"""What the Snakefile and its scripts share: gran-sim command lines from a config's `sim`
blocks, the seeds of a state point, where an unfinished run is kept, and the cost estimates
behind the rules' resources."""
import math
import os
import shlex

# gran-sim's defaults for the options the estimates need (gran-sim --help).
DEFAULT_PACKING = 0.5
DEFAULT_EQUILIBRATE = 100.0
DEFAULT_INITIAL_TEMPERATURE = 1.0
DEFAULT_FRAMES = 100
DEFAULT_FRAME_INTERVAL = 1.0


def unfinished_file(run_file):
    """Where gran-sim writes run `run_file` (runs/POINT/seedS.h5md) until it is complete
    (scripts/simulate.py): no output of any rule, so Snakemake never removes it, and an
    interrupted run is continued from there."""
    return os.path.join("unfinished", run_file)


def part_file(analysis, k):
    """Part k of an analysis split into part jobs: the per-frame sums of its piece of the frames
    (gran-analyze --partial), joined by gran-analyze merge into results/ANALYSIS.h5."""
    return f"parts/{analysis}/part{k}.h5"


def part_log(analysis, k):
    return f"logs/analyses/{analysis}/part{k}.log"


def calibration_refs(sim):
    """{option: calibration name} for the options whose value a calibration supplies."""
    return {key: value["calibrated"] for key, value in sim.items() if isinstance(value, dict)}


def sim_args(sim, value_of):
    """gran-sim options of a `sim` block as a list; value_of(name) gives the text that stands
    for the value of calibration `name` (a shell substitution in a rule, the number in a script)."""
    args = []
    for key, value in sim.items():
        if isinstance(value, dict):
            args += [f"--{key}", value_of(value["calibrated"])]
        elif value is True:
            args.append(f"--{key}")
        elif value is False:
            continue
        else:
            args += [f"--{key}", repr(value) if isinstance(value, float) else str(value)]
    return args


def shell_words(words):
    return " ".join(shlex.quote(str(w)) for w in words)


def seeds(point):
    """The seeds of a state point: `seed`, `seed` + 1, ... (`seeds` of them)."""
    return [point["seed"] + k for k in range(point.get("seeds", 1))]


def particles(sim):
    """N, from --particles or from --box and --packing (gran-sim rounds the same way)."""
    if "particles" in sim:
        return int(sim["particles"])
    packing = sim.get("packing", DEFAULT_PACKING)
    return int(round(packing * sim["box"] ** 2 / (math.pi / 4)))


def collision_rate(packing, temperature):
    """Enskog collisions per particle per unit time of hard disks, omega = 8 nu g(nu) sqrt(T/pi)
    with Henderson's contact value g(nu) = (1 - 7 nu/16) / (1 - nu)^2 (7.05 sqrt(T) at nu = 0.5;
    dissipation lowers it, so as an upper bound it errs on the safe side)."""
    contact = (1 - 7 * packing / 16) / (1 - packing) ** 2
    return 8 * packing * contact * math.sqrt(max(temperature, 1e-6) / math.pi)


def collisions(sim):
    """Estimated collisions of a run: equilibration plus the recorded part, N/2 per unit of
    collisions per particle. T is the larger of the initial and the target temperature."""
    temperature = max(float(sim.get("initial-temperature", DEFAULT_INITIAL_TEMPERATURE)),
                      float(sim.get("target-temperature", 0.0)))
    if "collisions-per-particle" in sim:
        recorded = float(sim["collisions-per-particle"])
    else:
        duration = sim.get("duration") or (sim.get("frames", DEFAULT_FRAMES) *
                                           sim.get("frame-interval", DEFAULT_FRAME_INTERVAL))
        recorded = collision_rate(sim.get("packing", DEFAULT_PACKING), temperature) * duration
    return particles(sim) / 2 * (float(sim.get("equilibrate", DEFAULT_EQUILIBRATE)) + recorded)


def frames(sim):
    """Frames of a run, estimated where `duration` or `collisions-per-particle` sets its length."""
    if "frames" in sim:
        return int(sim["frames"])
    if "duration" in sim:
        return int(sim["duration"] / sim.get("frame-interval", DEFAULT_FRAME_INTERVAL)) + 1
    return DEFAULT_FRAMES


def exact_frames(sim):
    """The frames of a run when the config fixes them: `frames`, or gran-sim's default when no
    option stops the run; None when `duration` or `collisions-per-particle` may stop it first."""
    if "duration" in sim or "collisions-per-particle" in sim:
        return None
    return int(sim.get("frames", DEFAULT_FRAMES))
