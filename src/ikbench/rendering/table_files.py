"""A table's file stem from its number (no pandas: the workflow reads the stems while Snakemake
builds the DAG, :mod:`ikbench.report.tables.table_catalog`)."""

from __future__ import annotations

__all__ = ["table_stem"]


def table_stem(number: str) -> str:
    """File stem with a zero-padded number so files sort in paper order: '8' -> 'table-08',
    '15b' -> 'table-15b'."""
    digits = "".join(ch for ch in number if ch.isdigit())
    return f"table-{int(digits):02d}{number[len(digits) :]}"
