"""A tiny markup shared by the HTML and LaTeX reports, so every sentence is written once.

Text templates (``*.txt.j2``) render to this markup; :func:`to_html` and :func:`to_latex` turn it
into either format. Blocks are separated by blank lines: ``## Heading``, ``### Subheading``,
bullet lists (lines starting ``- ``), preformatted blocks fenced by ``` lines, tables (lines
``| a | b | c |``, the first the header; a cell holds no ``|``), and paragraphs.
Unicode superscripts (10⁻³) become <sup> in HTML and ^{...} in LaTeX; a link to an anchor of
the document, ``[Table 8](#table-8)``, becomes <a href> in HTML and \\hyperref in LaTeX.
"""

from __future__ import annotations

import re
import unicodedata
from html import escape

from ikbench.rendering.formatting import FROM_SUPERSCRIPT, SUPERSCRIPT_RUN, latex_escape

__all__ = ["to_html", "to_latex", "blocks", "latex_anchor"]

_LINK = re.compile(r"\[([^\]]+)\]\(#([A-Za-z0-9_-]+)\)")


def _with_links(text: str, plain, link) -> str:
    """text with every [label](#anchor) as link(label, anchor), the rest through plain()."""
    pieces, last = [], 0
    for match in _LINK.finditer(text):
        pieces.append(plain(text[last : match.start()]))
        pieces.append(link(plain(match.group(1)), match.group(2)))
        last = match.end()
    pieces.append(plain(text[last:]))
    return "".join(pieces)


def blocks(text: str) -> list[tuple[str, object]]:
    """Parse markup into (kind, content): heading2/heading3 (str), list (list[str]), pre (str),
    table (list of rows, each a list of cell strings; the first the header), paragraph (str)."""
    out: list[tuple[str, object]] = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i].rstrip()
        if not line.strip():
            i += 1
            continue
        if line.startswith("```"):
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            out.append(("pre", "\n".join(lines[i + 1 : j])))
            i = j + 1
            continue
        if line.startswith("### "):
            out.append(("heading3", line[4:].strip()))
            i += 1
            continue
        if line.startswith("## "):
            out.append(("heading2", line[3:].strip()))
            i += 1
            continue
        if line.startswith("|"):
            rows = []
            while i < len(lines) and lines[i].startswith("|"):
                cells = [c.strip() for c in lines[i].strip().strip("|").split("|")]
                if not all(set(c) <= set("-: ") for c in cells):  # a |---| rule: no row
                    rows.append(cells)
                i += 1
            out.append(("table", rows))
            continue
        chunk = []
        while i < len(lines) and lines[i].strip() and not lines[i].startswith(("```", "## ")):
            chunk.append(lines[i].strip())
            i += 1
        if chunk[0].startswith("- "):
            items: list[str] = []
            for entry in chunk:
                if entry.startswith("- "):
                    items.append(entry[2:])
                else:
                    items[-1] += " " + entry
            out.append(("list", items))
        else:
            out.append(("paragraph", " ".join(chunk)))
    return out


def _html_inline(text: str) -> str:
    return _with_links(text, _html_plain, lambda label, anchor: f'<a href="#{anchor}">{label}</a>')


def _html_plain(text: str) -> str:
    escaped = escape(text)
    return SUPERSCRIPT_RUN.sub(
        lambda m: f"<sup>{m.group(0).translate(FROM_SUPERSCRIPT).replace('-', '−')}</sup>", escaped
    )


def to_html(text: str) -> str:
    """Markup -> HTML fragment."""
    parts = []
    for kind, content in blocks(text):
        if kind == "heading2":
            parts.append(f"<h3>{_html_inline(content)}</h3>")
        elif kind == "heading3":
            parts.append(f"<h4>{_html_inline(content)}</h4>")
        elif kind == "list":
            items = "".join(f"<li>{_html_inline(item)}</li>" for item in content)
            parts.append(f"<ul>{items}</ul>")
        elif kind == "pre":
            parts.append(f"<pre>{escape(content)}</pre>")
        elif kind == "table":
            parts.append(_html_table(content))
        else:
            parts.append(f"<p>{_html_inline(content)}</p>")
    return "\n".join(parts)


def _html_table(rows: list[list[str]]) -> str:
    head = "".join(f"<th>{_html_inline(c)}</th>" for c in rows[0])
    body = "".join("<tr>" + "".join(f"<td>{_html_inline(c)}</td>" for c in row) + "</tr>"
                   for row in rows[1:])  # fmt: skip
    return (f'<table class="text-table"><thead><tr>{head}</tr></thead>'
            f"<tbody>{body}</tbody></table>")  # fmt: skip


def _latex_table(rows: list[list[str]]) -> str:
    """A booktabs tabular at the text width: the last column takes 0.55 of it, the others share
    0.35 (small type, ragged right)."""
    n = len(rows[0])
    narrow = 0.35 / max(n - 1, 1)
    spec = "".join(rf">{{\raggedright\arraybackslash}}p{{{narrow:.3f}\linewidth}}"
                   for _ in range(n - 1))  # fmt: skip
    spec += r">{\raggedright\arraybackslash}p{0.55\linewidth}"
    lines = [" & ".join(_latex_inline(c) for c in row) + r" \\" for row in rows]
    return (  # a group, not braces: "{\\small" opens the report's longtables
        f"\\begingroup\\small\n\\begin{{tabular}}{{@{{}}{spec}@{{}}}}\n\\toprule\n{lines[0]}\n"
        "\\midrule\n" + "\n".join(lines[1:]) + "\n\\bottomrule\n\\end{tabular}\n\\endgroup"
    )


# The anchor of a table's later part in HTML ("table-8-2", tables/render.py to_html); in LaTeX
# every part of a table sits in the one float labelled with the table's id ("table-8").
_TABLE_PART = re.compile(r"^(table-[A-Za-z0-9]+)-[0-9]+$")


def latex_anchor(anchor: str) -> str:
    """The LaTeX label a markup link's ``anchor`` points to: a table part's is its table's."""
    return _TABLE_PART.sub(r"\1", anchor)


def _latex_inline(text: str) -> str:
    return _with_links(
        text, latex_escape, lambda label, anchor: f"\\hyperref[{latex_anchor(anchor)}]{{{label}}}"
    )


def _ascii(text: str) -> str:
    """Non-ASCII folded for verbatim blocks (pdflatex verbatim cannot take UTF-8 symbols)."""
    replacements = {"−": "-", "—": "--", "–": "-", "×": "x", "≤": "<=", "≥": ">=", "±": "+-"}
    text = "".join(replacements.get(ch, ch) for ch in text)
    folded = unicodedata.normalize("NFKD", text).encode("ascii", "replace").decode("ascii")
    return folded


def to_latex(text: str) -> str:
    """Markup -> LaTeX fragment (no preamble)."""
    parts = []
    for kind, content in blocks(text):
        if kind == "heading2":
            parts.append(f"\\subsection*{{{_latex_inline(content)}}}")
        elif kind == "heading3":
            parts.append(f"\\subsubsection*{{{_latex_inline(content)}}}")
        elif kind == "list":
            items = "\n".join(f"  \\item {_latex_inline(item)}" for item in content)
            parts.append(f"\\begin{{itemize}}\n{items}\n\\end{{itemize}}")
        elif kind == "table":
            parts.append(_latex_table(content))
        elif kind == "pre":
            parts.append(
                f"{{\\footnotesize\n\\begin{{verbatim}}\n{_ascii(content)}\n\\end{{verbatim}}\n}}"
            )
        else:
            parts.append(_latex_inline(content))
    return "\n\n".join(parts)
