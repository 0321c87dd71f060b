"""The discrepancy stage's jobs on the synthetic results, and the report section they feed:
"Why the numbers differ" (id why-differ), linked from "Paper vs reproduction"."""

from __future__ import annotations

import html as htmllib
import json
import re

import pandas as pd
import pytest
import yaml

from ikbench.analysis.report.render import write_report
from ikbench.jobs import discrepancy_budget, discrepancy_figure, discrepancy_score
from synthetic_results import shared_bundle

SPEC = {"best_of": 1000, "best_floor": 1e-3, "explained_factor": 1.5, "alpha": 0.05,
        "max_iterations": 500, "stagnation": 300,
        "zero_method": "wilcox", "titles": {"wrapped": "Wrapped bounds"},
        "where": {"wrapped": "Eq. 20"}, "hypotheses": ["wrapped"]}  # fmt: skip


def run_stage(built, out, hypothesis_runs):
    """The stage's three jobs on a results bundle into ``out``, as the workflow runs them
    (``hypothesis_runs``: the run table of the one hypothesis of SPEC)."""
    discrepancy_budget.run(SPEC, {"curves": str(built["curves"])},
                           {"cells": str(out / "budget_cells.csv"),
                            "shared": str(out / "budget_shared.csv")})  # fmt: skip
    discrepancy_score.run(SPEC, {"runs": str(built["runs"]), "curves": str(built["curves"]),
                                 "shared": str(out / "budget_shared.csv"),
                                 "hypotheses": [str(hypothesis_runs)]},
                          {"scores": str(out / "scores.csv"), "cells": str(out / "cells.csv"),
                           "conclusions": str(out / "conclusions.json")})  # fmt: skip
    discrepancy_figure.run(
        {},
        {"curves": str(built["curves"]), "cells": str(out / "budget_cells.csv")},
        {"png": str(out / "budget.png"), "pdf": str(out / "budget.pdf")},
    )


@pytest.fixture(scope="module")
def stage(repo_root, tmp_path_factory):
    built = shared_bundle(str(repo_root / "config" / "config.yaml"))
    out = tmp_path_factory.mktemp("discrepancy")
    # A "hypothesis" that reruns PSO with every f_pose doubled (the other solvers stand in).
    runs = pd.read_parquet(built["runs"])
    wrapped = runs[runs["solver"] == "PSO"].assign(f_pose=lambda f: 2 * f["f_pose"])
    wrapped.to_parquet(out / "wrapped.parquet")
    run_stage(built, out, out / "wrapped.parquet")
    with open(repo_root / "config" / "config.yaml", encoding="utf-8") as fh:
        config = yaml.safe_load(fh)
    report = out / "report"
    write_report(config, report / "report.html", report / "report.tex", built["tables"],
                 built["figures"], built["runs"], built["lm"], built["trajectory"],
                 built["stats"], pdf=False, discrepancy_dir=out)  # fmt: skip
    return {"out": out, "html": (report / "report.html").read_text(encoding="utf-8"),
            "tex": (report / "report.tex").read_text(encoding="utf-8"), "runs": runs}  # fmt: skip


def test_score_table_rows_and_rejection(stage):
    scores = pd.read_csv(stage["out"] / "scores.csv")
    assert set(scores["hypothesis"]) == {"protocol", "budget_common", "budget_per_solver",
                                         "wrapped"}  # fmt: skip
    assert list(scores["score"]) == sorted(scores["score"])
    baseline = scores.set_index("hypothesis").loc["protocol"]
    assert not baseline["rejected"] and baseline["cells"] == 15
    for row in scores.itertuples():
        if row.hypothesis != "protocol":
            assert row.rejected == (row.score >= baseline["score"] or row.cells_explained == 0)
    cells = pd.read_csv(stage["out"] / "cells.csv")
    # the "wrapped" variant's PSO means are exactly twice the protocol's (same runs, doubled)
    pso = cells[cells["solver"] == "PSO"].pivot(index="pose", columns="hypothesis",
                                                values="mean")  # fmt: skip
    assert (pso["wrapped"] / pso["protocol"]).tolist() == pytest.approx([2.0] * len(pso))
    gwo = cells[cells["solver"] == "GWO"].pivot(index="pose", columns="hypothesis", values="mean")
    assert gwo["wrapped"].tolist() == pytest.approx(gwo["protocol"].tolist())


def test_conclusions_are_of_the_best_variant(stage):
    scores = pd.read_csv(stage["out"] / "scores.csv")
    result = json.loads((stage["out"] / "conclusions.json").read_text())
    assert result["hypothesis"] == scores[scores["hypothesis"] != "protocol"].iloc[0]["hypothesis"]
    assert set(result["claims"]) == {"ga_best", "alo_worst", "all_pairs_significant"}
    for pose in result["poses"].values():
        assert sorted(pose["objective"]["order"]) == sorted(pose["objective"]["paper_order"])


def test_report_section_why_differ(stage):
    html, tex = stage["html"], stage["tex"]
    assert html.count('id="why-differ"') == 1
    comparison = html[html.index('id="comparison"') : html.index('id="why-differ"')]
    assert 'href="#why-differ"' in comparison
    findings = html[html.index('id="key-findings"') : html.index('id="comparison"')]
    assert 'href="#why-differ"' in findings  # the Key findings link to the section too
    assert "\\label{why-differ}" in tex and "\\ref{why-differ}" in tex
    scores = pd.read_csv(stage["out"] / "scores.csv")
    table = html[html.index('id="table-why-differ"') :]
    table = table[: table.index("</table>")]
    assert table.count("<tr") == len(scores) + 1
    assert table.count("<strong>rejected</strong>") == int(scores["rejected"].sum())
    best = scores[scores["hypothesis"] != "protocol"].iloc[0]
    verdict = re.search(r"The best match is “([^”]+)”: score ([0-9.]+)", html)
    assert htmllib.unescape(verdict.group(1)) == best["title"]
    assert float(verdict.group(2)) == pytest.approx(best["score"], abs=5e-4)
    assert 'id="figure-why-differ"' in html and "data:image/png;base64," in html


def test_report_without_the_stage_has_no_section(repo_root, tmp_path):
    built = shared_bundle(str(repo_root / "config" / "config.yaml"))
    with open(repo_root / "config" / "config.yaml", encoding="utf-8") as fh:
        config = yaml.safe_load(fh)
    write_report(config, tmp_path / "r.html", tmp_path / "r.tex", built["tables"],
                 built["figures"], built["runs"], pdf=False,
                 discrepancy_dir=None)  # fmt: skip
    html = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert "why-differ" not in html
    with pytest.raises(FileNotFoundError, match=r"discrepancy stage output missing: .*scores\.csv"):
        write_report(config, tmp_path / "s.html", tmp_path / "s.tex", built["tables"],
                     built["figures"], built["runs"], pdf=False,
                     discrepancy_dir=tmp_path / "missing")  # fmt: skip
    assert not (tmp_path / "s.html").exists()


def test_budget_figure_prints_at_the_column_width_with_readable_fonts(repo_root, stage):
    """Like every report figure: made at the text-column width (printed at scale 1), no text
    below MIN_FONT_PT."""
    import matplotlib.pyplot as plt

    from ikbench.analysis.discrepancy.budget import budget_table, curve_cells
    from ikbench.analysis.discrepancy.figure import budget_figure
    from ikbench.analysis.discrepancy.score_table import paper_cells
    from ikbench.analysis.figures.style import MIN_FONT_PT, TEXT_WIDTH_IN

    built = shared_bundle(str(repo_root / "config" / "config.yaml"))
    curves = pd.read_parquet(built["curves"])
    paper = paper_cells(sorted(curves["pose"].unique()))
    matched = budget_table(curve_cells(curves), paper, SPEC["best_of"], SPEC["best_floor"])
    fig = budget_figure(curves, matched, paper)
    assert fig.get_size_inches()[0] == pytest.approx(TEXT_WIDTH_IN)
    sizes = [t.get_fontsize() for t in fig.findobj(plt.Text) if t.get_text().strip()]
    assert min(sizes) >= MIN_FONT_PT
    plt.close(fig)
