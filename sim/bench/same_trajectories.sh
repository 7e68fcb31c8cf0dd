#!/bin/sh
# Runs the same gran-sim cases with two builds and checks that the trajectories are identical
# (h5diff of /particles, /observables and /events, every collision logged): for changes that
# must not alter a single bit, such as the engine's speed work.
#
#   sim/bench/same_trajectories.sh OLD_GRAN_SIM NEW_GRAN_SIM [N ...]
#
# Default N: 1762 and 28192 (above the look-ahead's threshold, so it is on). Each bath: elastic
# and inelastic undriven, white noise (with and without drift removal), Boltzmann, accelerated.
# Exit status 0 if every case is identical, 1 otherwise.
set -u
[ $# -ge 2 ] || { echo "usage: $0 OLD_GRAN_SIM NEW_GRAN_SIM [N ...]" >&2; exit 2; }
old=$1 new=$2
shift 2
sizes=${*:-"1762 28192"}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for n in $sizes; do
  while read -r name options; do
    common="--particles $n --packing 0.5 --equilibrate 10 --frames 6 --frame-interval 0.5 \
--seed 11 --collision-log all --quiet"
    # shellcheck disable=SC2086 # options are words
    if ! "$old" $common $options -o "$work/old.h5md" || ! "$new" $common $options -o "$work/new.h5md"; then
      echo "N = $n $name: a run failed"
      status=1
      continue
    fi
    verdict=
    for group in /particles /observables /events; do
      # h5diff exits 0 for datasets of different extents ("not comparable"): both count.
      if ! report=$(h5diff "$work/old.h5md" "$work/new.h5md" "$group" "$group") ||
        printf '%s' "$report" | grep -q "not comparable"; then
        verdict="$verdict DIFFERENT in $group"
        status=1
      fi
    done
    echo "N = $n $name: ${verdict:-identical}"
    rm -f "$work/old.h5md" "$work/new.h5md"
  done <<CASES
elastic --restitution elastic --forcing none
cooling --restitution paper --forcing none
white-noise --forcing white-noise --kick 0.5
white-noise-no-drift --forcing white-noise --kick 0.5 --remove-drift
boltzmann --forcing boltzmann --bath-particles 2 --bath-temperature 1.0
accelerated --forcing accelerated --acceleration 0.5
CASES
done
exit $status
