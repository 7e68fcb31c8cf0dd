#!/usr/bin/env bash
# The workflow on a real SLURM cluster: starts a one-node SLURM (Debian's munge, slurmctld,
# slurmd; as root, no systemd, everything in a temporary directory, loopback only), runs the
# tiny sweep through workflow/profiles/slurm, and checks that every trajectory is
# bit-identical (same_trajectory in lib.sh) to the same sweep run locally; then analyses split
# into part jobs of 2 CPUs each and merged, equal to the same study run locally unsplit
# (same_result); then one run longer
# than its time limit, stopped by SLURM and continued by the resubmitted job. The
# daemons this script started are stopped by their pids, also when it fails. A cluster that
# does not start is a failure, not a skip.
source "$(dirname "$0")/lib.sh"
CONFIG="$SRC/tests/workflow/tiny-sweep.yaml"

[[ $(id -u) -eq 0 ]] || fail "needs root (munged runs as user munge, the SLURM daemons as root)"
for program in /usr/sbin/munged /usr/sbin/slurmctld /usr/sbin/slurmd sbatch squeue scontrol h5diff; do
  command -v "$program" > /dev/null || fail "$program missing (bash .ci/install-deps installs it)"
done
[[ -r /etc/munge/munge.key ]] || fail "/etc/munge/munge.key missing (the munge package creates it)"

# The cluster's files: in /tmp, because munged refuses a socket below directories others
# could write or it cannot reach (the build tree may be either).
D=$(mktemp -d /tmp/gran-slurm.XXXXXX)
chmod 755 "$D"
mkdir -p "$D/munge" "$D/state" "$D/spool"
chown munge:munge "$D/munge"
chmod 755 "$D/munge"
PIDS=()

stop_cluster() {
  local code=$?
  set +e
  if [[ -n ${SLURM_CONF:-} ]] && [[ -f "$D/slurmctld.pid" ]]; then
    squeue --noheader --format=%i 2> /dev/null | xargs -r scancel 2> /dev/null
  fi
  for pidfile in "$D/slurmd.pid" "$D/slurmctld.pid" "$D/munge/munged.pid"; do
    [[ -s $pidfile ]] && PIDS+=("$(cat "$pidfile")")
  done
  for pid in "${PIDS[@]}"; do
    kill "$pid" 2> /dev/null
  done
  for pid in "${PIDS[@]}"; do  # wait for each to go, then insist
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2> /dev/null && kill -9 "$pid" 2> /dev/null
  done
  if [[ $code -ne 0 ]]; then
    for log in "$D/slurmctld.log" "$D/slurmd.log" "$D/munge/munged.log"; do
      [[ -f $log ]] && { echo "--- $log (tail)"; tail -n 20 "$log"; }
    done
  fi
  rm -rf "$D"
  exit $code
}
trap stop_cluster EXIT

# Two free loopback ports for slurmctld and slurmd, away from SLURM's defaults (6817/6818).
read -r CTLD_PORT SLURMD_PORT < <(/usr/bin/python3 -c '
import random, socket
ports = []
while len(ports) < 2:
    port = random.randrange(30000, 40000)
    with socket.socket() as s:
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            continue
    if port not in ports:
        ports.append(port)
print(*ports)')

su -s /bin/sh munge -c "/usr/sbin/munged --socket=$D/munge/munge.socket --pid-file=$D/munge/munged.pid \
  --log-file=$D/munge/munged.log --seed-file=$D/munge/munged.seed" || fail "munged did not start"
munge --socket="$D/munge/munge.socket" -n | unmunge --socket="$D/munge/munge.socket" | grep -q "STATUS: *Success" \
  || fail "munge does not authenticate"

NODE=$(hostname)
MEMORY=$(awk '/MemTotal/ {m = int($2 / 1024 * 0.8); print (m < 8000 ? m : 8000)}' /proc/meminfo)
cat > "$D/slurm.conf" <<EOF
ClusterName=gran-test
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$D/munge/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldLogFile=$D/slurmctld.log
SlurmdLogFile=$D/slurmd.log
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MinJobAge=600
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=2 RealMemory=$MEMORY State=UNKNOWN
PartitionName=main Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
# SLURM 24 starts a cgroup plugin in slurmd unless cgroup.conf disables it; this cluster tracks
# processes without cgroups (proctrack/linuxproc, task/none), and a chroot may have none mounted.
slurm_major=$(/usr/sbin/slurmd -V | sed -E 's/^[^0-9]*([0-9]+)\..*/\1/')
((slurm_major < 24)) || echo "CgroupPlugin=disabled" > "$D/cgroup.conf"
export SLURM_CONF="$D/slurm.conf"
/usr/sbin/slurmctld || fail "slurmctld did not start"
/usr/sbin/slurmd -N "$NODE" || fail "slurmd did not start"
for _ in $(seq 60); do
  [[ $(sinfo --noheader --format=%t 2> /dev/null) == idle ]] && break
  sleep 0.5
done
[[ $(sinfo --noheader --format=%t) == idle ]] || fail "the node is not idle: $(sinfo 2>&1)"
echo "one-node SLURM up: node $NODE, ports $CTLD_PORT/$SLURMD_PORT"

gran_snakemake --configfile "$CONFIG" --cores 2 --directory "$WORK/local" > "$WORK/local.out" 2>&1 \
  || fail "local run failed: $(tail -n 30 "$WORK/local.out")"
gran_snakemake --configfile "$CONFIG" --profile "$SRC/workflow/profiles/slurm" --jobs 2 --cores 1 \
  --directory "$WORK/cluster" > "$WORK/cluster.out" 2>&1 \
  || fail "run through the SLURM profile failed: $(tail -n 40 "$WORK/cluster.out")"

# Every job but the local rules ran as a SLURM job, and finished as one.
submitted=$(grep -c "^Submitted job .* with external jobid" "$WORK/cluster.out" || true)
expected=$(( $(ls "$WORK"/local/calibration/*.value "$WORK"/local/runs/*/*.h5md "$WORK"/local/results/*.h5 | wc -l) ))
[[ $submitted -ge 5 && $submitted -eq $expected ]] \
  || fail "$submitted jobs went to SLURM, expected $expected: $(cat "$WORK/cluster.out")"
[[ $(ls "$WORK/cluster/logs/slurm" | wc -l) -eq $submitted ]] || fail "a SLURM job wrote no output file"

compared=0
while IFS= read -r file; do
  relative=${file#"$WORK/local/"}
  [[ -f "$WORK/cluster/$relative" ]] || fail "$relative: not made on the cluster"
  same_trajectory "$file" "$WORK/cluster/$relative"
  compared=$((compared + 1))
done < <(find "$WORK/local/runs" "$WORK/local/calibration" -name '*.h5md' | sort)
[[ $compared -ge 5 ]] || fail "only $compared trajectories compared"
for value in "$WORK"/local/calibration/*.value; do
  cmp -s "$value" "$WORK/cluster/calibration/$(basename "$value")" || fail "$(basename "$value") differs"
done
cmp -s "$WORK/local/summary.tsv" "$WORK/cluster/summary.tsv" || fail "summary.tsv differs"
echo "sweep: $submitted SLURM jobs, $compared trajectories bit-identical to the local run"

# Analyses split into parts on the cluster: tiny-split.yaml with split_above 0 and 2 parts, so
# that corr, structure and vortex each run as 2 part jobs and a merge job, every one its own
# SLURM job given 2 CPUs (--cores 2: the threads of each analysis job, its --cpus-per-task).
# The merged results equal those of the same study run locally and unsplit.
SPLIT_CONFIG="$SRC/tests/workflow/tiny-split.yaml"
echo "resources: {split_above: 0, split_parts: 2}" > "$WORK/split.yaml"
gran_snakemake --configfile "$SPLIT_CONFIG" --cores 2 --directory "$WORK/local-split" > "$WORK/local-split.out" 2>&1 \
  || fail "local unsplit study failed: $(tail -n 30 "$WORK/local-split.out")"
gran_snakemake --configfile "$SPLIT_CONFIG" "$WORK/split.yaml" --profile "$SRC/workflow/profiles/slurm" --jobs 4 \
  --cores 2 --directory "$WORK/cluster-split" > "$WORK/cluster-split.out" 2>&1 \
  || fail "split study through the SLURM profile failed: $(tail -n 40 "$WORK/cluster-split.out")"
part_jobs=("$WORK"/cluster-split/logs/slurm/analyze_part-*.out)
merge_jobs=("$WORK"/cluster-split/logs/slurm/merge-*.out)
[[ ${#part_jobs[@]} -eq 6 && ${#merge_jobs[@]} -eq 3 ]] \
  || fail "expected 6 part and 3 merge SLURM jobs, found ${#part_jobs[@]} and ${#merge_jobs[@]}: $(ls "$WORK/cluster-split/logs/slurm")"
for out in "${part_jobs[@]}" "${merge_jobs[@]}"; do
  job=${out##*-}
  job=${job%.out}
  scontrol --oneliner show job "$job" | grep -q " NumCPUs=2 " || fail "SLURM job $job ($out) did not get 2 CPUs: \
$(scontrol --oneliner show job "$job")"
done
[[ $(grep -cE -- "^gran-analyze (corr|structure|vortex) .*--threads 2 --frames [0-9]+:[0-9]+:[0-9]+ --partial " \
     "$WORK/cluster-split.out") -eq 6 ]] || fail "the part jobs' commands lack --threads 2: $(cat "$WORK/cluster-split.out")"
for name in corr structure vortex corr-mixed collisions; do
  same_result "$WORK/local-split/results/$name.h5" "$WORK/cluster-split/results/$name.h5"
done
echo "split: ${#part_jobs[@]} part and ${#merge_jobs[@]} merge SLURM jobs of 2 CPUs each, results equal to the local unsplit study's"

# A run longer than its time limit: the job gets --time=1 (minimum_minutes 1, a collision rate
# that makes every estimate shorter), SLURM stops it (SIGTERM; gran-sim closes its file), and
# the profile's resubmission (attempt 2: --time=2) continues it from its last frame. SLURM
# limits are whole minutes, checked every 30 s, so the job is stopped 60-90 s after it starts:
# the run is made about 150 s long from this machine's speed, measured here.
LONG="$WORK/long.yaml"
SIM=(--particles 1000 --packing 0.5 --forcing boltzmann --bath-temperature 1.0 --equilibrate 20
     --frame-interval 200 --collision-log none)
start=$(date +%s%N)
gran-sim "${SIM[@]}" --frames 8 --seed 900 --quiet -o "$WORK/speed.h5md" || fail "speed run failed"
milliseconds=$((($(date +%s%N) - start) / 1000000))
frames=$((8 * 150000 / (milliseconds > 1 ? milliseconds : 1)))
((frames > 8)) || frames=8
cat > "$LONG" <<EOF
study: time-limit
runs:
  boltzmann: {seed: 900, sim: {particles: 1000, packing: 0.5, forcing: boltzmann, bath-temperature: 1.0,
                               equilibrate: 20, frame-interval: 200, collision-log: none, frames: $frames}}
resources: {minimum_minutes: 1, collisions_per_second: 1.0e+12}
EOF
echo "time limit: 8 frames took $milliseconds ms; the run has $frames frames"
gran_snakemake --configfile "$LONG" --cores 1 --directory "$WORK/local-long" > "$WORK/local-long.out" 2>&1 &
local_pid=$!
cluster_code=0
gran_snakemake --configfile "$LONG" --profile "$SRC/workflow/profiles/slurm" --jobs 1 --cores 1 \
  --directory "$WORK/cluster-long" > "$WORK/cluster-long.out" 2>&1 || cluster_code=$?
wait "$local_pid" || fail "local long run failed: $(tail -n 20 "$WORK/local-long.out")"
((cluster_code == 0)) || fail "the time-limited study failed: $(tail -n 40 "$WORK/cluster-long.out")"
timed_out=$(grep -l "DUE TO TIME LIMIT" "$WORK"/cluster-long/logs/slurm/*.out | wc -l)
((timed_out >= 1)) || fail "no job reached its time limit (the run was faster than measured?): \
$(cat "$WORK"/cluster-long/logs/slurm/*.out)"
RUN=runs/boltzmann/seed900.h5md
grep -q "gran workflow: continuing unfinished/$RUN" "$WORK/cluster-long/logs/runs/boltzmann/seed900.log" \
  || fail "the last attempt did not continue the run: $(cat "$WORK/cluster-long/logs/runs/boltzmann/seed900.log")"
h5ls "$WORK/cluster-long/$RUN/parameters/resume/1" > /dev/null 2>&1 || fail "$RUN has no resume record"
same_trajectory "$WORK/local-long/$RUN" "$WORK/cluster-long/$RUN"
grep -q "| run | boltzmann seed900 | done |" "$WORK/cluster-long/status.md" \
  || fail "status.md: $(cat "$WORK/cluster-long/status.md")"
echo "ok: $submitted SLURM jobs, $compared trajectories bit-identical to the local run; split analyses" \
  "equal to unsplit ones; a run stopped at its time limit $timed_out time(s) and continued is identical to the local run"
