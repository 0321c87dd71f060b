"""The studies report: report/studies.html (self-contained) and report/studies.tex,
one section per study group of config `studies`.

A group of several studies over the same poses is a *variants* section (the penalty ablation);
a study over a generated pose set is a *workspace* section. Figures go to
<tex dir>/studies-figures/ as PNG (embedded in the HTML) and PDF (included by the LaTeX).
"""

from __future__ import annotations

import base64
import logging
import os
from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from ikbench.paper.numbers import paper_solvers, pose_label
from ikbench.rendering.figure_style import save_figure
from ikbench.rendering.formatting import format_value
from ikbench.rendering.latex import compile_pdf
from ikbench.rendering.markup import to_html, to_latex
from ikbench.rendering.table_model import Table
from ikbench.rendering.table_output import to_html as table_html
from ikbench.rendering.table_output import to_latex as table_latex
from ikbench.report.figures.cd_diagram import cd_figure
from ikbench.report.figures.convergence import ecdf_figure
from ikbench.report.figures.ecdf_targets import ecdf_targets
from ikbench.report.inputs import read_frame
from ikbench.report.paper_report import html_env, latex_env, latex_figure_width, text_env
from ikbench.report.provenance import provenance
from ikbench.report.tables.compare import Key, Metric, compare
from ikbench.storage.atomic import write_text_atomic
from ikbench.studies.study_facts import (
    batch_ik_facts,
    near_singular_threshold,
    variant_facts,
    workspace_facts,
)
from ikbench.studies.study_figures import success_vs_conditioning, variant_boxes

# The templates this module renders (their includes follow; ikbench.pipeline.code_inputs).
TEMPLATES = ("studies_variants.txt.j2", "studies_workspace.txt.j2", "studies_findings.txt.j2",
             "studies.html.j2", "studies.tex.j2")  # fmt: skip

__all__ = ["write_studies_report", "group_studies", "FIGURE_DIR", "run"]

log = logging.getLogger(__name__)

FIGURE_DIR = "studies-figures"


def group_studies(config: dict) -> dict[str, dict]:
    """group -> {study name: Study} for the extra studies, in config order."""
    from ikbench.paper.studies import studies

    groups: dict[str, dict] = {}
    for name, study in studies(config, include_paper=False).items():
        groups.setdefault(study.group, {})[name] = study
    return groups


def _solvers(frames) -> list[str]:
    present = {s for f in frames if not f.empty for s in f["solver"]}
    return [s for s in paper_solvers() if s in present] + sorted(present - set(paper_solvers()))


def _figure(fig, outdir: Path, stem: str, tex_dir: Path) -> dict:
    png, pdf = save_figure(fig, outdir, stem)
    return {"png": base64.b64encode(png.read_bytes()).decode("ascii"),
            "pdf": os.path.relpath(pdf, tex_dir), "id": f"figure-{stem}",
            "width": latex_figure_width(pdf)}  # fmt: skip


def _table(number: str, title: str, rows: list[dict], keys: list[Key], metrics: list[Metric]):
    """A studies table (ours only) as {'html', 'latex'}."""
    frame = pd.DataFrame(rows, columns=[k.key for k in keys] + [m.key for m in metrics])
    frame, columns = compare(frame, None, keys, [Metric(m.key, m.header, m.fmt, paper=False)
                                                 for m in metrics])  # fmt: skip
    table = Table(number, title, frame, columns)
    return {"html": table_html(table), "latex": table_latex(table)}


def _threshold(groups: dict) -> float:
    for members in groups.values():
        for study in members.values():
            if study.generate:
                return float(study.generate["sigma_threshold"])
    return near_singular_threshold()


def _variants_section(group, members, roots, config, figdir, tex_dir, threshold) -> dict:
    runs = {name: read_frame(Path(roots[name]) / "runs.parquet") for name in members}
    facts = variant_facts(members, runs, config, threshold)
    solvers = _solvers(runs.values())
    titles = {name: study.title for name, study in members.items()}
    legend = {name: f"{title} ({name})" for name, title in titles.items()}  # as in the tables
    figure = _figure(variant_boxes(runs, legend, solvers), figdir, f"{group}-distributions",
                     tex_dir)  # fmt: skip
    figure["title"] = ("f_pose, position and rotation error and σ_min of the final solutions "
                       "(one panel each, log axes): per solver one box per variant (colour; "
                       "IQR, median line, mean triangle, min-max whiskers).")  # fmt: skip
    table = _table(
        f"{group}-1", "Per variant and solver: medians of the final solutions and shares of runs.",
        facts["per_solver"], [Key("variant", "Variant"), Key("solver", "Solver")],
        [Metric("runs", "runs", "d"), Metric("f_pose", "median f_pose", "n3"),
         Metric("position_mm", "median position error (mm)", "n3"),
         Metric("rotation_deg", "median rotation error (deg)", "n3"),
         Metric("sigma_min", "median σ_min", "n3"),
         Metric("near", f"share σ_min < {format_value(threshold, 'g3')}", "pct"),
         Metric("success", "success rate", "pct")],
    )  # fmt: skip
    return {"kind": "variants", "group": group, "facts": facts, "figures": [figure],
            "tables": [table, _ranking_table(group, facts, titles)],
            "text": text_env().get_template("studies_variants.txt.j2").render(f=facts)}  # fmt: skip


def _ranking_table(group: str, facts: dict, titles: dict[str, str]) -> dict:
    """Per variant and pose: the objective order (best first), Kendall τ against the paper's
    order and against the default variant's (a dash for the default itself)."""
    base = facts["base"]
    against_base = {(c["variant"], c["pose"]): c["tau"] for c in facts["changes"]}
    rows = [{"variant": r["variant"], "pose": pose_label(r["pose"]),
             "order": " < ".join(r["order"]) if r["order"] else None, "tau_paper": r["tau"],
             "tau_base": against_base.get((r["variant"], r["pose"]))}
            for r in facts["rankings"]]  # fmt: skip
    return _table(
        f"{group}-2", f"How the ranking changes: each variant's objective order per pose (mean "
        f"Friedman rank, best first) and Kendall τ of that order against the paper's and "
        f"against the default variant's ({base}: {titles.get(base, base)}).",
        rows, [Key("variant", "Variant"), Key("pose", "Pose")],
        [Metric("order", "order (best first)", "s"), Metric("tau_paper", "τ vs paper", "n3"),
         Metric("tau_base", "τ vs default", "n3")],
    )  # fmt: skip


def _workspace_section(group, name, study, roots, config, figdir, tex_dir) -> dict:
    root = Path(roots[name])
    runs, curves = read_frame(root / "runs.parquet"), read_frame(root / "curves.parquet")
    poses = {}
    if (root / "poses.yaml").exists():
        from ikbench.paper.pose_sets import read_pose_records

        poses = read_pose_records(root / "poses.yaml")
    alpha = float(config["statistics"]["alpha"])
    facts = workspace_facts(study, runs, poses, config, alpha)
    facts["batch"] = None
    if study.batch_ik is not None:
        facts["batch"] = batch_ik_facts(read_frame(root / "batch_ik.parquet"), poses,
                                        study.batch_ik)  # fmt: skip
    figures = []
    if not facts["empty"]:
        solvers = facts["solvers"]
        fig = success_vs_conditioning(facts["per_pose"], solvers, facts["sigma_threshold"])
        title = ("Success rate per pose against the pose's conditioning; lines: means in "
                 "quantile bins; dotted: the ill-conditioning threshold.")  # fmt: skip
        figures.append({**_figure(fig, figdir, f"{name}-success", tex_dir), "title": title})
        pooled = curves.assign(pose="all poses") if not curves.empty else curves
        targets = ecdf_targets((config.get("report") or {}).get("ecdf_targets"))
        fig = ecdf_figure(pooled, solvers, ["all poses"], targets)
        title = "Runtime-to-target ECDFs pooled over all poses (COCO style)."
        figures.append({**_figure(fig, figdir, f"{name}-ecdf", tex_dir), "title": title})
        panel = [("all poses (poses as blocks)", facts["ranks"], facts["cd"])]
        figures.append({**_figure(cd_figure(panel, 1), figdir, f"{name}-cd", tex_dir),
                        "title": "Critical-difference diagram over poses: mean rank of each "
                                 "solver's per-pose median f_pose."})  # fmt: skip
    text = text_env().get_template("studies_workspace.txt.j2").render(w=facts)
    tables = [] if facts["empty"] else [_table(
        f"{name}-1", "Per solver over the workspace poses.", facts["table"],
        [Key("solver", "Solver")],
        [Metric("success", "success rate", "pct"),
         Metric("success_well", "success, well-conditioned poses", "pct"),
         Metric("success_ill", "success, ill-conditioned poses", "pct"),
         Metric("median_f_pose", "median f_pose", "n3"),
         Metric("mean_rank", "mean rank over poses", "n3")],
    )]  # fmt: skip
    return {
        "kind": "workspace",
        "group": group,
        "facts": facts,
        "figures": figures,
        "text": text,
        "tables": tables,
    }


def write_studies_report(config: dict, html_path, tex_path, roots: dict[str, str],
                         pdf: bool = True) -> list[Path]:  # fmt: skip
    """Write the studies report; roots maps study name -> its results directory."""
    html_path, tex_path = Path(html_path), Path(tex_path)
    tex_dir = tex_path.parent
    figdir = tex_dir / FIGURE_DIR
    groups = group_studies(config)
    threshold = _threshold(groups)
    sections = []
    for group, members in groups.items():
        members = {n: s for n, s in members.items() if n in roots}
        if not members:
            continue
        single = len(members) == 1 and next(iter(members.values())).generate is not None
        if single:
            name, study = next(iter(members.items()))
            sections.append(_workspace_section(group, name, study, roots, config, figdir, tex_dir))
        else:
            sections.append(_variants_section(group, members, roots, config, figdir, tex_dir,
                                              threshold))  # fmt: skip
    for section in sections:
        section["html"], section["latex"] = to_html(section["text"]), to_latex(section["text"])
        members = groups[section["group"]]
        section["title"] = (next(iter(members.values())).title if len(members) == 1
                            else section["group"].replace("_", " ").capitalize())  # fmt: skip
    findings = text_env().get_template("studies_findings.txt.j2").render(sections=sections)
    context = {
        "title": config["report"]["title"] + ": studies",
        "sections": sections, "provenance": provenance(config),
        "findings_html": to_html(findings), "findings_latex": to_latex(findings),
    }  # fmt: skip
    html_path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(html_env().get_template("studies.html.j2").render(**context), html_path)
    write_text_atomic(latex_env().get_template("studies.tex.j2").render(**context), tex_path)
    written = [html_path, tex_path]
    if pdf and (compiled := compile_pdf(tex_path)) is not None:
        written.append(compiled)
    return written


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule studies_report: report/studies.html and report/studies.tex, one section per study
    group (rule studies_pdf compiles the PDF). spec: the report's config sections plus
    ``studies`` and ``roots`` (study name -> results folder); inputs: every study's files (read
    from the roots); outputs: html, tex."""
    config = {k: v for k, v in spec.items() if k != "roots"}
    for path in write_studies_report(config, outputs["html"], outputs["tex"],
                                     dict(spec["roots"]), pdf=False):  # fmt: skip
        log.info("wrote %s", path)
