"""Number formatting for tables, figure labels and report sentences: one rule, four targets.

Every real number goes through :func:`format_number`: ``digits`` significant digits whatever the
magnitude, scientific notation (m × 10^e) below 1e-3 and from 1e6 up, and never a zero for a
non-zero value (1.2e-16 prints as 1.20×10⁻¹⁶, not 0.000); a power of ten keeps at most three
significant digits. Targets: "text" (Unicode superscripts,
2.19×10⁻⁷, which :mod:`ikbench.rendering.markup` turns into HTML or LaTeX), "html", "latex"
and "mpl" (matplotlib mathtext, for figure labels). With ``exp_slot`` the power of ten sits in a box
wide enough for an exponent of ``exp_slot`` characters (an empty box for a number without one;
:func:`exponent_chars` gives what a column needs), so that right-aligned numbers of one column
line up on the exponent. With ``frac_slot`` a number with fewer than ``frac_slot`` digits after
its decimal point (of the mantissa, for a power of ten) is padded with invisible digits (HTML:
figure spaces U+2007, and a punctuation space U+2008 for a missing point; LaTeX: a phantom) set
after the power-of-ten box, so that with both slots a right-aligned column lines up on the
decimal point whether a number is printed plain or as m × 10^e, and a mantissa keeps its
"×10^e" next to it (:func:`fraction_chars` gives the column's slot).

Format codes of :func:`format_value`: "s" (string), "d" (integer), "n<k>" (k significant digits,
default 3), "g<k>" (the same with trailing zeros dropped, for constants such as α = 0.05), "p"
(p-value: n3, "< 10⁻³⁰⁰" for an underflowed 0), "pct" (fraction as a percentage, n3),
"vec<k>" (a sequence, each element with k decimals; an element that would print as zero
without being zero prints in scientific notation), "bool" (yes/no); a bool under any other
code prints True/False (as the CSV writes it), not as a number. "f<k>" and "e<k>" are
accepted as n<k+1>. A missing value (None, NaN, empty) is an em dash.
"""

from __future__ import annotations

import math
import re
import unicodedata
from collections.abc import Iterable, Sequence
from html import escape as html_escape

import numpy as np
import pandas as pd

__all__ = [
    "DASH", "format_number", "format_value", "is_scientific", "latex_escape", "is_missing",
    "exponent_chars", "exponent_slot_em", "fraction_chars", "numbers_in_text",
]  # fmt: skip

DASH = "—"
MINUS = "−"  # U+2212 for HTML and text; LaTeX math mode gets '-'
UNDERFLOW = 1e-300
SCIENTIFIC_BELOW = 1e-3
SCIENTIFIC_FROM = 1e6
SCIENTIFIC_DIGITS = 3  # at most this many significant digits in scientific notation
# width (em) of '×10' and of one exponent character: LaTeX (Computer Modern), HTML (sans-serif)
EXP_EM = {"latex": (1.8, 0.42), "html": (2.2, 0.5)}
TARGETS = ("text", "html", "latex", "mpl")
_TO_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
FROM_SUPERSCRIPT = str.maketrans("⁻⁰¹²³⁴⁵⁶⁷⁸⁹", "-0123456789")
SUPERSCRIPT_RUN = re.compile("([⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+)")  # one group: re.split keeps the runs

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
    """Escape LaTeX specials and map the few non-ASCII symbols the report uses to LaTeX; a run
    of Unicode superscripts (10⁻³⁰⁰) becomes one math superscript (10$^{-300}$); straight
    quotes become TeX's curly ones ("x" -> ``x'', an opening 'x' -> `x', an apostrophe stays
    '); any other non-ASCII character is folded to ASCII (pdflatex without extra fonts cannot
    set it)."""
    pieces = SUPERSCRIPT_RUN.split(str(text))  # plain, run, plain, ..., plain
    out, before = [], " "  # the character before (the start counts as a space): a quote's side
    for i, piece in enumerate(pieces):
        if i % 2:
            out.append(f"$^{{{piece.translate(FROM_SUPERSCRIPT)}}}$")
        else:
            previous = (before + piece)[:-1]
            out.extend(_latex_char(ch, p) for ch, p in zip(piece, previous, strict=True))
        before = piece[-1:] or before
    return "".join(out)


def _latex_char(ch: str, before: str) -> str:
    """One character for LaTeX; a straight quote opens after a space or an opening bracket."""
    if ch in "\"'":
        opening = before.isspace() or before in "([{"
        if ch == '"':
            return "``" if opening else "''"
        return "`" if opening else "'"
    return _LATEX_SPECIAL.get(ch, ch if ord(ch) < 128 else _fold(ch))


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


def _parts(number: float, digits: int, strip: bool) -> tuple[str, int | None]:
    """(unsigned mantissa or fixed-point text, exponent or None) of |number| != 0, finite."""
    digits = max(int(digits), 1)
    mantissa, exp_text = f"{abs(number):.{digits - 1}e}".split("e")
    exponent = int(exp_text)  # of the rounded value, so 9.9996e-4 -> 1.00e-3 counts as 1e-3
    if 10.0**exponent < SCIENTIFIC_BELOW or 10.0**exponent >= SCIENTIFIC_FROM:
        if digits > SCIENTIFIC_DIGITS:  # more digits of a power of ten say nothing more
            mantissa, exp_text = f"{abs(number):.{SCIENTIFIC_DIGITS - 1}e}".split("e")
            exponent = int(exp_text)
        return (_strip(mantissa) if strip else mantissa), exponent
    text = f"{abs(number):.{max(digits - 1 - exponent, 0)}f}"
    return (_strip(text) if strip else text), None


def _strip(text: str) -> str:
    return text.rstrip("0").rstrip(".") if "." in text else text


def _exponent(value, fmt: str) -> int | None:
    """The power of ten format_value(value, fmt) writes, None when it writes none."""
    kind, digits, strip = _numeric_code(fmt)
    if kind is None or isinstance(value, str) or is_missing(value):
        return None
    try:
        number = float(value) * (100.0 if kind == "pct" else 1.0)
    except (TypeError, ValueError):
        return None
    if number == 0.0 or not math.isfinite(number):
        return None
    return _parts(number, digits, strip)[1]


def is_scientific(value, fmt: str = "n3") -> bool:
    """Whether format_value(value, fmt) writes a power of ten."""
    return _exponent(value, fmt) is not None


def exponent_chars(values: Iterable, fmt: str = "n3") -> int:
    """Characters of the longest exponent format_value writes for these values (with its
    minus sign; 0 when none is written with a power of ten): the exponent slot of a column."""
    exponents = [e for e in (_exponent(v, fmt) for v in values) if e is not None]
    return max((len(str(e)) for e in exponents), default=0)


def exponent_slot_em(chars: int, target: str) -> float:
    """Width (em) of the power-of-ten box for an exponent of `chars` characters."""
    base, per_char = EXP_EM[target]
    return base + per_char * chars


def format_number(number: float, digits: int = 3, target: str = "text", strip: bool = False,
                  exp_slot: int = 0, frac_slot: int = 0) -> str:  # fmt: skip
    """One real number with `digits` significant digits for `target` (see the module doc)."""
    if target not in TARGETS:
        raise ValueError(f"unknown format target {target!r} (one of {', '.join(TARGETS)})")
    number = float(number)
    if math.isnan(number):
        return "---" if target == "latex" else DASH
    if math.isinf(number):
        if target in ("latex", "mpl"):
            return r"$-\infty$" if number < 0 else r"$\infty$"
        return (MINUS if number < 0 else "") + "∞"
    if number == 0.0:
        return "0" + _slot("", target, exp_slot) + _fraction_pad("0", target, frac_slot)
    body, exponent = _parts(number, digits, strip)
    pad = _fraction_pad(body, target, frac_slot)  # after the power of ten: m×10ᵏ stays one
    negative = number < 0
    if exponent is None:
        sign = {"latex": "$-$"}.get(target, MINUS) if negative else ""
        return sign + body + _slot("", target, exp_slot) + pad
    if target == "latex":
        power = f"$\\times10^{{{exponent}}}$"
        return ("$-$" if negative else "") + body + _slot(power, target, exp_slot) + pad
    if target == "mpl":
        return f"${'-' if negative else ''}{body}\\times10^{{{exponent}}}$"
    sign = MINUS if negative else ""
    exp_text = (MINUS if exponent < 0 else "") + str(abs(exponent))
    if target == "html":
        return sign + body + _slot(f"×10<sup>{exp_text}</sup>", target, exp_slot) + pad
    return f"{sign}{body}×10{str(exponent).translate(_TO_SUPERSCRIPT)}"


_E_NUMBER = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?)[eE]([-+]?\d+)(?!\w|\.\d)")


def numbers_in_text(text: str, target: str = "text") -> str:
    """A prose text (a note, a config description) with its e-notation numbers ("5.0e-4",
    "1e-08") written as every other number of the report (format_number with the digits the
    mantissa has: 5.0×10⁻⁴, 1×10⁻⁸, 0.00207), the rest of the text untouched."""

    def number(match: re.Match) -> str:
        mantissa = match.group(1)
        digits = len(mantissa.replace(".", "").lstrip("0")) or 1
        return format_number(float(match.group(0)), digits, target)

    return _E_NUMBER.sub(number, text)


def _fraction_digits(body: str) -> int:
    """Digits after the decimal point of a mantissa or fixed-point text (-1: no point)."""
    return len(body.split(".", 1)[1]) if "." in body else -1


def fraction_chars(values: Iterable, fmt: str = "n3") -> int:
    """Most digits after the decimal point format_value writes for these values (of the
    mantissa of a power of ten; 0 when none has a point): the fraction slot of a column."""
    kind, digits, strip = _numeric_code(fmt)
    if kind is None:
        return 0
    most = 0
    for value in values:
        if isinstance(value, str) or is_missing(value) or isinstance(value, bool):
            continue
        try:
            number = float(value) * (100.0 if kind == "pct" else 1.0)
        except (TypeError, ValueError):
            continue
        if number != 0.0 and math.isfinite(number):
            most = max(most, _fraction_digits(_parts(number, digits, strip)[0]))
    return most


def _fraction_pad(body: str, target: str, frac_slot: int) -> str:
    """Invisible digits (and point) that bring body's fraction to frac_slot digits."""
    have = _fraction_digits(body)
    missing = frac_slot - max(have, 0)
    if frac_slot <= 0 or missing <= 0 or target not in EXP_EM:
        return ""
    point = have < 0
    if target == "html":
        return ("\u2008" if point else "") + "\u2007" * missing
    return f"\\phantom{{{'.' if point else ''}{'0' * missing}}}"


def _slot(power: str, target: str, exp_slot: int) -> str:
    """The power of ten in a box for an exponent of exp_slot characters (aligning a column)."""
    if not exp_slot or target not in EXP_EM:
        return power
    width = exponent_slot_em(exp_slot, target)
    if target == "html":
        return f'<span class="x10" style="min-width:{width:.2f}em">{power}</span>'
    return f"\\makebox[{width:.2f}em][l]{{{power}}}"


def _numeric_code(fmt: str) -> tuple[str | None, int, bool]:
    """(kind, significant digits, strip) of a numeric format code; kind None otherwise."""
    if fmt in ("p", "pct"):
        return fmt, 3, False
    if fmt[:1] in ("n", "f", "e", "g") and (fmt[1:].isdigit() or fmt[1:] == ""):
        digits = int(fmt[1:] or 3)
        if fmt[0] in "fe":  # accepted as n<k+1>
            digits += 1
        return "n", digits, fmt[0] == "g"
    return None, 0, False


def format_value(value, fmt: str = "s", target: str = "text", exp_slot: int = 0,
                 frac_slot: int = 0) -> str:  # fmt: skip
    """Format one cell for target "text", "html", "latex" or "mpl" (escaped for that target)."""
    if is_missing(value):
        return {"latex": "---"}.get(target, DASH)
    if fmt.startswith("vec"):
        return _format_vector(value, int(fmt[3:] or 4), target)
    if fmt == "bool":
        return "yes" if bool(value) else "no"
    if isinstance(value, bool | np.bool_):  # a flag in a number column: as the CSV has it
        return str(bool(value))
    if fmt == "s" or isinstance(value, str):
        return _escape(str(value), target)
    number = float(value)
    if fmt == "d":
        if math.isinf(number):
            return format_number(number, 1, target)
        text = f"{int(round(number)):d}"
        return text.replace("-", {"latex": "$-$"}.get(target, MINUS))
    kind, digits, strip = _numeric_code(fmt)
    if kind is None:
        raise ValueError(f"unknown format code {fmt!r}")
    if kind == "pct":
        percent = r"\%" if target in ("latex", "mpl") else "%"
        return format_number(100.0 * number, digits, target, frac_slot=frac_slot) + percent
    if kind == "p" and number == 0.0:
        return {"latex": r"$<10^{-300}$", "html": "&lt; 10<sup>−300</sup>",
                "mpl": r"$<10^{-300}$"}.get(target, "< 10⁻³⁰⁰")  # fmt: skip
    return format_number(number, digits, target, strip=strip, exp_slot=exp_slot,
                         frac_slot=frac_slot)  # fmt: skip


def _escape(text: str, target: str) -> str:
    if target == "html":
        return html_escape(text)
    if target == "latex":
        return latex_escape(text)
    return text


def _format_vector(value, decimals: int, target: str) -> str:
    values: Sequence = list(np.asarray(value, dtype=float).ravel())
    return "(" + ", ".join(_vector_element(v, decimals, target) for v in values) + ")"


def _vector_element(v: float, decimals: int, target: str) -> str:
    """k decimals, or scientific (3 digits) for a non-zero value that would print as zero."""
    if not math.isfinite(v):
        return format_number(v, 3, target)
    text = f"{abs(v):.{decimals}f}"
    if v != 0.0 and float(text) == 0.0:
        return format_number(v, 3, target)
    if v < 0 and float(text) != 0.0:
        return {"latex": "$-$"}.get(target, MINUS) + text
    return text
