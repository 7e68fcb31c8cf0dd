#!/usr/bin/env bash
# Bad configs fail before any job starts, with a message naming the offending key (also the
# analyses' threads and parts): each case is a small config merged over
# tests/workflow/tiny-sweep.yaml (Snakemake merges later --configfile's into earlier ones, key
# by key).
source "$(dirname "$0")/lib.sh"
TESTS="$SRC/tests/workflow"

check() {  # name, override YAML, text the message must contain
  local name=$1 override=$2 expect=$3 out code
  printf '%s\n' "$override" > "$WORK/$name.yaml"
  set +e
  out=$(gran_snakemake --configfile "$TESTS/tiny-sweep.yaml" "$WORK/$name.yaml" --cores 1 \
        --directory "$WORK/$name" 2>&1)
  code=$?
  set -e
  [[ $code -ne 0 ]] || fail "$name: snakemake exited 0"
  grep -qF -- "$expect" <<<"$out" || fail "$name: message does not name '$expect':
$out"
  [[ ! -e "$WORK/$name/runs" && ! -e "$WORK/$name/calibration" && ! -e "$WORK/$name/logs" ]] \
    || fail "$name: a job ran before the config was rejected"
  echo "ok $name: $(grep -m1 -F -- "$expect" <<<"$out")"
}

check unknown-key 'runs: {boltzmann-K1: {sim: {pakcing: 0.5}}}' \
  "config: runs: boltzmann-K1: sim: Additional properties are not allowed ('pakcing' was unexpected)"
check unknown-top-key 'sedes: 3' "config: 'sedes' does not match"
check missing-value 'runs: {boltzmann-K1: {seed: null}}' "config: runs: boltzmann-K1: seed: None is not of type 'integer'"
check packing 'runs: {boltzmann-K4: {sim: {packing: 0.95}}}' \
  "config: runs: boltzmann-K4: sim: packing: 0.95 is greater than or equal to the maximum of 0.9069"
check negative-seeds 'runs: {elastic: {seeds: -2}}' "config: runs: elastic: seeds: -2 is less than the minimum of 1"
check unknown-calibration 'runs: {boltzmann-K1: {sim: {bath-temperature: {calibrated: bath-K9}}}}' \
  "runs: boltzmann-K1: sim: bath-temperature: no calibration named 'bath-K9'"
check name-clash 'runs: {boltzmann_K1: {seed: 1, sim: {particles: 100}}}' \
  "config: runs: boltzmann_K1: too like 'boltzmann-K1'"
check one-part 'resources: {split_above: 0, split_parts: 1}' \
  "config: resources: split_parts: 1 is less than the minimum of 2"
check zero-threads 'resources: {analysis_threads: 0}' \
  "config: resources: analysis_threads: 0 is less than the minimum of 1"
