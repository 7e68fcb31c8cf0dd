# Snakemake profile: every job an sbatch job on a SLURM cluster, sized by the rule's resources
# (threads -> --cpus-per-task, mem_mb -> --mem, runtime in minutes -> --time), its state read
# with scontrol/squeue (status.py; no accounting needed). Use with
#   snakemake -s workflow/Snakefile --configfile CONFIG --directory OUT \
#             --profile workflow/profiles/slurm
# The job's output goes to OUT/logs/slurm/RULE-JOBID.out. Site options (partition, account)
# go into GRAN_SBATCH_OPTIONS, e.g. GRAN_SBATCH_OPTIONS="--partition=short --account=me".
# A failed job is submitted again up to restart-times times: a run stopped at its time limit
# continues from its last frame, with a --time of attempt x the estimate (the Snakefile).
cluster: >-
  mkdir -p logs/slurm &&
  sbatch --parsable $GRAN_SBATCH_OPTIONS
  --job-name=gran-{rule}
  --cpus-per-task={threads}
  --mem={resources.mem_mb}M
  --time={resources.runtime}
  --output=logs/slurm/{rule}-%j.out
cluster-status: status.py
cluster-cancel: scancel
jobs: 100
keep-going: true
latency-wait: 30
max-status-checks-per-second: 2
printshellcmds: true
rerun-incomplete: true
restart-times: 3
