# The Snakemake workflow (workflow/): tiny configs end to end, bad configs, a failing run, an
# interrupted run continued, the DAG of a sweep with seeds, and the tiny sweep and a
# time-limited run on a one-node SLURM cluster started by the test; analyses split into part
# jobs and merged, against the same study unsplit.
# Each script takes the source tree, the directory of gran's programs and a scratch directory.
set(workflow_args ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/bin)
foreach(name e2e bad_config failing_run interrupt dry_run_seeds front_end split)
  add_test(NAME workflow.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh ${workflow_args} ${CMAKE_CURRENT_BINARY_DIR}/${name})
endforeach()
# The Ornstein-Zernike fit of the study's structure factors on synthetic bins (no programs).
add_test(NAME workflow.structure_fit
  COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_structure_fit.py)
# The sweep summary's power law, chi^2 and crossing of the reference (no programs).
add_test(NAME workflow.sweep_fit
  COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_fit.py)
# The report's caveat on error bars from few blocks and its numbers with errors (no programs).
add_test(NAME workflow.report_text
  COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_report_text.py)
# The fluctuating-hydrodynamics check of the paper report on a nearly elastic white-noise gas.
add_test(NAME workflow.driven_check
  COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_driven_check.py)
set_tests_properties(workflow.driven_check PROPERTIES
  ENVIRONMENT "GRAN_BIN=${PROJECT_BINARY_DIR}/bin;PYTHONPATH=${PROJECT_BINARY_DIR}/python")
# The SLURM profile's status script on the states scontrol reports (fake clients, no cluster).
add_test(NAME workflow.slurm_status
  COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm_status.py)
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

# The sweep report on a tiny sweep of constant restitution (sweep_report.sh), which leaves its
# study for gran-plot's parameter labels and axes (test_plot_parameters.py) and for report.html
# opened in headless Chromium without network (check_report_html.py: every figure loaded,
# every table rendered, a screenshot; and a page with a broken figure fails the check).
set(sweep_dir ${CMAKE_CURRENT_BINARY_DIR}/sweep_report)
add_test(NAME workflow.sweep_report
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_report.sh ${workflow_args} ${sweep_dir})
set_tests_properties(workflow.sweep_report PROPERTIES FIXTURES_SETUP sweep_study)
add_test(NAME workflow.plot_parameters
  COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_parameters.py)
set_tests_properties(workflow.plot_parameters PROPERTIES FIXTURES_REQUIRED sweep_study
  ENVIRONMENT "GRAN_SWEEP_DIR=${sweep_dir}/sweep")
add_test(NAME workflow.report_html
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_html.sh ${sweep_dir}/sweep ${CMAKE_CURRENT_BINARY_DIR}/report_html)
set_tests_properties(workflow.report_html PROPERTIES FIXTURES_REQUIRED sweep_study)
