#!/usr/bin/python3
"""Checks of gran-analyze pressure results and command line, run by ctest (tests/analysis).

  check_pressure_result.py elastic RESULT.h5
      the elastic hard-disk check at nu = 0.5: G = 1.55318 within 3 error bars and 0.5 %,
      with an error bar below 0.5 %
  check_pressure_result.py fit RESULT.h5 A B
      the first fit of RESULT recovers G = A + B log2(L/L0) within 4 of its error bars
  check_pressure_result.py schema RESULT.h5 PRESSURE.tsv
      every required path of data-schema/results/pressure.tsv exists with its type and dtype,
      and every column in the file is documented
  check_pressure_result.py cli GRAN_ANALYZE TRAJECTORY.h5 WORKDIR
      bad input gives exit 3 (data) or 2 (usage) with a message naming file and dataset/option
  check_pressure_result.py archive GRAN_ANALYZE TRAJECTORY.h5 WORKDIR
      copies marked with older/newer-minor gran schema versions (0.9, 1.7) give the same result
  check_pressure_result.py foreign GRAN_ANALYZE FILE.h5md...
      H5MD files from other programs (no per-interval observables) are refused, exit 3, naming
      the file and /observables/interval_duration
  check_pressure_result.py cooling GRAN_ANALYZE TRAJECTORY.h5 WORKDIR
      an undriven inelastic (cooling) run: the automatic transient detection refuses it, with
      --skip 0 it is analyzed and the virial G equals the cross-check G_u
  check_pressure_result.py plot GRAN_PLOT RESULT.h5 OUT.png
      gran-plot pressure draws a non-trivial image
"""
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

ELASTIC_G = 1.55318
ELASTIC_Z = 4.10636


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def check_elastic(path):
    with h5py.File(path, "r") as f:
        runs = f["runs"]
        g, g_err = float(runs["G"][0]), float(runs["G_error"][0])
        z, z_err = float(runs["Z"][0]), float(runs["Z_error"][0])
        e = float(runs["e_eff"][0])
        nu = float(runs["nu"][0])
        collisions = float(runs["collisions"][0])
        g_omega, g_omega_err = float(runs["G_omega"][0]), float(runs["G_omega_error"][0])
    print(f"nu = {nu:.5f}, collisions = {collisions:.3g}")
    print(f"G = {g:.5f} +- {g_err:.5f} (reference {ELASTIC_G}, deviation {(g - ELASTIC_G) / g_err:+.2f} "
          f"error bars, {100 * (g / ELASTIC_G - 1):+.3f} %)")
    print(f"Z = {z:.5f} +- {z_err:.5f} (reference {ELASTIC_Z}); e_eff = {e}")
    print(f"G_omega = {g_omega:.5f} +- {g_omega_err:.5f}")
    # The run is sized for a relative error of G of about 1.3 / sqrt(collisions) ~ 0.1 %; the
    # fixed seed makes the test deterministic, and 3 error bars is a 0.3 % false-alarm level.
    if abs(nu - 0.5) > 1e-3:
        fail(f"expected nu = 0.5, found {nu}")
    if abs(e - 1.0) > 1e-12:
        fail(f"expected e_eff = 1 for elastic disks, found {e}")
    if not (g_err > 0 and g_err < 0.005 * ELASTIC_G):
        fail(f"expected an error bar below 0.5 % of G, found {g_err}")
    if abs(g - ELASTIC_G) > 3 * g_err:
        fail(f"G = {g} +- {g_err} is more than 3 error bars from {ELASTIC_G}")
    if abs(g / ELASTIC_G - 1) > 0.005:
        fail(f"G = {g} is more than 0.5 % from {ELASTIC_G}")
    # Without velocity correlations the collision-rate estimate agrees with the virial one.
    if abs(g_omega - ELASTIC_G) > max(3 * g_omega_err, 0.005 * ELASTIC_G):
        fail(f"G_omega = {g_omega} +- {g_omega_err} disagrees with {ELASTIC_G}")


def check_fit(path, a_true, b_true):
    with h5py.File(path, "r") as f:
        fit = f["fit"]
        a, a_err, b, b_err = (float(fit[c][0]) for c in ("a", "a_error", "b", "b_error"))
        runs = int(fit["runs"][0])
    print(f"a = {a:.5f} +- {a_err:.5f} (true {a_true}), b = {b:.5f} +- {b_err:.5f} (true {b_true}), "
          f"{runs} runs")
    # Gaussian scatter: 4 error bars is a 6e-5 false-alarm level per parameter.
    if not (a_err > 0 and b_err > 0):
        fail("expected positive parameter errors")
    if abs(a - a_true) > 4 * a_err or abs(b - b_true) > 4 * b_err:
        fail("fit does not recover the line within 4 error bars")


def expand(path, f):
    """Concrete paths for a TSV path with {i}, {s}, {column} placeholders."""
    if "{i}" in path:
        runs = len(f["runs"]["L"])
        return [q for i in range(runs) for q in expand(path.replace("{i}", str(i)), f)]
    if "{s}" in path:
        fits = len(f["fit"]["a"]) if "fit" in f else 0
        return [q for s in range(fits) for q in expand(path.replace("{s}", str(s)), f)]
    if "{column}" in path:
        group = path.split("/{column}")[0]
        return [q for c in f[group] for q in expand(path.replace("{column}", c), f)]
    return [path]


def dtype_of(value):
    if isinstance(value, (bytes, str)) or (hasattr(value, "dtype") and value.dtype.kind in "SOU"):
        return "string"
    return {"f": "float", "i": "int", "u": "uint"}[np.asarray(value).dtype.kind] + \
        str(8 * np.asarray(value).dtype.itemsize)


def check_schema(path, tsv):
    rows = []
    with open(tsv) as t:
        lines = [l.rstrip("\n") for l in t if l.strip() and not l.startswith("#")]
    if lines[0] != "path\ttype\tdtype\tshape\tunit\trequired\tmeaning":
        fail(f"{tsv}: unexpected header {lines[0]!r}")
    for line in lines[1:]:
        fields = line.split("\t")
        if len(fields) != 7:
            fail(f"{tsv}: expected 7 fields, found {len(fields)} in {line!r}")
        rows.append(fields)
    documented = set()
    with h5py.File(path, "r") as f:
        for p, kind, dtype, shape, unit, required, meaning in rows:
            if required == "no" and p.split("@")[0].startswith("/fit") and "fit" not in f:
                continue
            for concrete in expand(p, f):
                obj_path, _, attr = concrete.partition("@")
                documented.add(concrete)
                if obj_path not in f:
                    if required == "yes":
                        fail(f"{path}: {obj_path}: documented as required, not in the file")
                    continue
                obj = f[obj_path]
                if kind == "attribute":
                    if attr not in obj.attrs:
                        if required == "yes":
                            fail(f"{path}: {concrete}: documented attribute missing")
                        continue
                    found = dtype_of(obj.attrs[attr])
                elif kind == "dataset":
                    if not isinstance(obj, h5py.Dataset):
                        fail(f"{path}: {obj_path}: expected a dataset")
                    found = dtype_of(obj[()])
                else:
                    if not isinstance(obj, h5py.Group):
                        fail(f"{path}: {obj_path}: expected a group")
                    continue
                if dtype != "any" and found != dtype:
                    fail(f"{path}: {concrete}: expected dtype {dtype}, found {found}")
        # Every column of every table must be documented.
        for table in ["runs", "fit"] + [f"run{i}/blocks" for i in range(len(f["runs"]["L"]))]:
            if table not in f:
                continue
            for column in f[table]:
                if f"/{table}/{column}" not in documented:
                    fail(f"{path}: /{table}/{column}: not documented in {tsv}")
                for a in ("unit", "description"):
                    if a not in f[table][column].attrs:
                        fail(f"{path}: /{table}/{column}: no {a} attribute")
    print(f"{len(documented)} documented paths checked")


def run(command, expect_code, *needles):
    result = subprocess.run(command, capture_output=True, text=True, timeout=120)
    shown = " ".join(command)
    if result.returncode != expect_code:
        fail(f"{shown}: expected exit {expect_code}, found {result.returncode}\n{result.stderr}")
    for needle in needles:
        if needle not in result.stderr:
            fail(f"{shown}: expected '{needle}' in the message, found:\n{result.stderr}")
    print(f"ok (exit {expect_code}): {result.stderr.strip()}")


def check_cli(analyze, trajectory, workdir):
    os.makedirs(workdir, exist_ok=True)
    out = os.path.join(workdir, "cli_out.h5")
    # A file that lacks one per-interval observable (as a foreign H5MD file would).
    missing = os.path.join(workdir, "no_virial.h5")
    shutil.copyfile(trajectory, missing)
    with h5py.File(missing, "r+") as f:
        del f["observables"]["interval_sum_virial"]
        # As written before schema 1.3, without per-frame checksums: otherwise the checksum of
        # the observables rows, not the missing dataset, is what the reader names.
        del f["checksums"]
        f["h5md/modules/gran"].attrs["version"] = np.array([1, 2], dtype=np.int32)
    run([analyze, "pressure", missing, "-o", out], 3, "no_virial.h5",
        "/observables/interval_sum_virial")
    # Not an HDF5 file at all.
    garbage = os.path.join(workdir, "garbage.h5")
    with open(garbage, "w") as g:
        g.write("not hdf5\n")
    run([analyze, "pressure", garbage, "-o", out], 3, "garbage.h5")
    # Usage errors.
    run([analyze, "pressure", trajectory, "--fit", "-o", out], 2, "--fit", "at least two runs")
    run([analyze, "pressure", trajectory, trajectory, "--fit", "-o", out], 2, "same L")
    run([analyze, "pressure", trajectory, "--fit", "--fit-range", "biggest", "-o", out], 2,
        "--fit-range")
    run([analyze, "pressure", trajectory, "--fit-range", "all", "-o", out], 2, "--fit")
    run([analyze, "pressure", trajectory, "--skip", "1e9", "-o", out], 2, "--skip")
    run([analyze, "pressure", trajectory, "-o", os.path.join(workdir, "out.txt")], 2, "out.txt")
    if os.path.exists(out):
        fail(f"{out}: written although every run failed")


def result_g(analyze, trajectory, out):
    completed = subprocess.run([analyze, "pressure", trajectory, "--skip", "0", "-o", out],
                               capture_output=True, text=True, timeout=120)
    if completed.returncode != 0:
        fail(f"{trajectory}: exit {completed.returncode}: {completed.stderr}")
    with h5py.File(out, "r") as f:
        return float(f["runs"]["G"][0]), float(f["runs"]["G_error"][0])


def check_archive(analyze, trajectory, workdir):
    os.makedirs(workdir, exist_ok=True)
    reference = result_g(analyze, trajectory, os.path.join(workdir, "current.h5"))
    for version in ([0, 9], [1, 7]):
        copy = os.path.join(workdir, f"schema_{version[0]}_{version[1]}.h5")
        shutil.copyfile(trajectory, copy)
        with h5py.File(copy, "a") as f:
            f["h5md/modules/gran"].attrs["version"] = np.array(version, dtype=np.int32)
        found = result_g(analyze, copy, os.path.join(workdir, "archived.h5"))
        if found != reference:
            fail(f"{copy}: G = {found}, expected {reference} as from the current schema")
        print(f"schema {version}: G = {found[0]} +- {found[1]}, as the current file")


def check_foreign(analyze, files):
    for path in files:
        out = os.path.join(os.getcwd(), "foreign_pressure.h5")  # never written: the run fails
        run([analyze, "pressure", path, "-o", out], 3, os.path.basename(path),
            "/observables/interval_duration")


def check_cooling(analyze, trajectory, workdir):
    os.makedirs(workdir, exist_ok=True)
    out = os.path.join(workdir, "cooling_pressure.h5")
    run([analyze, "pressure", trajectory, "-o", out], 3, "no steady state",
        "/observables/interval_thermal_energy_integral", os.path.basename(trajectory))
    completed = subprocess.run([analyze, "pressure", trajectory, "--skip", "0", "-o", out],
                               capture_output=True, text=True, timeout=120)
    print(completed.stdout)
    if completed.returncode != 0:
        fail(f"--skip 0: exit {completed.returncode}: {completed.stderr}")
    with h5py.File(out, "r") as f:
        runs = f["runs"]
        g, g_u, e = float(runs["G"][0]), float(runs["G_u"][0]), float(runs["e_eff"][0])
        automatic = float(runs["skip_automatic"][0])
    # Every collision's impulse is m (1 + e) u / 2, so (Z - 1)/(1 + e_eff) and
    # m sigma sum u / (4 A t n T) are the same number up to rounding (1e-9 relative).
    if abs(g - g_u) > 1e-9 * abs(g):
        fail(f"G = {g!r} and G_u = {g_u!r} differ")
    if not (0.7 <= e < 1.0):
        fail(f"expected 0.7 <= e_eff < 1 for the paper's e(u), found {e}")
    if automatic != 0:
        fail("expected skip_automatic = 0 with --skip")
    print(f"G = {g} = G_u = {g_u}, e_eff = {e}")


def check_plot(plot, result, image):
    if os.path.exists(image):
        os.remove(image)
    completed = subprocess.run([plot, "pressure", result, "-o", image], capture_output=True,
                               text=True, timeout=120)
    print(completed.stdout, completed.stderr)
    if completed.returncode != 0:
        fail(f"gran-plot pressure exited {completed.returncode}")
    size = os.path.getsize(image) if os.path.exists(image) else 0
    if size < 10000:
        fail(f"{image}: expected a non-trivial image, found {size} bytes")
    with open(image, "rb") as i:
        if i.read(8) != b"\x89PNG\r\n\x1a\n":
            fail(f"{image}: not a PNG file")
    variant = image[:-4] + "_variant.png"
    completed = subprocess.run([plot, "pressure", result, "--g-omega", "--no-paper", "--title", "t",
                                "-o", variant], capture_output=True, text=True, timeout=120)
    if completed.returncode != 0 or os.path.getsize(variant) < 10000:
        fail(f"gran-plot pressure --g-omega --no-paper: exit {completed.returncode}, {completed.stderr}")
    run_bad = subprocess.run([plot, "pressure", image, "-o", image + ".png"], capture_output=True,
                             text=True, timeout=120)
    if run_bad.returncode == 0 or not re.search(r"cannot open|expected", run_bad.stderr):
        fail(f"gran-plot pressure on a non-result file: exit {run_bad.returncode}, {run_bad.stderr}")
    print(f"{image}: {size} bytes")


def main(argv):
    mode = argv[1]
    if mode == "elastic":
        check_elastic(argv[2])
    elif mode == "fit":
        check_fit(argv[2], float(argv[3]), float(argv[4]))
    elif mode == "schema":
        check_schema(argv[2], argv[3])
    elif mode == "cli":
        check_cli(argv[2], argv[3], argv[4])
    elif mode == "archive":
        check_archive(argv[2], argv[3], argv[4])
    elif mode == "foreign":
        check_foreign(argv[2], argv[3:])
    elif mode == "cooling":
        check_cooling(argv[2], argv[3], argv[4])
    elif mode == "plot":
        check_plot(argv[2], argv[3], argv[4])
    else:
        fail(f"unknown mode {mode}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
