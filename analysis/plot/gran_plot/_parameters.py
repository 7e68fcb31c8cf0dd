"""The gran-sim parameters behind a result file's tables: what a curve is labelled by
(--label) and what a point is plotted against (gran-plot pressure --x).

A result table names its trajectory file(s) (@source_file of corr, collisions, structure and
vortex tables, @source_<i> of the pressure /runs table; an ensemble's seeds separated by
spaces). Each trajectory keeps gran-sim's settings under /parameters (data-schema/README.md),
keys such as restitution/epsilon, forcing/kick, packing_fraction. A trajectory is looked for
at the stored path (relative to the current directory), then beside the result file, then
one directory above it (a study's results/ next to its runs/)."""
import os
import sys

from ._common import fail

# Keys that differ between seeds of one state or name the run rather than its physics: never
# a label. The same list gran-analyze --ensemble ignores when it groups seeds by state.
NOT_PHYSICS = ("seed", "command_line", "config", "date")
NOT_PHYSICS_GROUPS = ("resume/", "software/", "stop/")


def physical(key):
    return key not in NOT_PHYSICS and not key.startswith(NOT_PHYSICS_GROUPS)


def locate(figure, result_path, source, required=True):
    """The path of trajectory `source` named by result file `result_path`; None if it is not
    found and not `required`."""
    here = os.path.dirname(os.path.abspath(result_path))
    tried = [source, os.path.join(here, source), os.path.join(os.path.dirname(here), source)]
    for path in tried:
        if os.path.isfile(path):
            return path
    if not required:
        return None
    raise SystemExit(fail(figure, f"{result_path}: source file {source}: not found (looked for "
                                  + ", ".join(tried) + "); run gran-plot where the trajectories are"))


def first_file(source):
    """The first trajectory of a table's source attribute (an ensemble lists its seeds), or ''."""
    words = str(source).split()
    return words[0] if words else ""


def read(figure, result_path, source, required=True):
    """{key: value} of the /parameters of the first file in `source` (an ensemble's seeds
    share every physical parameter), keys with '/' for subgroups; None if the file is not
    found and not `required`."""
    import h5py

    first = first_file(source)
    if not first:
        if not required:
            return None
        raise SystemExit(fail(figure, f"{result_path}: a table names no source file (@source_file)"))
    path = locate(figure, result_path, first, required)
    if path is None:
        return None
    values = {}

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and obj.shape == ():
            value = obj[()]
            values[name] = value.decode() if isinstance(value, bytes) else (
                value.item() if hasattr(value, "item") else value)

    with h5py.File(path, "r") as f:
        if "parameters" not in f:
            raise SystemExit(fail(figure, f"{path}: /parameters: expected gran-sim's settings, found none"))
        f["parameters"].visititems(visit)
    return values


def derived(params):
    """Keys gran-sim computed rather than was given: the kick of a run given
    --target-temperature (gran-sim settles the kick that holds T there)."""
    return {"forcing/kick"} if "forcing/target_temperature" in params else set()


# The forcing constants that set a run's temperature: a study usually calibrates them per state
# point to hold T (workflow calibrations), so they differ whenever anything else does.
TEMPERATURE_CONSTANTS = ("forcing/kick", "forcing/acceleration", "forcing/bath_temperature")


def differing(parameter_sets):
    """The physical keys whose values differ between the parameter sets, leaving out those
    gran-sim derived from the others: sorted, the temperature-setting forcing constants last."""
    keys = sorted({k for p in parameter_sets for k in p if physical(k)},
                  key=lambda k: (k in TEMPERATURE_CONSTANTS, k))
    skip = set().union(*(derived(p) for p in parameter_sets)) if parameter_sets else set()
    return [k for k in keys if k not in skip and len({repr(p.get(k)) for p in parameter_sets}) > 1]


# gran-sim options whose stored key is not their name (parameter_keys.hpp).
OPTION_KEYS = {"packing": "packing_fraction", "restitution": "restitution/model", "forcing": "forcing/model"}


def resolve(figure, option, key, parameter_sets):
    """The stored key that `key` names: the key itself, the one key whose last part it is
    (`epsilon` for restitution/epsilon, `bath-particles` for forcing/bath_particles, as the
    gran-sim options are spelt), or the key of gran-sim option `packing`, `restitution` or
    `forcing`. Exit 2 listing the keys otherwise."""
    keys = sorted({k for p in parameter_sets for k in p if physical(k)})
    key = OPTION_KEYS.get(key, key) if OPTION_KEYS.get(key) in keys else key
    if key in keys:
        return key
    leaf = key.replace("-", "_")
    matches = [k for k in keys if k.rsplit("/", 1)[-1] == leaf]
    if len(matches) == 1:
        return matches[0]
    why = f"ambiguous ({', '.join(matches)})" if matches else "not a stored parameter"
    raise SystemExit(fail(figure, f"{option} {key}: {why}; the inputs' parameters are: " + ", ".join(keys), 2))


def short(keys):
    """Display names: each key's last part, or the full key where two share a last part."""
    leaves = [k.rsplit("/", 1)[-1] for k in keys]
    return [leaf if leaves.count(leaf) == 1 else k for k, leaf in zip(keys, leaves)]


def text(value):
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def labels(parameter_sets, keys):
    """One label per parameter set: `name = value` for each key."""
    names = short(keys)
    return [", ".join(f"{n} = {text(p.get(k))}" for n, k in zip(names, keys)) for p in parameter_sets]


def relabel(figure, runs, option_key):
    """Curve labels of `runs` (dicts with "label", "result" and "source") from their
    parameters: by --label KEY when given, else by the physical parameters that differ between
    the inputs when the box does not (then the box-size labels are kept)."""
    if option_key is None and len(runs) < 2:
        return
    sets = [read(figure, run["result"], run["source"], option_key is not None) for run in runs]
    if None in sets:
        missing = runs[sets.index(None)]
        print(f"gran-plot {figure}: note: {missing['result']}: source file {first_file(missing['source']) or '(none named)'} "
              "not found; curves labelled by box size (--label KEY needs the trajectories)", file=sys.stderr)
        return
    if option_key is not None:
        keys = [resolve(figure, "--label", option_key, sets)]
    else:
        keys = differing(sets)
        if not keys or "box" in keys:
            return
    for run, label in zip(runs, labels(sets, keys)):
        run["label"] = label
