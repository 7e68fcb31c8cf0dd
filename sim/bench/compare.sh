#!/bin/sh
# Speed of one benchmark binary against another, alternating in one run: round r runs both
# with the same arguments, OLD first in odd rounds and NEW first in even ones, and every line
# that reports a rate ("coll/s (CPU)" of gran-sim-bench, "collisions/s" of gran-bench-forcing)
# gives a ratio NEW / OLD per round, and so does gran-sim-bench's output cost ("write ...
# ms/frame", where a ratio below 1 means NEW writes faster). Prints the per-round ratios and
# their median per line.
# On a shared host the single rates swing with the neighbours' load; neighbouring runs swing
# together, so the median ratio is the figure to quote.
#
#   sim/bench/compare.sh OLD_BIN NEW_BIN ROUNDS [ARGUMENTS ...]
#
# e.g. sim/bench/compare.sh /path/old/gran-sim-bench build/release/bin/gran-sim-bench 7 200 1762
#      sim/bench/compare.sh OLD/gran-bench-forcing NEW/gran-bench-forcing 7 --particles 1762 white-noise
set -eu
if [ $# -lt 3 ]; then
  echo "usage: $0 OLD_BIN NEW_BIN ROUNDS [ARGUMENTS ...]" >&2
  exit 2
fi
old=$1
new=$2
rounds=$3
shift 3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The rates of one run, one line each: "label<TAB>collisions per CPU second".
rates() {
  "$@" | awk '
    / coll\/s \(CPU\)/ {
      for (k = 1; k <= NF; ++k) if ($k == "coll/s") { label = $1 " N=" $3; printf "%s\t%s\n", label, $(k - 1); break }
      for (k = 2; k < NF; ++k) if ($k == "write" && $(k + 2) == "ms/frame") { printf "%s write ms\t%s\n", label, $(k + 1); break }
    }
    / collisions\/s / { for (k = 1; k <= NF; ++k) if ($k == "collisions/s") { printf "%s N=%s\t%s\n", $1, $4, $(k - 1); break } }'
}

r=1
while [ "$r" -le "$rounds" ]; do
  if [ $((r % 2)) -eq 1 ]; then
    rates "$old" "$@" >"$work/old.$r"
    rates "$new" "$@" >"$work/new.$r"
  else
    rates "$new" "$@" >"$work/new.$r"
    rates "$old" "$@" >"$work/old.$r"
  fi
  paste "$work/old.$r" "$work/new.$r" |
    awk -F '\t' -v r="$r" '{ printf "round %d  %-22s old %.4g  new %.4g  new/old %.3f\n", r, $1, $2, $4, $4 / $2 }'
  r=$((r + 1))
done
for r in $(seq 1 "$rounds"); do
  paste "$work/old.$r" "$work/new.$r" | awk -F '\t' '{ printf "%s\t%.6f\n", $1, $4 / $2 }'
done | sort -t "$(printf '\t')" -k1,1 -k2,2n | awk -F '\t' '
  { ratio[$1, ++n[$1]] = $2; if (!($1 in seen)) { seen[$1] = 1; order[++labels] = $1 } }
  END {
    for (l = 1; l <= labels; ++l) {
      key = order[l]; m = n[key]
      median = m % 2 ? ratio[key, (m + 1) / 2] : (ratio[key, m / 2] + ratio[key, m / 2 + 1]) / 2
      printf "median new/old  %-22s %.3f  (%d rounds, range %.3f-%.3f)\n", key, median, m, ratio[key, 1], ratio[key, m]
    }
  }'
