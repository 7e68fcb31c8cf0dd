"""Every analysis's CSV result, read back with pandas, equals its HDF5 result table by table.

Usage: check_csv_tables.py GRAN_ANALYZE OUTDIR TRAJ_A TRAJ_B PRESSURE_RUN...

Runs corr, structure, currents, collisions and vortex on TRAJ_A TRAJ_B (two files: two runs, so several
tables) and pressure --fit on PRESSURE_RUN..., each with -o OUT.h5 and -o OUT.csv. For each:
OUT.csv holds the result's first table and names every table's file in '# file F table T'
lines; each file reads with pandas.read_csv(F, comment="#", float_precision="round_trip")
into exactly the columns of the HDF5 table /T with equal values (17 significant digits
round-trip exactly; NaN where the HDF5 has NaN), and with pandas' default converter to
within 1e-11 relative (it is not correctly rounded: it keeps about 16 written digits, leading
zeros included, and %.17g writes up to 4 of those, e.g. 0.00010688254553747927: about 1e-12); each file's '# table T attribute K = V' lines equal the HDF5 attributes of /T;
the tables are those of the HDF5 file, no more, no fewer. Prints one line per analysis and
exits 1 on any difference.
"""
import math
import os
import subprocess
import sys

import h5py
import numpy as np
import pandas


def h5_tables(path):
    """{table name: (columns {name: array}, attributes {name: value})} of a result file."""
    tables = {}

    def visit(name, item):
        if isinstance(item, h5py.Group) and not name.startswith("gran_result"):
            columns = {k: v[()] for k, v in item.items() if isinstance(v, h5py.Dataset)}
            if columns:
                tables[name] = (columns, dict(item.attrs))

    with h5py.File(path, "r") as f:
        f.visititems(visit)
    return tables


def csv_files(path):
    """[(table name, file)] from the '# file F table T' lines of a CSV result's main file."""
    files = []
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            if line.startswith("# file "):
                file, name = line[len("# file "):].rstrip("\n").split(" table ")
                files.append((name, os.path.join(os.path.dirname(path), file)))
    return files


def csv_attributes(path, table):
    prefix = f"# table {table} attribute "
    attributes = {}
    with open(path) as f:
        for line in f:
            if line.startswith(prefix):
                key, value = line[len(prefix):].rstrip("\n").split(" = ", 1)
                attributes[key] = value
    return attributes


def same_attribute(h5_value, text):
    if isinstance(h5_value, bytes):
        h5_value = h5_value.decode()
    if isinstance(h5_value, str):
        return h5_value.replace("\n", " ") == text
    if isinstance(h5_value, (int, np.integer)):
        return str(int(h5_value)) == text
    value = float(h5_value)
    return (math.isnan(value) and math.isnan(float(text))) or value == float(text)


def compare(h5_path, csv_path):
    problems = []
    h5 = h5_tables(h5_path)
    files = csv_files(csv_path)
    if not files or files[0][1] != csv_path:
        problems.append(f"{csv_path}: expected its own table listed first, found {files[:1]}")
    if sorted(name for name, _ in files) != sorted(h5):
        problems.append(f"tables: CSV {sorted(n for n, _ in files)} != HDF5 {sorted(h5)}")
    for name, file in files:
        if name not in h5:
            continue
        columns, attributes = h5[name]
        exact = pandas.read_csv(file, comment="#", float_precision="round_trip")
        fast = pandas.read_csv(file, comment="#")
        if sorted(exact.columns) != sorted(columns) or list(fast.columns) != list(exact.columns):
            problems.append(f"{file}: columns {list(exact.columns)} != {sorted(columns)}")
            continue
        for column, values in columns.items():
            read = exact[column].to_numpy(dtype=np.float64)
            if read.shape != values.shape or not np.array_equal(read, values, equal_nan=True):
                problems.append(f"{file}: column {column} differs from /{name}/{column}")
            elif not np.allclose(fast[column].to_numpy(dtype=np.float64), values, rtol=1e-11,
                                 atol=0, equal_nan=True):
                problems.append(f"{file}: column {column} (default converter) differs from "
                                f"/{name}/{column} by more than 1e-11 relative")
        text = csv_attributes(file, name)
        if sorted(text) != sorted(attributes):
            problems.append(f"{file}: attributes {sorted(text)} != {sorted(attributes)}")
        for key, value in attributes.items():
            if key in text and not same_attribute(value, text[key]):
                problems.append(f"{file}: attribute {key} = {text[key]!r}, HDF5 {value!r}")
    return problems, len(files)


def main(argv):
    analyze, out, a, b, *pressure_runs = argv[1:]
    os.makedirs(out, exist_ok=True)
    runs = {
        "corr": ["corr", a, b],
        "structure": ["structure", a, b, "--blocks", "3"],
        "currents": ["currents", a, b, "--blocks", "3"],
        "collisions": ["collisions", a, b],
        "vortex": ["vortex", a, b, "--extent", "3", "--lag", "0", "1"],
        "pressure": ["pressure", *pressure_runs, "--fit"],
    }
    failed = False
    for kind, arguments in runs.items():
        for extension in ("h5", "csv"):
            subprocess.run([analyze, *arguments, "-o", os.path.join(out, f"{kind}.{extension}")],
                           check=True, stdout=subprocess.DEVNULL)
        problems, tables = compare(os.path.join(out, f"{kind}.h5"),
                                   os.path.join(out, f"{kind}.csv"))
        print(f"{kind}: {tables} tables, {len(problems)} problems")
        for problem in problems:
            print(f"  {problem}")
        failed = failed or bool(problems) or tables < 2
    leftovers = [f for f in os.listdir(out) if ".tmp-" in f]
    if leftovers:
        print(f"temporary files left: {leftovers}")
        failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
