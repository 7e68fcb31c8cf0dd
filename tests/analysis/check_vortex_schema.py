"""Checks a gran-analyze vortex result file against data-schema/results/vortex.tsv: every
required path exists with the documented type and dtype, and every dataset in the file is
documented. Usage: check_vortex_schema.py vortex.tsv RESULT.h5 RUNS LAGS"""
import sys

import h5py
import numpy as np


def expand(path, runs, lags):
    """The concrete paths of a templated one: {run} -> run0.., {lag} -> lag0.."""
    out = [path]
    if "{run}" in path:
        out = [p.replace("{run}", f"run{r}") for p in out for r in range(runs)]
    if "{lag}" in path:
        out = [p.replace("{lag}", f"lag{k}") for p in out for k in range(lags)]
    return out


def main(tsv, result, runs, lags):
    rows = [line.rstrip("\n").split("\t") for line in open(tsv) if line.strip() and not line.startswith("#")]
    header, rows = rows[0], rows[1:]
    assert header == ["path", "type", "dtype", "shape", "unit", "required", "meaning"], header
    problems = []
    documented = set()
    with h5py.File(result, "r") as f:
        for path, kind, dtype, _shape, _unit, required, _meaning in rows:
            for concrete in expand(path, runs, lags):
                obj_path, _, attr = concrete.partition("@")
                documented.add(obj_path)
                if obj_path not in f:
                    if required == "yes":
                        problems.append(f"{concrete}: missing")
                    continue
                obj = f[obj_path]
                if kind == "attribute":
                    if attr not in obj.attrs:
                        if required == "yes":
                            problems.append(f"{concrete}: missing attribute")
                        continue
                    value = obj.attrs[attr]
                    is_string = isinstance(value, (str, bytes))
                    if (dtype == "string") != is_string:
                        problems.append(f"{concrete}: expected {dtype}, found {type(value).__name__}")
                    elif dtype in ("int64", "float64") and np.asarray(value).dtype != np.dtype(dtype):
                        problems.append(f"{concrete}: expected {dtype}, found {np.asarray(value).dtype}")
                elif kind == "dataset":
                    if not isinstance(obj, h5py.Dataset):
                        problems.append(f"{concrete}: expected a dataset")
                    elif dtype == "float64" and obj.dtype != np.float64:
                        problems.append(f"{concrete}: expected float64, found {obj.dtype}")
                elif kind == "group" and not isinstance(obj, h5py.Group):
                    problems.append(f"{concrete}: expected a group")
        undocumented = []
        f.visit(lambda name: undocumented.append("/" + name) if "/" + name not in documented else None)
    problems += [f"{p}: in the file but not in {tsv}" for p in undocumented]
    for p in problems:
        print(p)
    print(f"{result}: {len(problems)} problems against {tsv}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])))
