"""The Monte Carlo shards of a study on disk: where they live, and which files must be rebuilt.

Layout: ``{root}/shards/{solver}/{block}/{shard}.parquet`` (the run table of one job) and
``... {shard}.curves.parquet`` (its best-so-far curves), for every solver x pose block x shard
of the study (:class:`ikbench.paper.studies.Study`).

Content check (:mod:`ikbench.storage.integrity`). A shard file is good when its SHA-256 is the
one recorded when it was written, its Parquet footer reads, its columns and types are those of
the schema (:data:`ikbench.storage.records.RUNS_SCHEMA` / ``CURVES_SCHEMA``) and it holds one
row per (pose of the block, run of the shard). The digest finds any changed byte (a
flipped bit in a data page or in the footer, a truncation, a partial copy); the footer check
says what is wrong when the file no longer parses. The 83 shards of the paper and discrepancy
studies (~110 MB) cost ~0.2 s of CPU (benchmarks/bench.py section 'integrity'). The workflow runs
:func:`plan_rebuild` when it builds its DAG: a damaged file is set aside as ``<name>.damaged``
(so Snakemake sees it missing) and, like a missing shard of a study whose ``runs.parquet``
already exists, becomes a target, so that exactly those jobs and the study's gather rerun; the
good shards and tables are reused. :func:`plan_rebuild_files` does the same for the gathered
files (run and curve tables, LM, trajectory, statistics, league): digest and footer.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass

from ikbench.storage.integrity import MISSING, Rebuild, damaged_message, file_problems

__all__ = ["Shard", "shards_of", "plan_rebuild"]


@dataclass(frozen=True)
class Shard:
    """One Monte Carlo job's two files and the number of rows each must hold."""

    runs: str
    curves: str
    rows: int


def shards_of(study) -> list[Shard]:
    """Every shard of ``study`` (a :class:`ikbench.paper.studies.Study`) in (solver, block, shard)
    order."""
    out = []
    for solver in study.solvers:
        for block, poses in study.blocks().items():
            for shard in study.shards():
                start, stop = study.shard_runs(shard)
                stem = f"{study.root}/shards/{solver}/{block}/{shard}"
                out.append(Shard(f"{stem}.parquet", f"{stem}.curves.parquet",
                                 len(poses) * (stop - start)))  # fmt: skip
    return out


def plan_rebuild(shards: Iterable[Shard], gathered: str | os.PathLike) -> Rebuild:
    """Check every existing shard file of one study; set damaged ones aside (renamed to
    ``<name>.damaged``). Targets: every file set aside, plus, while the study's gathered table
    ``gathered`` exists, every missing shard file (Snakemake would otherwise not rebuild a
    missing intermediate file whose consumer is up to date)."""
    from ikbench.storage.records import CURVES_SCHEMA, RUNS_SCHEMA

    gathered_exists = os.path.exists(gathered)
    files = [
        (path, schema, shard.rows)
        for shard in shards
        for path, schema in ((shard.runs, RUNS_SCHEMA), (shard.curves, CURVES_SCHEMA))
    ]
    targets: list[str] = []
    messages: list[str] = []
    for (path, _, _), problem in zip(files, file_problems(files), strict=True):
        if problem is MISSING:
            if gathered_exists:
                targets.append(path)
                messages.append(f"shard {path} is missing: it will be recomputed")
        elif problem:
            messages.append(f"shard {damaged_message(path, problem)}")
            targets.append(path)
    return Rebuild(targets, messages)
