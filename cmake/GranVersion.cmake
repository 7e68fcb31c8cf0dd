# The software version and git commit stamped into every file gran writes.
execute_process(COMMAND git -C "${PROJECT_SOURCE_DIR}" rev-parse --short=12 HEAD
  OUTPUT_VARIABLE GRAN_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GRAN_GIT_COMMIT)
  set(GRAN_GIT_COMMIT "unknown")
endif()
