"""status.md, written at the end of every invocation of the workflow (its onsuccess and onerror
handlers): every job of the study with its output and whether it is made, interrupted, failed
or not run.

A run was interrupted when its output is missing but its unfinished file exists
(study.unfinished_file: scripts/simulate.py keeps the finished frames there, and the next
invocation continues it). Any other job failed when its output is missing but its log exists
(the job started: Snakemake removes the output of a failed job and keeps its log); it was not
run when neither exists (one of its inputs failed, or the invocation stopped first).

Only files that exist are named as `path`; a file not made is given as (path: not made)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study  # noqa: E402


def jobs(config, run_files, parts):
    """(kind, name, output, log) of every job the config defines; parts(NAME) is the number of
    part jobs of analysis NAME (0: it runs as one job)."""
    out = []
    for name in config["calibrations"]:
        out.append(("calibration", name, f"calibration/{name}.value", f"logs/calibration/{name}.log"))
    for point, spec in config["runs"].items():
        for path in run_files(point):
            seed = os.path.basename(path)[:-len(".h5md")]
            out.append(("run", f"{point} {seed}", path, f"logs/runs/{point}/{seed}.log"))
    for name, analysis in config["analyses"].items():
        output = f"figures/{name}.png" if analysis["command"] == "snapshot" else f"results/{name}.h5"
        for k in range(parts(name)):
            out.append(("analysis part", f"{name} part{k}", study.part_file(name, k), study.part_log(name, k)))
        out.append(("analysis", name, output, f"logs/analyses/{name}.log"))
    for name in config["figures"]:
        out.append(("figure", name, f"figures/{name}.png", f"logs/figures/{name}.log"))
    kind = config["report"]["kind"]
    if kind in ("paper", "sweep"):
        out.append(("report", "report", "report.md", "logs/report.log"))
        out.append(("report", "report.html", "report.html", "logs/report-html.log"))
    elif kind == "flow-sweep":
        out.append(("report", "summary", "summary.md", "logs/summary.log"))
    return out


def last_line(path):
    with open(path, errors="replace") as f:
        lines = [line.strip() for line in f if line.strip()]
    return lines[-1] if lines else "(empty log)"


def existing(path):
    return f"`{path}`" if os.path.exists(path) else f"({path}: not made)"


def write(path, config, run_files, parts, success):
    """Writes status.md; returns one line per failed or interrupted job."""
    rows, failures = [], []
    for kind, name, output, log in jobs(config, run_files, parts):
        unfinished = study.unfinished_file(output) if kind == "run" else None
        shown = output
        if os.path.exists(output):
            state = "done"
        elif unfinished and os.path.exists(unfinished):
            state, shown = "interrupted", unfinished
            failures.append(f"{kind} {name}: interrupted; `{unfinished}` keeps its finished frames, and the "
                            "next invocation continues it")
        elif os.path.exists(log):
            state = "FAILED"
            failures.append(f"{kind} {name}: {log}: {last_line(log)}")
        else:
            state = "not run"
        rows.append(f"| {kind} | {name} | {state} | {existing(shown)} | {existing(log)} |")
    lines = [f"# Status of study {config['study']}", "",
             "Every job of the study after the last invocation of the workflow, which "
             + ("finished." if success else "stopped with errors."), ""]
    if failures:
        lines += ["## Failed or interrupted", ""] + [f"- {line}" for line in failures] + [""]
    not_run = sum("| not run |" in row for row in rows)
    if not_run:
        lines += [f"{not_run} job(s) not run: an input of theirs failed or is missing.", ""]
    lines += ["| job | name | state | file | log |", "|---|---|---|---|---|", *rows]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return failures
