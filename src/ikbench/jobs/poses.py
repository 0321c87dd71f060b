"""Rule poses: a study's pose set (configured poses with their analytic-IK certificate, or a
generated workspace set) -> {root}/poses.yaml."""

from __future__ import annotations

import logging
from collections.abc import Mapping

from ikbench.paper.pose_sets import build_pose_set, write_pose_set

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.poses")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.jobspecs.poses_spec; outputs["poses"]: the pose-set file."""
    records = build_pose_set(spec)
    write_pose_set(records, outputs["poses"], study=spec.get("study", ""))
    ill = sum(r.ill_conditioned for r in records)
    log.info("%d poses (%d ill-conditioned) -> %s", len(records), ill, outputs["poses"])
