#!/usr/bin/env bash
# Analyses split into part jobs (resources: split_above, split_parts) on tiny-split.yaml. The
# dry run shows --threads on every threaded analysis command, the one-run --frames of the
# unsplit study, the part jobs' contiguous --frames pieces and the merge jobs, and says which
# analysis cannot be split. Then the study is run unsplit and split: every part job ran (its
# part file and log, snakemake --summary's rule), and each merged result equals the unsplit
# one bit for bit apart from its provenance (h5diff of every dataset and attribute, so also
# frame_selection and frames_used); the figure of a split analysis is made as before.
source "$(dirname "$0")/lib.sh"
CONFIG="$SRC/tests/workflow/tiny-split.yaml"
SPLIT="$WORK/split.yaml"
echo "resources: {split_above: 0, split_parts: 3}" > "$SPLIT"

# Unsplit: one job per analysis, with snakemake's 2 cores as threads, and the frames one run uses.
dry=$(gran_snakemake --configfile "$CONFIG" --cores 2 --directory "$WORK/unsplit" -n -p 2>&1) || fail "dry run failed: $dry"
for expected in "gran-analyze corr --ensemble runs/pair/seed40.h5md runs/pair/seed41.h5md runs/single/seed50.h5md --blocks 3 --frames 0:12:1 --progress 10 --threads 2 -o results/corr.h5" \
                "gran-analyze vortex  runs/long/seed60.h5md --extent 5 --bin 1 --lag 0.0 0.5 --frames 0:229:3 --progress 10 --threads 2 -o results/vortex.h5" \
                "gran-analyze corr  runs/single/seed50.h5md runs/long/seed60.h5md --blocks 3 --progress 10 --threads 2 -o results/corr-mixed.h5" \
                "gran-analyze collisions  runs/single/seed50.h5md --progress 10 --threads 2 -o results/collisions.h5"; do
  grep -qF "$expected" <<<"$dry" || fail "the unsplit dry run has no '$expected': $dry"
done
! grep -q "analyze_part\|gran-analyze merge" <<<"$dry" || fail "the unsplit dry run has part or merge jobs: $dry"

# Split: 3 parts each of corr, structure (12 frames) and vortex (every 3rd of 230 frames).
dry=$(gran_snakemake --configfile "$CONFIG" "$SPLIT" --cores 2 --directory "$WORK/split" -n -p 2>&1) || fail "dry run failed: $dry"
echo "$dry" > "$WORK/split-dry-run.out"
for name in corr structure; do
  for frames in 0:4:1 4:8:1 8:12:1; do
    k=$(( ${frames%%:*} / 4 ))
    grep -qE "^gran-analyze $name --ensemble runs/pair/seed40.h5md runs/pair/seed41.h5md runs/single/seed50.h5md --blocks 3 --progress 10 --threads 2 --frames $frames --partial -o parts/$name/part$k.h5 " <<<"$dry" \
      || fail "no part job $k of $name with --frames $frames: $dry"
  done
  grep -qF "gran-analyze merge parts/$name/part0.h5 parts/$name/part1.h5 parts/$name/part2.h5 --progress 10 --threads 2 -o results/$name.h5" <<<"$dry" \
    || fail "no merge job of $name: $dry"
done
k=0
for frames in 0:73:3 75:151:3 153:229:3; do
  grep -qF "gran-analyze vortex  runs/long/seed60.h5md --extent 5 --bin 1 --lag 0.0 0.5 --progress 10 --threads 2 --frames $frames --partial -o parts/vortex/part$k.h5" <<<"$dry" \
    || fail "no vortex part job $k with --frames $frames: $dry"
  k=$((k + 1))
done
grep -qF "gran workflow: analysis corr-mixed runs as one job (not split): its runs have different frames (12, 230)" <<<"$dry" \
  || fail "the dry run does not say why corr-mixed is not split: $dry"
jobs() { grep -m1 -E "^$1 " <<<"$dry" | awk '{print $2}'; }  # the count in the job stats
[[ $(jobs analyze_part) -eq 9 && $(jobs merge) -eq 3 && $(jobs analyze) -eq 2 ]] \
  || fail "expected 9 part jobs, 3 merge jobs and 2 analyze jobs: $dry"

gran_snakemake --configfile "$CONFIG" --cores 2 --directory "$WORK/unsplit" > "$WORK/unsplit.out" 2>&1 \
  || fail "unsplit study failed: $(tail -n 30 "$WORK/unsplit.out")"
gran_snakemake --configfile "$CONFIG" "$SPLIT" --cores 2 --directory "$WORK/split" > "$WORK/split.out" 2>&1 \
  || fail "split study failed: $(tail -n 30 "$WORK/split.out")"

summary=$(gran_snakemake --configfile "$CONFIG" "$SPLIT" --cores 2 --directory "$WORK/split" --summary 2> /dev/null | cut -f1,3)
for name in corr structure vortex; do
  for k in 0 1 2; do
    grep -qxF "parts/$name/part$k.h5	analyze_part" <<<"$summary" || fail "parts/$name/part$k.h5 not made by analyze_part: $summary"
    grep -q "wrote parts/$name/part$k.h5 (partial result: " "$WORK/split/logs/analyses/$name/part$k.log" \
      || fail "part $k of $name: $(cat "$WORK/split/logs/analyses/$name/part$k.log")"
  done
  grep -qxF "results/$name.h5	merge" <<<"$summary" || fail "results/$name.h5 not made by merge: $summary"
  grep -q "| analysis part | $name part2 | done |" "$WORK/split/status.md" || fail "status.md: $(cat "$WORK/split/status.md")"
done
grep -qxF "results/corr-mixed.h5	analyze" <<<"$summary" || fail "corr-mixed was not one analyze job: $summary"
for name in corr structure vortex corr-mixed collisions; do
  same_result "$WORK/unsplit/results/$name.h5" "$WORK/split/results/$name.h5"
done
[[ -s "$WORK/split/figures/corr-figure.png" ]] || fail "the figure of the split corr was not made"

again=$(gran_snakemake --configfile "$CONFIG" "$SPLIT" --cores 2 --directory "$WORK/split" -n 2>&1)
grep -q "Nothing to be done" <<<"$again" || fail "a second invocation would redo jobs: $again"
echo "ok: 9 part jobs and 3 merges, results equal to the unsplit study's"
