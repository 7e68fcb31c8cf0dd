"""A text dump written by Debian's LAMMPS, read by MDAnalysis and analysed through gran.mda,
agrees with its H5MD conversion (written by MDAnalysis' H5MDWriter) analysed through gran.open."""

import os
import shutil
import subprocess

import numpy as np
import pytest

import gran

# A 2D granular gas: 400 disks of diameter 1 on a square lattice at number density 0.5,
# Hookean contacts with normal damping (inelastic), 3000 steps of 1e-3, a frame every 100.
LAMMPS_INPUT = """
units lj
dimension 2
atom_style sphere
boundary p p p
lattice sq 0.5
region box block 0 20 0 20 -0.5 0.5
create_box 1 box
create_atoms 1 box
set type 1 diameter 1.0
set type 1 density 1.2732395
velocity all create 1.0 4928459 dist gaussian mom yes
pair_style gran/hooke 2000.0 NULL 50.0 NULL 0.5 0
pair_coeff * *
comm_modify vel yes
neighbor 0.3 bin
fix 1 all nve/sphere disc
fix 2 all enforce2d
timestep 0.001
dump 1 all custom 100 gas.lammpstrj id type x y z vx vy vz
dump_modify 1 sort id
run 3000
"""


@pytest.fixture(scope="module")
def lammps_dump(scratch):
    lmp = shutil.which("lmp")
    assert lmp, "Debian's lammps package provides lmp (.ci/install-deps installs it)"
    directory = os.path.join(scratch, "lammps")
    os.makedirs(directory)
    with open(os.path.join(directory, "in.gas"), "w") as out:
        out.write(LAMMPS_INPUT)
    result = subprocess.run([lmp, "-in", "in.gas", "-log", "none", "-screen", "none"],
                            cwd=directory, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    return os.path.join(directory, "gas.lammpstrj")


def test_dump_through_mda_equals_its_h5md_conversion_through_gran(lammps_dump):
    import MDAnalysis as mda

    import gran.mda

    u = mda.Universe(lammps_dump, topology_format="LAMMPSDUMP", format="LAMMPSDUMP")
    assert len(u.trajectory) == 31 and len(u.atoms) == 400
    converted = lammps_dump.replace(".lammpstrj", ".h5md")
    # The dump carries no units (LAMMPS lj units), so the file is written without them.
    with mda.Writer(converted, n_atoms=len(u.atoms), format="H5MD", positions=True,
                    velocities=True, convert_units=False) as writer:
        for _ in u.trajectory:
            writer.write(u.atoms)

    through_mda = gran.mda.VelocityCorrelation(u.atoms, dr=0.5).run(start=1).results
    traj = gran.open(converted)
    assert traj.n_frames == 31 and traj.file_dimension == 3
    through_file = gran.VelocityCorrelation(dr=0.5).compute_trajectory(traj, start=1)
    # The same float32 numbers reach the kernel both ways (the dump's text parsed by
    # MDAnalysis, stored as float32 in the H5MD file), so the results agree to rounding.
    for name in ("r", "pairs", "par", "perp", "par_over_T", "par_over_T_error", "perp_over_T"):
        np.testing.assert_allclose(getattr(through_mda, name), getattr(through_file, name),
                                   rtol=1e-12, atol=0, equal_nan=True, err_msg=name)
    assert through_mda.temperature == pytest.approx(through_file.temperature, rel=1e-12)
    # A real signal: contact correlations of an inelastic gas are positive and resolved.
    assert np.isfinite(through_mda.par_over_T).sum() > 20

    field_mda = gran.mda.FlowField(u.atoms, extent=4, lag_frames=2).run(start=1).results
    field_file = gran.FlowField(extent=4).compute_trajectory(traj, 2, start=1)
    np.testing.assert_allclose(field_mda.u_x, field_file.u_x, rtol=1e-12, atol=1e-15)
    assert field_mda.n_frames == field_file.n_frames == 28
