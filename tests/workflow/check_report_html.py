#!/usr/bin/python3
"""Opens a report.html in headless Chromium with the network cut off and checks that it shows:
every figure loaded (img.complete and naturalWidth > 0), every table rendered (laid out with a
height, a header and at least one row), as many figures and tables as report.md has, and no
reference to anything outside the file. Writes a screenshot.

Usage: check_report_html.py REPORT.html REPORT.md SCREENSHOT.png WORK_DIR [--expect-failure]

A small script, added to a copy of the page, marks each image and table after the load event;
Chromium's --dump-dom prints the DOM with those marks. Chromium runs with every host name
unresolvable and a proxy on a closed port, so a page that needed the network would fail to
load. --expect-failure inverts the exit status: the test of a page with a missing figure,
which shows that the check can fail."""
import html.parser
import os
import re
import signal
import subprocess
import sys

MARKER = """<script>
window.addEventListener("load", function () {
  for (const img of document.images)
    img.setAttribute("data-loaded", img.complete && img.naturalWidth > 0 ? "yes" : "no");
  for (const table of document.querySelectorAll("table"))
    table.setAttribute("data-rendered", table.offsetHeight > 0 && table.rows.length > 1 ? "yes" : "no");
  document.body.setAttribute("data-checked", "yes");
});
</script>"""

OFFLINE = ["--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
           "--host-resolver-rules=MAP * ~NOTFOUND", "--proxy-server=127.0.0.1:9"]
SECONDS = 60  # one page load, far more than the few seconds Chromium takes


def chromium(work, args):
    """Runs chromium with `args` in its own process group and returns its stdout; on a time-out
    the group it started is killed."""
    command = ["chromium", *OFFLINE, f"--user-data-dir={os.path.join(work, 'profile')}", *args]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               start_new_session=True)
    try:
        out, err = process.communicate(timeout=SECONDS)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        process.communicate()
        raise SystemExit(f"FAIL: chromium did not finish within {SECONDS} s: {' '.join(command)}")
    if process.returncode != 0:
        raise SystemExit(f"FAIL: chromium exited {process.returncode}: {err[-2000:]}")
    return out


class Marks(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.images, self.tables, self.checked = [], [], False

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "img":
            self.images.append((attrs.get("alt", ""), attrs.get("data-loaded")))
        elif tag == "table":
            self.tables.append(attrs.get("data-rendered"))
        elif tag == "body":
            self.checked = attrs.get("data-checked") == "yes"


def problems(page, markdown, screenshot, work):
    """Everything wrong with the page, as a list of sentences."""
    found = []
    text = open(page, encoding="utf-8").read()
    outside = re.findall(r'(?:src|href)\s*=\s*"((?!data:|#)[^"]*)"', text)
    if outside:
        found.append(f"{page} refers to files or addresses outside itself: {outside[:5]}")
    marked = os.path.join(work, "marked.html")
    with open(marked, "w", encoding="utf-8") as f:
        f.write(text.replace("</body>", MARKER + "</body>"))
    marks = Marks()
    marks.feed(chromium(work, ["--virtual-time-budget=5000", "--dump-dom", "file://" + os.path.abspath(marked)]))
    if not marks.checked:
        found.append("the page's load event never ran (the DOM carries no marks)")
    source = open(markdown, encoding="utf-8").read()
    figures = len(re.findall(r"^!\[", source, flags=re.M))
    tables = len(re.findall(r"^\|(?:-+\|)+\s*$", source, flags=re.M))
    if len(marks.images) != figures:
        found.append(f"{len(marks.images)} images in the page, {figures} figures in {markdown}")
    found += [f"figure not loaded: {alt[:80]}" for alt, loaded in marks.images if loaded != "yes"]
    if len(marks.tables) != tables:
        found.append(f"{len(marks.tables)} tables in the page, {tables} in {markdown}")
    found += [f"table {k} not rendered" for k, rendered in enumerate(marks.tables) if rendered != "yes"]
    chromium(work, ["--window-size=1100,1400", f"--screenshot={os.path.abspath(screenshot)}",
                    "file://" + os.path.abspath(page)])
    with open(screenshot, "rb") as f:
        head = f.read(8)
    if head != b"\x89PNG\r\n\x1a\n":
        found.append(f"{screenshot}: not a PNG")
    return found


def main(argv):
    expect_failure = "--expect-failure" in argv
    page, markdown, screenshot, work = [a for a in argv if a != "--expect-failure"]
    os.makedirs(work, exist_ok=True)
    found = problems(page, markdown, screenshot, work)
    for line in found:
        print(("expected: " if expect_failure else "FAIL: ") + line)
    if expect_failure:
        return 0 if found else 1
    print("ok" if not found else "")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
