"""``report.html``: a sweep's report.md as one page, its figures inline, each run's row linking to the run's view.

The markdown is rendered by markdown-it-py (CommonMark with tables); every ``<img>`` of a PNG beside the report
becomes a ``data:`` URI, so the page holds its figures and, like the views, asks the network for nothing.
"""

from __future__ import annotations

import base64
import html
import re
from pathlib import Path

from markdown_it import MarkdownIt

REPORT_PAGE = "report.html"
_STYLE = ("body{font:14px/1.45 system-ui,sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}"
          "table{border-collapse:collapse;margin:1em 0;font-size:13px}td,th{border:1px solid #ccc;padding:2px 6px}"
          "th{background:#f2f2f2}img{max-width:100%}")
_IMAGE = re.compile(r'<img src="([^":]+\.png)"')


def report_page(markdown: str, folder: Path, title: str) -> str:
    """The HTML page of a report's markdown, the PNGs it names (relative to ``folder``) inline."""
    body = MarkdownIt("commonmark").enable("table").render(markdown)

    def inline(match: re.Match) -> str:
        image = folder / html.unescape(match.group(1))
        if not image.is_file():
            return match.group(0)
        return f'<img src="data:image/png;base64,{base64.b64encode(image.read_bytes()).decode("ascii")}"'

    body = _IMAGE.sub(inline, body)
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'; "
            "img-src data:\">\n"
            f"<title>{html.escape(title)}</title>\n<style>{_STYLE}</style>\n</head>\n<body>\n{body}</body>\n</html>\n")


def write_report_page(folder: Path, report: Path) -> Path:
    """Write ``folder/report.html`` from ``report`` (report.md); returns its path."""
    from rampgame_experiments.live_view import write_page

    out = folder / REPORT_PAGE
    write_page(out, report_page(report.read_text(), folder, f"rampgame: {folder.resolve().name}"))
    return out
