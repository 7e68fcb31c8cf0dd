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
    out = query(["scontrol", "--oneliner", "show", "job", job])
    if out:
        for field in out.split():
            if field.startswith("JobState="):
                return field.split("=", 1)[1]
    out = query(["squeue", "--noheader", "--jobs", job, "--format=%T"])
    return out.strip() if out else None


def main():
    job = sys.argv[1].split(";")[0]
    current = state(job)
    if current == "COMPLETED":
        print("success")
    elif current in RUNNING:
        print("running")
    else:
        print("failed")


if __name__ == "__main__":
    main()
