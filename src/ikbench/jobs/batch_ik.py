"""Rule batch_ik: a study's poses solved by batch IK -> {root}/batch_ik.parquet."""

from __future__ import annotations

import logging
from collections.abc import Mapping

from ikbench.paper.pose_sets import read_pose_set
from ikbench.storage.atomic import write_frame
from ikbench.studies.batch_ik import batch_ik_runs

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.batch_ik")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.jobspecs.batch_ik_spec; inputs["poses"]: the pose set; outputs["batch"]."""
    frame = batch_ik_runs(spec, read_pose_set(inputs["poses"], spec["poses"]))
    write_frame(frame, outputs["batch"])
    first = frame.iloc[0]
    log.info("%d of %d poses solved in %.4f s on %d cores -> %s", int(frame["success"].sum()),
             len(frame), first["wall_s"], first["workers"], outputs["batch"])  # fmt: skip
