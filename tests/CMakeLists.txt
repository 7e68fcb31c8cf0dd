include(GoogleTest)

# Python checks (MDAnalysis, h5py) run with ${GRAN_PYTHON}, set at the top level.

add_subdirectory(formats)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(workflow)  # the Snakemake workflow, its SLURM profile, and paper.quick
add_subdirectory(hostile)
add_subdirectory(cli)  # misspelt options and keys, missing files, exit codes
add_subdirectory(python_install)  # pip install . (pyproject.toml) and the Python tests on it
