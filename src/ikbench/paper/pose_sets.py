"""Pose sets of a study: configured poses, or poses drawn across the workspace.

A generated set (``studies.<name>.poses.generate`` in the config) has ``count`` poses named
``<prefix>000, <prefix>001, ...`` (known from the config alone, so the workflow needs no
checkpoint). Pose i is drawn from its own stream, SeedSequence(master_seed, spawn_key=(crc32
("poseset"), crc32(key), i)) with key = the study name, so raising ``count`` keeps the earlier
poses. Each pose is the forward kinematics of a random joint vector and is *certified* by the
analytic IK: it has at least one exact solution inside the joint limits whose FK matches it to
1e-9. Its conditioning is the sigma_min of its best-conditioned exact solution (the largest
sigma_min over all exact solutions): a pose is ill-conditioned when even that is below
``sigma_threshold`` (default 0.01 m/rad), i.e. every way of reaching it is near a singularity.

The ill-conditioned share is exact and spread evenly: pose i is ill-conditioned iff
floor((i + 1) f) > floor(i f), f = ill_conditioned_fraction (for f = 0.2: ws004, ws009, ...),
floor(count * f) poses in all. Well-conditioned poses come from uniform joint vectors (rejected
while their best sigma_min is below the threshold); ill-conditioned ones from joint vectors with
a nearly stretched elbow, q3 ~ N(0, 0.05 rad), rejected until the criterion holds (often enough
met for rejection to be cheap: docs/measurements.md). ``sigma_floor`` (default 0) also rejects
poses whose best sigma_min is below it: set it above the objective's barrier eps so that every
pose has an exact solution outside the penalised region (else the penalised search cannot reach
it).

An arm without the UR closed form (e.g. a 7-joint chain) has no such certificate: its pose is
reachable by construction, the drawn joint vector is its one known solution (n_solutions 1),
and its conditioning is that solution's sigma_min; ill-conditioned shares need the closed form
and are refused by :mod:`ikbench.pipeline.checks`.

Pose-set files (``{root}/poses.yaml``) map each name to ``position``, ``rotation`` (so that
:func:`ikbench.kinematics.pose.poses_from_config` reads them) plus ``n_solutions``,
``sigma_min_best``, ``ill_conditioned`` and ``source`` ("configured" or "generated").
"""

from __future__ import annotations

import logging
import math
import os
import zlib
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import yaml

from ikbench.kinematics.analytic import NotAnalyticError, analytic_solutions
from ikbench.kinematics.pose import Pose, poses_from_config
from ikbench.kinematics.robot import DHRobot
from ikbench.kinematics.robots import load_robot

__all__ = [
    "PoseRecord",
    "certify",
    "certify_draw",
    "ill_conditioned_flags",
    "generated_pose_names",
    "generate_poses",
    "configured_poses",
    "build_pose_set",
    "write_pose_set",
    "read_pose_records",
    "read_pose_set",
    "MAX_ATTEMPTS",
    "run",
]

log = logging.getLogger(__name__)

CERTIFY_TOL = 1e-9
ILL_Q3_SIGMA = 0.05
MAX_ATTEMPTS = 10_000


@dataclass(frozen=True)
class PoseRecord:
    """A pose of a set with its certificate.

    n_solutions: exact analytic solutions within the limits; sigma_min_best: largest sigma_min
    (m/rad) over them (nan for a non-UR arm); ill_conditioned: sigma_min_best < threshold.
    """

    pose: Pose
    n_solutions: int
    sigma_min_best: float
    ill_conditioned: bool
    source: str

    @property
    def name(self) -> str:
        return self.pose.name

    def as_entry(self) -> dict:
        return {
            "position": [float(x) for x in self.pose.position],
            "rotation": [[float(x) for x in row] for row in self.pose.rotation],
            "n_solutions": int(self.n_solutions),
            "sigma_min_best": float(self.sigma_min_best),
            "ill_conditioned": bool(self.ill_conditioned),
            "source": self.source,
        }


def certify(robot: DHRobot, T) -> tuple[int, float]:
    """(number of exact solutions within the limits, best sigma_min) of the flange pose T.

    Solutions whose FK misses T by more than 1e-9 are not counted. (0, nan) if unreachable;
    raises NotAnalyticError for an arm without the UR structure.
    """
    solutions = [s for s in analytic_solutions(robot, T) if s.residual <= CERTIFY_TOL]
    if not solutions:
        return 0, math.nan
    sigma = robot.sigma_min(np.array([s.q for s in solutions]))
    return len(solutions), float(np.max(sigma))


def ill_conditioned_flags(count: int, fraction: float) -> np.ndarray:
    """Which of ``count`` poses are ill-conditioned: floor(count * fraction), spread evenly."""
    i = np.arange(count)
    return np.floor((i + 1) * fraction + 1e-12) > np.floor(i * fraction + 1e-12)


def _pose_generator(master_seed: int, key: str, index: int) -> np.random.Generator:
    seq = np.random.SeedSequence(
        entropy=int(master_seed),
        spawn_key=(zlib.crc32(b"poseset"), zlib.crc32(key.encode("utf-8")), int(index)),
    )
    return np.random.Generator(np.random.PCG64(seq))


def certify_draw(robot, q, T) -> tuple[int, float]:
    """:func:`certify` of T = FK(q), or for an arm without a closed form (1, sigma_min(q)): the
    drawn q is one exact solution within the limits, and the only one known."""
    try:
        return certify(robot, T)
    except NotAnalyticError:
        return 1, float(robot.sigma_min(q))


def _draw(
    robot: DHRobot, rng: np.random.Generator, ill: bool, threshold: float, floor: float, name: str
):
    lower, upper = np.asarray(robot.lower), np.asarray(robot.upper)
    for _ in range(MAX_ATTEMPTS):
        q = lower + (upper - lower) * rng.random(robot.n_joints)
        if ill:
            q[2] = np.clip(rng.normal(0.0, ILL_Q3_SIGMA), lower[2], upper[2])
        T = robot.fk(q)
        n, sigma = certify_draw(robot, q, T)
        if n == 0:
            continue
        if (sigma < threshold) == ill and sigma >= floor:
            return Pose.from_transform(name, T), n, sigma
    kind = "ill-conditioned" if ill else "well-conditioned"
    raise RuntimeError(f"pose {name}: no {kind} reachable pose in {MAX_ATTEMPTS} draws")


def generated_pose_names(generate: Mapping) -> list[str]:
    """<prefix>000 ... for a generated set of ``generate["count"]`` poses (at least 3 digits)."""
    count = int(generate["count"])
    width = max(3, len(str(count - 1)))
    prefix = generate["prefix"]
    return [f"{prefix}{i:0{width}d}" for i in range(count)]


def generate_poses(
    robot: DHRobot,
    count: int,
    ill_conditioned_fraction: float,
    sigma_threshold: float,
    *,
    master_seed: int,
    sigma_floor: float,
    key: str,
    prefix: str,
    names: list[str] | None = None,
) -> list[PoseRecord]:
    """Draw ``count`` certified-reachable poses (see the module docstring; the settings are
    those of a generated pose set in the config schema, sigma in m/rad)."""
    if names is None:
        names = generated_pose_names({"count": count, "prefix": prefix})
    flags = ill_conditioned_flags(count, ill_conditioned_fraction)
    records = []
    for i, (name, ill) in enumerate(zip(names, flags, strict=True)):
        rng = _pose_generator(master_seed, key, i)
        pose, n, sigma = _draw(robot, rng, bool(ill), sigma_threshold, sigma_floor, name)
        records.append(PoseRecord(pose, n, sigma, bool(ill), "generated"))
    return records


def configured_poses(
    robot: DHRobot, entries: Mapping[str, Mapping], sigma_threshold: float
) -> list[PoseRecord]:
    """Records of configured poses (certified where the arm has the UR structure)."""
    records = []
    for pose in poses_from_config(entries).values():
        try:
            n, sigma = certify(robot, pose.matrix)
        except NotAnalyticError:
            n, sigma = 0, math.nan
        ill = bool(sigma < sigma_threshold) if not math.isnan(sigma) else False
        records.append(PoseRecord(pose, n, sigma, ill, "configured"))
    return records


def build_pose_set(spec: Mapping) -> list[PoseRecord]:
    """The pose set of a job spec (ikbench.paper.specs.poses_spec / validation_spec)."""
    robot = load_robot(spec["robot"])
    if "configured" in spec:
        return configured_poses(robot, spec["configured"], float(spec["sigma_threshold"]))
    g = spec["generate"]
    return generate_poses(
        robot,
        count=int(g["count"]),
        ill_conditioned_fraction=float(g["ill_conditioned_fraction"]),
        sigma_threshold=float(g["sigma_threshold"]),
        sigma_floor=float(g["sigma_floor"]),
        master_seed=int(spec["master_seed"]),
        key=str(spec["key"]),
        prefix=str(g["prefix"]),
    )


def write_pose_set(records: list[PoseRecord], path: str | os.PathLike, study: str = "") -> None:
    """Write ``{study, poses: {name: entry}}`` as YAML atomically (exact float round trip)."""
    from ikbench.storage.atomic import write_text_atomic

    document = {"study": study, "poses": {r.name: r.as_entry() for r in records}}
    text = yaml.safe_dump(document, sort_keys=False, default_flow_style=None, width=120)
    write_text_atomic(text, path)


def read_pose_records(path: str | os.PathLike) -> dict[str, dict]:
    """name -> entry (position, rotation, n_solutions, sigma_min_best, ill_conditioned, source)."""
    with open(path, encoding="utf-8") as fh:
        return dict((yaml.safe_load(fh) or {}).get("poses") or {})


def read_pose_set(path: str | os.PathLike, names=None) -> dict[str, Pose]:
    """name -> Pose of a pose-set file (only ``names`` if given, in that order)."""
    entries = read_pose_records(path)
    if names is not None:
        missing = [n for n in names if n not in entries]
        if missing:
            raise KeyError(f"{path}: no pose(s) {missing}")
        entries = {n: entries[n] for n in names}
    plain = {n: {"position": e["position"], "rotation": e["rotation"]} for n, e in entries.items()}
    return poses_from_config(plain)


def run(spec: Mapping, inputs: Mapping, outputs: Mapping) -> None:
    """Rule poses: a study's pose set (configured poses with their analytic-IK certificate, or
    a generated workspace set) -> {root}/poses.yaml. spec: ikbench.paper.specs.poses_spec."""
    records = build_pose_set(spec)
    write_pose_set(records, outputs["poses"], study=spec.get("study", ""))
    ill = sum(r.ill_conditioned for r in records)
    log.info("%d poses (%d ill-conditioned) -> %s", len(records), ill, outputs["poses"])
