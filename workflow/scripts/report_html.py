#!/usr/bin/python3
"""report.html from report.md: the same text, tables and figures in one self-contained file.

Usage: report_html.py REPORT.md -o REPORT.html

The Markdown is converted by Python-Markdown (Debian python3-markdown) with its tables
extension; every image the report links to (`![caption](figures/NAME.png)`, relative to the
report) is embedded as a data: URI, and the style sheet is inline, so the page needs no other
file and no network: it opens offline in any browser, and can be mailed or archived alone.
A linked image that does not exist is an error naming it (exit 3)."""
import argparse
import base64
import html
import mimetypes
import os
import re
import sys

STYLE = """
body { font-family: sans-serif; max-width: 70em; margin: 2em auto; padding: 0 1em; line-height: 1.4; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: left; }
th { background: #eee; }
img { max-width: 100%; border: 1px solid #ddd; }
figure { margin: 1.5em 0; }
code { background: #f4f4f4; padding: 0 0.2em; }
"""

IMAGE = re.compile(r'<img alt="([^"]*)" src="([^"]+)"\s*/?>')


def embed_images(body, base):
    """`body` with every <img src> that is a file relative to `base` replaced by a data: URI,
    each image in a <figure> with its alt text as the caption."""
    def data_uri(match):
        alt, src = html.unescape(match.group(1)), html.unescape(match.group(2))
        path = os.path.join(base, src)
        if not os.path.isfile(path):
            raise SystemExit(f"report_html: error: {src}: linked from the report, not found at {path}")
        kind = mimetypes.guess_type(path)[0] or "application/octet-stream"
        with open(path, "rb") as f:
            encoded = base64.b64encode(f.read()).decode("ascii")
        return (f'<img alt="{html.escape(alt)}" src="data:{kind};base64,{encoded}">'
                f"<figcaption>{html.escape(alt)}</figcaption>")
    return IMAGE.sub(data_uri, body)


def convert(markdown_text, base):
    """The HTML page of a Markdown report whose images are relative to directory `base`."""
    import markdown

    body = markdown.markdown(markdown_text, extensions=["tables"])
    # A paragraph holding only an image becomes a figure with its caption.
    body = re.sub(r"<p>(<img [^>]*>)</p>", r"<figure>\1</figure>", body)
    body = embed_images(body, base)
    title = re.search(r"<h1>(.*?)</h1>", body)
    title = re.sub(r"<[^>]+>", "", title.group(1)) if title else "gran report"
    return (f"<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n"
            f"<style>{STYLE}</style>\n</head>\n<body>\n{body}\n</body>\n</html>\n")


def write(markdown_path, html_path):
    with open(markdown_path, encoding="utf-8") as f:
        page = convert(f.read(), os.path.dirname(os.path.abspath(markdown_path)))
    with open(html_path, "w", encoding="utf-8") as f:
        f.write(page)


def main(argv):
    parser = argparse.ArgumentParser(prog="report_html.py", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("report", help="the report (.md)")
    parser.add_argument("-o", "--output", required=True, help="the page to write (.html)")
    args = parser.parse_args(argv)
    if not os.path.isfile(args.report):
        print(f"report_html: error: {args.report}: no such file", file=sys.stderr)
        return 2
    try:
        write(args.report, args.output)
    except SystemExit as e:
        print(e, file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
