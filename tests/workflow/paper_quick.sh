#!/usr/bin/env bash
# The quick version of the paper's study through the workflow, from scratch: gran-sim ->
# gran-analyze -> gran-plot -> report.md. Snakemake exits non-zero if a job fails or if one of
# the report's sanity checks fails (G below the elastic value in every box, <v1par v2par>
# positive at contact, the white-noise flow-field ratio at least 5x the elastic one).
source "$(dirname "$0")/lib.sh"
gran_snakemake --configfile "$SRC/workflow/config/paper-quick.yaml" --cores 2 --keep-going --directory "$WORK"
[[ -s "$WORK/report.md" ]] || fail "no report.md"
echo "ok: $WORK/report.md"
