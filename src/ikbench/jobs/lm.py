"""Rule lm: the LM baseline (Table 7) on every pose of a study -> {root}/lm.parquet."""

from __future__ import annotations

from collections.abc import Mapping

from ikbench.paper.lm_baseline import lm_baseline
from ikbench.paper.pose_sets import read_pose_set
from ikbench.storage.atomic import write_frame

__all__ = ["run"]


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.jobspecs.lm_spec; inputs["poses"]: the pose set; outputs["lm"]."""
    poses = read_pose_set(inputs["poses"], spec["poses"])
    write_frame(lm_baseline(spec, poses), outputs["lm"])
