"""pdflatex on a report's .tex (the report_pdf and studies_pdf jobs, and the library's
write_report(pdf=True))."""

from __future__ import annotations

import logging
import os
import shutil
import subprocess
from pathlib import Path

__all__ = ["compile_pdf", "AUXILIARY"]

log = logging.getLogger("ikbench.analysis.report")

AUXILIARY = (".aux", ".log", ".out", ".toc")


def compile_pdf(tex_path: str | os.PathLike, runs: int = 2) -> Path | None:
    """pdflatex tex_path (twice, for the cross-references) in its directory; None when pdflatex
    is not installed. Raises RuntimeError with the log's tail when pdflatex fails."""
    tex_path = Path(tex_path)
    if shutil.which("pdflatex") is None:
        log.warning("pdflatex not found: %s not compiled (install texlive-latex-base and "
                    "texlive-latex-recommended)", tex_path)  # fmt: skip
        return None
    for _ in range(runs):
        done = subprocess.run(
            ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", tex_path.name],
            cwd=tex_path.parent, capture_output=True, text=True, timeout=300,
        )  # fmt: skip
        if done.returncode != 0:
            tail = "\n".join(done.stdout.splitlines()[-30:])
            raise RuntimeError(f"pdflatex failed on {tex_path}:\n{tail}")
    for suffix in AUXILIARY:  # kept only when pdflatex fails (for the error)
        tex_path.with_suffix(suffix).unlink(missing_ok=True)
    return tex_path.with_suffix(".pdf")
