#!/usr/bin/env bash
# The workflow end to end on tiny configs: the paper report (every rule: calibrations, runs,
# analyses, snapshot, figures, report.md showing its figures, report.html embedding them) and a
# sweep summary, whose jobs' logs hold progress lines; then a second invocation has nothing to
# do (Snakemake's up-to-date check replaces the old restart bookkeeping).
source "$(dirname "$0")/lib.sh"
TESTS="$SRC/tests/workflow"

gran_snakemake --configfile "$TESTS/tiny-paper.yaml" --cores 2 --keep-going --directory "$WORK/paper" report.md report.html
for section in "## 1. Box-size study" "### Fit G = a + b log2(L/L0)" "## 2. Elastic hard disks" \
               "## 3. Flow field around a particle" "## 4. Velocity structure factors" "## Run times" "## Sanity checks"; do
  grep -qF "$section" "$WORK/paper/report.md" || fail "report.md has no section '$section'"
done
for fig in fig1 fig2 fig4 fig7 snapshot-white-noise; do
  [[ -s "$WORK/paper/figures/$fig.png" ]] || fail "figures/$fig.png missing"
  grep -q "^!\[$fig: .*\](figures/$fig.png)\$" "$WORK/paper/report.md" || fail "report.md does not show figures/$fig.png"
done
[[ $(grep -o 'src="data:image/png;base64,' "$WORK/paper/report.html" | wc -l) -eq 5 ]] || fail "report.html does not embed the 5 figures"
# The run times are the last section, after the differences that refer to them as below.
[[ $(grep '^## ' "$WORK/paper/report.md" | tail -1) == "## Run times" ]] || fail "report.md does not end with its run times"
grep -q "| run | box-a seed100 | done |" "$WORK/paper/status.md" || fail "status.md does not list box-a as done"
! grep -q "FAILED" "$WORK/paper/status.md" || fail "status.md lists a failure"

gran_snakemake --configfile "$TESTS/tiny-sweep.yaml" --cores 2 --keep-going --directory "$WORK/sweep"
[[ -s "$WORK/sweep/figures/flow-ratio.png" ]] || fail "sweep figure missing"
grep -q "^| 1 | 1 |" "$WORK/sweep/summary.md" || fail "summary.md has no row for K = 1 with 1 seed"
grep -q "^| 4 | 1 |" "$WORK/sweep/summary.md" || fail "summary.md has no row for K = 4 with 1 seed"
[[ $(wc -l < "$WORK/sweep/summary.tsv") -eq 3 ]] || fail "summary.tsv should have a header and 2 rows"
# progress: 0 puts gran-sim's and gran-analyze's progress lines into the jobs' logs.
grep -q "^gran-sim: frame [0-9]*/8, t = .* collisions/s, ETA " "$WORK/sweep/logs/runs/boltzmann-K1/seed1100.log" \
  || fail "the run's log has no progress line: $(cat "$WORK/sweep/logs/runs/boltzmann-K1/seed1100.log")"
grep -q ": frame [0-9]* of [0-9]*, .* frames/s, ETA " "$WORK/sweep/logs/analyses/vortex-K1.log" \
  || fail "the analysis's log has no progress line: $(cat "$WORK/sweep/logs/analyses/vortex-K1.log")"

again=$(gran_snakemake --configfile "$TESTS/tiny-sweep.yaml" --cores 2 --directory "$WORK/sweep" -n 2>&1)
grep -q "Nothing to be done" <<<"$again" || fail "a second invocation would redo jobs: $again"

# The paper report showing the finished sweep (report: flow_sweep): only the report is redone.
echo "report: {flow_sweep: ../sweep}" > "$WORK/with-sweep.yaml"
gran_snakemake --configfile "$TESTS/tiny-paper.yaml" "$WORK/with-sweep.yaml" --cores 2 --directory "$WORK/paper" \
  report.md report.html
grep -qF "### Flow-field ratio against bath-particles" "$WORK/paper/report.md" || fail "report.md does not show the sweep's summary"
grep -qF "](../sweep/figures/flow-ratio.png)" "$WORK/paper/report.md" || fail "report.md does not show the sweep's figure"
[[ $(grep -o 'src="data:image/png;base64,' "$WORK/paper/report.html" | wc -l) -eq 6 ]] || fail "report.html does not embed the sweep's figure"
echo "report: {flow_sweep: ../nowhere}" > "$WORK/with-nothing.yaml"
missing=$(gran_snakemake --configfile "$TESTS/tiny-paper.yaml" "$WORK/with-nothing.yaml" --cores 2 \
  --directory "$WORK/paper" -n 2>&1) && fail "a missing flow_sweep was accepted"
grep -qF "report: flow_sweep" <<<"$missing" || fail "a missing flow_sweep is not named: $missing"
echo "ok"
