"""Rule montecarlo: one shard, runs [start, stop) of one solver on a block of poses ->
the shard's run and curve tables (runs.records.RUNS_SCHEMA, CURVES_SCHEMA)."""

from __future__ import annotations

import json
import logging
from collections.abc import Mapping

from ikbench.paper.montecarlo import resolve_hyperparameters, run_shard
from ikbench.paper.pose_sets import read_pose_set
from ikbench.pipeline.entry import optional_file
from ikbench.storage import records

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.montecarlo")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping, progress_every: int = 50) -> None:
    """spec: setup.jobspecs.montecarlo_spec; inputs: poses (the study's pose set), tuned (the
    tuning result, or none); outputs: runs, curves. A progress line every ``progress_every``
    runs."""
    poses = read_pose_set(inputs["poses"], spec["poses"])
    hp = resolve_hyperparameters(spec, optional_file(inputs.get("tuned", [])))
    log.info("shard %s %s runs %s..%s poses %s", spec["study"], spec["solver"], spec["runs"][0],
             spec["runs"][1] - 1, ", ".join(spec["poses"]))  # fmt: skip
    log.info("hyperparameters %s", json.dumps(hp, sort_keys=True))
    runs, curves = run_shard(spec, poses, hp, progress=log.info, every=progress_every)
    # curves first: the run table is the shard's "done" marker for a reader
    records.write_table(curves, outputs["curves"], records.CURVES_SCHEMA)
    records.write_table(runs, outputs["runs"], records.RUNS_SCHEMA)
    log.info("wrote %d rows to %s", len(runs), outputs["runs"])
