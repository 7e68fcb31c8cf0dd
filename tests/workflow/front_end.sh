#!/usr/bin/env bash
# gran-paper is a front end over snakemake: --quick --out DIR is the workflow on
# config/paper-quick.yaml in DIR, and further options go to snakemake (here -n, a dry run).
source "$(dirname "$0")/lib.sh"
out=$("$SRC/analysis/pipeline/gran-paper" --quick --bin "$BIN" --out "$WORK/quick" --jobs 2 -n -p 2>&1) \
  || fail "gran-paper --quick -n failed: $out"
grep -q -- "--configfile $SRC/workflow/config/paper-quick.yaml --cores 2 --keep-going --directory $WORK/quick -n -p" <<<"$out" \
  || fail "not the workflow's command: $out"
grep -q "simulate.py --output runs/box-L210.4/seed102.h5md .* -- .*--seed 102$" <<<"$out" || fail "no box-L210.4 run in the dry run: $out"
[[ ! -e "$WORK/quick/runs" ]] || fail "the dry run made files"
set +e
"$SRC/analysis/pipeline/gran-paper" --bin "$WORK/nowhere" --out "$WORK/x" > "$WORK/bad.out" 2>&1
code=$?
set -e
[[ $code -ne 0 ]] && grep -q -- "--bin $WORK/nowhere: no gran-sim" "$WORK/bad.out" || fail "bad --bin: $(cat "$WORK/bad.out")"
echo ok
