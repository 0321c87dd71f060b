"""The discrepancy stage's jobs on the synthetic results, and the report section they feed:
"Why the numbers differ" (id why-differ), linked from "Paper vs reproduction"."""

from __future__ import annotations

import html
import math
import re
import shutil
import subprocess

import pandas as pd
import pytest
import yaml

from ikbench.discrepancy import budget_figure, calibration, verdict_tables
from ikbench.rendering.formatting import format_value
from ikbench.report.paper_report import write_report
from synthetic_results import shared_bundle

# The specs of the stage's jobs (heldout_spec, stage_spec and calibration_spec in one), with
# few bootstrap replicates and known-truth tables ("same" replays as a stop rule: a relative
# tolerance of 0.5 over 2 iterations).
SPEC = {"best_of": 1000, "alpha": 0.05, "zero_method": "wilcox", "replicates": 40, "seed": 5,
        "titles": {"wrapped": "Wrapped bounds", "same": "Changes no run"},
        "where": {"wrapped": "Eq. 20"}, "hypotheses": ["wrapped", "same"],
        "parts": {"wrapped": ["PSO.boundary"], "same": ["stop rule"]}, "tables": 2,
        "budgets": [20, 300],
        "stop_rules": {"same": {"stagnation": 2, "stagnation_unit": "iterations",
                                "tolerance": 0.5, "solvers": ["PSO"]}}}  # fmt: skip
# The stage fixture adds a "combination" of the two.
COMBINED = {**SPEC, "titles": {**SPEC["titles"], "both": "Both"},
            "hypotheses": ["wrapped", "same", "both"],
            "parts": {**SPEC["parts"], "both": ["PSO.boundary", "stop rule"]},
            "combines": {"both": ["wrapped", "same"]}}  # fmt: skip
CALIBRATION = {"rates": "calibration.csv", "cells": "calibration_cells.csv",
               "trials": "calibration_trials.csv", "truths": "calibration_truths.csv"}  # fmt: skip


def run_stage(built, out, hypothesis_runs, spec=SPEC):
    """The stage's four jobs on a results bundle into ``out``, as the workflow runs them
    (``hypothesis_runs``: the run tables of the spec's hypotheses, in its order); the bundle's
    own curves stand in for the held-aside runs."""
    names = {"heldout": "heldout.csv", "cells": "heldout_cells.csv", "bands": "bands.csv"}
    verdict_tables.run_heldout(spec, {"curves": str(built["curves"]), "runs": str(built["runs"])},
                            {k: str(out / v) for k, v in names.items()})  # fmt: skip
    hypotheses = [str(p) for p in hypothesis_runs]
    verdict_tables.run_scores(spec, {"runs": str(built["runs"]), "hypotheses": hypotheses},
                          {"scores": str(out / "paired.csv"),
                           "cells": str(out / "paired_cells.csv")})  # fmt: skip
    calibration.run(spec, {"curves": str(built["curves"]), "runs": str(built["runs"]),
                                       "heldaside": str(built["curves"]),
                                       "hypotheses": hypotheses},
                                {k: str(out / v) for k, v in CALIBRATION.items()})  # fmt: skip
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
    assert list(table.index) == ["protocol", "common", "per_solver", "per_cell", "paper_times",
                                 "matched_solver", "matched_cell"]  # fmt: skip
    assert table["k"].tolist() == [0, 1, 5, 15, 1, 5, 15]
    # AICc with k + 1 parameters (tau) on 15 means; undefined at 16
    for _, row in table.iterrows():
        k = row["k"] + 1
        if k < 14:
            assert row["aicc"] == pytest.approx(row["neg2ll"] + 2 * k + 2 * k * (k + 1) / (14 - k))
        else:
            assert math.isnan(row["aicc"])
    assert table["chosen"].sum() == 1 and table.loc[table["aicc"].idxmin(), "chosen"]
    protocol, matched = table.loc["protocol"], table.loc["matched_cell"]
    assert protocol["delta_std"] == protocol["delta_std_low"] == protocol["delta_std_high"] == 0
    # kept only on held-out outcomes: the paired intervals of the std score below 0, to the
    # protocol and to the mean-matched protocol
    for _, row in table.iterrows():
        assert row["kept"] == (row["k"] > 0 and row["delta_std_high"] < 0
                               and row["delta_std_matched_high"] < 0
                               and row["explained"] >= max(protocol["explained"],
                                                           matched["explained"]))  # fmt: skip
    cells = pd.read_csv(stage["out"] / "heldout_cells.csv")
    assert len(cells) == 7 * 15
    # the per-solver budget is one budget per solver, shared by its poses
    per_solver = cells[cells["family"] == "per_solver"]
    assert (per_solver.groupby("solver")["evaluations"].nunique() == 1).all()


def test_calibration_covers_every_cell_and_family(stage):
    trials = pd.read_csv(stage["out"] / "calibration_trials.csv", keep_default_na=False)
    explained = trials[trials["decision"] == "explained"]
    assert explained.groupby("family")[["solver", "pose"]].apply(
        lambda f: len(f.drop_duplicates())).eq(15).all()  # fmt: skip
    assert set(explained["family"]) == {
        "protocol", "common", "per_solver", "per_cell", "paper_times", "matched_solver",
        "matched_cell"}  # fmt: skip
    truths = pd.read_csv(stage["out"] / "calibration_truths.csv", keep_default_na=False)
    assert truths["kind"].value_counts().to_dict() == {
        "protocol": 1, "common": 2, "per_solver": 2, "per_cell": 2, "paper_times": 2,
        "rescaled": 2, "wrong solver": 2, "stop rule": 1}  # fmt: skip
    rates = pd.read_csv(stage["out"] / "calibration.csv")
    supported = trials[trials["decision"] == "supported"]
    assert set(supported["family"]) <= {"wrapped", "same", "both"}
    assert (supported.loc[supported["family"] == "same", "truth_class"] != "").all()
    assert {"explained", "kept", "chosen", "supported"} <= set(rates["decision"])


def test_paired_table_same_runs(stage):
    paired = pd.read_csv(stage["out"] / "paired.csv").set_index("variant")
    assert (paired["n"] == stage["half"]).all()  # the protocol on the variants' runs only
    same = paired.loc["same"]
    assert same["score"] == paired.loc["protocol", "score"]
    assert same["delta_low"] == same["delta_high"] == 0.0 and not same["supported"]
    cells = pd.read_csv(stage["out"] / "paired_cells.csv")
    pso = cells[cells["solver"] == "PSO"].pivot(index="pose", columns="variant", values="mean")
    assert (pso["wrapped"] / pso["protocol"]).tolist() == pytest.approx([2.0] * len(pso))
    assert paired.loc["protocol_matched", "mean_score"] == pytest.approx(0.0, abs=1e-12)


def test_report_section_why_differ(stage):
    html, tex = stage["html"], stage["tex"]
    assert html.count('id="why-differ"') == 1
    comparison = html[html.index('id="comparison"') : html.index('id="why-differ"')]
    assert 'href="#why-differ"' in comparison
    findings = html[html.index('id="key-findings"') : html.index('id="comparison"')]
    assert 'href="#why-differ"' in findings and "what the fit did not see" in findings
    assert "\\label{why-differ}" in tex and "\\ref{why-differ}" in tex
    # Tables D1 and D2 come from the report's table renderer too (wrapped labels, intervals)
    table = html[html.index('id="table-D1"') :]
    table = table[: table.index("</table>")]
    assert table.count("<tr") == 1 + 7 + 1 and table.count(" (fitted)</td>") == 6  # + notes
    heldout = pd.read_csv(stage["out"] / "heldout.csv").set_index("family")
    std, low, high = (format_value(heldout.loc["per_solver", f"heldout_std{e}"], "n3", "html")
                      for e in ("", "_low", "_high"))  # fmt: skip
    assert f"<td>{std} [{low}, {high}]</td>" in table
    d2 = html[html.index('id="table-D2"') :]
    d2 = d2[: d2.index("</table>")]
    assert d2.count("<tr") == 1 + 5 + 1  # the protocol, the mean-matched, 3 variants, + notes
    assert "Wrapped bounds<br><small>Eq. 20</small></td>" in d2
    for name in ("D1", "D2"):
        assert f"\\renewcommand{{\\thetable}}{{{name}}}" in tex
    assert tex.count("\\begin{landscape}") >= 2 and "p{17em}" in tex
    # the protocol's "explained" is quoted with its calibrated rates (Table D3's first row)
    rates = pd.read_csv(stage["out"] / "calibration.csv").set_index(["decision", "family"])
    r = rates.loc[("explained", "protocol")]
    quoted = (
        f"“explained” on known truths: true positives {int(r['tp'])} of "
        f"{int(r['tp_trials'])} ({format_value(r['tp_rate'], 'n2', 'text')} ["
    )
    assert quoted in html
    # a decision whose false-positive interval is not below its true-positive one is no evidence
    rest = html[html.index(quoted) :]
    end = rest.index("])", rest.index("false positives")) + 2
    flagged = rest[end:].startswith(": the false-positive rate is not clearly below")
    assert flagged == (not r["fp_high"] < r["tp_low"]), rest[: end + 80]
    for n in range(1, 6):
        assert html.count(f"Table D{n}.") == 1
    assert 'id="figure-why-differ"' in html and "Figure D1." in html
    assert "\\renewcommand{\\thetable}{D\\arabic{table}}" in tex
    # Tables D3-D5 come from the report's table renderer, numbered by the section
    for name in ("D3", "D4", "D5"):
        assert f'id="table-{name}"' in html and f"\\renewcommand{{\\thetable}}{{{name}}}" in tex
    d3 = html[html.index('id="table-D3"') :]
    assert d3[: d3.index("</table>")].count("<tr") == 1 + 7 + 1  # a row per family, + notes
    assert "rejected" not in html[html.index('id="why-differ"') :].split("Table 5")[0]
    # the combination, named with its singles and checked against the rule (neither single is
    # supported here, so the rule combines nothing)
    assert "“Both” (Wrapped bounds + Changes no run; " in html
    text = html.replace("&#x27;", "'")
    assert "was chosen by hand after the singles' results of an earlier run were seen" in text
    assert ("is not the rule's choice: fewer than two parts have a supported setting, so the rule "
            "picks no combination.") in text  # fmt: skip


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
                "our protocol as printed and than the protocol rescaled to the paper's means, "
                "and explain "
                + (f"{counts[0]} of the {cells} cells each" if len(set(counts)) == 1 else
                   f"{', '.join(map(str, counts[:-1]))} and {counts[-1]} of the {cells} cells "
                   "respectively") + f" (the protocol: {int(protocol['explained'])})")  # fmt: skip
    elif names:
        said = (f"{names[0]} predicts the paper's std better than our protocol as printed and "
                "than the protocol rescaled to the paper's means, and "
                f"explains {counts[0]} of the {cells} cells "
                f"(the protocol: {int(protocol['explained'])})")  # fmt: skip
    else:
        said = ("no budget predicts the paper's std better than both our protocol as printed "
                "and the protocol rescaled to the paper's means; the protocol explains "
                f"{int(protocol['explained'])} of the {cells} cells")  # fmt: skip
    findings = html.unescape(stage["html"][: stage["html"].index('id="comparison"')])
    assert ("Why the numbers differ: fitted on the paper's means alone (their likelihood under "
            "our own sampling variance; the paper's std, best and ranks enter no fit) and judged "
            f"on what the fit did not see, {said}") in findings  # fmt: skip


def test_run_variants_paragraph_sums_up_table_d2(stage):
    """The "Run variants" paragraph counts Table D2's verdicts and names the closest supported
    variant, instead of restating every row's numbers (review 42, item 17), by the section's
    one criterion against both baselines."""
    paired = pd.read_csv(stage["out"] / "paired.csv").set_index("variant")
    q, m = paired.loc["protocol"], paired.loc["protocol_matched"]
    variants = paired.drop(index=["protocol", "protocol_matched"])
    supported = variants[variants["supported"].astype(bool)].sort_values("delta", kind="stable")
    assert (variants["supported"] == ((variants["delta_high"] < 0)
                                      & (variants["delta_matched_high"] < 0))).all()  # fmt: skip

    def n3(v):
        return format_value(v, "n3", "text")

    verb = "is" if len(supported) == 1 else "are"
    expected = (
        f"Run variants (Table D2: {q['n']} runs per cell, the protocol restricted to the same run "
        f"indices; the criterion: protocol {n3(q['score'])} [{n3(q['score_low'])}, "
        f"{n3(q['score_high'])}], mean-matched protocol {n3(m['score'])} [{n3(m['score_low'])}, "
        f"{n3(m['score_high'])}]): {len(supported)} of the {len(variants)} variants {verb} "
        "supported by paired differences below 0 to both"
    )  # fmt: skip
    if len(supported):
        best = supported.iloc[0]
        expected += (f", the closest to the paper “{best['title']}” ({n3(best['delta'])} "
                     f"[{n3(best['delta_low'])}, {n3(best['delta_high'])}])")  # fmt: skip
    text = html.unescape(stage["html"])
    paragraph = text[text.index("Run variants (") :]
    paragraph = paragraph[: paragraph.index("</p>")]
    assert paragraph.startswith(expected)
    assert "“supported” on known truths: true positives" in paragraph


def test_table_d2_protocol_row_has_no_paired_difference(stage):
    """Table D2's protocol row shows "—" for its paired difference, as D1 does, with D1's note."""
    d2 = stage["html"][stage["html"].index('id="table-D2"') :]
    d2 = d2[: d2.index("</table>")]
    protocol = next(r for r in d2.split("<tr") if "The protocol" in r or ">protocol<" in r)
    assert "0 [0, 0]" not in protocol and "—" in protocol
    assert "—: no value (the protocol has no paired difference to itself" in d2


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
    """hyperref names D1-D5 and Figure D1 table.D1 ..., not table.1 again (review 42, item 7):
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
    """Table D5's paper times keep three significant digits: GA's 31.0 s beside ALO's 28.6 s
    (a g-format printed "31"), JADE's 0.0867 s as it is."""
    from ikbench.discrepancy.section import _budget_table

    rows = [{"solver": s, "evaluations": e, "paper_time_s": t, "time_family": f}
            for s, e, t, f in (("ALO", 420, 28.6, 15030), ("GA", 2046, 31.0, 14030),
                               ("JADE", 540, 0.0867, 300))]  # fmt: skip
    cells = re.findall(r"<td[^>]*>(.*?)</td>", _budget_table(rows)["html"])
    assert cells[2::4] == ["28.6", "31.0", "0.0867"]  # the paper's time column
