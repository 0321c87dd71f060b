"""Rules report_pdf and studies_pdf: pdflatex on a report's .tex -> its .pdf.

python -m ikbench.jobs.pdf --tex report/report.tex
"""

from __future__ import annotations

import logging
from pathlib import Path

from ikbench.analysis.report.latex import compile_pdf
from ikbench.jobs.entry import parser, run_main

__all__ = ["main"]

log = logging.getLogger("ikbench.jobs.pdf")


def _work(args) -> None:
    if compile_pdf(args.tex) is None:
        raise SystemExit(f"pdflatex not found: {args.tex} not compiled")
    log.info("wrote %s", Path(args.tex).with_suffix(".pdf"))


def main(argv=None) -> int:
    parse = parser("pdf", __doc__, spec=False)
    parse.add_argument("--tex", required=True)
    return run_main("pdf", parse, _work, argv)


if __name__ == "__main__":
    raise SystemExit(main())
