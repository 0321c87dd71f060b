"""Rule tune: the wrapper PSO (Table 3) of one solver -> tuned hyperparameters and the trace."""

from __future__ import annotations

import logging
from collections.abc import Mapping

from ikbench.paper.tuning import tune, write_tuning

__all__ = ["run"]

log = logging.getLogger("ikbench.jobs.tune")


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """spec: setup.jobspecs.tune_spec; outputs: yaml (tuned hyperparameters), trace (every
    candidate evaluated, CSV)."""
    document, trace = tune(spec, progress=log.info)
    write_tuning(document, trace, outputs["yaml"], outputs["trace"])
    log.info("tuned %s: %s (mean f_pose %.6g, paper values %.6g)", document["solver"],
             document["tuned"], document["objective_tuned"],
             document["objective_paper"])  # fmt: skip
