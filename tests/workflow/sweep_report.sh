#!/usr/bin/env bash
# The sweep report end to end on a tiny sweep of constant restitution (tiny-restitution-sweep.yaml,
# three e with two seeds each): report.md with its table and its figure shown (a Markdown image
# relative to the report), report.html self-contained (figures as data: URIs, nothing fetched),
# sweep.tsv one row per e with both seeds pooled, and a second invocation with nothing to do.
# The study is left in WORK/sweep for workflow.plot_parameters and workflow.report_html.
# Also: report_html.py names a linked figure that is missing (exit 3), the shipped
# restitution-sweep.yaml passes the config checks (dry run), and a sweep report whose analyses
# miss a state point is refused naming the key.
source "$(dirname "$0")/lib.sh"
TESTS="$SRC/tests/workflow"
OUT="$WORK/sweep"

gran_snakemake --configfile "$TESTS/tiny-restitution-sweep.yaml" --cores 2 --keep-going --directory "$OUT"
for file in report.md report.html sweep.tsv figures/sweep.png figures/correlations.png figures/G-vs-epsilon.png; do
  [[ -s "$OUT/$file" ]] || fail "$file missing"
done
[[ $(cut -f1,2,3 "$OUT/sweep.tsv" | tail -n +2 | tr '\n' ' ') == "e0.70	0.7	2 e0.85	0.85	2 e0.95	0.95	2 " ]] ||
  fail "sweep.tsv should have one row per e in order, two seeds each: $(cat "$OUT/sweep.tsv")"
grep -q '^| e0.85 | 0.85 | 2 | ' "$OUT/report.md" || fail "report.md has no row for e = 0.85 with 2 seeds"
grep -q '^!\[.*\](figures/sweep.png)$' "$OUT/report.md" || fail "report.md does not show figures/sweep.png"
grep -q 'src="data:image/png;base64,' "$OUT/report.html" || fail "report.html embeds no figure"
! grep -qE '(src|href)="(https?:|//|figures/)' "$OUT/report.html" || fail "report.html refers to another file"

# A report linking a figure that is not there: report_html.py names it and exits 3.
mkdir -p "$WORK/dangling"
sed 's|(figures/sweep.png)|(figures/none.png)|' "$OUT/report.md" > "$WORK/dangling/report.md"
status=0
message=$(/usr/bin/python3 "$SRC/workflow/scripts/report_html.py" "$WORK/dangling/report.md" -o "$WORK/dangling/report.html" 2>&1) || status=$?
[[ $status -eq 3 ]] || fail "report_html.py with a missing figure exited $status: $message"
grep -q "figures/none.png: linked from the report, not found" <<<"$message" || fail "the missing figure is not named: $message"

again=$(gran_snakemake --configfile "$TESTS/tiny-restitution-sweep.yaml" --cores 2 --directory "$OUT" -n 2>&1)
grep -q "Nothing to be done" <<<"$again" || fail "a second invocation would redo jobs: $again"

dry=$(gran_snakemake --configfile "$SRC/workflow/config/restitution-sweep.yaml" --directory "$WORK/shipped" -n 2>&1) ||
  fail "restitution-sweep.yaml: dry run failed: $dry"
grep -q "sweep_report" <<<"$dry" || fail "restitution-sweep.yaml: no sweep_report job in the dry run"
grep -q "report_html" <<<"$dry" || fail "restitution-sweep.yaml: no report_html job in the dry run"

sed 's/  structure: {command: structure, runs: \*points}/  structure: {command: structure, runs: [e0.70]}/' \
  "$TESTS/tiny-restitution-sweep.yaml" > "$WORK/missing-point.yaml"
if bad=$(gran_snakemake --configfile "$WORK/missing-point.yaml" --directory "$WORK/bad" -n 2>&1); then
  fail "a sweep whose structure analysis misses two points was accepted"
fi
grep -q "config: analyses: structure: runs: the sweep's analyses take the same state points" <<<"$bad" ||
  fail "the refusal does not name analyses: structure: runs: $bad"
echo "ok"
