"""The discrepancy stage's jobs on the synthetic results, and the report section they feed:
"Why the numbers differ" (id why-differ), linked from "Paper vs reproduction"."""

from __future__ import annotations

import html
import re
import shutil
import subprocess

import pandas as pd
import pytest
import yaml

from ikbench.discrepancy import budget_figure, verdict_tables
from ikbench.rendering.formatting import format_value
from ikbench.report.paper_report import write_report
from synthetic_results import shared_bundle

SPEC = {"best_of": 1000, "alpha": 0.05, "zero_method": "wilcox", "replicates": 40, "seed": 5,
        "grid_points": 16, "titles": {"wrapped": "Wrapped bounds", "same": "Changes no run"},
        "where": {"wrapped": "Eq. 20"}, "hypotheses": ["wrapped", "same"]}  # fmt: skip
# The stage fixture adds a "combination" of the two.
COMBINED = {**SPEC, "titles": {**SPEC["titles"], "both": "Both"},
            "hypotheses": ["wrapped", "same", "both"],
            "parts": {"wrapped": ["PSO.boundary"], "same": ["stop rule"],
                      "both": ["PSO.boundary", "stop rule"]},
            "combines": {"both": ["wrapped", "same"]}}  # fmt: skip
OUTPUTS = ("heldout", "cells", "power", "bands")


def run_stage(built, out, hypothesis_runs, spec=SPEC):
    """The stage's three jobs on a results bundle into ``out``, as the workflow runs them
    (``hypothesis_runs``: the run tables of the spec's hypotheses, in its order)."""
    names = {"heldout": "heldout.csv", "cells": "heldout_cells.csv", "power": "power.csv",
             "bands": "bands.csv"}  # fmt: skip
    verdict_tables.run_heldout(spec, {"curves": str(built["curves"]), "runs": str(built["runs"])},
                            {k: str(out / v) for k, v in names.items()})  # fmt: skip
    verdict_tables.run_scores(spec, {"runs": str(built["runs"]),
                                 "hypotheses": [str(p) for p in hypothesis_runs]},
                          {"scores": str(out / "paired.csv"),
                           "cells": str(out / "paired_cells.csv")})  # fmt: skip
    budget_figure.run(
        {},
        {"bands": str(out / "bands.csv"), "cells": str(out / "heldout_cells.csv")},
        {"png": str(out / "budget.png"), "pdf": str(out / "budget.pdf")},
    )


@pytest.fixture(scope="module")
def stage(repo_root, tmp_path_factory):
    built = shared_bundle(str(repo_root / "config" / "config.yaml"))
    out = tmp_path_factory.mktemp("discrepancy")
    # Three "hypotheses" on the first half of the runs: PSO with every f_pose doubled, PSO
    # rerun unchanged (the other solvers stand in from the paper study), and their
    # "combination" (doubled again).
    runs = pd.read_parquet(built["runs"])
    half = runs[(runs["solver"] == "PSO") & (runs["run"] < runs["run"].max() // 2 + 1)]
    half.assign(f_pose=lambda f: 2 * f["f_pose"]).to_parquet(out / "wrapped.parquet")
    half.to_parquet(out / "same.parquet")
    paths = [out / "wrapped.parquet", out / "same.parquet", out / "wrapped.parquet"]
    run_stage(built, out, paths, COMBINED)
    with open(repo_root / "config" / "config.yaml", encoding="utf-8") as fh:
        config = yaml.safe_load(fh)
    report = out / "report"
    write_report(config, report / "report.html", report / "report.tex", built["tables"],
                 built["figures"], built["runs"], built["lm"], built["trajectory"],
                 built["stats"], pdf=False, discrepancy_dir=out)  # fmt: skip
    return {"out": out, "html": (report / "report.html").read_text(encoding="utf-8"),
            "tex": (report / "report.tex").read_text(encoding="utf-8"), "runs": runs,
            "half": int(half["run"].nunique())}  # fmt: skip


def test_heldout_table_rows(stage):
    table = pd.read_csv(stage["out"] / "heldout.csv").set_index("family")
    assert list(table.index) == ["protocol", "common", "per_solver", "per_cell", "paper_times"]
    assert table["k"].tolist() == [0, 1, 5, 15, 1]
    assert (table["aic"] == table["chi2"] + 2 * table["k"]).all()
    protocol = table.loc["protocol"]
    assert protocol["delta_std"] == protocol["delta_std_low"] == protocol["delta_std_high"] == 0
    # kept only on held-out outcomes: the paired interval of the std score below 0
    for _, row in table.iterrows():
        assert row["kept"] == (row["k"] > 0 and row["delta_std_high"] < 0
                               and row["explained"] >= protocol["explained"])  # fmt: skip
    cells = pd.read_csv(stage["out"] / "heldout_cells.csv")
    assert len(cells) == 5 * 15
    # the per-solver budget is one budget per solver, shared by its poses
    per_solver = cells[cells["family"] == "per_solver"]
    assert (per_solver.groupby("solver")["evaluations"].nunique() == 1).all()


def test_power_check_covers_every_target(stage):
    power = pd.read_csv(stage["out"] / "power.csv")
    assert len(power) == 15 * 15
    counts = power["kind"].value_counts()
    assert counts["right"] == 15 and counts["wrong solver"] == 60 and counts["wrong pose"] == 30


def test_paired_table_same_runs(stage):
    paired = pd.read_csv(stage["out"] / "paired.csv").set_index("variant")
    assert (paired["n"] == stage["half"]).all()  # the protocol on the variants' runs only
    same = paired.loc["same"]
    assert same["score"] == paired.loc["protocol", "score"]
    assert same["delta_low"] == same["delta_high"] == 0.0 and not same["supported"]
    cells = pd.read_csv(stage["out"] / "paired_cells.csv")
    pso = cells[cells["solver"] == "PSO"].pivot(index="pose", columns="variant", values="mean")
    assert (pso["wrapped"] / pso["protocol"]).tolist() == pytest.approx([2.0] * len(pso))


def test_report_section_why_differ(stage):
    html, tex = stage["html"], stage["tex"]
    assert html.count('id="why-differ"') == 1
    comparison = html[html.index('id="comparison"') : html.index('id="why-differ"')]
    assert 'href="#why-differ"' in comparison
    findings = html[html.index('id="key-findings"') : html.index('id="comparison"')]
    assert 'href="#why-differ"' in findings and "held out" in findings
    assert "\\label{why-differ}" in tex and "\\ref{why-differ}" in tex
    # Tables D1 and D2 come from the report's table renderer too (wrapped labels, intervals)
    table = html[html.index('id="table-D1"') :]
    table = table[: table.index("</table>")]
    assert table.count("<tr") == 1 + 5 + 1 and table.count(" (fitted)</td>") == 4  # + notes
    heldout = pd.read_csv(stage["out"] / "heldout.csv").set_index("family")
    std, low, high = (format_value(heldout.loc["per_solver", f"heldout_std{e}"], "n3", "html")
                      for e in ("", "_low", "_high"))  # fmt: skip
    assert f"<td>{std} [{low}, {high}]</td>" in table
    d2 = html[html.index('id="table-D2"') :]
    d2 = d2[: d2.index("</table>")]
    assert d2.count("<tr") == 1 + 4 + 1  # the protocol and three variants, + notes
    assert "Wrapped bounds<br><small>Eq. 20</small></td>" in d2
    for name in ("D1", "D2"):
        assert f"\\renewcommand{{\\thetable}}{{{name}}}" in tex
    assert tex.count("\\begin{landscape}") >= 2 and "p{17em}" in tex
    power = pd.read_csv(stage["out"] / "power.csv")
    wrong = power[power["kind"] == "wrong solver"]["explained"].mean()
    printed = re.search(r"cell comes out explained in ([0-9.]+) % of 60 cases", html)
    assert float(printed.group(1)) == pytest.approx(100 * wrong, rel=1e-2)
    for n in range(1, 5):
        assert html.count(f"Table D{n}.") == 1
    assert 'id="figure-why-differ"' in html and "Figure D1." in html
    assert "\\renewcommand{\\thetable}{D\\arabic{table}}" in tex
    # Tables D3 and D4 come from the report's table renderer, numbered by the section
    assert 'id="table-D3"' in html and 'id="table-D4"' in html
    assert "\\renewcommand{\\thetable}{D3}" in tex and "\\renewcommand{\\thetable}{D4}" in tex
    d3 = html[html.index('id="table-D3"') :]
    assert d3[: d3.index("</table>")].count("<tr") == 1 + len(power["kind"].unique())
    assert "rejected" not in html[html.index('id="why-differ"') :].split("Table 5")[0]
    # the combination, named with its singles and checked against the rule (neither single is
    # supported here, so the rule combines nothing)
    assert "“Both” (Wrapped bounds + Changes no run; " in html
    assert ("is not the rule's choice: fewer than two parts have a supported setting, so the rule "
            "picks no combination.") in html.replace("&#x27;", "'")  # fmt: skip


def test_key_finding_counts_the_kept_budgets_cells_of_table_d1(stage):
    """The Key finding on the stage names the families Table D1 keeps (lower-case mid-sentence)
    with the cells they explain, and the protocol's count apart (review 42, item 5)."""
    heldout = pd.read_csv(stage["out"] / "heldout.csv").set_index("family")
    kept = heldout[heldout["kept"].astype(bool)]
    protocol = heldout.loc["protocol"]
    names = [t[0].lower() + t[1:] for t in kept["title"]]
    counts = [int(n) for n in kept["explained"]]
    cells = int(protocol["cells"])
    if len(names) > 1:
        said = (f"{', '.join(names[:-1])} and {names[-1]} predict the paper's std better than "
                "our protocol as printed and explain "
                + (f"{counts[0]} of the {cells} cells each" if len(set(counts)) == 1 else
                   f"{', '.join(map(str, counts[:-1]))} and {counts[-1]} of the {cells} cells "
                   "respectively") + f" (the protocol: {int(protocol['explained'])})")  # fmt: skip
    elif names:
        said = (f"{names[0]} predicts the paper's std better than our protocol as printed and "
                f"explains {counts[0]} of the {cells} cells "
                f"(the protocol: {int(protocol['explained'])})")  # fmt: skip
    else:
        said = ("no budget predicts the paper's std better than our protocol as printed, which "
                f"explains {int(protocol['explained'])} of the {cells} cells")  # fmt: skip
    findings = html.unescape(stage["html"][: stage["html"].index('id="comparison"')])
    assert ("Why the numbers differ: fitted on the means and judged held out (on statistics no "
            f"budget was fitted to), {said}") in findings  # fmt: skip


def test_run_variants_paragraph_sums_up_table_d2(stage):
    """The "Run variants" paragraph counts Table D2's verdicts and names the closest supported
    variant, instead of restating every row's numbers (review 42, item 17)."""
    paired = pd.read_csv(stage["out"] / "paired.csv").set_index("variant")
    q, variants = paired.loc["protocol"], paired.drop(index="protocol")
    supported = variants[variants["supported"].astype(bool)].sort_values("delta", kind="stable")
    best = supported.iloc[0]

    def n3(v):
        return format_value(v, "n3", "text")

    expected = (
        f"Run variants (Table D2: {q['n']} runs per cell, the protocol restricted to the same run "
        "indices; score = mean over cells of (|ln mean ratio| + |ln std ratio|) / 2, protocol "
        f"{n3(q['score'])} [{n3(q['score_low'])}, {n3(q['score_high'])}]): {len(supported)} of "
        f"the {len(variants)} variants are supported by a paired difference below 0, the "
        f"closest to the paper “{best['title']}” ({n3(best['delta'])} [{n3(best['delta_low'])}, "
        f"{n3(best['delta_high'])}]); 1 is not supported at its setting. Combinations"
    )  # fmt: skip
    assert (len(supported), len(variants)) == (2, 3)
    text = html.unescape(stage["html"])
    paragraph = text[text.index("Run variants (") :]
    paragraph = paragraph[: paragraph.index("</p>")]
    assert paragraph.startswith(expected)
    assert "Changes no run" not in paragraph.split("Combinations")[0]  # a D2 row, not restated


def test_table_d2_protocol_row_has_no_paired_difference(stage):
    """Table D2's protocol row shows "—" for its paired difference, as D1 does, with D1's note."""
    d2 = stage["html"][stage["html"].index('id="table-D2"') :]
    d2 = d2[: d2.index("</table>")]
    protocol = next(r for r in d2.split("<tr") if "The protocol" in r or ">protocol<" in r)
    assert "0 [0, 0]" not in protocol and "—" in protocol
    assert "—: no value (the protocol has no paired difference to itself)." in d2


def test_every_latex_link_target_is_a_label(stage):
    """Every \\hyperref/\\ref target of the .tex is a \\label of it (a table part's HTML anchor,
    table-8-2, links its table's float in LaTeX)."""
    tex = stage["tex"]
    targets = set(re.findall(r"\\hyperref\[([^\]]+)\]", tex)) | set(
        re.findall(r"\\ref\{([^}]+)\}", tex)
    )
    labels = set(re.findall(r"\\label\{([^}]+)\}", tex))
    assert {"table-8", "why-differ", "table-15b"} <= targets
    assert targets - labels == set()


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex not installed")
def test_d_numbered_floats_have_their_own_pdf_destinations(stage):
    """hyperref names D1-D4 and Figure D1 table.D1 ..., not table.1 again (review 42, item 7):
    one pdflatex pass logs no duplicate destination."""
    folder = stage["out"] / "report"
    done = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-draftmode", "report.tex"],
                          cwd=folder, capture_output=True, text=True, timeout=300)  # fmt: skip
    log = (folder / "report.log").read_text(encoding="utf-8", errors="replace")
    assert done.returncode == 0, log[-2000:]
    assert "destination with the same identifier" not in log
    assert "\\renewcommand{\\theHtable}{D\\arabic{table}}" in stage["tex"]


def test_report_without_the_stage_has_no_section(repo_root, tmp_path):
    built = shared_bundle(str(repo_root / "config" / "config.yaml"))
    with open(repo_root / "config" / "config.yaml", encoding="utf-8") as fh:
        config = yaml.safe_load(fh)
    write_report(config, tmp_path / "r.html", tmp_path / "r.tex", built["tables"],
                 built["figures"], built["runs"], pdf=False,
                 discrepancy_dir=None)  # fmt: skip
    html = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert "why-differ" not in html
    with pytest.raises(FileNotFoundError, match=r"stage output missing: .*heldout\.csv"):
        write_report(config, tmp_path / "s.html", tmp_path / "s.tex", built["tables"],
                     built["figures"], built["runs"], pdf=False,
                     discrepancy_dir=tmp_path / "missing")  # fmt: skip
    assert not (tmp_path / "s.html").exists()


def test_band_figure_prints_at_the_column_width_with_readable_fonts(stage):
    """Like every report figure: made at the text-column width (printed at scale 1), no text
    below MIN_FONT_PT."""
    import matplotlib.pyplot as plt

    from ikbench.discrepancy.budget_figure import band_figure
    from ikbench.discrepancy.verdict_tables import paper_frame
    from ikbench.rendering.figure_style import MIN_FONT_PT, TEXT_WIDTH_IN

    bands = pd.read_csv(stage["out"] / "bands.csv")
    cells = pd.read_csv(stage["out"] / "heldout_cells.csv")
    paper = paper_frame(sorted(bands["pose"].unique()))
    fig = band_figure(bands, cells[cells["family"] == "per_solver"], paper)
    assert fig.get_size_inches()[0] == pytest.approx(TEXT_WIDTH_IN)
    sizes = [t.get_fontsize() for t in fig.findobj(plt.Text) if t.get_text().strip()]
    assert min(sizes) >= MIN_FONT_PT
    plt.close(fig)


def test_band_figure_rows_name_their_pose_and_quantity(stage):
    """The y axis of each row's first panel says what it shows: the pose and f_pose."""
    import matplotlib.pyplot as plt

    from ikbench.discrepancy.budget_figure import band_figure
    from ikbench.discrepancy.verdict_tables import paper_frame

    bands = pd.read_csv(stage["out"] / "bands.csv")
    cells = pd.read_csv(stage["out"] / "heldout_cells.csv")
    fig = band_figure(bands, cells[cells["family"] == "per_solver"],
                      paper_frame(sorted(bands["pose"].unique())))  # fmt: skip
    n_solvers = bands["solver"].nunique()
    labels = [ax.get_ylabel() for ax in fig.axes[::n_solvers]]
    expected = {"home": "Home", "industrial_painting": "Industrial painting",
                "near_singular": "Near-singularity"}  # fmt: skip
    order = [p for p in expected if p in set(bands["pose"])]
    assert labels == [f"{expected[p]}\nf_pose" for p in order]
    plt.close(fig)


def test_a_sweep_with_no_supported_setting_is_rejected_over_its_range():
    from ikbench.discrepancy.section import _sweeps

    rows = pd.DataFrame(
        {
            "variant": ["a", "b", "c", "d"],
            "title": ["A", "B", "C", "D"],
            "sweep": ["window", "window", "tol", ""],
            "supported": [False, False, True, False],
            "delta": [0.1, 0.2, -0.3, 0],
            "delta_low": [0.0, 0.1, -0.4, 0],
            "delta_high": [0.2, 0.3, -0.2, 0],
        }
    )
    # "tol" has one setting only: no range is covered, so it is no sweep of its own
    (window,) = _sweeps(rows)
    assert (window["name"], window["titles"], window["rejected"]) == ("window", ["A", "B"], True)
    assert window["supported"] == [] and window["best"] == "A"
    rows.loc[1, ["supported", "delta", "delta_low", "delta_high"]] = [True, -0.5, -0.6, -0.4]
    (window,) = _sweeps(rows)
    assert window["rejected"] is False and window["supported"] == ["B"]
    assert (window["best"], window["best_delta_high"]) == ("B", -0.4)


def test_combinations_are_checked_against_the_rule():
    from ikbench.discrepancy.section import _combinations

    rows = pd.DataFrame({
        "variant": ["s", "g", "w", "sg"], "title": ["S", "G", "W", "S+G"],
        "supported": [True, True, False, True], "delta": [-0.4, -0.1, 0.2, -0.5],
        "delta_low": [-0.5, -0.2, 0.1, -0.6], "delta_high": [-0.3, -0.05, 0.3, -0.4],
        "parts": ["stop rule", "GA.scheme", "PSO.boundary", "GA.scheme; stop rule"],
        "combines": [float("nan")] * 3 + ["s + g"]})  # fmt: skip
    out = _combinations(rows)
    assert out["choice"] == ["S", "G"]
    (row,) = out["rows"]
    assert row["variant"] == "sg" and row["follows"] and row["of"] == ["S", "G"]
    assert (row["best_single"], row["best_single_delta"]) == ("S", -0.4)
    rows.loc[3, "combines"] = "s + w"
    assert not _combinations(rows)["rows"][0]["follows"]


def test_sweep_wording_follows_from_the_sweep_rows():
    """Issue 17, item 5: an unsupported variant is "not supported at this setting" unless its
    sweep covers a range (two settings or more beside the protocol's) and none of them is
    supported: then it is rejected over the swept range."""
    from ikbench.discrepancy.section import NOT_SUPPORTED, REJECTED, _sweeps, verdict_records

    rows = pd.DataFrame({
        "variant": ["protocol", "a", "b", "c", "d", "e"],
        "title": ["P", "A", "B", "C", "D", "E"],
        "sweep": ["", "window", "window", "tol", "unit", "unit"],
        "supported": [False, False, False, False, True, False],
        "delta": [0.0, 0.1, 0.2, 0.05, -0.3, 0.01],
        "delta_low": [0.0, 0.0, 0.1, -0.01, -0.4, -0.02],
        "delta_high": [0.0, 0.2, 0.3, 0.1, -0.2, 0.03]})  # fmt: skip
    sweeps = _sweeps(rows[rows["variant"] != "protocol"])
    assert [(x["name"], x["rejected"]) for x in sweeps] == [("unit", False), ("window", True)]
    verdicts = {r["variant"]: r["verdict"] for r in verdict_records(rows, sweeps)}
    # c: its sweep has one setting, no range; e: its sweep has a supported setting (d)
    assert verdicts == {"protocol": "baseline", "a": REJECTED, "b": REJECTED,
                        "c": NOT_SUPPORTED, "d": "supported", "e": NOT_SUPPORTED}  # fmt: skip
    (window,) = [x for x in sweeps if x["name"] == "window"]
    assert [(r["title"], r["delta_high"]) for r in window["settings"]] == [("A", 0.2), ("B", 0.3)]


def test_budget_table_prints_the_papers_times_to_three_digits():
    """Table D4's paper times keep three significant digits: GA's 31.0 s beside ALO's 28.6 s
    (a g-format printed "31"), JADE's 0.0867 s as it is."""
    from ikbench.discrepancy.section import _budget_table

    rows = [{"solver": s, "evaluations": e, "paper_time_s": t, "time_family": f}
            for s, e, t, f in (("ALO", 420, 28.6, 15030), ("GA", 2046, 31.0, 14030),
                               ("JADE", 540, 0.0867, 300))]  # fmt: skip
    cells = re.findall(r"<td[^>]*>(.*?)</td>", _budget_table(rows)["html"])
    assert cells[2::4] == ["28.6", "31.0", "0.0867"]  # the paper's time column
