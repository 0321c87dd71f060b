"""The configuration: loading, validation, and the resolved view of every study.

``config/config.yaml`` holds the whole protocol; ``workflow/schemas/config.schema.yaml``
describes, types and defaults every key. :func:`validate_config` applies the schema (filling
defaults exactly as ``snakemake.utils.validate`` does) and then :func:`check_config` checks what a
JSON schema cannot: names that refer to other sections, runs that are a multiple of the shard
size, reserved study names.

Studies. The paper reproduction is the study ``"paper"`` (the ``protocol`` section) and writes
under ``results/``; every entry of ``studies`` is a variation of it and writes under
``results/<name>/`` with the same layout. :func:`study` resolves one study into a
:class:`Study` (every key filled from the protocol and the top-level objective), and the
``*_spec`` functions build the JSON-able job descriptions the workflow passes to the package's
command-line entry points (``python -m ikbench.runner ...``) as Snakemake ``params``, so that a
changed setting reruns exactly the jobs that use it.

Shards. A Monte Carlo job computes runs ``[k * runs_per_shard, (k + 1) * runs_per_shard)`` of a
block of ``poses_per_shard`` consecutive poses for one solver. ``runs`` must be a multiple of
``runs_per_shard`` (so raising ``runs`` only adds shards). Block names are the pose name for
one-pose blocks and ``<first>-<last>`` otherwise.
"""

from __future__ import annotations

import copy
import functools
import json
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

# The pose names of a generated set are the pose-set module's (jobs import it, not this one).
from ikbench.study_poses import generated_pose_names

__all__ = [
    "ConfigError",
    "success_limits",
    "PAPER",
    "RESULTS",
    "RESERVED_NAMES",
    "Study",
    "schema_path",
    "load_schema",
    "load_yaml",
    "load_config",
    "validate_config",
    "check_config",
    "study_names",
    "study_root",
    "study",
    "studies",
    "generated_pose_names",
    "base_solver",
    "is_hybrid",
    "config_hyperparameters",
    "tuning_box",
    "validation_spec",
    "poses_spec",
    "montecarlo_spec",
    "gather_spec",
    "lm_spec",
    "tune_spec",
    "trajectory_spec",
    "to_json",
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
BASE_SOLVERS = ("PSO", "GWO", "GA", "JADE", "ALO")
LM = "LM"
HYBRID_SUFFIX = "+LM"
SHARD_WIDTH = 4


class ConfigError(ValueError):
    """A configuration that cannot be used; the message names the offending key."""


# ---------------------------------------------------------------------------- schema
def schema_path() -> Path:
    """workflow/schemas/config.schema.yaml of the repository this package lives in."""
    here = Path(__file__).resolve()
    for parent in here.parents:
        candidate = parent / "workflow" / "schemas" / "config.schema.yaml"
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(
        "workflow/schemas/config.schema.yaml not found above " + str(here.parent)
    )


def load_schema(path: str | Path | None = None) -> dict:
    with open(path or schema_path(), encoding="utf-8") as fh:
        return yaml.safe_load(fh)


@functools.cache
def _schema_default(section: str, key: str):
    return load_schema()["properties"][section]["properties"][key]["default"]


def success_limits(config: Mapping) -> tuple[float, float]:
    """(position mm, rotation deg) of the success criterion: config `statistics`
    success_position_mm / success_rotation_deg, the schema's defaults where absent."""
    section = config.get("statistics") or {}
    keys = ("success_position_mm", "success_rotation_deg")
    mm, deg = (float(section.get(key, _schema_default("statistics", key))) for key in keys)
    return mm, deg


def _key_path(error) -> str:
    parts = [str(p) for p in error.absolute_path]
    return ".".join(parts) if parts else "<top level>"


def validate_config(cfg: dict, schema: dict | None = None, set_defaults: bool = True) -> dict:
    """Validate ``cfg`` in place against the schema (filling defaults) and run
    :func:`check_config`. Returns ``cfg``; raises :class:`ConfigError` naming the key."""
    import jsonschema
    from jsonschema import Draft202012Validator, validators

    schema = copy.deepcopy(schema if schema is not None else load_schema())
    base = Draft202012Validator
    if set_defaults:
        validate_properties = base.VALIDATORS["properties"]

        def set_default(validator, properties, instance, subschema):
            if isinstance(instance, dict):
                for name, sub in properties.items():
                    if isinstance(sub, dict) and "default" in sub:
                        instance.setdefault(name, copy.deepcopy(sub["default"]))
            yield from validate_properties(validator, properties, instance, subschema)

        base = validators.extend(base, {"properties": set_default})
    errors = sorted(base(schema).iter_errors(cfg), key=lambda e: list(e.absolute_path))
    if errors:
        raise ConfigError(_schema_message(jsonschema.exceptions.best_match(errors)))
    check_config(cfg)
    return cfg


MESSAGE_LIMIT = 240


def _schema_message(error) -> str:
    """One short line for a schema error: an unknown key is named with the keys allowed
    there; other messages are cut to MESSAGE_LIMIT characters (they may quote a whole value)."""
    where = _key_path(error)
    allowed = error.schema.get("properties") if isinstance(error.schema, dict) else None
    if error.validator == "additionalProperties" and isinstance(error.instance, dict) and allowed:
        unknown = sorted(set(error.instance) - set(allowed))
        if unknown:
            prefix = "" if where == "<top level>" else f"{where}."
            return (
                f"config key {prefix}{unknown[0]}: unknown key; allowed here: "
                f"{', '.join(sorted(allowed))}"
            )
    message = error.message
    if len(message) > MESSAGE_LIMIT:
        message = message[: MESSAGE_LIMIT - 3] + "..."
    return f"config key {where}: {message}"


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader that refuses a key given twice in one mapping."""


def _construct_mapping(loader: _StrictLoader, node: yaml.MappingNode, deep: bool = False):
    loader.flatten_mapping(node)
    seen: dict = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise ConfigError(
                f"{loader.name}:{key_node.start_mark.line + 1}: duplicate key {key!r} "
                f"(first given on line {seen[key] + 1}); a YAML mapping keeps only one"
            )
        seen[key] = key_node.start_mark.line
    return loader.construct_mapping(node, deep=deep)


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def _display(path: str | os.PathLike) -> str:
    """A path as the user would type it: relative to the working directory when below it."""
    path = os.fspath(path)
    relative = os.path.relpath(path) if os.path.isabs(path) else path
    return path if relative.startswith("..") else relative


def load_yaml(path: str | os.PathLike) -> dict:
    """The mapping of a YAML (or JSON) config file; ConfigError on a syntax error or a
    duplicate key (``file:line``; plain YAML loaders keep the last of two equal keys), or
    when the document is not a mapping."""
    shown = _display(path)
    with open(path, encoding="utf-8") as fh:
        text = fh.read()
    loader = _StrictLoader(text)
    loader.name = shown
    try:
        document = loader.get_single_data()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"{shown}:{mark.line + 1}:{mark.column + 1}" if mark else shown
        problem = exc.problem or exc.context or "not valid YAML"
        raise ConfigError(f"{where}: not valid YAML: {problem}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{shown}: not valid YAML ({exc})") from None
    finally:
        loader.dispose()
    document = {} if document is None else document
    if not isinstance(document, dict):
        raise ConfigError(f"{shown}: the config must be a mapping, got {type(document).__name__}")
    return document


def load_config(path: str | Path, validate: bool = True) -> dict:
    """Read a YAML config file (:func:`load_yaml`) and (by default) validate it and fill its
    defaults (:func:`validate_config`; the deeper checks: ikbench.configcheck)."""
    cfg = load_yaml(path)
    return validate_config(cfg) if validate else cfg


# ---------------------------------------------------------------------------- solver names
def is_hybrid(name: str) -> bool:
    return name.endswith(HYBRID_SUFFIX) and len(name) > len(HYBRID_SUFFIX)


def base_solver(name: str) -> str:
    """The metaheuristic of a hybrid ("JADE+LM" -> "JADE"), else the name itself."""
    return name[: -len(HYBRID_SUFFIX)] if is_hybrid(name) else name


def _known_solver(cfg: Mapping, name: str) -> bool:
    configured = set(cfg.get("solvers", {})) | set(BASE_SOLVERS)
    if name == LM:
        return True
    return base_solver(name) in configured and base_solver(name) != LM


def config_hyperparameters(cfg: Mapping, solver: str) -> dict:
    """Hyperparameters the config gives ``solver`` (paper values): for a hybrid X+LM, X's
    values under their own names plus the hybrid's own section (its polish settings)."""
    sections = cfg.get("solvers", {})
    if is_hybrid(solver):
        merged = dict((sections.get(base_solver(solver)) or {}).get("hyperparameters") or {})
        merged.update((sections.get(solver) or {}).get("hyperparameters") or {})
        return merged
    return dict((sections.get(solver) or {}).get("hyperparameters") or {})


def tuning_box(cfg: Mapping, solver: str) -> dict[str, list[float]]:
    return {k: [float(v[0]), float(v[1])] for k, v in
            ((cfg.get("solvers", {}).get(solver) or {}).get("tuning") or {}).items()}  # fmt: skip


# ---------------------------------------------------------------------------- studies
@dataclass(frozen=True)
class Study:
    """One study, every setting resolved.

    poses: pose names in order; generate: the generator settings of a generated set (None for
    configured poses); objective: {penalty, eta, eps, residual: {kind, length_scale}}.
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


def _merge(base: Mapping, override: Mapping) -> dict:
    out = copy.deepcopy(dict(base))
    for key, value in (override or {}).items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _objective(cfg: Mapping, override: Mapping | None = None) -> dict:
    residual = {"kind": "matrix", "length_scale": 0.25, "form": "squared"}
    defaults = {"penalty": "barrier", "eta": 1000.0, "eps": 1e-4, "residual": residual}
    merged = _merge(_merge(defaults, cfg.get("objective") or {}), override or {})
    residual = merged.get("residual")
    if isinstance(residual, str):
        merged["residual"] = {"kind": residual, "length_scale": 0.25, "form": "squared"}
    return merged


_PROTOCOL_DEFAULTS = {
    "master_seed": 20260140,
    "poses": ["home", "industrial_painting", "near_singular"],
    "solvers": list(BASE_SOLVERS),
    "population": 30,
    "max_iterations": 500,
    "stagnation": 300,
    "runs": 1000,
    "runs_per_shard": 250,
    "poses_per_shard": 1,
    "hyperparameters": "paper",
    "progress_every": 50,
}


def _protocol(cfg: Mapping) -> dict:
    return {**_PROTOCOL_DEFAULTS, **(cfg.get("protocol") or {})}


def study(cfg: Mapping, name: str) -> Study:
    """The resolved settings of study ``name`` ("paper" or a key of ``studies``)."""
    if name.startswith("discrepancy/"):  # a hypothesis of the discrepancy stage
        from ikbench.discrepancy.hypotheses import hypothesis_study

        return hypothesis_study(cfg, name)
    protocol = _protocol(cfg)
    if name == PAPER:
        entry: Mapping = {}
    else:
        studies_ = cfg.get("studies") or {}
        if name not in studies_:
            raise ConfigError(f"unknown study {name!r}; configured: {study_names(cfg)}")
        entry = studies_[name] or {}
    poses = entry.get("poses", protocol["poses"])
    generate = None
    if isinstance(poses, Mapping):
        generate = {"ill_conditioned_fraction": 0.0, "sigma_threshold": 0.01, "sigma_floor": 0.0,
                    "prefix": "ws", **poses["generate"]}  # fmt: skip
        pose_names = generated_pose_names(generate)
    else:
        pose_names = list(poses)
    return Study(
        name=name,
        root=study_root(name),
        group=str(entry.get("group", name)),
        title=str(entry.get("title", "Paper reproduction" if name == PAPER else name)),
        description=str(entry.get("description", "")),
        poses=tuple(pose_names),
        generate=generate,
        solvers=tuple(entry.get("solvers", protocol["solvers"])),
        runs=int(entry.get("runs", protocol["runs"])),
        runs_per_shard=int(entry.get("runs_per_shard", protocol["runs_per_shard"])),
        poses_per_shard=int(entry.get("poses_per_shard", protocol["poses_per_shard"])),
        population=int(entry.get("population", protocol["population"])),
        max_iterations=int(entry.get("max_iterations", protocol["max_iterations"])),
        stagnation=entry.get("stagnation", protocol["stagnation"]),
        hyperparameters=str(entry.get("hyperparameters", protocol["hyperparameters"])),
        objective=_objective(cfg, entry.get("objective")),
    )


def studies(cfg: Mapping, include_paper: bool = True) -> dict[str, Study]:
    return {name: study(cfg, name) for name in study_names(cfg, include_paper)}


# ---------------------------------------------------------------------------- cross checks
def check_config(cfg: Mapping) -> None:
    """Checks beyond the schema; raises :class:`ConfigError` naming the key."""
    poses = cfg.get("poses") or {}
    protocol = _protocol(cfg)
    for name in cfg.get("solvers") or {}:
        if name == LM or (is_hybrid(name) and base_solver(name) == LM):
            raise ConfigError(f"config key solvers.{name}: LM is configured in the lm section")
    for name, section in (cfg.get("solvers") or {}).items():
        for hp, box in ((section or {}).get("tuning") or {}).items():
            if box[0] > box[1]:
                raise ConfigError(f"config key solvers.{name}.tuning.{hp}: lo > hi in {box}")
    for where, names in (
        ("protocol.solvers", protocol["solvers"]),
        ("tuning.solvers", (cfg.get("tuning") or {}).get("solvers", [])),
        ("trajectory.solvers", (cfg.get("trajectory") or {}).get("solvers", [])),
    ):
        for name in names:
            if not _known_solver(cfg, name):
                raise ConfigError(f"config key {where}: unknown solver {name!r}")
    for name in (cfg.get("tuning") or {}).get("solvers", []):
        if name == LM or is_hybrid(name):
            raise ConfigError(
                f"config key tuning.solvers: {name!r} has no tuning box (tune {base_solver(name)})"
            )
    waypoints = [w["name"] for w in (cfg.get("trajectory") or {}).get("waypoints", [])]
    if len(set(waypoints)) != len(waypoints):
        raise ConfigError("config key trajectory.waypoints: waypoint names must be unique")

    for name in cfg.get("studies") or {}:
        if name.lower() in RESERVED_NAMES:
            raise ConfigError(
                f"config key studies.{name}: the name is reserved ({sorted(RESERVED_NAMES)}); "
                "the paper study is the protocol section"
            )
    seen_generated: dict[str, str] = {}
    for name in study_names(cfg):
        where = "protocol" if name == PAPER else f"studies.{name}"
        s = study(cfg, name)
        if s.generate is None:
            for pose in s.poses:
                if pose not in poses:
                    raise ConfigError(
                        f"config key {where}.poses: unknown pose {pose!r}; "
                        f"configured: {sorted(poses)}"
                    )
        else:
            for pose in s.poses:
                if pose in poses:
                    raise ConfigError(
                        f"config key {where}.poses.generate.prefix: generated name {pose!r} "
                        "is also a configured pose"
                    )
                if pose in seen_generated:
                    raise ConfigError(
                        f"config key {where}.poses.generate.prefix: generated name {pose!r} is "
                        f"also generated by study {seen_generated[pose]!r}; choose another prefix"
                    )
                seen_generated[pose] = name
        for solver in s.solvers:
            if solver == LM or not _known_solver(cfg, solver):
                raise ConfigError(
                    f"config key {where}.solvers: unknown solver {solver!r} "
                    "(LM runs in the lm rule)"
                )
        if s.runs % s.runs_per_shard:
            raise ConfigError(
                f"config key {where}.runs: {s.runs} is not a multiple of runs_per_shard "
                f"({s.runs_per_shard}); shards must be whole so that raising runs adds shards"
            )
        if s.hyperparameters == "tuned":
            tuned = set((cfg.get("tuning") or {}).get("solvers", []))
            for solver in s.solvers:
                if base_solver(solver) not in tuned:
                    raise ConfigError(
                        f"config key {where}.hyperparameters: 'tuned' needs "
                        f"{base_solver(solver)!r} in tuning.solvers"
                    )
    from ikbench.discrepancy.hypotheses import check_hypotheses

    check_hypotheses(cfg)


# ---------------------------------------------------------------------------- job specs
def to_json(spec: Any) -> str:
    """Canonical JSON of a spec (sorted keys): the form passed to and recorded by Snakemake."""
    return json.dumps(spec, sort_keys=True, separators=(",", ":"))


def _robot(cfg: Mapping) -> dict:
    return copy.deepcopy(dict(cfg["robot"]))


def poses_spec(cfg: Mapping, name: str) -> dict:
    """What builds the pose set of a study: configured entries, or the generator settings."""
    s = study(cfg, name)
    spec = {"study": name, "robot": _robot(cfg)}
    if s.generate is None:
        spec["configured"] = {p: copy.deepcopy(cfg["poses"][p]) for p in s.poses}
        spec["sigma_threshold"] = 0.01
    else:
        spec["generate"] = dict(s.generate)
        spec["master_seed"] = int(_protocol(cfg)["master_seed"])
        spec["key"] = name
    return spec


def validation_spec(cfg: Mapping) -> dict:
    """The tuning's validation pose set (generated; names val000, ...)."""
    v = {"count": 3, "ill_conditioned_fraction": 0.0, "sigma_threshold": 0.01,
         **((cfg.get("tuning") or {}).get("validation") or {})}  # fmt: skip
    return {
        "study": "tuning",
        "robot": _robot(cfg),
        "generate": {**v, "prefix": "val"},
        "master_seed": int(_protocol(cfg)["master_seed"]),
        "key": "tuning",
    }


def block_poses(cfg: Mapping, name: str, block: str) -> tuple[str, ...]:
    blocks = study(cfg, name).blocks()
    if block not in blocks:
        raise ConfigError(f"study {name!r} has no pose block {block!r}")
    return blocks[block]


def montecarlo_spec(cfg: Mapping, name: str, solver: str, block: str, shard: str) -> dict:
    s = study(cfg, name)
    start, stop = s.shard_runs(shard)
    return {
        "study": name,
        "solver": solver,
        "poses": list(block_poses(cfg, name, block)),
        "runs": [start, stop],
        "master_seed": int(_protocol(cfg)["master_seed"]),
        "robot": _robot(cfg),
        "objective": s.objective,
        "budget": s.budget(),
        "hyperparameter_source": s.hyperparameters,
        "hyperparameters": {
            **config_hyperparameters(cfg, solver),
            **s.hyperparameter_overrides.get(solver, {}),
        },
    }


def gather_spec(cfg: Mapping, name: str) -> dict:
    s = study(cfg, name)
    return {"study": name, "solvers": list(s.solvers), "poses": list(s.poses), "runs": s.runs}


def lm_spec(cfg: Mapping, name: str) -> dict:
    lm = dict(cfg.get("lm") or {})
    repeats = int(lm.pop("timing_repeats", 25))
    return {"study": name, "robot": _robot(cfg), "lm": lm, "timing_repeats": repeats,
            "poses": list(study(cfg, name).poses)}  # fmt: skip


def tune_spec(cfg: Mapping, solver: str) -> dict:
    t = {"particles": 8, "iterations": 6, "runs_per_pose": 4, **(cfg.get("tuning") or {})}
    protocol = _protocol(cfg)
    budget = {k: t.get(k, protocol[k]) for k in ("population", "max_iterations", "stagnation")}
    return {
        "solver": solver,
        "box": tuning_box(cfg, solver),
        "hyperparameters": config_hyperparameters(cfg, solver),
        "particles": int(t["particles"]),
        "iterations": int(t["iterations"]),
        "runs_per_pose": int(t["runs_per_pose"]),
        "budget": budget,
        "objective": _objective(cfg),
        "master_seed": int(protocol["master_seed"]),
        "robot": _robot(cfg),
        "validation": validation_spec(cfg),
    }


def trajectory_spec(cfg: Mapping, solver: str) -> dict:
    traj = cfg.get("trajectory") or {}
    protocol = _protocol(cfg)
    return {
        "solver": solver,
        "waypoints": copy.deepcopy(traj.get("waypoints", [])),
        "rotation_tolerance": float(traj.get("rotation_tolerance", 1e-3)),
        "runs": int(traj.get("runs", 20)),
        "master_seed": int(protocol["master_seed"]),
        "robot": _robot(cfg),
        "objective": _objective(cfg),
        "budget": {k: protocol[k] for k in ("population", "max_iterations", "stagnation")},
        "hyperparameter_source": protocol["hyperparameters"],
        "hyperparameters": config_hyperparameters(cfg, solver) if solver != LM else {},
        "lm": {k: v for k, v in (cfg.get("lm") or {}).items() if k != "timing_repeats"},
    }


def name_regex(names) -> str:
    """An alternation that matches exactly one of ``names`` (for wildcard_constraints)."""
    names = sorted(set(names), key=lambda n: (-len(n), n))
    return "|".join(re.escape(n) for n in names) if names else "(?!)"


# Keys that change no number, table or figure (they only shape the logs): left out of the
# config views passed to jobs, so that changing them reruns nothing.
LOG_ONLY_KEYS = {"protocol": ("progress_every",)}


def config_view(cfg: Mapping, sections) -> dict:
    """The ``sections`` of ``cfg`` a job reads, without LOG_ONLY_KEYS (a rule param)."""
    view = {k: copy.deepcopy(cfg[k]) for k in sections if k in cfg}
    for section, keys in LOG_ONLY_KEYS.items():
        if isinstance(view.get(section), dict):
            for key in keys:
                view[section].pop(key, None)
    return view
