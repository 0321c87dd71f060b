"""Render the paper report: report.html (self-contained) and report.tex (+ report.pdf).

The document follows the paper's order (outline below). Tables are the HTML and LaTeX
fragments written by :mod:`ikbench.report.tables`; figures are the PNG (embedded as base64 in the
HTML) and PDF (included by the LaTeX) files written by :mod:`ikbench.report.figures`. Every
sentence with a number is rendered by a jinja2 template from the data (methods from the config, the
comparison from the statistics and the paper's values).
"""

from __future__ import annotations

import base64
import logging
import os
import re
from collections.abc import Mapping
from pathlib import Path

import jinja2

from ikbench.discrepancy.section import discrepancy_context
from ikbench.paper.numbers import caption, load_paper, not_paper_robot_reason
from ikbench.rendering.formatting import format_value, latex_escape, numbers_in_text
from ikbench.rendering.latex import compile_pdf
from ikbench.rendering.markup import to_html, to_latex
from ikbench.rendering.table_output import LANDSCAPE_BEGIN
from ikbench.report.comparison import comparison_context
from ikbench.report.figures.figure_catalog import CATALOG
from ikbench.report.findings import findings_context
from ikbench.report.inputs import Inputs, load_inputs
from ikbench.report.methods import methods_context
from ikbench.report.provenance import provenance
from ikbench.report.tables.table_registry import TABLES, table_spec
from ikbench.storage.atomic import write_text_atomic

# The templates this module renders (their includes follow; ikbench.pipeline.code_inputs).
TEMPLATES = (
    "methods.txt.j2", "comparison.txt.j2", "findings.txt.j2", "discrepancy.txt.j2",
    "report.html.j2", "discrepancy_link.html.j2", "report.tex.j2", "discrepancy_link.tex.j2",
)  # fmt: skip

__all__ = [
    "OUTLINE",
    "check_outline",
    "render_report",
    "write_report",
    "text_env",
    "latex_env",
    "run",
]

log = logging.getLogger("ikbench.report")

# (section title, items): "t:<number>" a table, "f:<stem>" a figure; the paper's order.
OUTLINE = [
    ("Set-up", ["t:2", "t:3", "t:4"]),
    ("Distribution diagnostics", ["t:5", "t:6", "f:fig-03-histograms", "f:fig-04-qq"]),
    ("Levenberg–Marquardt baseline", ["t:7", "f:fig-05-arm-lm"]),
    ("Metaheuristic results", ["f:fig-06-boxplots", "t:8", "t:9", "t:10", "t:11", "t:12",
                               "t:13", "f:fig-convergence", "f:fig-ecdf"]),
    ("Pose error", ["t:14"]),
    ("Rank-based comparison", ["t:15", "t:15b", "t:15c", "f:fig-cd"]),
    ("Execution error and forward-kinematics check", ["t:16", "t:17", "f:fig-07-arm-best"]),
    ("Trajectory task", ["t:18", "t:19", "t:20", "f:fig-08-trajectory"]),
]  # fmt: skip


def check_outline(outline: list[tuple[str, list[str]]]) -> None:
    """ValueError unless the outline shows every registered table and figure exactly once."""
    shown = [entry for _, entries in outline for entry in entries]
    wanted = [f"t:{s.number}" for s in TABLES] + [f"f:{s.stem}" for s in CATALOG]
    missing = [e for e in wanted if e not in shown]
    unknown = [e for e in shown if e not in wanted]
    twice = sorted({e for e in shown if shown.count(e) > 1})
    if missing or unknown or twice:
        raise ValueError(f"report outline: missing {missing}, unknown {unknown}, twice {twice}")


check_outline(OUTLINE)

TEMPLATE_LOADER = jinja2.PackageLoader("ikbench.rendering", "templates")
TEXT_WIDTH_BP = 481.9  # report.tex: A4 less 2 cm margins = 17 cm


def _num(value, fmt: str = "g3") -> str:
    return format_value(value, fmt, "text")


def series(items, quoted: bool = False) -> str:
    """Items as a sentence lists them: "a", "a and b", "a, b and c" (each in curly quotes
    with ``quoted``)."""
    words = [f"“{item}”" if quoted else str(item) for item in items]
    return " and ".join(filter(None, [", ".join(words[:-1]), *words[-1:]]))


def _p_equals(value) -> str:
    """'= 0.0123' or '< 10⁻³⁰⁰' (an underflowed p) for 'p {{ x | peq }}' in a sentence."""
    text = format_value(value, "p", "text")
    return text if text.startswith("<") else f"= {text}"


def _environment(**options) -> jinja2.Environment:
    """A Jinja environment of the package's templates; a missing variable is an error."""
    return jinja2.Environment(loader=TEMPLATE_LOADER, undefined=jinja2.StrictUndefined, **options)


def text_env() -> jinja2.Environment:
    """Environment of the markup templates (*.txt.j2): plain text; filters `num` (a number as
    the tables print it), `numbers` (a value's text with its e-notation so written), `peq`."""
    env = _environment(autoescape=False, keep_trailing_newline=True)
    env.filters["num"] = _num
    env.filters["numbers"] = lambda value: numbers_in_text(str(value))
    env.filters["series"] = series
    env.filters["peq"] = _p_equals
    return env


def html_env() -> jinja2.Environment:
    env = _environment(autoescape=True, trim_blocks=True, lstrip_blocks=True)
    env.filters["num"] = lambda v, fmt="g3": jinja2.filters.Markup(format_value(v, fmt, "html"))
    return env


def latex_env() -> jinja2.Environment:
    """LaTeX-friendly delimiters: ((* block *)), ((( variable ))), ((= comment =))."""
    env = _environment(
        autoescape=False, block_start_string="((*", block_end_string="*))",
        variable_start_string="(((", variable_end_string=")))",
        comment_start_string="((=", comment_end_string="=))",
        trim_blocks=True, lstrip_blocks=True,
    )  # fmt: skip
    env.filters["num"] = lambda v, fmt="g3": format_value(v, fmt, "latex")
    env.filters["tex"] = latex_escape
    return env


def _items(tables_dir: Path, figures_dir: Path, tex_dir: Path) -> list[dict]:
    """The outline with each item's HTML and LaTeX content."""
    specs = {spec.stem: spec for spec in CATALOG}
    sections = []
    for title, entries in OUTLINE:
        items = []
        for entry in entries:
            kind, key = entry.split(":", 1)
            if kind == "t":
                stem = table_spec(key).stem
                items.append({
                    "kind": "table", "id": f"table-{key}", "number": key,
                    "html": _read(tables_dir / f"{stem}.html"),
                    "latex": _read(tables_dir / f"{stem}.tex"),
                    "paper_caption": caption("table", key) if key.isdigit() else "",
                })  # fmt: skip
            else:
                spec = specs[key]
                png, pdf = figures_dir / f"{key}.png", figures_dir / f"{key}.pdf"
                items.append({
                    "kind": "figure", "id": spec.id, "number": spec.number, "title": spec.title,
                    "display_number": spec.display_number,
                    "paper_caption": caption("figure", spec.number) if spec.number else "",
                    "png": _base64(png),
                    "pdf": os.path.relpath(_existing(pdf), tex_dir),
                    "width": latex_figure_width(pdf),
                })  # fmt: skip
        sections.append({"title": title, "items": items,
                         "landscape_heading": _lift_landscape_opening(items)})  # fmt: skip
    return sections


LANDSCAPE_OPEN = LANDSCAPE_BEGIN + "\n"  # how tables/render.py to_latex opens a landscape page


def _lift_landscape_opening(items: list[dict]) -> bool:
    """Cut the opening line of a section's first table when tables/render.py set it on a
    landscape page, and say whether it did: report.tex.j2 then opens the landscape page before
    the \\section, so the heading prints on the table's page instead of alone on the page
    pdflscape leaves."""
    first = items[0] if items else {}
    if first.get("kind") != "table" or not first["latex"].startswith(LANDSCAPE_OPEN):
        return False
    first["latex"] = first["latex"][len(LANDSCAPE_OPEN) :]
    return True


def latex_figure_width(pdf: Path) -> str:
    """\\includegraphics width of a figure: its own (print) size from the PDF's MediaBox, at
    most the text width, so a figure made at the column width prints at scale 1."""
    match = re.search(rb"/MediaBox\s*\[\s*[-0-9.]+\s+[-0-9.]+\s+([0-9.]+)", _bytes(pdf))
    if match is None:
        return r"\textwidth"
    return f"{min(float(match.group(1)), TEXT_WIDTH_BP):.1f}bp"


def _existing(path: Path) -> Path:
    """``path``; FileNotFoundError naming it when it is absent (every table and figure the
    outline names is a declared input of the report: a missing one is broken wiring)."""
    if not path.is_file():
        raise FileNotFoundError(f"report input missing: {path}")
    return path


def _bytes(path: Path) -> bytes:
    return _existing(path).read_bytes()


def _read(path: Path) -> str:
    return _existing(path).read_text(encoding="utf-8")


def _base64(path: Path) -> str:
    return base64.b64encode(_bytes(path)).decode("ascii")


def mid_sentence(title: str) -> str:
    """A title as it reads inside a sentence: its capital initial lowered, unless the title
    starts with an acronym or a symbol ("One budget per solver" -> "one budget per solver",
    "GA with MATLAB ga's operators" unchanged)."""
    return title[0].lower() + title[1:] if title[:1].isupper() and title[1:2].islower() else title


def _why_differ_finding(discrepancy: dict | None) -> dict | None:
    """The facts of the Key findings' sentence on the discrepancy stage (None without it):
    the budget families kept held out (label: the title as it reads mid-sentence; explained:
    their cells explained held out, Table D1's "both"), the protocol's count of the same, and
    the kept families whose "kept" does not separate right from wrong truths in the
    calibration (uncalibrated)."""
    if not discrepancy:
        return None
    kept = discrepancy["kept"]
    rates = discrepancy["calibration"]["rates"]
    return {"kept": [{"label": mid_sentence(r["title"]), "explained": int(r["explained"])}
                     for r in kept],
            "explained": discrepancy["protocol"]["explained"],
            "cells": discrepancy["cells_total"],
            "uncalibrated": [
                mid_sentence(r["title"]) for r in kept
                if not (rates.get(f"kept/{r['family']}") or {}).get("separates")]}  # fmt: skip


def _context(inputs: Inputs, tables_dir, figures_dir, tex_dir, benchmarks, benchmark_root,
             discrepancy_dir=None):  # fmt: skip
    config = inputs.config
    text = text_env()
    methods = text.get_template("methods.txt.j2").render(m=methods_context(config, inputs.study))
    facts = comparison_context(inputs)
    if inputs.paper_robot():
        comparison = text.get_template("comparison.txt.j2").render(c=facts)
        discrepancy = discrepancy_context(discrepancy_dir, tex_dir)
    else:  # the paper's numbers are the UR3's: nothing to compare
        reason = not_paper_robot_reason(inputs.robot())
        comparison = (
            f"Not applicable: {reason} The comparison with the paper and its section "
            f'"Why the numbers differ" are left out; the tables show our values alone.'
        )
        discrepancy = None
    findings = text.get_template("findings.txt.j2").render(
        f=findings_context(inputs, facts, why_differ=_why_differ_finding(discrepancy))
    )
    return {
        "findings": findings,
        "discrepancy": discrepancy,
        "discrepancy_text": (
            text.get_template("discrepancy.txt.j2").render(d=discrepancy) if discrepancy else ""
        ),  # fmt: skip
        "title": config["report"]["title"],
        "paper": load_paper(),
        "methods": methods,
        "comparison": comparison,
        "sections": _items(Path(tables_dir), Path(figures_dir), Path(tex_dir)),
        "provenance": provenance(config, benchmarks, benchmark_root),
    }


# markup -> (converter, report template, discrepancy-link template); the template names stay
# literal so that ikbench.pipeline.code_inputs finds them as the report job's code inputs.
_FORMATS = {
    "html": (to_html, "report.html.j2", "discrepancy_link.html.j2"),
    "latex": (to_latex, "report.tex.j2", "discrepancy_link.tex.j2"),
}


def _render(env: jinja2.Environment, markup: str, context: dict) -> str:
    """The report in one markup of :data:`_FORMATS`: the prose blocks converted and passed as
    ``<block>_<markup>``; with a discrepancy stage the comparison ends in the sentence linking
    it to "Why the numbers differ"."""
    convert, report_template, link_template = _FORMATS[markup]
    prose = {f"{key}_{markup}": convert(context[key]) for key in ("methods", "findings")}
    comparison = convert(context["comparison"])
    if context["discrepancy"]:
        comparison += "\n" + env.get_template(link_template).render()
    prose[f"comparison_{markup}"] = comparison
    prose[f"discrepancy_{markup}"] = convert(context["discrepancy_text"])
    return env.get_template(report_template).render(**context, **prose)


def render_report(inputs: Inputs, tables_dir, figures_dir, tex_dir, benchmarks=(),
                  benchmark_root="results/benchmarks",
                  discrepancy_dir=None) -> tuple[str, str]:  # fmt: skip
    """(html, latex) of the paper report: Key findings first, and the section "Why the numbers
    differ" (linked from the findings and the comparison) when ``discrepancy_dir`` holds the
    discrepancy stage's outputs."""
    context = _context(inputs, tables_dir, figures_dir, tex_dir, benchmarks, benchmark_root,
                       discrepancy_dir)  # fmt: skip
    html = _render(html_env(), "html", context)
    latex = _render(latex_env(), "latex", context)
    return html, latex


def write_report(
    config: dict,
    html_path: str | os.PathLike,
    tex_path: str | os.PathLike,
    tables_dir: str | os.PathLike,
    figures_dir: str | os.PathLike,
    runs: str | os.PathLike | None,
    lm: str | os.PathLike | None = None,
    trajectory: str | os.PathLike | None = None,
    stats=(),
    benchmarks=(),
    benchmark_root: str | os.PathLike = "results/benchmarks",
    study: str = "paper",
    pdf: bool = True,
    discrepancy_dir: str | os.PathLike | None = None,
) -> list[Path]:
    """Write report.html and report.tex (and report.pdf when pdflatex exists and pdf=True)."""
    inputs = load_inputs(config, runs, lm=lm, trajectory=trajectory, stats=stats, study=study)
    html_path, tex_path = Path(html_path), Path(tex_path)
    tex_path.parent.mkdir(parents=True, exist_ok=True)
    html_path.parent.mkdir(parents=True, exist_ok=True)
    html, latex = render_report(inputs, tables_dir, figures_dir, tex_path.parent, benchmarks,
                                benchmark_root, discrepancy_dir)  # fmt: skip
    write_text_atomic(html, html_path)
    write_text_atomic(latex, tex_path)
    written = [html_path, tex_path]
    if pdf:
        compiled = compile_pdf(tex_path)
        if compiled is not None:
            written.append(compiled)
    return written


def _folder(files) -> str:
    return str(Path(files if isinstance(files, str) else files[0]).parent)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule report: report/report.html and report/report.tex of the paper study (rule
    report_pdf compiles the PDF). spec: the config sections the report reads; inputs: tables,
    figures (their files, read from their folders), runs, lm, trajectory (or None), stats,
    discrepancy (None for a robot other than the paper's UR3: no such section), benchmarks
    (the paper study's benchmark files, under <runs folder>/benchmarks); outputs: html, tex.
    The report documents every solver the study runs (its defaults and choices), so its code
    inputs hold those solvers' modules too."""
    benchmark_root = str(Path(inputs["runs"]).parent / "benchmarks")
    paths = write_report(dict(spec), outputs["html"], outputs["tex"], _folder(inputs["tables"]),
                         _folder(inputs["figures"]), inputs["runs"], inputs["lm"],
                         inputs["trajectory"], list(inputs["stats"]),
                         list(inputs["benchmarks"]), benchmark_root, pdf=False,
                         discrepancy_dir=_folder(inputs["discrepancy"]) if inputs["discrepancy"]
                         else None)  # fmt: skip
    for path in paths:
        log.info("wrote %s", path)
