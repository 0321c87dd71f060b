"""Number formatting for tables and report sentences, one function for text, HTML and LaTeX.

Format codes: "s" (string), "d" (integer), "f<k>" (k decimals), "e<k>" (scientific, k decimals),
"g<k>" (k significant digits), "p" (p-value: scientific with 2 decimals, "< 1e-300" for an
underflowed 0), "pct" (fraction as a percentage with 1 decimal), "vec<k>" (a sequence of numbers
with k decimals), "bool" (yes/no). A missing value (None, NaN, empty) is an em dash. The
"text" target writes powers of ten with Unicode superscripts (2.19×10⁻⁷), which
:mod:`ikbench.report.markup` turns into HTML or LaTeX.
"""

from __future__ import annotations

import math
import unicodedata
from collections.abc import Sequence
from html import escape as html_escape

import numpy as np
import pandas as pd

__all__ = ["DASH", "format_value", "latex_escape", "is_missing"]

DASH = "—"
MINUS = "−"  # U+2212 for HTML and text; LaTeX math mode gets '-'
UNDERFLOW = 1e-300
_TO_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")

_LATEX_SPECIAL = {
    "\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
    "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}",
    "—": "---", "–": "--", "−": "$-$", "Δ": r"$\Delta$", "χ": r"$\chi$", "²": r"$^2$",
    "σ": r"$\sigma$", "°": r"$^\circ$", "≤": r"$\le$", "≥": r"$\ge$", "×": r"$\times$",
    "±": r"$\pm$", "η": r"$\eta$", "ε": r"$\varepsilon$", "μ": r"$\mu$", "α": r"$\alpha$",
    "‖": r"$\|$", "·": r"$\cdot$", "<": r"$<$", ">": r"$>$", "’": "'", "≈": r"$\approx$",
    "√": r"$\surd$", "π": r"$\pi$", "θ": r"$\theta$", "→": r"$\to$", "|": r"\textbar{}",
    "∈": r"$\in$", "₀": r"$_0$", "τ": r"$\tau$", "∞": r"$\infty$", "“": "``", "”": "''",
}  # fmt: skip


def latex_escape(text: str) -> str:
    """Escape LaTeX specials and map the few non-ASCII symbols the report uses to LaTeX; any
    other non-ASCII character is folded to ASCII (pdflatex without extra fonts cannot set it)."""
    return "".join(_LATEX_SPECIAL.get(ch, ch if ord(ch) < 128 else _fold(ch)) for ch in str(text))


def _fold(ch: str) -> str:
    folded = unicodedata.normalize("NFKD", ch).encode("ascii", "ignore").decode("ascii")
    return folded or "?"


def is_missing(value) -> bool:
    """None, NaN, pandas NA or the empty string."""
    if value is None or (isinstance(value, str) and value == ""):
        return True
    if isinstance(value, float | np.floating):
        return math.isnan(value)
    if value is pd.NA:
        return True
    return False


def format_value(value, fmt: str = "s", target: str = "text") -> str:
    """Format one cell for target "text", "html" or "latex" (already escaped for that target)."""
    if is_missing(value):
        return {"latex": "---"}.get(target, DASH)
    if fmt.startswith("vec"):
        return _format_vector(value, int(fmt[3:] or 4), target)
    if fmt == "bool":
        return "yes" if bool(value) else "no"
    if fmt == "s" or isinstance(value, str):
        text = str(value)
        return _escape(text, target)
    number = float(value)
    if math.isinf(number):
        return (
            _escape(("−" if number < 0 else "") + "∞", target)
            if target != "latex"
            else (r"$-\infty$" if number < 0 else r"$\infty$")
        )
    if fmt == "d":
        return _signed(f"{int(round(number)):d}", target)
    if fmt == "pct":
        return _signed(f"{100.0 * number:.1f}", target) + (r"\%" if target == "latex" else "%")
    if fmt == "p":
        if number == 0.0:
            return {"latex": r"$<10^{-300}$", "html": "&lt; 10<sup>−300</sup>"}.get(
                target, "< 10⁻³⁰⁰"
            )
        return _scientific(number, 2, target)
    kind, digits = fmt[0], int(fmt[1:] or 3)
    if kind == "f":
        return _signed(f"{number:.{digits}f}", target)
    if kind == "e":
        return _scientific(number, digits, target)
    if kind == "g":
        text = f"{number:.{digits}g}"
        if "e" in text:
            return _scientific(number, max(digits - 1, 0), target)
        return _signed(text, target)
    raise ValueError(f"unknown format code {fmt!r}")


def _escape(text: str, target: str) -> str:
    if target == "html":
        return html_escape(text)
    if target == "latex":
        return latex_escape(text)
    return text


def _signed(text: str, target: str) -> str:
    """Replace an ASCII leading minus with a typographic one ('-0.000' stays a plain zero)."""
    if text.startswith("-"):
        body = text[1:]
        if set(body) <= set("0.") and target != "latex":
            return body
        return ("$-$" if target == "latex" else MINUS) + body
    return text


def _scientific(number: float, digits: int, target: str) -> str:
    """m × 10^e, or the plain mantissa when the exponent is 0."""
    if number == 0.0:
        return "0"
    exponent = int(math.floor(math.log10(abs(number))))
    mantissa = number / 10.0**exponent
    if round(abs(mantissa), digits) >= 10.0:
        mantissa, exponent = mantissa / 10.0, exponent + 1
    m = f"{mantissa:.{digits}f}"
    if exponent == 0:
        return _signed(m, target)
    if target == "html":
        return f"{_signed(m, target)}×10<sup>{_signed(str(exponent), target)}</sup>"
    if target == "latex":
        return f"${m}\\times10^{{{exponent}}}$"
    return f"{_signed(m, target)}×10{str(exponent).translate(_TO_SUPERSCRIPT)}"


def _format_vector(value, digits: int, target: str) -> str:
    values: Sequence = list(np.asarray(value, dtype=float).ravel())
    inner = ", ".join(format_value(v, f"f{digits}", target) for v in values)
    return f"({inner})"
