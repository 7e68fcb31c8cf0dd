#!/usr/bin/env bash
# A run that fails does not stop the rest of the sweep (--keep-going), and the end of the
# workflow names it: one state point of the tiny sweep gets an option gran-sim rejects when it
# starts (a kick without a white-noise bath), which the schema cannot know.
source "$(dirname "$0")/lib.sh"
TESTS="$SRC/tests/workflow"
printf '%s\n' 'runs: {elastic: {sim: {kick: 1.0}}}' > "$WORK/broken.yaml"
set +e
gran_snakemake --configfile "$TESTS/tiny-sweep.yaml" "$WORK/broken.yaml" --cores 2 --keep-going \
  --directory "$WORK/run" > "$WORK/snakemake.out" 2>&1
code=$?
set -e
[[ $code -ne 0 ]] || fail "snakemake exited 0 although a run failed"
status="$WORK/run/status.md"
[[ -f "$status" ]] || fail "no status.md"
grep -q "^- run elastic seed1500: logs/runs/elastic/seed1500.log: gran-sim: error: --kick" "$status" \
  || fail "status.md does not name the failed run: $(cat "$status")"
grep -q "run elastic seed1500: .*gran-sim: error" "$WORK/snakemake.out" || fail "the failure is not reported on stderr"
# everything that does not depend on the failed run finished
for f in runs/boltzmann-K1/seed1100.h5md runs/boltzmann-K4/seed1400.h5md summary.md figures/flow-ratio.png; do
  [[ -s "$WORK/run/$f" ]] || fail "$f missing: the failure stopped the rest of the sweep"
done
[[ $(grep -c "| FAILED |" "$status") -eq 1 ]] || fail "status.md should list exactly one failure"
echo ok
