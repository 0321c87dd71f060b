"""Everything a table or figure builder reads, loaded once: config, runs, curves, LM, trajectory,
statistics and tuning results of one study.

An input the study does not have is passed as None (an empty frame: e.g. no trajectory task);
builders then render the paper's values with em dashes for ours. A path that is given but
absent is an error naming it: inside the workflow every given path is a declared input.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from ikbench.paper.numbers import is_paper_robot, paper_poses, paper_solvers
from ikbench.storage.parquet_read import read_parquet

__all__ = ["Inputs", "load_inputs", "read_frame", "read_stats", "read_tuning"]


@dataclass
class Inputs:
    """The data of one study. Frames may be empty; `stats` maps compute_all names to frames."""

    config: dict
    runs: pd.DataFrame
    curves: pd.DataFrame = field(default_factory=pd.DataFrame)
    lm: pd.DataFrame = field(default_factory=pd.DataFrame)
    trajectory: pd.DataFrame = field(default_factory=pd.DataFrame)
    stats: dict[str, pd.DataFrame] = field(default_factory=dict)
    tuning: dict[str, dict] = field(default_factory=dict)
    study: str = "paper"

    def poses(self) -> list[str]:
        """Pose order: the config's poses, then any other pose present in the runs."""
        configured = list((self.config.get("poses") or {}).keys())
        present = list(dict.fromkeys(self.runs["pose"])) if "pose" in self.runs else []
        return configured + [p for p in present if p not in configured]

    def solvers(self) -> list[str]:
        """Solvers present in the runs: the paper's order first, then the rest by name."""
        present = set(self.runs["solver"]) if "solver" in self.runs else set()
        ordered = [s for s in paper_solvers() if s in present]
        return ordered + sorted(present - set(ordered))

    def solver_rows(self) -> list[str]:
        """Row order of comparison tables: the paper's solvers (present or not), then ours."""
        return list(dict.fromkeys(paper_solvers() + self.solvers()))

    def pose_rows(self) -> list[str]:
        """Row order for pose tables: the paper's poses, then the other configured poses."""
        return list(dict.fromkeys(paper_poses() + self.poses()))

    def robot(self):
        """The study's robot (a DHRobot or a URDF Chain; a URDF is parsed once per process)."""
        from ikbench.kinematics.robots import load_robot

        return load_robot(self.config["robot"])

    def paper_robot(self) -> bool:
        """Whether the study's robot is the paper's UR3 (its numbers and joint vectors apply)."""
        return is_paper_robot(self.robot())

    def stat(self, name: str) -> pd.DataFrame:
        """A statistics table (empty if absent), filtered to this study when it has a column."""
        frame = self.stats.get(name, pd.DataFrame())
        if "study" in frame.columns:
            frame = frame[frame["study"] == self.study]
        return frame.reset_index(drop=True)


def read_frame(path: str | os.PathLike | None, study: str | None = None) -> pd.DataFrame:
    """A Parquet (or CSV) file as a DataFrame; empty if path is None (an input the study does
    not have, e.g. no trajectory task); FileNotFoundError naming a given path that is absent.
    Rows of other studies are dropped when the frame has a study column."""
    if path is None:
        return pd.DataFrame()
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"input missing: {path}")
    frame = pd.read_csv(path) if path.suffix == ".csv" else read_parquet(path)
    if study is not None and "study" in frame.columns and frame["study"].nunique() > 1:
        frame = frame[frame["study"] == study]
    for column in frame.columns:
        if (
            frame[column].dtype == object
            and len(frame)
            and isinstance(frame[column].iloc[0], np.ndarray)
        ):
            frame[column] = frame[column].map(lambda v: np.asarray(v, dtype=float))
    return frame.reset_index(drop=True)


def read_stats(paths: Iterable[str | os.PathLike]) -> dict[str, pd.DataFrame]:
    """Statistics tables keyed by file stem (results/stats/<name>.parquet or .csv)."""
    frames: dict[str, pd.DataFrame] = {}
    for path in paths:
        if not path:
            continue
        path = Path(path)
        if path.suffix in (".parquet", ".csv") and path.stem not in frames:
            frames[path.stem] = read_frame(path)
    return frames


def read_tuning(paths: Iterable[str | os.PathLike]) -> dict[str, dict]:
    """Tuning results keyed by solver (file stem of results/tuning/<solver>.yaml). A file with a
    'hyperparameters' mapping gives that mapping; otherwise its scalar top-level entries."""
    tuned: dict[str, dict] = {}
    for path in paths:
        if not path:
            continue
        path = Path(path)
        with open(path, encoding="utf-8") as fh:
            document = yaml.safe_load(fh) or {}
        solver = str(document.get("solver", path.stem)) if isinstance(document, Mapping) else ""
        if not isinstance(document, Mapping):
            continue
        values = document.get("hyperparameters", document.get("best", document))
        if isinstance(values, Mapping):
            tuned[solver] = {
                str(k): v for k, v in values.items() if isinstance(v, int | float | str | bool)
            }
    return tuned


def load_inputs(
    config: dict,
    runs: str | os.PathLike | None,
    curves: str | os.PathLike | None = None,
    lm: str | os.PathLike | None = None,
    trajectory: str | os.PathLike | None = None,
    stats: Iterable[str | os.PathLike] = (),
    tuning: Iterable[str | os.PathLike] = (),
    study: str = "paper",
) -> Inputs:
    """Load the files of one study (None gives an empty frame; a missing file is an error)."""
    return Inputs(
        config=config,
        runs=read_frame(runs, study),
        curves=read_frame(curves, study),
        lm=read_frame(lm, study),
        trajectory=read_frame(trajectory, study),
        stats=read_stats(stats),
        tuning=read_tuning(tuning),
        study=study,
    )
