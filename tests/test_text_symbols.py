"""Report text from the config and the solvers' design choices is written with the symbols
latex_escape sets (‖ ² × ± → −), not ASCII stand-ins ("||e_p||^2", "x", "+-", "->")."""

from __future__ import annotations

import re

from ikbench.rendering.formatting import latex_escape
from ikbench.solvers.gwo import GWO

ASCII_MATHS = re.compile(r"\|\||\^2|\d \+- ?\d|\+-\d| x |->")


def _texts(config) -> dict[str, str]:
    """Every title / where / sweep text of the studies and the discrepancy hypotheses."""
    entries = {**config["studies"], **config["discrepancy"]["hypotheses"]}
    return {f"{name}.{key}": str(entry[key]) for name, entry in entries.items()
            for key in ("title", "where", "sweep") if key in (entry or {})}  # fmt: skip


def test_config_texts_use_the_report_symbols(config):
    texts = _texts(config)
    assert len(texts) > 20
    assert {k: t for k, t in texts.items() if ASCII_MATHS.search(t)} == {}
    assert latex_escape(texts["residual_physical.title"]) == (
        r"Physical residual: $\|$e\_p$\|$$^{2}$ + (0.25 m $\times$ angle)$^{2}$, barrier penalty"
    )
    assert latex_escape(texts["smooth_rescaled.title"]) == (
        r"Smooth penalty of eq. 16--17 with $\eta$ = 10$^{-3}$ (10$^{-6}$ $\times$ the printed "
        "1000)"
    )
    assert texts["wrap_bounds.where"].endswith("best joints sit exactly at ±180°")


def test_gwo_design_choice_prints_gwo_m_update_of_a():
    """The '*' of GWO.m's a = 2 - l*(2/Max_iter) had been lost from the text (not by the
    markup nor by latex_escape, which keep '*': it was missing from the string)."""
    why = {entry[0]: entry[-1] for entry in GWO.DESIGN_CHOICES}["a_initial, a_final"]
    assert "(GWO.m: a = 2 − l × 2 / Max_iter)" in why
    assert "“linear 2 → 0”" in why


def test_methods_text_writes_numbers_and_norms_as_the_tables_do(config):
    """The Methods paragraph: LM's tolerance 1e-8 and sigma_min bound 1e-4 and ALO's
    roulette_eps 1e-12 as powers of ten (not '1e-08'), the norms with ‖ and no stray '_F'."""
    from ikbench.report.methods import methods_context
    from ikbench.report.paper_report import text_env

    text = text_env().get_template("methods.txt.j2").render(m=methods_context(config))
    assert "tolerance 1×10⁻⁸ on the error norm" in text
    assert "below σ_min = 1×10⁻⁴" in text
    assert "roulette_eps = 1×10⁻¹²" in text
    assert "f_pose = √(‖e_p‖² + ‖R_d − R(q)‖²)" in text
    assert re.search(r"\d[eE][-+]?\d", text) is None and "||" not in text and "²_F" not in text
