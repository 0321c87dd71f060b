"""Render a :class:`~ikbench.rendering.table_model.Table` as CSV, an HTML table and a booktabs LaTeX
table.

CSV holds the raw values (one row per frame row; ours, paper and difference columns side by
side). HTML and LaTeX show the display columns with a two-row header (metric group over
ours / paper / Δ) and the notes as a footnote.
"""

from __future__ import annotations

import json
import re
from html import escape
from pathlib import Path

import numpy as np

from ikbench.rendering.formatting import (
    exponent_chars,
    format_value,
    fraction_chars,
    is_missing,
    latex_escape,
)
from ikbench.rendering.table_model import DIFF, KEY, OURS, PAPER, ROLE_LABELS, Column, Table
from ikbench.storage.atomic import write_text_atomic

__all__ = ["to_csv", "to_html", "to_latex", "write_table_files", "estimated_width_em",
           "LONG_TABLE_ROWS", "TEXT_WIDTH_EM"]  # fmt: skip

LONG_TABLE_ROWS = 32  # longer LaTeX tables become a longtable that can break across pages
TEXT_WIDTH_EM = 53.0  # A4, 2 cm margins: 17 cm of text = 53 em at \small (9 pt)
TABCOLSEP_PT = 4.0  # \tabcolsep of the report's tables (LaTeX's default: 6 pt)
TABCOLSEP_EM = TABCOLSEP_PT / 9.0
TABCOLSEP = f"\\setlength{{\\tabcolsep}}{{{TABCOLSEP_PT:g}pt}}"
HEAD_CHARS = 14  # longer LaTeX headers are stacked on several lines
LANDSCAPE_BEGIN = r"\begin{landscape}"  # the first line of a table set on a landscape page
POWER_BOX = re.compile(r"\\makebox\[([0-9.]+)em\]\[l\]\{(?:\$\\times10\^\{-?\d+\}\$)?\}")


def to_csv(table: Table) -> str:
    """The raw frame as CSV (vectors as JSON lists)."""
    frame = table.frame.copy()
    for column in frame.columns:
        if frame[column].map(lambda v: isinstance(v, list | tuple | np.ndarray)).any():
            frame[column] = frame[column].map(_json_cell)
    return frame.to_csv(index=False, lineterminator="\n")


def _json_cell(value):
    if isinstance(value, list | tuple | np.ndarray):
        return json.dumps([float(v) for v in np.asarray(value, dtype=float).ravel()])
    return value


def _display_rows(table: Table, target: str) -> tuple[list[list[str]], list[str]]:
    """Formatted body cells and the per-row source label ('' for wide tables)."""
    rows, sources = [], []
    if table.layout == "stacked":
        roles = [r for r in (OURS, PAPER, DIFF) if any(c.role == r for c in table.columns)]
        groups = table.metric_groups()
        slots = {id(cols): _group_aligned(table, cols) for _, cols in groups}
        for _, record in table.frame.iterrows():
            for i, role in enumerate(roles):
                keys = [
                    format_value(c.shown(record.get(c.key)), c.fmt, target) if i == 0 else ""
                    for c in table.key_columns()
                ]
                values = []
                for _, columns in groups:
                    match = [c for c in columns if c.role == role]
                    values.append(
                        format_value(
                            record.get(match[0].key),
                            match[0].fmt,
                            target,
                            exp_slot=slots[id(columns)][0],
                            frac_slot=slots[id(columns)][1],
                        )  # fmt: skip
                        if match
                        else ""
                    )
                rows.append(keys + [format_value(ROLE_LABELS[role], "s", target)] + values)
                sources.append(role)
        return rows, sources
    slots = [_group_aligned(table, [c]) for c in table.columns]
    for _, record in table.frame.iterrows():
        rows.append([_cell(record, c, target, slot)
                     for c, slot in zip(table.columns, slots, strict=True)])  # fmt: skip
        sources.append("")
    return rows, sources


def _cell(record, column: Column, target: str, slot: tuple[int, int]) -> str:
    """One body cell of a wide table: the value (with its interval "v [low, high]"), then the
    detail line of a wrapped column."""
    value = column.shown(record.get(column.key))
    if column.interval is None:
        text = format_value(value, column.fmt, target, exp_slot=slot[0], frac_slot=slot[1])
    elif is_missing(value):
        text = format_value(value, column.fmt, target)
    else:
        low, high = (format_value(record.get(k), column.fmt, target) for k in column.interval)
        text = f"{format_value(value, column.fmt, target)} [{low}, {high}]"
    detail = record.get(column.detail) if column.detail else None
    if is_missing(detail):
        return text
    shown = format_value(detail, "s", target)
    if target == "html":
        return f"{text}<br><small>{shown}</small>"
    return f"{text}\\newline{{\\footnotesize {shown}}}"


def _group_aligned(table: Table, columns) -> tuple[int, int]:
    """(exponent slot, fraction slot) in characters that these columns' cells share: a column
    holding a power of ten lines up on the decimal point, plain and scientific cells alike
    ((0, 0) for a column without one: its right-aligned cells keep their significant digits
    flush; padding those too widened the joint-angle Tables 7, 9 and 13 by ~36 pt, onto a
    landscape page). A column that also holds text or True/False (Table 3's values of
    different parameters) is not aligned either: its right-aligned cells stay flush, numbers and
    words alike, rather than words standing out past the padded numbers."""
    present = [c for c in columns if c.key in table.frame.columns and c.interval is None]
    if any(table.frame[c.key].map(_is_word).any() for c in present):
        return 0, 0
    exp = max([exponent_chars(table.frame[c.key], c.fmt) for c in present] + [0])
    frac = max([fraction_chars(table.frame[c.key], c.fmt) for c in present] + [0])
    return exp, frac if exp else 0


def _is_word(value) -> bool:
    """A cell value shown as a word rather than a number: a non-empty string or a bool."""
    return isinstance(value, bool | np.bool_) or (isinstance(value, str) and value != "")


def _header_cells(table: Table) -> tuple[list[tuple[str, int]], list[str], bool]:
    """(top row [(text, colspan)], bottom row, two_rows) for the display columns."""
    keys = table.key_columns()
    groups = table.metric_groups()
    if table.layout == "stacked":
        top = [(c.header, 1) for c in keys] + [("", 1)] + [(h, 1) for h, _ in groups]
        return top, [], False
    two_rows = any(len(cols) > 1 or cols[0].role != OURS for _, cols in groups)
    top = [(c.header, 1) for c in keys] + [(h, len(cols)) for h, cols in groups]
    bottom = [""] * len(keys) + [c.sub_header for _, cols in groups for c in cols]
    return top, bottom, two_rows


def to_html(table: Table) -> str:
    """HTML <table id="table-N"> (one per part: "table-N-2", ... for the later ones) with
    caption, two-row header, body and notes, then the paper's caption of the table."""
    html = "".join(_html_part(part) for part in table.split_parts())
    if table.paper_caption and table.number.isdigit():
        html += (
            f'<p class="paper-caption">Paper, Table {escape(table.number)}: '
            f"{escape(table.paper_caption)}</p>\n"
        )
    return html


def _part_caption(table: Table, target: str) -> str:
    """'Table 8. <title> <part label>' for the first part, 'Table 8 (continued). <label>'."""
    esc = escape if target == "html" else latex_escape
    label = esc(table.part_label)
    if table.part_index:
        return label
    return esc(table.title) + (f" {label}" if label else "")


def _html_part(table: Table) -> str:
    top, bottom, two_rows = _header_cells(table)
    n_keys = len(table.key_columns())
    lines = [f'<table id="{table.part_id}" class="report-table">']
    number = escape(table.number) + (" (continued)" if table.part_index else "")
    lines.append(
        f'<caption><span class="table-number">Table {number}.</span> '
        f"{_part_caption(table, 'html')}</caption>"
    )
    lines.append("<thead>")
    n_left = n_keys + (1 if table.layout == "stacked" else 0)  # key cells, then a role cell
    cells = []
    heads = table.key_columns() + [cols[0] for _, cols in table.metric_groups()]
    for i, (text, span) in enumerate(top):
        attrs = f' colspan="{span}"' if span > 1 else ""
        if two_rows and i < n_keys:
            attrs += ' rowspan="2"'
        classes = ["key"] if i < n_left else []  # over its left-aligned key (and role) values
        if table.layout != "stacked" and span == 1 and heads[i].wrap_em:
            classes.append("wrap")  # over its left-aligned text
        attrs += f' class="{" ".join(classes)}"' if classes else ""
        cells.append(f"<th{attrs}>{escape(text)}</th>")
    lines.append("<tr>" + "".join(cells) + "</tr>")
    if two_rows:
        lines.append("<tr>" + "".join(f"<th>{escape(t)}</th>" for t in bottom[n_keys:]) + "</tr>")
    lines.append("</thead>")
    lines.append("<tbody>")
    rows, sources = _display_rows(table, "html")
    roles = [c.role for c in table.columns]
    for row, source in zip(rows, sources, strict=True):
        css = f' class="row-{source}"' if source else ""
        tds = []
        for j, cell in enumerate(row):
            role = roles[j] if not source and j < len(roles) else ""
            role = "key" if j < n_left else role
            wrap = table.columns[j].wrap_em if not source and j < len(roles) else 0.0
            classes = [role] if role in (PAPER, DIFF, "key") else []
            klass = " ".join(classes + (["wrap"] if wrap else []))
            attrs = f' class="{klass}"' if klass else ""
            attrs += f' style="min-width:{wrap:g}em"' if wrap else ""
            tds.append(f"<td{attrs}>{cell}</td>")
        lines.append(f"<tr{css}>" + "".join(tds) + "</tr>")
    lines.append("</tbody>")
    notes = table.all_notes()
    if notes:
        width = len(rows[0]) if rows else len(top)
        body = "<br>".join(escape(note) for note in notes)
        lines.append(
            f'<tfoot><tr><td colspan="{width}" class="notes"><div>{body}</div></td></tr></tfoot>'
        )
    lines.append("</table>")
    return "\n".join(lines) + "\n"


def _latex_tabular(table: Table) -> tuple[str, list[str], list[str], list[str]]:
    """(column spec, header lines, body lines, plain cell texts for the width estimate)."""
    top, bottom, two_rows = _header_cells(table)
    rows, _ = _display_rows(table, "latex")
    n_cols = sum(span for _, span in top)
    n_keys = len(table.key_columns()) + (1 if table.layout == "stacked" else 0)
    if table.layout == "stacked":
        spec = "l" * n_keys + "r" * (n_cols - n_keys)
    else:
        spec = "".join(_latex_align(c) for c in table.columns)  # the body's column order
    header = []
    if two_rows:
        cells, rules, start = [], [], 1
        for text, span in top:
            if span > 1:
                cells.append(f"\\multicolumn{{{span}}}{{c}}{{{_latex_head(text)}}}")
                rules.append(f"\\cmidrule(lr){{{start}-{start + span - 1}}}")
            elif text and start > len(table.key_columns()):
                cells.append(_latex_head(text))
            else:
                cells.append("")
            start += span
        header.append(" & ".join(cells) + r" \\")
        header.append(" ".join(rules))
        labels = [_latex_head(c.header) for c in table.key_columns()]
        header.append(" & ".join(labels + [_latex_head(t) for t in bottom[len(labels) :]]) + r" \\")
    else:
        header.append(" & ".join(_latex_head(text) for text, _ in top) + r" \\")
    body = [" & ".join(row) + r" \\" for row in rows]
    return spec, header, body, [r for row in rows for r in row]


def _latex_align(column: Column) -> str:
    """A column's LaTeX alignment: l for keys, r for values, a ragged-right p{} when wrapped."""
    if column.wrap_em:
        return f">{{\\raggedright\\arraybackslash}}p{{{column.wrap_em:g}em}}"
    return "l" if column.role == KEY else "r"


def _head_lines(text: str) -> list[str]:
    """A header broken at spaces into lines of at most HEAD_CHARS characters (a longer word
    keeps its own line)."""
    lines: list[str] = []
    for word in text.split():
        if lines and len(lines[-1]) + 1 + len(word) <= HEAD_CHARS:
            lines[-1] += " " + word
        else:
            lines.append(word)
    return lines or [""]


def _latex_head(text: str) -> str:
    """A header cell, stacked on several lines when long (so it does not widen its column)."""
    lines = _head_lines(text)
    if len(lines) == 1:
        return latex_escape(lines[0])
    body = r" \\ ".join(latex_escape(line) for line in lines)
    return f"\\begin{{tabular}}[b]{{@{{}}c@{{}}}}{body}\\end{{tabular}}"


def estimated_width_em(table: Table) -> float:
    """A rough printed width (em of the table's font) of the LaTeX tabular: per column the
    longest cell or sub-header at 0.5 em a character (a power-of-ten box counts its width),
    plus the column gaps. It decides whether a table goes on a landscape page."""
    top, bottom, two_rows = _header_cells(table)
    rows, _ = _display_rows(table, "latex")
    n_cols = sum(span for _, span in top)
    widths = [0.0] * n_cols
    heads = bottom if two_rows else [t for t, _ in top]
    if two_rows:
        heads = [c.header for c in table.key_columns()] + heads[len(table.key_columns()) :]
    for j, head in enumerate(heads[:n_cols]):
        widths[j] = 0.5 * max(len(line) for line in _head_lines(head))
    wrapped = [c.wrap_em for c in table.columns] if table.layout != "stacked" else []
    for row in rows:
        for j, cell in enumerate(row[:n_cols]):
            widths[j] = max(widths[j], _visible_em(cell))
    for j, width in enumerate(wrapped):
        widths[j] = width or widths[j]  # a wrapped column is as wide as it is set
    return sum(widths) + n_cols * 2 * TABCOLSEP_EM


def _visible_em(cell: str) -> float:
    box = POWER_BOX.search(cell)  # the padding of the point may follow it
    text = cell[: box.start()] + cell[box.end() :] if box else cell
    text = re.sub(r"\\[a-zA-Z]+|\\(?=_)", "", text)
    text = re.sub(r"[{}$^]", "", text)
    return 0.5 * len(text) + (float(box.group(1)) if box else 0.0)


def to_latex(table: Table) -> str:
    """A booktabs table at \\small, caption, label = table.id, parts one under the other and
    the paper's caption in the same float ([H]: where the source has it, so the PDF reads in
    the HTML's order); a landscape page when wider than the text; a longtable when long."""
    parts = table.split_parts()
    landscape = max(estimated_width_em(p) for p in parts) > TEXT_WIDTH_EM
    number = f"\\renewcommand{{\\thetable}}{{{latex_escape(table.number)}}}"
    caption = f"\\caption{{{latex_escape(table.title)}}}\\label{{{table.id}}}"
    paper = (
        f"\\par\\smallskip{{\\footnotesize\\itshape Paper, Table {latex_escape(table.number)}: "
        f"{latex_escape(table.paper_caption)}\\par}}"
        if table.paper_caption and table.number.isdigit()
        else ""
    )
    notes = " ".join(latex_escape(n) for n in parts[-1].all_notes())
    note_par = f"\\par\\smallskip{{\\footnotesize {notes}\\par}}" if notes else ""
    long = table.long_table or len(_display_rows(table, "latex")[0]) > LONG_TABLE_ROWS
    if len(parts) == 1 and long:
        spec, header, body, _ = _latex_tabular(table)
        lines = [r"{\small", TABCOLSEP, number, f"\\begin{{longtable}}{{{spec}}}", caption + r" \\"]
        lines += [r"\toprule", *header, r"\midrule", r"\endfirsthead"]
        lines += [r"\toprule", *header, r"\midrule", r"\endhead"]
        lines += [r"\bottomrule", r"\endlastfoot", *body, r"\end{longtable}"]
        lines += [x for x in (note_par, paper) if x] + ["}"]
    else:
        lines = [r"\begin{table}[H]", number, r"\centering", r"\small", TABCOLSEP, caption]
        for part in parts:
            spec, header, body, _ = _latex_tabular(part)
            if part.part_label:
                lines.append(f"\\par\\smallskip{{\\itshape {latex_escape(part.part_label)}}}\\par")
            lines += [f"\\begin{{tabular}}{{{spec}}}", r"\toprule", *header, r"\midrule", *body]
            lines += [r"\bottomrule", r"\end{tabular}"]
        lines += [x for x in (note_par, paper) if x] + [r"\end{table}"]
    if landscape:
        lines = [LANDSCAPE_BEGIN, *lines, r"\end{landscape}"]
    return "\n".join(lines) + "\n"


def write_table_files(table: Table, outdir: str | Path) -> list[Path]:
    """Write outdir/<stem>.csv, .tex and .html; return the paths."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = []
    for suffix, render in ((".csv", to_csv), (".tex", to_latex), (".html", to_html)):
        path = outdir / f"{table.stem}{suffix}"
        write_text_atomic(render(table), path)
        paths.append(path)
    return paths
