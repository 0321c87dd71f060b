"""pdflatex on a report's .tex (the report_pdf and studies_pdf jobs, and the library's
write_report(pdf=True))."""

from __future__ import annotations

import logging
import os
import re
import shutil
import subprocess
from collections.abc import Mapping
from pathlib import Path

__all__ = ["compile_pdf", "needs_rerun", "AUXILIARY", "MAX_RUNS", "run"]

log = logging.getLogger("ikbench.report")

AUXILIARY = (".aux", ".log", ".out", ".toc")
MAX_RUNS = 5  # a TOC that spills onto a further page moves every page number once more
# What LaTeX, hyperref (rerunfilecheck) and longtable write to the log when the page numbers,
# labels, outlines or column widths read from the .aux are stale.
_RERUN = re.compile(r"Rerun to get |Label\(s\) may have changed|Rerun LaTeX")


def needs_rerun(log_text: str) -> bool:
    """Whether a pdflatex log asks for another pass (stale cross-references, TOC, widths)."""
    return _RERUN.search(log_text) is not None


def compile_pdf(tex_path: str | os.PathLike, max_runs: int = MAX_RUNS) -> Path | None:
    """pdflatex tex_path in its directory, pass after pass until its log no longer asks for a
    rerun (at most ``max_runs`` passes: the TOC's page numbers need a pass more once the TOC
    pushes the text onto a further page); None when pdflatex is not installed. Raises
    RuntimeError with the log's tail when pdflatex fails."""
    tex_path = Path(tex_path)
    if shutil.which("pdflatex") is None:
        log.warning("pdflatex not found: %s not compiled (install texlive-latex-base and "
                    "texlive-latex-recommended)", tex_path)  # fmt: skip
        return None
    for _ in range(max_runs):
        done = subprocess.run(
            ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", tex_path.name],
            cwd=tex_path.parent, capture_output=True, text=True, timeout=300,
        )  # fmt: skip
        if done.returncode != 0:
            tail = "\n".join(done.stdout.splitlines()[-30:])
            raise RuntimeError(f"pdflatex failed on {tex_path}:\n{tail}")
        log_path = tex_path.with_suffix(".log")
        if not needs_rerun(log_path.read_text(encoding="utf-8", errors="replace")):
            break
    else:
        log.warning("%s: cross-references still unsettled after %d pdflatex passes",
                    tex_path, max_runs)  # fmt: skip
    for suffix in AUXILIARY:  # kept only when pdflatex fails (for the error)
        tex_path.with_suffix(suffix).unlink(missing_ok=True)
    return tex_path.with_suffix(".pdf")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rules report_pdf and studies_pdf: pdflatex on a report's .tex (inputs["tex"], its
    figures beside it) -> its .pdf (outputs["pdf"])."""
    if compile_pdf(inputs["tex"]) is None:
        raise SystemExit(f"pdflatex not found: {inputs['tex']} not compiled")
    log.info("wrote %s", outputs["pdf"])
