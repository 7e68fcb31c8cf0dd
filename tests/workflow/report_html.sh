#!/usr/bin/env bash
# report.html of the study in DIR (workflow.sweep_report's) in headless Chromium, offline:
# every figure loads and every table renders (check_report_html.py), with a screenshot in
# WORK/report.png. Then a copy whose figure is replaced by bytes that are no image must fail the
# same check. Usage: report_html.sh DIR WORK
set -euo pipefail
STUDY=$1
WORK=$2
CHECK="$(dirname "$0")/check_report_html.py"
rm -rf "$WORK"
mkdir -p "$WORK"

/usr/bin/python3 "$CHECK" "$STUDY/report.html" "$STUDY/report.md" "$WORK/report.png" "$WORK/good"

sed -E 's|src="data:image/png;base64,[^"]*"|src="data:image/png;base64,AAAA"|' "$STUDY/report.html" > "$WORK/broken.html"
/usr/bin/python3 "$CHECK" "$WORK/broken.html" "$STUDY/report.md" "$WORK/broken.png" "$WORK/bad" --expect-failure
echo "ok"
