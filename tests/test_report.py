"""The report: every table and figure in a self-contained HTML, sentences that match the
statistics they state, methods from the config, provenance, and a LaTeX file that compiles."""

from __future__ import annotations

import copy
import math
import os
import re
import shutil
from importlib import resources

import numpy as np
import pandas as pd
import pytest
import yaml

from browser import CHROMIUM, cell_alignments
from ikbench.config import validate_config
from ikbench.paper.numbers import load_paper
from ikbench.rendering.formatting import format_value, numbers_in_text
from ikbench.rendering.latex import compile_pdf, needs_rerun
from ikbench.rendering.markup import to_html, to_latex
from ikbench.report.comparison import comparison_context, kendall_tau
from ikbench.report.figures.figure_registry import FIGURES
from ikbench.report.inputs import load_inputs
from ikbench.report.paper_report import mid_sentence, text_env, write_report
from ikbench.report.provenance import config_hash, rule_times
from ikbench.report.tables.table_registry import table_stems
from ikbench.studies.studies_report import write_studies_report
from synthetic_results import build_bundle, copy_bundle, shared_bundle, write_synthetic_results


@pytest.fixture(scope="module")
def bundle(repo_root, config, tmp_path_factory):
    """A copy of the shared synthetic bundle, its report rebuilt with benchmark files to read."""
    built = copy_bundle(shared_bundle(str(repo_root / "config" / "config.yaml")),
                        tmp_path_factory.mktemp("report") / "bundle")  # fmt: skip
    results = built["root"] / "results"
    bench = results / "benchmarks"
    (bench / "montecarlo" / "PSO").mkdir(parents=True, exist_ok=True)
    header = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
    (bench / "lm.tsv").write_text(header + "1.5\t0:00:01\t100.0\t1\t1\t1\t0\t0\t0\t1\n")
    for shard, seconds in (("0000", 2.0), ("0001", 3.0)):
        (bench / "montecarlo" / "PSO" / f"{shard}.tsv").write_text(
            header + f"{seconds}\t0:00:02\t50.0\t1\t1\t1\t0\t0\t0\t1\n"
        )
    write_report(config, built["root"] / "report" / "report.html",
                 built["root"] / "report" / "report.tex", built["tables"], built["figures"],
                 built["runs"], built["lm"], built["trajectory"], built["stats"],
                 sorted(bench.glob("**/*.tsv")), bench, pdf=False)  # fmt: skip
    return built


@pytest.fixture(scope="module")
def html(bundle):
    return (bundle["root"] / "report" / "report.html").read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def inputs(bundle, config):
    return load_inputs(config, bundle["runs"], lm=bundle["lm"], trajectory=bundle["trajectory"],
                       stats=bundle["stats"])  # fmt: skip


@pytest.fixture(scope="module")
def comparison_text(inputs):
    return text_env().get_template("comparison.txt.j2").render(c=comparison_context(inputs))


def test_html_holds_every_table_and_figure(html):
    for stem in table_stems():
        number = stem.removeprefix("table-").lstrip("0")
        assert f'id="table-{number}"' in html, stem
    for spec in FIGURES:
        assert f'<figure id="{spec.id}">' in html
    assert html.count('src="data:image/png;base64,') == len(FIGURES)


def test_html_is_self_contained(html):
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", html, re.I)
    assert "<link" not in html and "<script" not in html
    assert not re.search(r"url\(\s*['\"]?https?:", html)
    assert all(ref.startswith("#") for ref in re.findall(r'href="([^"]*)"', html))


def test_comparison_sentences_match_the_statistics(inputs, comparison_text):
    friedman = inputs.stat("friedman_objective").set_index("pose")
    ranks = inputs.stat("ranks_objective")
    for pose, label in (("home", "Home configuration"), ("near_singular", "Near-singularity")):
        line = next(
            s for s in comparison_text.splitlines() if s.startswith(f"- {label}, objective")
        )
        order = ranks[ranks.pose == pose].sort_values(["mean_rank", "solver"])["solver"]
        assert f"ours {' < '.join(order)};" in line
        chi2 = format_value(friedman.loc[pose, "chi2"], "n3", "text")
        assert (
            f"Friedman χ² = {chi2} over {int(friedman.loc[pose, 'n_blocks'])} paired runs" in line
        )
        assert "the paper's χ² = 1807," in line or pose != "home"
    summary = inputs.stat("summary")
    home = summary[summary.pose == "home"].sort_values("mean").iloc[0]
    mean = format_value(home["mean"], "n3", "text")
    assert f"the lowest mean f_pose is {home['solver']}'s ({mean})" in comparison_text
    normality = inputs.stat("normality")
    rejected = int((normality.verdict == "rejected").sum())
    assert (
        f"rejected (α = 0.05) for {rejected} of our {len(normality)} solver–pose" in comparison_text
    )
    lm = inputs.lm.set_index("pose")
    iterations = int(lm.loc["industrial_painting", "iterations"])
    assert f"LM, Industrial painting: converged in {iterations} iterations" in comparison_text


def test_wilcoxon_pair_counts_keep_their_own_denominators(inputs):
    """A solver missing from our runs shrinks our pair count (4 solvers: 6 pairs), never the
    paper's (5 solvers: 10 pairs, all significant)."""
    from dataclasses import replace

    from ikbench.statistics.study_tables import compute_all

    runs = inputs.runs[inputs.runs["solver"] != "ALO"]
    four = replace(inputs, runs=runs, stats=compute_all(runs))
    text = text_env().get_template("comparison.txt.j2").render(c=comparison_context(four))
    lines = [s for s in text.splitlines() if "Holm-significant Wilcoxon pairs" in s]
    assert len(lines) == 6  # 3 poses x 2 metrics
    for line in lines:
        assert re.search(r"Wilcoxon pairs: \d of 6 \(the paper: 10 of 10\)\.", line), line
    full = text_env().get_template("comparison.txt.j2").render(c=comparison_context(inputs))
    assert full.count("of 10 (the paper: 10 of 10).") == 6


@pytest.mark.parametrize("name", ["comparison", "methods", "studies_variants", "studies_workspace"])
def test_no_number_is_typed_into_a_sentence_template(name):
    source = resources.files("ikbench.rendering").joinpath(f"templates/{name}.txt.j2").read_text()
    literal = re.sub(r"\{\{.*?\}\}|\{%.*?%\}|\{#.*?#\}", "", source, flags=re.S)
    assert not re.findall(r"[0-9]", literal)


def test_comparison_renders_into_the_html(html, comparison_text):
    assert to_html(comparison_text) in html


def test_methods_come_from_the_config(html, config):
    for solver in config["protocol"]["solvers"]:
        assert f"<h4>{solver}</h4>" in html
        for key, value in config["solvers"][solver]["hyperparameters"].items():
            shown = numbers_in_text(str(value), "html")  # 1e-12 as 1×10<sup>−12</sup>
            assert f"{key} = {shown}" in html
    assert f"ran {config['protocol']['runs']} independent runs per pose" in html
    assert f"singularity penalty &quot;{config['objective']['penalty']}&quot;" in html


@pytest.mark.parametrize("name", ["PSO", "GWO", "GA", "JADE", "ALO"])
def test_solver_choices_write_no_hyperparameter_value(name):
    """Each paper solver declares its choices: (choice, why) for a choice naming declared
    hyperparameters (their values are read from the study, written nowhere else), (choice,
    value, why) for a convention that is no hyperparameter; every declared hyperparameter is
    named by a choice, so the methods table shows each with its reason."""
    from ikbench.report.methods import choice_rows, solver_documentation

    doc = solver_documentation(name)
    assert doc["summary"] and len(doc["choices"]) >= 3 and doc["origin"] == ""
    named = set()
    for entry in doc["choices"]:
        assert all(isinstance(x, str) and x.strip() for x in entry), entry
        names = {n.strip() for n in entry[0].split(",")}
        if len(entry) == 2:
            assert names <= set(doc["defaults"]), (name, entry)
            named |= names
        else:
            assert len(entry) == 3 and not names & set(doc["defaults"]), (name, entry)
    assert named == set(doc["defaults"]), name
    rows = choice_rows(doc["choices"], doc["defaults"], doc["declarations"])
    assert len(rows) == len(doc["choices"])  # no hyperparameter left without its reason


def test_a_choice_writing_a_hyperparameters_value_is_refused():
    """A (choice, value, why) entry naming a declared hyperparameter would repeat its value:
    the class is refused when it is created."""
    from ikbench.solvers import Metaheuristic
    from ikbench.solvers.hyperparameters import DeclarationError, Hyperparameter

    with pytest.raises(DeclarationError, match="writes the value of a declared hyperparameter"):
        type("Twice", (Metaheuristic,), {
            "HYPERPARAMETERS": (Hyperparameter("F", 0.5, "Weight."),),
            "DESIGN_CHOICES": (("F", "0.5", "Storn and Price."),),
        })  # fmt: skip
    with pytest.raises(DeclarationError, match=r"names no declared hyperparameter\(s\) \['G'\]"):
        type("Unnamed", (Metaheuristic,), {
            "HYPERPARAMETERS": (Hyperparameter("F", 0.5, "Weight."),),
            "DESIGN_CHOICES": (("G", "Storn and Price."),),
        })  # fmt: skip


def test_a_declared_hyperparameter_without_a_choice_gets_its_meaning():
    from ikbench.report.methods import choice_rows
    from ikbench.solvers.hyperparameters import Hyperparameter

    declarations = (Hyperparameter("F", 0.5, "Differential weight."),
                    Hyperparameter("CR", 0.9, "Crossover rate."))  # fmt: skip
    rows = choice_rows((("F", "Storn and Price."), ("init", "uniform", "Common draws.")),
                       {"F": 0.7, "CR": 0.9}, declarations)  # fmt: skip
    assert rows == [("F", "0.7", "Storn and Price."), ("init", "uniform", "Common draws."),
                    ("CR", "0.9", "Crossover rate.")]  # fmt: skip


def test_methods_choices_are_a_table_of_the_studys_values(config, monkeypatch):
    """The methods table shows a configured hyperparameter's value, not the default; the
    solvers' docstrings are not read (editing one changes nothing)."""

    import ikbench.solvers.pso as pso_module
    from ikbench.report.methods import methods_context

    cfg = copy.deepcopy(config)
    cfg["solvers"]["PSO"]["hyperparameters"].update(boundary="wrap", c1=1.5)
    before = methods_context(cfg)
    monkeypatch.setattr(pso_module, "__doc__", "Choices: edited")
    monkeypatch.setattr(pso_module.PSO, "__doc__", "Choices: edited")
    assert methods_context(cfg) == before
    pso = next(s for s in before["solvers"] if s["name"] == "PSO")
    rows = [(c, v) for c, v, _ in pso["choices"]]
    assert ("boundary", "wrap") in rows and ("w_max, w_min, c1, c2", "0.9, 0.4, 1.5, 2.0") in rows
    text = text_env().get_template("methods.txt.j2").render(m=before)
    assert "| boundary | wrap | Projection onto the box" in text
    html, latex = to_html(text), to_latex(text)
    assert "<tr><td>boundary</td><td>wrap</td><td>Projection onto the box" in html
    assert ":mod:" not in html and "<pre>" not in html
    assert "boundary & wrap & Projection onto the box" in latex and "\\toprule" in latex


def test_markup_table():
    text = "| choice | value |\n|---|---|\n| a & b | 10⁻³ |"
    assert to_html(text) == ('<table class="text-table"><thead><tr><th>choice</th><th>value</th>'
                             "</tr></thead><tbody><tr><td>a &amp; b</td><td>10<sup>−3</sup></td>"
                             "</tr></tbody></table>")  # fmt: skip
    latex = to_latex(text)
    assert "choice & value \\\\\n\\midrule\na \\& b & 10$^{-3}$ \\\\" in latex


def test_provenance(bundle, html, config):
    assert config_hash(config) in html  # the bundle's report was built from this config
    times = rule_times(sorted((bundle["root"] / "results" / "benchmarks").glob("**/*.tsv")),
                       bundle["root"] / "results" / "benchmarks")  # fmt: skip
    row = times.set_index("rule").loc["montecarlo"]
    assert (row.jobs, row.wall_s, row.max_s) == (2, 5.0, 3.0)
    assert "<td>montecarlo</td><td>2</td><td>5.00</td><td>3.00</td>" in html


def test_markup_and_kendall_tau():
    text = "## Head\n\nA p of 2.19×10⁻⁷.\n\n- one\n- two"
    assert (
        to_html(text)
        == "<h3>Head</h3>\n<p>A p of 2.19×10<sup>−7</sup>.</p>\n<ul><li>one</li><li>two</li></ul>"
    )
    assert r"$^{-7}$" in to_latex(text) and r"\begin{itemize}" in to_latex(text)
    assert kendall_tau(["A", "B", "C"], ["A", "B", "C"]) == pytest.approx(1.0)
    assert kendall_tau(["A", "B", "C"], ["C", "B", "A"]) == pytest.approx(-1.0)


def test_degenerate_runs_render_with_dashes(tmp_path, config, bundle):
    runs = pd.read_parquet(bundle["runs"])
    runs = runs[(runs.solver != "JADE") & (runs.run < 2)].copy()
    out = build_bundle(tmp_path, config, n_runs=2, runs_frame=runs)
    text = (tmp_path / "report" / "report.html").read_text(encoding="utf-8")
    assert "Missing from our runs: JADE" in text
    assert "—" in text and 'id="table-15c"' in text
    assert out["report"][0].exists()


def test_a_declared_figure_that_is_absent_stops_the_report_naming_it(tmp_path, config, bundle):
    """Inside the DAG every figure is a declared input: a missing one is broken wiring, an
    error naming the file (not an empty image), and no report file is written."""
    figures = tmp_path / "figures"
    shutil.copytree(bundle["figures"], figures)
    (figures / "fig-04-qq.png").unlink()
    with pytest.raises(FileNotFoundError, match=r"report input missing: .*fig-04-qq\.png"):
        write_report(config, tmp_path / "r.html", tmp_path / "r.tex", bundle["tables"], figures,
                     bundle["runs"], pdf=False)  # fmt: skip
    assert not (tmp_path / "r.html").exists() and not (tmp_path / "r.tex").exists()


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex not installed "
                    "(apt-get install texlive-latex-base texlive-latex-recommended)")  # fmt: skip
def test_latex_compiles(bundle):
    pdf = compile_pdf(bundle["root"] / "report" / "report.tex", max_runs=1)
    assert pdf is not None and pdf.read_bytes()[:5] == b"%PDF-"


def _studies_config(config) -> dict:
    cfg = copy.deepcopy(config)
    variant = {"group": "penalty_ablation", "runs": 4, "runs_per_shard": 4}
    cfg["studies"] = {
        "penalty_none": {**variant, "title": "No penalty", "objective": {"penalty": "none"}},
        "penalty_barrier": {**variant, "title": "Barrier", "objective": {"penalty": "barrier"}},
        "ws": {"group": "workspace", "title": "Workspace", "runs": 4, "runs_per_shard": 4,
               "poses": {"generate": {"count": 3, "sigma_threshold": 0.01}}},
    }  # fmt: skip
    return validate_config(cfg)


def write_studies_inputs(folder, config) -> tuple[dict, dict]:
    """(config with the studies, {study: root}): synthetic runs of every study of
    :func:`_studies_config` under ``folder`` (4 runs each) and the workspace study's pose set,
    its third pose ill-conditioned."""
    cfg = _studies_config(config)
    roots = {}
    for seed, name in enumerate(cfg["studies"]):
        write_synthetic_results(folder / name, config, n_runs=4, study=name, seed=seed)
        roots[name] = str(folder / name)
    poses = {name: {**entry, "sigma_min_best": sigma, "ill_conditioned": sigma < 0.01}
             for (name, entry), sigma in zip(config["poses"].items(), (0.12, 0.11, 0.004),
                                             strict=True)}  # fmt: skip
    (folder / "ws" / "poses.yaml").write_text(yaml.safe_dump({"study": "ws", "poses": poses}))
    return cfg, roots


def test_studies_report_has_a_section_per_group(tmp_path, config):
    cfg, roots = write_studies_inputs(tmp_path, config)
    html_path, tex_path = tmp_path / "report" / "studies.html", tmp_path / "report" / "studies.tex"
    written = write_studies_report(cfg, html_path, tex_path, roots, pdf=False)
    text = html_path.read_text(encoding="utf-8")
    assert 'id="study-penalty_ablation"' in text and 'id="study-workspace"' in text
    assert text.count('src="data:image/png;base64,') == 4
    assert not re.search(r"""(src|href)\s*=\s*["']?https?:""", text)
    # the variant the paper's numbers resemble, recomputed here from the runs
    summary = load_paper()["summary"]
    distances = {}
    for name in ("penalty_none", "penalty_barrier"):
        runs = pd.read_parquet(tmp_path / name / "runs.parquet")
        means = runs.groupby(["pose", "solver"])["f_pose"].mean()
        logs = [abs(math.log10(means[(p, s)] / v[1])) for p, rows in summary.items()
                for s, v in rows.items()]  # fmt: skip
        distances[name] = float(np.median(logs))
    closest = min(distances, key=distances.get)
    title = cfg["studies"][closest]["title"]
    assert f"resemble &quot;{title}&quot; most" in text
    assert format_value(distances[closest], "n3", "text") in text
    assert "3 poses (1 ill-conditioned" in text
    if shutil.which("pdflatex"):
        assert compile_pdf(written[1], max_runs=1) is not None


def test_pdf_job_fails_naming_the_tex_without_pdflatex(tmp_path, monkeypatch):
    from ikbench.rendering import latex
    from ikbench.rendering import latex as pdf

    tex = tmp_path / "report.tex"
    tex.write_text("\\documentclass{article}\\begin{document}x\\end{document}\n")
    monkeypatch.setattr(latex.shutil, "which", lambda name: None)
    with pytest.raises(SystemExit, match=r"pdflatex not found: .*report\.tex not compiled"):
        pdf.run({}, {"tex": str(tex)}, {"pdf": str(tex.with_suffix(".pdf"))})
    assert not tex.with_suffix(".pdf").exists()


def _fake_pdflatex(folder, stale_passes: int):
    """A pdflatex on PATH (in ``folder``/bin) that counts its passes in passes.txt and logs
    LaTeX's rerun request for its first ``stale_passes`` passes (as when the TOC moves pages)."""
    bin_dir = folder / "bin"
    bin_dir.mkdir()
    script = bin_dir / "pdflatex"
    script.write_text(
        "#!/bin/sh\n"
        'stem=$(basename "$3" .tex)\n'
        "n=$(($(cat passes.txt 2>/dev/null || echo 0) + 1)); echo $n > passes.txt\n"
        f'if [ $n -le {stale_passes} ]; then\n'
        '  echo "LaTeX Warning: Label(s) may have changed. Rerun to get cross-references'
        ' right." > "$stem.log"\n'
        'else echo "Output written on $stem.pdf (1 page)." > "$stem.log"; fi\n'
        'printf "%%PDF-1.5" > "$stem.pdf"; touch "$stem.aux" "$stem.toc"\n'
    )  # fmt: skip
    script.chmod(0o755)
    return bin_dir


@pytest.mark.parametrize(("stale", "max_runs", "passes"), [(0, 5, 1), (2, 5, 3), (9, 4, 4)])
def test_pdflatex_reruns_until_the_log_stops_asking(tmp_path, monkeypatch, stale, max_runs,
                                                    passes):  # fmt: skip
    """One pass more after each log asking for a rerun, at most max_runs; aux files removed."""
    monkeypatch.setenv("PATH", f"{_fake_pdflatex(tmp_path, stale)}:{os.environ['PATH']}")
    tex = tmp_path / "report.tex"
    tex.write_text("\\documentclass{article}\\begin{document}x\\end{document}\n")
    assert compile_pdf(tex, max_runs=max_runs) == tmp_path / "report.pdf"
    assert int((tmp_path / "passes.txt").read_text()) == passes
    assert not (tmp_path / "report.aux").exists() and not (tmp_path / "report.log").exists()


@pytest.mark.parametrize(("log", "rerun"), [
    ("LaTeX Warning: Label(s) may have changed. Rerun to get cross-references right.", True),
    ("Package rerunfilecheck Warning: File `r.out' has changed.\n"
     "(rerunfilecheck)                Rerun to get outlines right", True),
    ("Package longtable Warning: Table widths have changed. Rerun LaTeX.", True),
    ("Output written on report.pdf (42 pages, 1234 bytes).", False),
])  # fmt: skip
def test_needs_rerun_reads_latex_hyperref_and_longtable_requests(log, rerun):
    assert needs_rerun(log) is rerun


@pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (apt-get install chromium)")
def test_html_headers_align_with_their_columns(bundle):
    """A key (text) column's header is left-aligned over its left-aligned values (Table 3's
    "Parameter", 15b's "Metric", 15c's "Pair"); the provenance wall times are right-aligned
    (review 42, item 16)."""
    tables = {t["id"] or t["cls"]: t for t in cell_alignments(
        bundle["root"] / "report" / "report.html")}  # fmt: skip
    checked = []
    for t in tables.values():
        if "report-table" not in t["cls"]:
            continue
        keys = [c for c in t["body"] if c["cls"] == "key"]
        assert all(c["align"] == "left" for c in keys), t["id"]
        for head in t["head"][: len(keys)]:
            assert head["align"] == "left", (t["id"], head["text"])
            checked.append((t["id"], head["text"]))
        if len(t["head"]) > len(keys):  # the first value column's header stays right-aligned
            assert t["head"][len(keys)]["align"] == "right", t["id"]
    assert {("table-3", "Parameter"), ("table-15b", "Metric"), ("table-15c", "Pair")} <= set(
        checked)  # fmt: skip
    times = tables["prov prov-times"]
    assert [c["align"] for c in times["head"]] == ["left"] + ["right"] * 4
    assert [c["text"] for c in times["body"]][:2] == [
        "montecarlo",
        "2",
    ]  # 2 shards; most wall time first
    assert [c["align"] for c in times["body"]] == ["left"] + ["right"] * 4


def test_latex_intro_keeps_the_citations_parentheses(bundle):
    """report.tex.j2's ((( ))) markers once swallowed the literal parentheses (review 42, 6)."""
    tex = (bundle["root"] / "report" / "report.tex").read_text(encoding="utf-8")
    citation = load_paper()["report"]["citation"]
    assert f"inverse kinematics by metaheuristics ({citation}). Each table" in tex


@pytest.mark.parametrize(("runs", "sentence"), [
    (1000, "A test statistic such as χ² grows with the number of paired runs and its p-value "
           "shrinks; with the paper's number of runs they compare in size as well as by verdict "
           "and by order."),
    (8, "A test statistic such as χ² grows with the number of paired runs and its p-value "
        "shrinks, so with a different number of runs they are compared by verdict and by order, "
        "not by size."),
])  # fmt: skip
def test_comparison_says_how_statistics_compare_at_its_run_counts(inputs, runs, sentence):
    """Section 2 speaks of a different number of runs only when the counts differ (review 42,
    item 14: both were 1000)."""
    facts = {**comparison_context(inputs), "runs_min": runs, "runs_max": runs}
    assert load_paper()["protocol"]["runs_per_solver_and_pose"] == 1000
    text = text_env().get_template("comparison.txt.j2").render(c=facts)
    assert text.startswith(f"Our runs: {runs} per solver and pose; the paper's: 1000. {sentence}")


def test_latex_links_to_a_table_part_go_to_its_table():
    """HTML numbers a table's later parts table-8-2, ...; LaTeX keeps them in one float
    labelled table-8 (review 42, item 7: \\hyperref[table-8-2] was dead)."""
    assert to_latex("[Tables 8, 10](#table-8-2)") == r"\hyperref[table-8]{Tables 8, 10}"
    assert to_latex("[b](#table-15b) [c](#table-D1-3) [w](#why-differ)") == (
        r"\hyperref[table-15b]{b} \hyperref[table-D1]{c} \hyperref[why-differ]{w}")  # fmt: skip
    assert to_html("[x](#table-8-2)") == '<p><a href="#table-8-2">x</a></p>'


@pytest.mark.parametrize(("title", "inside"), [
    ("One budget per solver", "one budget per solver"),
    ("GA with MATLAB ga's default operators", "GA with MATLAB ga's default operators"),
    ("Fitness = f_pose", "fitness = f_pose"), ("eta = 1e-3", "eta = 1e-3"),
])  # fmt: skip
def test_titles_lose_their_capital_mid_sentence_but_not_an_acronym(title, inside):
    assert mid_sentence(title) == inside


def test_series_lists_items_as_a_sentence_does():
    from ikbench.report.paper_report import series

    assert [series(x) for x in ([], ["a"], ["a", "b"], [3, 3, 1])] == ["", "a", "a and b",
                                                                      "3, 3 and 1"]  # fmt: skip
    assert series(["x", "y", "z"], quoted=True) == "“x”, “y” and “z”"
