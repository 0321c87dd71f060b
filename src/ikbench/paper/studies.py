"""The studies of a validated config, every setting resolved, and the solver names they use.

The paper reproduction is the study ``"paper"`` (the ``protocol`` section) and writes under
``results/``; every entry of ``studies`` is a variation of it and writes under
``results/<name>/`` with the same layout. :func:`study` resolves one study into a
:class:`Study`: a key the entry leaves out takes the protocol's value, its objective is merged
into the top-level objective. The config must be validated
(:func:`ikbench.config.load_config`): the schema's defaults are read, never repeated here. The
discrepancy stage's hypotheses are studies too (:mod:`ikbench.discrepancy.hypotheses`).

Shards. A Monte Carlo job computes runs ``[k * runs_per_shard, (k + 1) * runs_per_shard)`` of a
block of ``poses_per_shard`` consecutive poses for one solver. ``runs`` must be a multiple of
``runs_per_shard`` (so raising ``runs`` only adds shards). Block names are the pose name for
one-pose blocks and ``<first>-<last>`` otherwise.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from ikbench.config import ConfigError, merged

# The pose names of a generated set are the pose-set module's (jobs import it, not this one).
from ikbench.paper.pose_sets import generated_pose_names
from ikbench.solvers.registry import base_solver, is_hybrid

__all__ = [
    "study_of_root",
    "PAPER",
    "RESULTS",
    "RESERVED_NAMES",
    "SHARD_WIDTH",
    "Study",
    "shard_name",
    "study_names",
    "study_root",
    "study_objective",
    "study",
    "studies",
    "config_hyperparameters",
    "tuning_box",
]

PAPER = "paper"
RESULTS = "results"
# Directory names the study layout uses under results/: a study may not be called like them.
RESERVED_NAMES = frozenset(
    {
        PAPER, "shards", "tuning", "logs", "benchmarks", "trajectory", "stats", "tables",
        "figures", "report", "compile", "studies", "all", "league", "discrepancy",
    }
)  # fmt: skip
SHARD_WIDTH = 4


def config_hyperparameters(cfg: Mapping, solver: str) -> dict:
    """Hyperparameters the config gives ``solver`` (paper values): for a hybrid X+LM, X's
    values under their own names plus the hybrid's own section (its polish settings)."""
    sections = cfg.get("solvers", {})
    if is_hybrid(solver):
        values = dict((sections.get(base_solver(solver)) or {}).get("hyperparameters") or {})
        values.update((sections.get(solver) or {}).get("hyperparameters") or {})
        return values
    return dict((sections.get(solver) or {}).get("hyperparameters") or {})


def tuning_box(cfg: Mapping, solver: str) -> dict[str, list[float]]:
    """Hyperparameter -> [lo, hi] of ``solver``'s tuning box (empty: nothing to tune)."""
    return {k: [float(v[0]), float(v[1])] for k, v in
            ((cfg.get("solvers", {}).get(solver) or {}).get("tuning") or {}).items()}  # fmt: skip


# ---------------------------------------------------------------------------- studies
@dataclass(frozen=True)
class Study:
    """One study, every setting resolved.

    poses: pose names in order; generate: the generator settings of a generated set (None for
    configured poses); objective: {penalty, eta, eps, residual: {kind, length_scale, form}};
    batch_ik: {epsilon, max_attempts} when the study also solves its poses by batch IK, else None.
    """

    name: str
    root: str
    group: str
    title: str
    description: str
    poses: tuple[str, ...]
    generate: dict | None
    solvers: tuple[str, ...]
    runs: int
    runs_per_shard: int
    poses_per_shard: int
    population: int
    max_iterations: int
    stagnation: int | None
    hyperparameters: str
    objective: dict = field(default_factory=dict)
    stagnation_unit: str = "iterations"
    tolerance: float = 0.0
    hyperparameter_overrides: dict = field(default_factory=dict)
    batch_ik: dict | None = None
    master_seed: int | None = None  # None: the protocol's (held-aside runs have their own)

    @property
    def n_shards(self) -> int:
        return -(-self.runs // self.runs_per_shard)

    def shards(self) -> list[str]:
        return [shard_name(k) for k in range(self.n_shards)]

    def shard_runs(self, shard: str | int) -> tuple[int, int]:
        """[start, stop) run indices of a shard."""
        k = int(shard)
        start = k * self.runs_per_shard
        return start, min(start + self.runs_per_shard, self.runs)

    def blocks(self) -> dict[str, tuple[str, ...]]:
        """Block name -> its poses (poses_per_shard consecutive poses)."""
        size = self.poses_per_shard
        out = {}
        for i in range(0, len(self.poses), size):
            chunk = self.poses[i : i + size]
            out[chunk[0] if len(chunk) == 1 else f"{chunk[0]}-{chunk[-1]}"] = chunk
        return out

    def budget(self) -> dict:
        """Budget keys of the runs; stagnation_unit and tolerance only when not the default."""
        out = {
            "population": self.population,
            "max_iterations": self.max_iterations,
            "stagnation": self.stagnation,
        }
        if self.stagnation_unit != "iterations":
            out["stagnation_unit"] = self.stagnation_unit
        if self.tolerance:
            out["tolerance"] = self.tolerance
        return out


def shard_name(k: int) -> str:
    return f"{int(k):0{SHARD_WIDTH}d}"


def study_names(cfg: Mapping, include_paper: bool = True) -> list[str]:
    extra = list((cfg.get("studies") or {}).keys())
    return ([PAPER] if include_paper else []) + extra


def study_root(name: str) -> str:
    """results for the paper, results/<name> for any other study."""
    return RESULTS if name == PAPER else f"{RESULTS}/{name}"


def study_of_root(root: str) -> str:
    """The study whose results folder is ``root`` (the inverse of :func:`study_root`)."""
    if root == RESULTS:
        return PAPER
    name = root.removeprefix(f"{RESULTS}/")
    if name == root or not name:
        raise ValueError(f"{root!r} is not a study's results folder ({RESULTS}/<study>)")
    return name


def study_objective(cfg: Mapping, override: Mapping | None = None) -> dict:
    """The top-level objective with a study's (or hypothesis') ``override`` merged in."""
    return merged(cfg["objective"], override or {})


def study(cfg: Mapping, name: str) -> Study:
    """The resolved settings of study ``name`` ("paper" or a key of ``studies``)."""
    protocol = cfg["protocol"]
    if name == PAPER:
        entry: Mapping = {}
    else:
        studies_ = cfg.get("studies") or {}
        if name not in studies_:
            raise ConfigError(f"unknown study {name!r}; configured: {study_names(cfg)}")
        entry = studies_[name] or {}
    poses = entry.get("poses", protocol["poses"])
    generate = dict(poses["generate"]) if isinstance(poses, Mapping) else None
    return Study(
        name=name,
        root=study_root(name),
        group=str(entry.get("group", name)),
        title=str(entry.get("title", "Paper reproduction" if name == PAPER else name)),
        description=str(entry.get("description", "")),
        poses=tuple(poses if generate is None else generated_pose_names(generate)),
        generate=generate,
        solvers=tuple(entry.get("solvers", protocol["solvers"])),
        runs=int(entry.get("runs", protocol["runs"])),
        runs_per_shard=int(entry.get("runs_per_shard", protocol["runs_per_shard"])),
        poses_per_shard=int(entry.get("poses_per_shard", protocol["poses_per_shard"])),
        population=int(entry.get("population", protocol["population"])),
        max_iterations=int(entry.get("max_iterations", protocol["max_iterations"])),
        stagnation=entry.get("stagnation", protocol["stagnation"]),
        hyperparameters=str(entry.get("hyperparameters", protocol["hyperparameters"])),
        objective=study_objective(cfg, entry.get("objective")),
        batch_ik=None if entry.get("batch_ik") is None else dict(entry["batch_ik"]),
    )


def studies(cfg: Mapping, include_paper: bool = True) -> dict[str, Study]:
    return {name: study(cfg, name) for name in study_names(cfg, include_paper)}
