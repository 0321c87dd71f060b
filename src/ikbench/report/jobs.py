"""The report side's workflow jobs: one function per rule, and their command line.

    python -m ikbench.report.jobs stats   --runs R --outdir D --alpha A --zero-method Z ...
    python -m ikbench.report.jobs tables  --config C --outdir D --runs R --lm L ...
    python -m ikbench.report.jobs figures --config C --outdir D --runs R --curves K ...
    python -m ikbench.report.jobs report  --config C --html H --tex T ...
    python -m ikbench.report.jobs studies --config C --html H --tex T --roots ...

Each rule of workflow/rules/{stats,tables,figures,report}.smk runs one of these in its own
process (matplotlib's pyplot is not thread-safe, so figures never run inside Snakemake's
process); the config comes in as the JSON the rule records in its params.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from ikbench.joblog import setup_logging

__all__ = ["stats_job", "main"]

log = logging.getLogger("ikbench.report.jobs")


def stats_job(runs: str, outdir: str, alpha: float, zero_method: str, success_mm: float,
              success_deg: float) -> list[Path]:  # fmt: skip
    """results/stats/<name>.{csv,parquet} from one study's run table (compute_all, with the
    summary's success thresholds from the config)."""
    import pandas as pd

    from ikbench.stats import compute_all, summary, write_all

    table = pd.read_parquet(runs)
    results = compute_all(table, alpha=alpha, zero_method=zero_method)
    results["summary"] = summary(table, success_mm=success_mm, success_deg=success_deg)
    paths = write_all(results, outdir)
    log.info("stats of %d runs -> %d files in %s", len(table), len(paths), outdir)
    return paths


def _optional(path: str | None) -> str | None:
    return path if path else None


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m ikbench.report.jobs")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("stats")
    p.add_argument("--runs", required=True)
    p.add_argument("--outdir", required=True)
    p.add_argument("--alpha", type=float, required=True, help="statistics.alpha")
    p.add_argument("--zero-method", required=True, help="statistics.zero_method")
    p.add_argument("--success-mm", type=float, required=True,
                   help="statistics.success_position_mm")  # fmt: skip
    p.add_argument("--success-deg", type=float, required=True,
                   help="statistics.success_rotation_deg")  # fmt: skip
    p = sub.add_parser("pdf", help="compile a report's .tex into its .pdf with pdflatex")
    p.add_argument("--tex", required=True)
    for name in ("tables", "figures", "report", "studies"):
        p = sub.add_parser(name)
        p.add_argument("--config", required=True, help="the config as JSON text")
        p.add_argument("--study", default="paper")
        p.add_argument("--runs", default="")
        p.add_argument("--curves", default="")
        p.add_argument("--lm", default="")
        p.add_argument("--trajectory", default="")
        p.add_argument("--stats", nargs="*", default=[])
        p.add_argument("--tuning", nargs="*", default=[])
        p.add_argument("--outdir", default="")
        p.add_argument("--targets", default="", help="report.ecdf_targets as JSON")
        p.add_argument("--html", default="")
        p.add_argument("--tex", default="")
        p.add_argument("--tables-dir", default="")
        p.add_argument("--figures-dir", default="")
        p.add_argument("--benchmarks", nargs="*", default=[], help="benchmark files to list")
        p.add_argument("--benchmark-root", default="results/benchmarks")
        p.add_argument("--roots", nargs="*", default=[], help="study=root pairs")
        p.add_argument("--no-pdf", action="store_true")
        p.add_argument("--discrepancy-dir", default="", help="the discrepancy stage's outputs")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    setup_logging()
    args = _parser().parse_args(argv)
    if args.command == "stats":
        stats_job(args.runs, args.outdir, args.alpha, args.zero_method, args.success_mm,
                  args.success_deg)  # fmt: skip
        return 0
    if args.command == "pdf":
        from ikbench.report.render import compile_pdf

        if compile_pdf(args.tex) is None:
            raise SystemExit(f"pdflatex not found: {args.tex} not compiled")
        log.info("wrote %s", Path(args.tex).with_suffix(".pdf"))
        return 0
    config = json.loads(args.config)
    if args.command == "tables":
        from ikbench.tables import write_tables

        paths = write_tables(config, args.outdir, _optional(args.runs), _optional(args.lm),
                             _optional(args.trajectory), args.stats, args.tuning,
                             study=args.study)  # fmt: skip
    elif args.command == "figures":
        from ikbench.figures import write_figures

        targets = json.loads(args.targets) if args.targets else None
        paths = write_figures(config, args.outdir, _optional(args.runs), _optional(args.curves),
                              _optional(args.lm), _optional(args.trajectory), args.stats,
                              targets, study=args.study)  # fmt: skip
    elif args.command == "report":
        from ikbench.report.render import write_report

        paths = write_report(config, args.html, args.tex, args.tables_dir, args.figures_dir,
                             _optional(args.runs), _optional(args.lm), _optional(args.trajectory),
                             args.stats, args.benchmarks, args.benchmark_root,
                             study=args.study, pdf=not args.no_pdf,
                             discrepancy_dir=_optional(args.discrepancy_dir))  # fmt: skip
    else:
        from ikbench.report.studies import write_studies_report

        roots = dict(pair.split("=", 1) for pair in args.roots)
        paths = write_studies_report(config, args.html, args.tex, roots, pdf=not args.no_pdf)
    for path in paths:
        log.info("wrote %s", path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
