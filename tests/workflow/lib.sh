# Shared by the workflow tests: usage SCRIPT SOURCE_DIR BIN_DIR WORK_DIR. Runs snakemake on
# the source tree's workflow with gran's programs from BIN_DIR first on PATH.
set -euo pipefail
SRC=$1
BIN=$2
WORK=$3
export PATH="$BIN:$PATH"
rm -rf "$WORK"
mkdir -p "$WORK"

gran_snakemake() {
  snakemake -s "$SRC/workflow/Snakefile" "$@"
}

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# Fails unless trajectories $1 and $2 hold the same run bit for bit: h5diff of every frame
# (/particles), the per-frame series (/observables), the collision log (/events, when there is
# one) and the checkpoints (/checkpoint). /parameters is not compared: it holds the command
# line, and a resumed file its resume records. h5diff exits 0 for datasets of different
# extents ("not comparable"), which counts as different.
same_trajectory() {
  local group report
  for group in /particles /observables /events /checkpoint; do
    if [[ $group == /events ]] && ! h5ls "$1/events" > /dev/null 2>&1; then
      h5ls "$2/events" > /dev/null 2>&1 && fail "$2 has a collision log, $1 has none"
      continue
    fi
    report=$(h5diff "$1" "$2" "$group" "$group") || fail "$1 and $2 differ in $group: $report"
    ! grep -q "not comparable" <<<"$report" || fail "$1 and $2 differ in $group: $report"
  done
}

# Fails unless gran-analyze result files $1 and $2 hold the same tables bit for bit: h5diff of
# every dataset and attribute except /gran_result/provenance (command line, inputs, version).
same_result() {
  local report
  report=$(h5diff --exclude-path /gran_result/provenance "$1" "$2") || fail "$1 and $2 differ: $report"
  ! grep -q "not comparable" <<<"$report" || fail "$1 and $2 differ: $report"
}
