"""gran.CollisionVelocities and gran.pressure: the tables of gran-analyze collisions and
pressure, and their errors."""

import numpy as np
import pytest

import gran
from conftest import table_columns


def test_collision_velocities_equal_gran_analyze_collisions(sim_run, analyze):
    f = analyze("collisions", "collisions", sim_run, "--bin-width", 0.2, "--blocks", 8)
    cli = f["run0/collisions"]
    cv = gran.CollisionVelocities(bin_width=0.2, blocks=8).compute(gran.open(sim_run))
    for name, values in table_columns(cli).items():
        np.testing.assert_array_equal(getattr(cv, name), values, err_msg=name)
    for name in ("temperature", "vc2_over_T", "vc2_over_T_error", "hellinger_u",
                 "collisions_used"):
        assert getattr(cv, name) == cli.attrs[name], name
    assert cv.table.units["p_vc"] == "1"


def test_collision_velocities_without_a_log(formats_fixtures):
    path = f"{formats_fixtures}/foreign_lammps.h5md"
    with pytest.raises(gran.FormatError, match="/events/collisions: expected a collision log"):
        gran.CollisionVelocities().compute(path)
    with pytest.raises(ValueError, match="bin"):
        gran.CollisionVelocities(bin_width=-1.0)


def test_pressure_equals_gran_analyze_pressure(sim_run, analyze):
    f = analyze("pressure", "pressure", sim_run, "--skip", 5, "--blocks", 5)
    tables = gran.pressure(sim_run, skip=5.0, blocks=5)
    assert set(tables) == {name for name in _groups(f) if not name.startswith("gran_result")}
    for name, table in tables.items():
        for column, values in table_columns(f[name]).items():
            np.testing.assert_array_equal(table[column], values, err_msg=f"{name}/{column}")
        assert table.units.keys() == table.columns.keys()
    runs = tables["runs"]
    assert runs["N"][0] == 500 and runs.units["T"] == "m v0^2"


def test_pressure_frames_equal_gran_analyze_pressure_frames(sim_run, analyze):
    f = analyze("pressure-frames", "pressure", sim_run, "--frames", "10:-5:2", "--blocks", 5)
    runs = gran.pressure(sim_run, start=10, stop=-5, step=2, blocks=5)["runs"]
    for column, values in table_columns(f["runs"]).items():
        np.testing.assert_array_equal(runs[column], values, err_msg=f"runs/{column}")
    assert runs["skip_automatic"][0] == 0 and runs["intervals"][0] > 5
    with pytest.raises(ValueError, match="exclude skip"):
        gran.pressure(sim_run, skip=1.0, start=10)


def test_pressure_errors(sim_run, scratch):
    with pytest.raises(FileNotFoundError):
        gran.pressure([f"{scratch}/missing.h5"])
    with pytest.raises(ValueError, match="^blocks: "):
        gran.pressure(sim_run, blocks=1)


def _groups(f):
    names = []
    f.visititems(lambda name, obj: names.append(name)
                 if hasattr(obj, "keys") and any(not hasattr(obj[k], "keys") for k in obj)
                 else None)
    return names
