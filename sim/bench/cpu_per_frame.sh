#!/bin/sh
# CPU seconds per written frame of one gran-sim against another, alternating in one run: each
# round runs OLD then NEW, each twice with the same arguments (SHORT and LONG frames, frames
# 0.0001 sigma/v0 apart so that writing dominates), and prints (CPU of the long run - CPU of
# the short one) / (LONG - SHORT) in ms per frame. CPU time is user + system of gran-sim alone
# (GNU time, 10 ms resolution), so choose LONG - SHORT large enough. Quote the median of the
# per-round ratios NEW / OLD: on a shared host neighbouring runs swing together.
#
#   sim/bench/cpu_per_frame.sh OLD_GRAN_SIM NEW_GRAN_SIM N SHORT LONG ROUNDS
#
# e.g. sim/bench/cpu_per_frame.sh /path/old/gran-sim build/release/bin/gran-sim 1762 20 220 5
set -eu
if [ $# -ne 6 ]; then
  echo "usage: $0 OLD_GRAN_SIM NEW_GRAN_SIM N SHORT LONG ROUNDS" >&2
  exit 2
fi
old=$1 new=$2 n=$3 short=$4 long=$5 rounds=$6
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cpu_seconds() {  # gran-sim binary, frames
  rm -f "$work/run.h5md"
  /usr/bin/time -f "%U %S" -o "$work/time" "$1" --particles "$n" --packing 0.5 --frames "$2" \
    --frame-interval 0.0001 --equilibrate 0.01 --seed 5 -q -o "$work/run.h5md" < /dev/null
  awk '{print $1 + $2}' "$work/time"
}
for r in $(seq 1 "$rounds"); do
  for which in old new; do
    if [ "$which" = old ]; then bin=$old; else bin=$new; fi
    a=$(cpu_seconds "$bin" "$short")
    c=$(cpu_seconds "$bin" "$long")
    echo "round $r $which N=$n ms/frame $(awk -v a="$a" -v c="$c" -v f=$((long - short)) \
      'BEGIN { printf "%.3f", (c - a) * 1000 / f }')"
  done
done
