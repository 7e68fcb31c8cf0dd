# The Snakemake workflow (workflow/): tiny configs end to end, bad configs, a failing run, an
# interrupted run continued, the DAG of a sweep with seeds, and the tiny sweep and a
# time-limited run on a one-node SLURM cluster started by the test.
# Each script takes the source tree, the directory of gran's programs and a scratch directory.
set(workflow_args ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/bin)
foreach(name e2e bad_config failing_run interrupt dry_run_seeds front_end)
  add_test(NAME workflow.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh ${workflow_args} ${CMAKE_CURRENT_BINARY_DIR}/${name})
endforeach()
# The Ornstein-Zernike fit of the study's structure factors on synthetic bins (no programs).
add_test(NAME workflow.structure_fit
  COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_structure_fit.py)
# The cluster has two CPUs, and the test compares against a local run on two cores; its
# time-limited run takes minutes (SLURM limits are whole minutes).
add_test(NAME workflow.slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm.sh ${workflow_args} ${CMAKE_CURRENT_BINARY_DIR}/slurm)
set_tests_properties(workflow.slurm PROPERTIES RUN_SERIAL TRUE TIMEOUT 900)

# The quick version of the paper's study, end to end through snakemake; fails if a job or one
# of the report's sanity checks fails (paper_quick.sh).
add_test(NAME paper.quick
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paper_quick.sh ${workflow_args} ${CMAKE_CURRENT_BINARY_DIR}/paper-quick)
set_tests_properties(paper.quick PROPERTIES TIMEOUT 1500 RUN_SERIAL TRUE)
