#!/usr/bin/env bash
# The DAG of a sweep with seeds: workflow/config/boltzmann-sweep.yaml (7 values of K, 3 seeds
# each) as a dry run: 7 calibrations, 21 gran-sim runs with the seeds seed, seed+1, seed+2 of
# each state point, and each vortex analysis given its state point's 3 files with --ensemble,
# its frames and --threads.
source "$(dirname "$0")/lib.sh"
out=$(gran_snakemake --configfile "$SRC/workflow/config/boltzmann-sweep.yaml" --cores 2 \
      --directory "$WORK/dry" -n -p 2>&1) || fail "dry run failed: $out"
count() { grep -cE "$1" <<<"$out" || true; }
[[ $(count 'simulate.py --output runs/') -eq 21 ]] || fail "expected 21 gran-sim runs: $out"
[[ $(count '^ +wildcards: calibration=bath-K') -eq 7 ]] || fail "expected 7 calibrations"
for k in 1 2 4 8 12 16 24; do
  base=$((1000 + 100 * k))
  line=$(grep -E "^gran-analyze vortex .* -o results/vortex-K$k.h5" <<<"$out") || fail "no vortex analysis for K = $k"
  expected="gran-analyze vortex --ensemble runs/boltzmann-K$k/seed$base.h5md runs/boltzmann-K$k/seed$((base + 1)).h5md runs/boltzmann-K$k/seed$((base + 2)).h5md "
  [[ $line == "$expected"* ]] || fail "K = $k: '$line' is not '$expected...'"
  # The frames one run uses (every 2nd of 200), and snakemake's 2 cores as gran-analyze's threads.
  [[ $line == *" --frames 0:199:2 --progress 10 --threads 2 -o results/vortex-K$k.h5 "* ]] \
    || fail "K = $k: '$line' has not --frames 0:199:2 and --threads 2"
  grep -qE "simulate.py .* -- .*--bath-particles $k .*--seed $((base + 2))$" <<<"$out" || fail "K = $k: no run with seed $((base + 2))"
done
grep -q "sweep_summary" <<<"$out" || fail "no summary job"
[[ ! -e "$WORK/dry/runs" ]] || fail "a dry run made files"
# seeds: 1 gives no --ensemble
one=$(gran_snakemake --configfile "$SRC/tests/workflow/tiny-sweep.yaml" --cores 1 --directory "$WORK/dry1" -n -p 2>&1) \
  || fail "dry run failed: $one"
grep -q "^gran-analyze vortex  runs/boltzmann-K1/seed1100.h5md --extent" <<<"$one" || fail "seeds: 1: $one"
echo ok
