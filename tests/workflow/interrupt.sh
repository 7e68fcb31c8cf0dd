#!/usr/bin/env bash
# An interrupted study keeps its runs: snakemake is stopped while gran-sim runs, by Ctrl-C
# (SIGINT to its process group, as a terminal sends it) and by SIGKILL of every process of the
# group (a killed session or machine); the next invocation continues the run from its last
# frame (a resume record in the file, from a frame > 0) and the result is bit-identical
# (same_trajectory: frames, observables, collision log, checkpoints) to an uninterrupted
# workflow. status.md names only files that exist. A job still writing the run (a lock held
# by another process) makes the next one fail, naming it. The report does not time a resumed
# run by its last attempt, even one whose last attempt had nothing left to do.
source "$(dirname "$0")/lib.sh"
RUN=runs/white-noise/seed700.h5md
UNFINISHED=unfinished/$RUN
# One white-noise run with a calibrated kick and a collision log, some seconds long.
cat > "$WORK/config.yaml" <<'EOF'
study: interrupt
calibrations:
  kick: {method: kick, seed: 70, target: 1.0,
         sim: {particles: 200, packing: 0.5, forcing: white-noise, target-temperature: 1.0, equilibrate: 5,
               frames: 2, frame-interval: 0.5}}
runs:
  white-noise: {seed: 700, sim: {particles: 400, packing: 0.5, forcing: white-noise, kick: {calibrated: kick},
                                 equilibrate: 20, frames: 100, frame-interval: 50, collision-log: 100}}
EOF
study() {
  gran_snakemake --configfile "$WORK/config.yaml" --cores 1 --directory "$@"
}

# Every `path` named in status.md exists.
check_status_names() {
  local status=$1/status.md path
  [[ -f $status ]] || fail "no $status"
  while IFS= read -r path; do
    [[ -e $1/$path ]] || fail "status.md names $path, which does not exist: $(cat "$status")"
  done < <(grep -o '`[^`]*`' "$status" | tr -d '`')
}

# "NAME SECONDS" of the run, as the paper report's run-time table gets it (scripts/results.py).
run_time() {
  (cd "$1" && /usr/bin/python3 -c "import sys; sys.path.insert(0, sys.argv[1]); import results
name, _, _, seconds = results.run_times(['$RUN'])[0]; print(name, 'None' if seconds is None else 'timed')" \
    "$SRC/workflow/scripts")
}

study "$WORK/whole" > "$WORK/whole.out" 2>&1 || fail "uninterrupted study failed: $(tail -n 20 "$WORK/whole.out")"
[[ -f $WORK/whole/$RUN && ! -e $WORK/whole/$UNFINISHED ]] || fail "the finished run was not moved to $RUN"
check_status_names "$WORK/whole"
[[ $(run_time "$WORK/whole") == "white-noise seed700 timed" ]] || fail "run time: $(run_time "$WORK/whole")"

# Starts the study in DIR in a process group of its own; returns when the run has written
# frame 0 (its unfinished file exists) and a second more. Its pid in $pid.
start_and_wait_for_frames() {
  local dir=$1
  setsid snakemake -s "$SRC/workflow/Snakefile" --configfile "$WORK/config.yaml" --cores 1 \
    --directory "$dir" > "$dir.out" 2>&1 &
  pid=$!
  for _ in $(seq 600); do
    [[ -f $dir/$UNFINISHED ]] && break
    kill -0 "$pid" 2> /dev/null || fail "the study ended before its run wrote frame 0: $(tail "$dir.out")"
    sleep 0.1
  done
  [[ -f $dir/$UNFINISHED ]] || fail "no $UNFINISHED after a minute"
  sleep 1
}

# Rerun, then the same trajectory as the uninterrupted study, continued from a frame > 0.
rerun_and_compare() {
  local dir=$1
  study "$dir" > "$dir.rerun.out" 2>&1 || fail "the rerun failed: $(tail -n 20 "$dir.rerun.out")"
  [[ -f $dir/$RUN && ! -e $dir/$UNFINISHED ]] || fail "$dir: the resumed run was not moved to $RUN"
  grep -q "gran workflow: continuing $UNFINISHED" "$dir/logs/runs/white-noise/seed700.log" \
    || fail "the rerun did not continue the run: $(cat "$dir/logs/runs/white-noise/seed700.log")"
  first=$(h5dump -d /parameters/resume/1/first_frame -y "$dir/$RUN" | awk '/^ *DATA {/ {getline; print $1}')
  [[ $first =~ ^[0-9]+$ && $first -gt 0 && $first -lt 100 ]] || fail "resume record first_frame '$first'"
  same_trajectory "$WORK/whole/$RUN" "$dir/$RUN"
  check_status_names "$dir"
  grep -q "| run | white-noise seed700 | done |" "$dir/status.md" || fail "$dir/status.md: $(cat "$dir/status.md")"
  # The report's run times: the benchmark timed only the last attempt, so the run is not timed.
  [[ $(run_time "$dir") == "white-noise seed700 (resumed) None" ]] || fail "run time of a resumed run: $(run_time "$dir")"
  echo "$dir: continued from frame $first, identical to the uninterrupted run"
}

# Ctrl-C: gran-sim closes its file, snakemake exits non-zero, the file stays for the rerun.
start_and_wait_for_frames "$WORK/sigint"
kill -INT -- "-$pid"
set +e
{ wait "$pid"; } 2> /dev/null
code=$?
set -e
[[ $code -ne 0 ]] || fail "snakemake exited 0 after Ctrl-C"
[[ ! -e $WORK/sigint/$RUN && -f $WORK/sigint/$UNFINISHED ]] || fail "after Ctrl-C: $(ls -R "$WORK/sigint")"
grep -q "stopped by signal 2 after .* frames" "$WORK/sigint/logs/runs/white-noise/seed700.log" \
  || fail "gran-sim did not stop cleanly: $(cat "$WORK/sigint/logs/runs/white-noise/seed700.log")"
check_status_names "$WORK/sigint"
grep -q "| run | white-noise seed700 | interrupted | \`$UNFINISHED\` |" "$WORK/sigint/status.md" \
  || fail "status.md does not list the run as interrupted: $(cat "$WORK/sigint/status.md")"
rerun_and_compare "$WORK/sigint"

# SIGKILL of snakemake and everything it started: no clean close, snakemake's lock stays
# (the next invocation needs --unlock, as Snakemake says), the finished frames are continued.
start_and_wait_for_frames "$WORK/sigkill"
kill -KILL -- "-$pid"
set +e
{ wait "$pid"; } 2> /dev/null
set -e
for _ in $(seq 100); do  # the group's other processes (shell, simulate.py, gran-sim) go too
  pgrep -g "$pid" > /dev/null || break
  sleep 0.1
done
! pgrep -g "$pid" > /dev/null || fail "processes of the killed group still run"
[[ ! -e $WORK/sigkill/$RUN && -f $WORK/sigkill/$UNFINISHED ]] || fail "after SIGKILL: $(ls -R "$WORK/sigkill")"
study "$WORK/sigkill" --unlock > "$WORK/sigkill.unlock.out" 2>&1 || fail "--unlock failed"
rerun_and_compare "$WORK/sigkill"

# An unfinished file of another configuration (here another kick) is not continued: gran-sim
# refuses it, and the run starts afresh, the same as the uninterrupted one.
mkdir -p "$WORK/changed/$(dirname "$UNFINISHED")"
gran-sim --particles 400 --packing 0.5 --forcing white-noise --kick 0.5 --equilibrate 20 --frames 3 \
  --frame-interval 50 --collision-log 100 --seed 700 --quiet -o "$WORK/changed/$UNFINISHED" || fail "gran-sim failed"
study "$WORK/changed" > "$WORK/changed.out" 2>&1 || fail "study over a foreign unfinished file failed: $(tail "$WORK/changed.out")"
grep -q "cannot be continued: the configuration differs .*starting the run afresh" "$WORK/changed/logs/runs/white-noise/seed700.log" \
  || fail "no fresh start: $(cat "$WORK/changed/logs/runs/white-noise/seed700.log")"
same_trajectory "$WORK/whole/$RUN" "$WORK/changed/$RUN"
[[ $(run_time "$WORK/changed") == "white-noise seed700 timed" ]] || fail "the fresh run has a resume record"

# Stopped after gran-sim wrote the last frame but before the rename: the next job has nothing
# to run and its benchmark times almost nothing, so the report does not time the run either.
mkdir -p "$WORK/complete/$(dirname "$UNFINISHED")"
cp "$WORK/whole/$RUN" "$WORK/complete/$UNFINISHED"
study "$WORK/complete" > "$WORK/complete.out" 2>&1 || fail "study over a complete unfinished file failed: $(tail "$WORK/complete.out")"
grep -q "nothing to do" "$WORK/complete/logs/runs/white-noise/seed700.log" \
  || fail "gran-sim ran again: $(cat "$WORK/complete/logs/runs/white-noise/seed700.log")"
same_trajectory "$WORK/whole/$RUN" "$WORK/complete/$RUN"
[[ $(run_time "$WORK/complete") == "white-noise seed700 (resumed) None" ]] \
  || fail "run time of a run finished by an earlier attempt: $(run_time "$WORK/complete")"

# A job still writing the file (here: a process holding its lock) is not joined by another.
mkdir -p "$WORK/locked/$(dirname "$UNFINISHED")"
(exec 9> "$WORK/locked/$UNFINISHED.job-lock" && flock 9 && exec sleep 60) &
holder=$!
for _ in $(seq 50); do [[ -e $WORK/locked/$UNFINISHED.job-lock ]] && break; sleep 0.1; done
set +e
study "$WORK/locked" > "$WORK/locked.out" 2>&1
code=$?
set -e
kill "$holder"
wait "$holder" 2> /dev/null || true
[[ $code -ne 0 ]] || fail "a second writer of $UNFINISHED was started"
grep -q "^- run white-noise seed700: .*$UNFINISHED is being written by another job" "$WORK/locked/status.md" \
  || fail "status.md does not say why: $(cat "$WORK/locked/status.md")"
check_status_names "$WORK/locked"
echo ok
