"""Rule trajectory: every run of the trajectory task (Table 18) for one solver."""

from __future__ import annotations

import logging
from collections.abc import Mapping

from ikbench.paper.trajectory import run_trajectory
from ikbench.pipeline.entry import optional_file
from ikbench.storage.atomic import write_frame

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.trajectory")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.jobspecs.trajectory_spec; inputs["tuned"]: the tuning result or none;
    outputs["trajectory"]."""
    frame = run_trajectory(spec, optional_file(inputs.get("tuned", [])), progress=log.info)
    write_frame(frame.reset_index(drop=True), outputs["trajectory"])
    log.info("%d rows -> %s", len(frame), outputs["trajectory"])
