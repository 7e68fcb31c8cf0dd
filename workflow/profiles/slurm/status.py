#!/usr/bin/python3
"""Snakemake --cluster-status for SLURM without accounting: prints success, failed or running
for the job id in argv[1] (sbatch --parsable's output, "ID" or "ID;CLUSTER"), from
`scontrol show job` and, for a job scontrol has already forgotten, `squeue`.

A job that neither knows has left the controller's memory (MinJobAge, 300 s by default) since
the last check: Snakemake checks every few seconds, so that job ended long ago without its
state being seen, which this script reports as failed rather than guess."""
import subprocess
import sys
import time

RUNNING = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED", "REQUEUE_HOLD",
           "REQUEUE_FED", "RESIZING", "SIGNALING", "STAGE_OUT", "STOPPED", "RESV_DEL_HOLD"}


def query(args):
    """stdout of a SLURM client; None when it failed, retried a few times for a busy controller."""
    for attempt in range(5):
        done = subprocess.run(args, capture_output=True, text=True)
        if done.returncode == 0:
            return done.stdout
        if "Invalid job id" in done.stderr:
            return ""
        time.sleep(2 * (attempt + 1))
    return None


def state(job):
    """(JobState, ExitCode) of the job; ExitCode is None where only squeue knows the job."""
    out = query(["scontrol", "--oneliner", "show", "job", job])
    if out:
        fields = dict(f.split("=", 1) for f in out.split() if "=" in f)
        if "JobState" in fields:
            return fields["JobState"], fields.get("ExitCode")
    out = query(["squeue", "--noheader", "--jobs", job, "--format=%T"])
    return (out.strip() if out else None), None


def main():
    job = sys.argv[1].split(";")[0]
    current, exit_code = state(job)
    # A job whose script ends by itself after its time limit, before SLURM's next limit check
    # (every 30 s) stops it, is TIMEOUT with exit code 0:0: its work is done, and reporting it
    # failed would make Snakemake delete the finished output and run it again. A job SLURM
    # stopped has a non-zero code (the signal, or gran-sim's 143).
    if current == "COMPLETED" or (current == "TIMEOUT" and exit_code == "0:0"):
        print("success")
    elif current in RUNNING:
        print("running")
    else:
        print("failed")


if __name__ == "__main__":
    main()
