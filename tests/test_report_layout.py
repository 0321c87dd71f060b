"""The report reads on screen and in print: no table wider than its column in a 1280 px
browser window (headless Chromium), LaTeX tables unscaled at body size or one step below with
the paper's caption in the same float, a sensible page count, and the Key findings block
worded from the statistics with links to the tables behind each sentence."""

from __future__ import annotations

import re
import shutil
import subprocess

import pytest
import yaml

from browser import CHROMIUM, table_widths
from ikbench.rendering.formatting import format_value, latex_escape
from ikbench.rendering.latex import compile_pdf
from ikbench.rendering.markup import to_html, to_latex
from ikbench.report.inputs import load_inputs
from ikbench.report.paper_report import OUTLINE, write_report
from ikbench.report.tables.table_registry import table_spec
from synthetic_results import shared_bundle

WINDOW_PX = 1280
MAX_PAGES = 45  # the synthetic bundle's PDF has ~30 pages; a float pile-up or a table per
# page would exceed this


@pytest.fixture(scope="module")
def report(repo_root, tmp_path_factory):
    """report.html and report.tex of the shared synthetic bundle, with the full config."""
    built = shared_bundle(str(repo_root / "config" / "config.yaml"))
    with open(repo_root / "config" / "config.yaml", encoding="utf-8") as fh:
        config = yaml.safe_load(fh)
    out = tmp_path_factory.mktemp("layout")
    write_report(config, out / "report.html", out / "report.tex", built["tables"],
                 built["figures"], built["runs"], built["lm"], built["trajectory"],
                 built["stats"], pdf=False)  # fmt: skip
    return {"html": out / "report.html", "tex": out / "report.tex", "bundle": built,
            "config": config}  # fmt: skip


@pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (apt-get install chromium)")
def test_no_table_is_wider_than_its_column_at_1280px(report):
    measured = table_widths(report["html"], WINDOW_PX)
    assert measured["window"] == WINDOW_PX
    assert measured["page"] <= WINDOW_PX  # nothing widens the page either
    tables = [t for t in measured["tables"] if t["id"].startswith("table-")]
    assert len(tables) >= 21  # every paper table (and the later parts of split ones)
    too_wide = [(t["id"], t["scroll"], t["container"]) for t in tables
                if t["scroll"] > t["container"]]  # fmt: skip
    assert not too_wide


def _floats(tex: str) -> list[str]:
    """Each table float or longtable group of the report body."""
    return re.findall(r"\\begin\{table\}\[H\].*?\\end\{table\}|\{\\small\n.*?\\end\{longtable\}"
                      r".*?\n\}", tex, re.S)  # fmt: skip


def test_latex_tables_unscaled_with_their_paper_caption(report):
    tex = report["tex"].read_text(encoding="utf-8")
    assert not re.search(r"\\(resizebox|scalebox|adjustbox)", tex)
    floats = _floats(tex)
    labels = [re.search(r"\\label\{(table-[0-9a-z]+)\}", f).group(1) for f in floats]
    assert {"table-8", "table-15", "table-15c", "table-17", "table-20"} <= set(labels)
    for body in floats:
        tabulars = re.findall(r"\\begin\{(?:tabular|longtable)\}.*?\\end\{(?:tabular|longtable)\}",
                              body, re.S)  # fmt: skip
        assert tabulars
        head = body[: body.index(tabulars[0])]
        assert "\\small" in head  # body size 10 pt, tables one step below
        for tabular in tabulars:  # nothing smaller inside the table
            assert not re.search(r"\\(footnotesize|scriptsize|tiny)", tabular)
    # every "Paper, Table N" caption sits in the float of table N
    captions = re.findall(r"Paper, Table (\d+):", tex)
    assert len(captions) >= 19
    for number in captions:
        owner = [f for f in floats if f"Paper, Table {number}:" in f]
        assert len(owner) == 1 and f"\\label{{table-{number}}}" in owner[0], number
    # placed where the source has them, so the PDF reads in the HTML's order
    assert "[htbp]" not in tex


def _compiled(report, folder, max_runs: int = 1):
    """The report's PDF compiled in ``folder`` (its figure paths made absolute)."""
    tex = folder / "report.tex"
    source = report["tex"].read_text(encoding="utf-8")
    figures = report["bundle"]["figures"]
    source = re.sub(r"\{([^{}]*figures/)(fig-[^{}]+\.pdf)\}",
                    lambda m: "{" + str(figures / m.group(2)) + "}", source)  # fmt: skip
    tex.write_text(source, encoding="utf-8")
    pdf = compile_pdf(tex, max_runs=max_runs)
    assert pdf is not None
    return pdf


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex not installed")
def test_pdf_page_count_is_sensible(report, tmp_path):
    pdf = _compiled(report, tmp_path)
    info = (
        subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True)
        if shutil.which("pdfinfo")
        else None
    )
    pages = (
        int(re.search(r"Pages:\s+(\d+)", info.stdout).group(1))
        if info is not None and info.returncode == 0
        else (len(re.findall(rb"/Type\s*/Page[^s]", pdf.read_bytes())))
    )
    assert 10 <= pages <= MAX_PAGES


@pytest.mark.skipif(shutil.which("pdftotext") is None or shutil.which("pdflatex") is None,
                    reason="pdflatex or pdftotext (poppler-utils) not installed")  # fmt: skip
def test_a_section_opening_with_a_landscape_table_has_its_heading_on_that_page(report, tmp_path):
    """pdflscape starts a new page: a \\section before \\begin{landscape} would stand alone on
    the page before its table (review 42, item 2). The heading opens the landscape page."""
    tex = report["tex"].read_text(encoding="utf-8")
    assert not re.search(r"\\section\{[^}]*\}\n\\begin\{landscape\}", tex)
    opened = re.findall(r"\\begin\{landscape\}\n\\section\{([^}]*)\}", tex)
    tables = report["bundle"]["tables"]
    landscape_first = [
        latex_escape(title) for title, entries in OUTLINE if entries[0].startswith("t:")
        and (tables / f"{table_spec(entries[0][2:]).stem}.tex").read_text(encoding="utf-8")
        .startswith("\\begin{landscape}")
    ]  # fmt: skip
    assert opened == landscape_first and "Pose error" in opened and len(opened) >= 3
    pdf = _compiled(report, tmp_path, max_runs=3)
    pages = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True,
                           check=True).stdout.split("\f")[:-1]  # fmt: skip
    alone = [i + 1 for i, page in enumerate(pages) if len(re.sub(r"\s+", " ", page)) < 80]
    assert alone == []


def test_key_findings_come_first_and_link_their_tables(report):
    html = report["html"].read_text(encoding="utf-8")
    assert html.index('id="key-findings"') < html.index('id="methods"')
    block = re.search(r'<section class="findings">(.*?)</section>', html, re.S).group(1)
    links = re.findall(r'href="#([^"]+)"', block)
    assert links and all(f'id="{anchor}"' in html for anchor in links)
    assert "#why-differ" not in block  # no such section in this report: no link to it
    built, config = report["bundle"], report["config"]
    inputs = load_inputs(config, built["runs"], lm=built["lm"], trajectory=built["trajectory"],
                         stats=built["stats"])  # fmt: skip
    summary = inputs.stat("summary")
    home = summary[summary.pose == "home"].sort_values(["success_rate", "solver"],
                                                       ascending=[False, True])  # fmt: skip
    best = home.iloc[0]
    rate = format_value(best["success_rate"], "pct", "html")
    assert f"Home configuration: {best['solver']} succeeds in {rate} of its runs" in block
    tex = report["tex"].read_text(encoding="utf-8")
    assert tex.index("Key findings") < tex.index("\\tableofcontents")
    assert "\\hyperref[table-8]" in tex


def test_findings_link_why_differ_only_when_that_section_exists(report, tmp_path):
    """Without the discrepancy stage's outputs no link to #why-differ; with them the Key
    findings link to that section, in the HTML and the LaTeX."""
    import pandas as pd

    from ikbench.report.paper_report import render_report
    from test_discrepancy_report import run_stage

    built, config = report["bundle"], report["config"]
    inputs = load_inputs(config, built["runs"], lm=built["lm"], trajectory=built["trajectory"],
                         stats=built["stats"])  # fmt: skip
    args = (inputs, built["tables"], built["figures"], tmp_path)
    html, latex = render_report(*args, discrepancy_dir=None)
    assert "#why-differ" not in html and "why-differ" not in latex
    out = tmp_path / "discrepancy"
    out.mkdir()
    runs = pd.read_parquet(built["runs"])
    runs[runs["solver"] == "PSO"].to_parquet(out / "wrapped.parquet")
    run_stage(built, out, [out / "wrapped.parquet", out / "wrapped.parquet"])
    html, latex = render_report(*args, discrepancy_dir=out)
    block = re.search(r'<section class="findings">(.*?)</section>', html, re.S).group(1)
    assert '<a href="#why-differ">' in block and 'id="why-differ"' in html
    assert "\\hyperref[why-differ]" in latex and "\\label{why-differ}" in latex


def test_markup_links():
    assert to_html("See [Table 8](#table-8).") == '<p>See <a href="#table-8">Table 8</a>.</p>'
    assert to_latex("See [Table 8](#table-8).") == r"See \hyperref[table-8]{Table 8}."
    assert to_html("[a & b](#x-1)") == '<p><a href="#x-1">a &amp; b</a></p>'


@pytest.fixture(scope="module")
def studies_html(tmp_path_factory, config):
    from ikbench.studies.studies_report import write_studies_report
    from test_report import write_studies_inputs

    tmp = tmp_path_factory.mktemp("studies")
    cfg, roots = write_studies_inputs(tmp, config)
    html = tmp / "report" / "studies.html"
    write_studies_report(cfg, html, tmp / "report" / "studies.tex", roots, pdf=False)
    return html


def test_studies_report_findings_first_with_links(studies_html):
    html = studies_html.read_text(encoding="utf-8")
    block = re.search(r'<section class="findings">(.*?)</section>', html, re.S).group(1)
    links = re.findall(r'href="#([^"]+)"', block)
    assert set(links) == {"study-penalty_ablation", "study-workspace"}
    assert all(f'id="{anchor}"' in html for anchor in links)
    assert "the paper&#x27;s numbers resemble" in block or "no variant has results" in block
    tex = (studies_html.parent / "studies.tex").read_text(encoding="utf-8")
    assert "\\label{study-workspace}" in tex and "\\hyperref[study-workspace]" in tex


@pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (apt-get install chromium)")
def test_studies_tables_fit_at_1280px(studies_html):
    measured = table_widths(studies_html, WINDOW_PX)
    assert measured["page"] <= WINDOW_PX
    tables = [t for t in measured["tables"] if t["id"].startswith("table-")]
    assert [t["id"] for t in tables] == ["table-penalty_ablation-1", "table-penalty_ablation-2",
                                         "table-ws-1"]  # fmt: skip
    assert all(t["scroll"] <= t["container"] for t in tables), tables


@pytest.fixture(scope="module")
def league_html(tmp_path_factory, repo_root):
    """The league page of config/test.yaml's tiny league on synthetic queries of every set."""
    from figure_catalog import league_runs
    from ikbench.config import load_config
    from ikbench.league.page import write_league

    league = load_config(repo_root / "config" / "test.yaml")["league"]
    solvers = list(league["solvers"])
    robots = list(league["robots"])
    spec = {"title": league["title"], "robots": robots, "solvers": solvers,
            "random_counts": {s: 40 for s in solvers}, "time_limit_s": league["time_limit_s"],
            "epsilon": league["epsilon"], "start": league["start"], "alpha": 0.05,
            "zero_method": "wilcox"}  # fmt: skip
    out = tmp_path_factory.mktemp("league")
    write_league(
        spec, league_runs(solvers, robots=tuple(robots)), str(out), str(out / "league.html")
    )
    return out / "league.html"


@pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (apt-get install chromium)")
def test_league_tables_fit_at_1280px(league_html):
    measured = table_widths(league_html, WINDOW_PX)
    assert measured["page"] <= WINDOW_PX
    tables = {t["id"]: t for t in measured["tables"]}
    names = ("fastest", "goal", "success", "median", "p99", "published", "table", "friedman",
             "wilcoxon")  # fmt: skip
    assert set(tables) == {f"table-league-{name}" for name in names}
    assert all(t["scroll"] <= t["container"] for t in tables.values()), tables
