"""The one list of report tables, as data: each table's number and, for a per-pose table, the
paper pose it shows, in the paper's order.

Everything that names tables derives from :data:`CATALOG`: the workflow's outputs
(:func:`table_stems`, read while Snakemake builds the DAG without importing any table builder,
pandas or scipy) and :data:`ikbench.report.tables.table_registry.TABLES` (the same entries with
their builders).
"""

from __future__ import annotations

from dataclasses import dataclass

from ikbench.paper.numbers import paper_poses
from ikbench.rendering.table_files import table_stem

__all__ = ["TableEntry", "CATALOG", "PER_POSE", "table_stems"]

# The per-pose tables: kind -> the number of its table for the first paper pose (the next
# pose's is two more: 8, 10, 12 and 9, 11, 13).
PER_POSE = {"summary": 8, "best_joints": 9}


@dataclass(frozen=True)
class TableEntry:
    """One table: number ('8', '15b') and, for the per-pose tables, their kind and pose."""

    number: str
    pose: str | None = None
    kind: str | None = None

    @property
    def stem(self) -> str:
        return table_stem(self.number)


def _catalog() -> list[TableEntry]:
    entries = [TableEntry(n) for n in ("2", "3", "4", "5", "6", "7")]
    for i, pose in enumerate(paper_poses()):
        entries += [TableEntry(str(first + 2 * i), pose, kind) for kind, first in PER_POSE.items()]
    entries += [TableEntry(n) for n in ("14", "15", "15b", "15c", "16", "17", "18", "19", "20")]
    return entries


CATALOG = _catalog()


def table_stems() -> list[str]:
    """File stems of every table, in the paper's order (the workflow's outputs)."""
    return [entry.stem for entry in CATALOG]
