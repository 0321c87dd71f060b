"""The held-aside runs of the discrepancy stage's calibration (config key
``discrepancy.calibration``): the protocol as printed, run again under another seed as the
study ``discrepancy/_heldaside`` (``results/discrepancy/_heldaside/``, the layout of every
study), by the Monte Carlo and gather rules like any other study.

Their master seed is :func:`heldaside_seed` of the protocol's: a SeedSequence child keyed by the
study's name, so the runs are independent of the paper study's (no run starts where one of
those does) and still derive from the config alone. A hypothesis name starts with a letter, so
``_heldaside`` never collides with one. The calibration job's spec is :func:`calibration_spec`.
"""

from __future__ import annotations

import dataclasses
import zlib
from collections.abc import Mapping

import numpy as np

from ikbench.config import ConfigError
from ikbench.discrepancy.hypotheses import PREFIX, hypothesis_study, stage_spec
from ikbench.discrepancy.replayable import stop_rule_replayable
from ikbench.paper.studies import PAPER, Study, study, study_root

__all__ = ["HELDASIDE", "heldaside_seed", "heldaside_study", "calibration_spec",
           "check_heldaside"]  # fmt: skip

HELDASIDE = PREFIX + "_heldaside"


def heldaside_seed(master_seed: int) -> int:
    """The held-aside runs' master seed: 63 bits of SeedSequence(master_seed) spawned at the
    CRC-32 of the study's name."""
    sequence = np.random.SeedSequence(int(master_seed), spawn_key=(zlib.crc32(HELDASIDE.encode()),))
    return int(sequence.generate_state(1, dtype=np.uint64)[0] >> np.uint64(1))


def heldaside_study(cfg: Mapping) -> Study:
    """The protocol as printed with the calibration's runs, shards and seed."""
    section = cfg["discrepancy"]["calibration"]
    return dataclasses.replace(
        study(cfg, PAPER),
        name=HELDASIDE,
        root=study_root(HELDASIDE),
        group="discrepancy",
        title="Held-aside runs of the protocol (calibration)",
        description="The protocol as printed under another seed: known-truth tables.",
        runs=int(section["runs"]),
        runs_per_shard=int(section["runs_per_shard"]),
        poses_per_shard=int(section["poses_per_shard"]),
        master_seed=heldaside_seed(cfg["protocol"]["master_seed"]),
    )


def check_heldaside(cfg: Mapping) -> None:
    """The held-aside runs come in whole shards."""
    s = heldaside_study(cfg)
    if s.runs % s.runs_per_shard:
        raise ConfigError(f"config key discrepancy.calibration.runs: {s.runs} is not a multiple "
                          f"of runs_per_shard ({s.runs_per_shard})")  # fmt: skip


def calibration_spec(cfg: Mapping) -> dict:
    """What the calibration job reads: the score job's spec (setup.hypotheses.stage_spec:
    heldout_spec, titles, parts, combines, hypotheses), the calibration section (tables,
    budgets) and each hypothesis' stop rule (stagnation, stagnation_unit, tolerance; only for
    the hypotheses whose runs can be replayed from curves,
    :func:`ikbench.discrepancy.replayable.stop_rule_replayable`)."""
    section = cfg["discrepancy"]["calibration"]
    spec = {**stage_spec(cfg), "tables": int(section["tables"]),
            "budgets": [float(x) for x in section["budgets"]]}  # fmt: skip
    stop_rules = {}
    for name in spec["hypotheses"]:
        if stop_rule_replayable(cfg, PREFIX + name):
            s = hypothesis_study(cfg, PREFIX + name)
            stop_rules[name] = {"stagnation": s.stagnation, "stagnation_unit": s.stagnation_unit,
                                "tolerance": s.tolerance, "solvers": list(s.solvers)}  # fmt: skip
    spec["stop_rules"] = stop_rules
    return spec
