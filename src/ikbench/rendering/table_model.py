"""The table model shared by every report table: columns with a role and a number format.

A :class:`Table` holds raw values in a DataFrame (what the CSV stores) and a list of
:class:`Column` that say how to show them. Columns come in groups: a key column (pose, solver,
...), or a metric shown as "ours", "paper" and "diff" sub-columns under one group header.
Missing values (NaN, None) are shown as an em dash and the table gets a footnote saying why.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field

import pandas as pd

from ikbench.rendering.table_files import table_stem

__all__ = [
    "Column",
    "Table",
    "table_stem",
    "not_applicable",
    "ours_only",
    "NOT_APPLICABLE",
    "KEY",
    "OURS",
    "PAPER",
    "DIFF",
    "MISSING_NOTE",
]

KEY, OURS, PAPER, DIFF = "key", "ours", "paper", "diff"
ROLE_LABELS = {OURS: "ours", PAPER: "paper", DIFF: "Δ"}
MISSING_NOTE = (
    "— : no value (the paper has none, the statistic is undefined for these data, e.g. too few "
    "runs, zero variance or all ties, or the solver or pose is missing from the runs)."
)


NOT_APPLICABLE = "Not applicable"


@dataclass(frozen=True)
class Column:
    """One displayed column.

    key: column name in Table.frame. header: the group header (a metric name, or the key's
    name). role: KEY, OURS, PAPER or DIFF. fmt: number format understood by
    :func:`ikbench.rendering.formatting.format_value` ("n3", "g4", "p", "d", "pct", "vec4", "s",
    ...).

    Two further kinds of cell, for tables whose rows are long labels or estimates with
    intervals: ``interval`` (keys of the low and high ends) shows the value as
    "v [low, high]", all three in ``fmt`` (a missing value: the dash alone); ``wrap_em`` > 0
    makes a text column of that width (em of the table's font) whose text wraps (LaTeX
    ``p{}``, ragged right; HTML a wrapping cell at least that wide), and ``detail`` names a
    column shown as a second line in smaller type under the cell's text (wrapped columns only).
    ``labels`` maps a stored value to the text shown for it (a pose key to its display label,
    ``industrial_painting`` -> "Industrial painting"); the frame and the CSV keep the value.
    """

    key: str
    header: str
    role: str = OURS
    fmt: str = "s"
    interval: tuple[str, str] | None = None
    wrap_em: float = 0.0
    detail: str = ""
    labels: Callable[[str], str] | None = None

    def shown(self, value):
        """The value as displayed: its label when the column has labels and it is a string."""
        return self.labels(value) if self.labels and isinstance(value, str) and value else value

    def __post_init__(self):
        if self.detail and not self.wrap_em:
            raise ValueError(f"column {self.key!r}: a detail line needs a wrapped column "
                             "(wrap_em > 0)")  # fmt: skip
        if self.interval is not None and len(self.interval) != 2:
            raise ValueError(f"column {self.key!r}: interval names the low and high keys, got "
                             f"{self.interval!r}")  # fmt: skip

    @property
    def sub_header(self) -> str:
        """The second header row: '' for keys, 'ours' / 'paper' / 'Δ' for metrics."""
        return "" if self.role == KEY else ROLE_LABELS[self.role]


@dataclass
class Table:
    """A report table: number ('8', '15b'), title, raw frame, columns, notes.

    layout "wide" shows one row per frame row with grouped metric columns; "stacked" shows each
    frame row as up to three rows (ours, paper, Δ) under the same metric headers, for joint
    vectors where a wide table would not fit. parts [(label, [group header, ...]), ...] splits
    the metric groups into several printed tables under one number (each repeats the key
    columns), for tables too wide for a page; every metric group goes into exactly one part.
    long_table: set in LaTeX as a longtable (breaking across pages) whatever its row count, for
    a table of few rows made tall by wrapped text.
    """

    number: str
    title: str
    frame: pd.DataFrame
    columns: list[Column]
    notes: list[str] = field(default_factory=list)
    paper_caption: str = ""
    layout: str = "wide"
    parts: list[tuple[str, list[str]]] = field(default_factory=list)
    part_label: str = ""  # the fields below are set on the tables split_parts returns
    part_index: int = 0
    missing_note: bool | None = None  # None: whether this table's own cells miss a value
    long_table: bool = False

    @property
    def id(self) -> str:
        """The HTML id and LaTeX label, e.g. 'table-8', 'table-15b'."""
        return f"table-{self.number}"

    @property
    def stem(self) -> str:
        """File stem of this table (see :func:`table_stem`)."""
        return table_stem(self.number)

    def split_parts(self) -> list[Table]:
        """One Table per part (the table itself when it has none); the first keeps the id,
        the others get '<id>-2', ...; the notes go with the last part."""
        if not self.parts:
            return [self]
        groups = dict(self.metric_groups())
        named = [h for _, headers in self.parts for h in headers]
        missing = [h for h in groups if h not in named]
        unknown = [h for h in named if h not in groups]
        if missing or unknown or len(named) != len(set(named)):
            raise ValueError(
                f"table {self.number}: parts must name every metric group once "
                f"(missing {missing}, unknown {unknown}, named {named})"
            )
        tables = []
        for i, (label, headers) in enumerate(self.parts):
            last = i == len(self.parts) - 1
            tables.append(Table(
                self.number, self.title, self.frame,
                self.key_columns() + [c for h in headers for c in groups[h]],
                self.notes if last else [], self.paper_caption, self.layout,
                part_label=label, part_index=i, missing_note=last and self.has_missing(),
            ))  # fmt: skip
        return tables

    @property
    def part_id(self) -> str:
        """The id of this part: the table's id for the first, '<id>-<k>' for the k-th."""
        return self.id if self.part_index == 0 else f"{self.id}-{self.part_index + 1}"

    def key_columns(self) -> list[Column]:
        return [c for c in self.columns if c.role == KEY]

    def metric_groups(self) -> list[tuple[str, list[Column]]]:
        """Non-key columns grouped by header, in first-appearance order."""
        groups: dict[str, list[Column]] = {}
        for column in self.columns:
            if column.role != KEY:
                groups.setdefault(column.header, []).append(column)
        return list(groups.items())

    def has_missing(self) -> bool:
        """True if any displayed cell is missing (rendered as an em dash)."""
        shown = [c.key for c in self.columns if c.key in self.frame.columns]
        return bool(self.frame[shown].map(_is_missing).to_numpy().any()) if shown else False

    def all_notes(self) -> list[str]:
        """The table's notes plus the missing-value note when a cell is missing (of the whole
        table, on the last part of a split one)."""
        missing = self.has_missing() if self.missing_note is None else self.missing_note
        return self.notes + ([MISSING_NOTE] if missing else [])


def _is_missing(value) -> bool:
    if value is None:
        return True
    if isinstance(value, float | int) and not isinstance(value, bool):
        return value != value  # NaN
    if isinstance(value, str):
        return value == ""
    try:
        return bool(pd.isna(value))
    except (TypeError, ValueError):
        return False


def not_applicable(number: str, title: str, reason: str) -> Table:
    """A table that has no meaning for this study: one cell "Not applicable: <reason>" under the
    table's number and title (so the CSV, HTML and LaTeX files and the report still say why)."""
    return Table(number, title, pd.DataFrame({"reason": [f"{NOT_APPLICABLE}: {reason}"]}),
                 [Column("reason", NOT_APPLICABLE, OURS, "s")])  # fmt: skip


def ours_only(table: Table, reason: str) -> Table:
    """``table`` without its paper and Δ columns, the notes about them and the paper's caption,
    with ``reason`` (why the paper's values do not apply) as a note."""
    columns = [c for c in table.columns if c.role in (KEY, OURS)]
    kept = {c.header for c in columns if c.role == OURS}
    parts = [(label, [h for h in headers if h in kept]) for label, headers in table.parts]
    notes = [n for n in table.notes if "paper" not in n.lower() and "Δ" not in n]
    return dataclasses.replace(
        table, columns=columns, notes=[*notes, reason], paper_caption="",
        parts=[(label, headers) for label, headers in parts if headers],
    )  # fmt: skip
