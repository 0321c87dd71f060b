"""Measure rendered HTML in headless Chromium (Debian's `chromium`): the width of every table
against the width of the column it sits in, at a given window width.

A copy of the page gets a script that writes the measurements into the DOM as JSON; Chromium's
--dump-dom prints the DOM after the load event, so no remote-debugging protocol is needed.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import tempfile
from html import unescape as html_unescape
from pathlib import Path

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars"]  # fmt: skip

_SCRIPT = """<script>
window.addEventListener("load", () => {
  const natural = (t) => {  // the table's own width, whatever its display
    const display = t.style.display;
    t.style.display = "table";
    const width = Math.ceil(t.getBoundingClientRect().width);
    t.style.display = display;
    return width;
  };
  const rows = [...document.querySelectorAll("table")].map((t) => ({
    id: t.id || (t.caption ? t.caption.textContent.slice(0, 40) : t.className),
    scroll: t.scrollWidth, width: Math.ceil(t.getBoundingClientRect().width),
    natural: natural(t),
    container: (() => { const p = t.parentElement, s = getComputedStyle(p);
      return p.clientWidth - parseFloat(s.paddingLeft) - parseFloat(s.paddingRight); })(),
    font_px: parseFloat(getComputedStyle(t.querySelector("td") || t).fontSize),
  }));
  const out = document.createElement("pre");
  out.id = "ikbench-measure";
  out.textContent = JSON.stringify({page: document.documentElement.scrollWidth,
                                    window: window.innerWidth, tables: rows});
  document.body.appendChild(out);
});
</script>"""


def table_widths(html: str | Path, window_px: int = 1280) -> dict:
    """{"page", "window", "tables": [{id, scroll, width, natural, container, font_px}]} of an
    HTML file rendered at window_px wide (CSS px): scroll is the table's scrollWidth, natural
    its width laid out as a plain table, container the content width of its parent."""
    return _measure(html, _SCRIPT, window_px)


_ALIGN_SCRIPT = """<script>
window.addEventListener("load", () => {
  const cells = (row) => row ? [...row.cells].map((c) => ({
    text: c.textContent.trim(), cls: c.className, span: c.colSpan,
    align: getComputedStyle(c).textAlign})) : [];
  const rows = [...document.querySelectorAll("table")].map((t) => ({
    id: t.id, cls: t.className,
    head: cells(t.tHead ? t.tHead.rows[0] : t.rows[0]),
    body: cells(t.tBodies.length && t.tBodies[0].rows.length > (t.tHead ? 0 : 1)
                ? t.tBodies[0].rows[t.tHead ? 0 : 1] : null),
  }));
  const out = document.createElement("pre");
  out.id = "ikbench-measure";
  out.textContent = JSON.stringify({tables: rows});
  document.body.appendChild(out);
});
</script>"""


def cell_alignments(html: str | Path) -> list[dict]:
    """Per table of an HTML file: {id, cls, head, body}, head the cells of its first header row
    and body those of its first body row, each {text, cls, span, align} with align the
    computed CSS text-align (a table without <thead>: its first row is the head)."""
    return _measure(html, _ALIGN_SCRIPT, 1280)["tables"]


def _measure(html: str | Path, script: str, window_px: int) -> dict:
    """The JSON ``script`` writes into <pre id="ikbench-measure"> of the page at window_px."""
    if CHROMIUM is None:
        raise RuntimeError("chromium is not installed (apt-get install chromium)")
    text = Path(html).read_text(encoding="utf-8")
    with tempfile.TemporaryDirectory() as tmp:
        page = Path(tmp) / "page.html"
        page.write_text(text.replace("</body>", script + "</body>"), encoding="utf-8")
        done = subprocess.run(
            [CHROMIUM, *FLAGS, f"--user-data-dir={tmp}/profile", f"--window-size={window_px},900",
             "--dump-dom", page.as_uri()],
            capture_output=True, text=True, timeout=180,
        )  # fmt: skip
    match = re.search(r'<pre id="ikbench-measure">(.*?)</pre>', done.stdout, re.S)
    if match is None:
        raise RuntimeError(f"chromium printed no measurements: {done.stderr[-2000:]}")
    return json.loads(html_unescape(match.group(1)))
