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
