"""The paper's numbers (package data ikbench/data/paper.yaml, copied from the shared reference).

The report never reads ../shared at run time: every paper value comes from this file.
"<1e-300" p-values are read as 0.0, the same underflow our own p-values show.
"""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from ikbench.config import package_yaml

if TYPE_CHECKING:
    import pandas as pd

# Package data this module reads (a code input of every job that imports it).
DATA_FILES = ("paper.yaml",)

__all__ = [
    "load_paper",
    "paper_number",
    "paper_solvers",
    "paper_poses",
    "pose_label",
    "caption",
    "is_paper_robot",
    "not_paper_robot_reason",
    "paper_pose_of",
]

# Joint vectors (rad) at which a robot's FK is compared with the paper's UR3 (is_paper_robot).
_PROBE_Q = np.array(
    [[0.0] * 6, [0.3, -0.7, 1.1, -0.4, 0.9, -1.3], [-2.1, 1.6, -0.2, 2.8, -1.7, 0.5]]
)


@lru_cache(maxsize=1)
def load_paper() -> dict:
    """The parsed paper.yaml (cached; do not mutate)."""
    return package_yaml(f"data/{DATA_FILES[0]}")


def paper_number(value) -> float:
    """A paper value as float: '<1e-300' -> 0.0 (underflow), None -> NaN."""
    if value is None:
        return float("nan")
    if isinstance(value, str):
        text = value.replace(" ", "")
        if text.startswith("<"):
            return 0.0
        return float(text)
    return float(value)


def paper_summary(pose: str) -> pd.DataFrame:
    """Tables 8/10/12 for one pose: a row per solver with the named columns of
    report.summary_columns (best, mean, std of f_pose; mean, std of time in s)."""
    import pandas as pd  # here: the workflow's config check reads this module, not tables

    paper = load_paper()
    keys = list(paper["report"]["summary_columns"])
    rows = paper["summary"].get(pose, {})
    records = [{"solver": s, **dict(zip(keys, v, strict=True))} for s, v in rows.items()]
    return pd.DataFrame(records, columns=["solver", *keys])


def paper_solvers() -> list[str]:
    """The paper's solver order (rows of Tables 5, 8-14)."""
    return list(load_paper()["report"]["solvers"])


def paper_poses() -> list[str]:
    """The paper's three pose names, in its order."""
    return list(load_paper()["report"]["poses"])


def pose_label(pose: str) -> str:
    """The paper's label of a pose ('Home configuration'), or the name with spaces."""
    return load_paper()["report"]["pose_labels"].get(pose, str(pose).replace("_", " "))


def caption(kind: str, number) -> str:
    """The paper's caption of table or figure `number` ('' if it has none)."""
    return load_paper()["captions"][f"{kind}s"].get(int(number), "")


def is_paper_robot(robot) -> bool:
    """Whether ``robot`` (a DHRobot or a Chain, from DH or URDF) is the paper's UR3: six joints
    whose flange pose equals that of the paper's DH table (Table 2) to 1e-9 at fixed joint
    vectors. The paper's joint vectors, branches and numbers mean something only then."""
    from ikbench.kinematics.chain import dh_chain

    if robot.n_joints != 6:
        return False
    paper = load_paper()["robot"]
    lower, upper = paper["joint_limits_rad"]
    ur3 = dh_chain(paper["a_m"], paper["alpha_rad"], paper["d_m"], [lower] * 6, [upper] * 6,
                   [0.0] * 6)  # fmt: skip
    # the plain numpy FK (Chain.reference_fk): the config check asks this in Snakemake's own
    # process, which then loads no compiled kernel
    chain = robot.chain  # a DHRobot's chain, or the Chain itself
    return bool(np.allclose(chain.reference_fk(_PROBE_Q), ur3.reference_fk(_PROBE_Q), rtol=0.0,
                            atol=1e-9))  # fmt: skip


def not_paper_robot_reason(robot) -> str:
    """Why the paper's values do not apply to a study of ``robot`` (not the paper's UR3)."""
    return (
        f"the paper's values are the UR3's, and this study's robot is {robot.name} "
        f"({robot.n_joints} joints)."
    )


def paper_pose_of(position, rotation) -> str | None:
    """The name of the paper pose (Table 4) or trajectory waypoint (Table 18) at ``position``
    (3,) m to 1e-4 (the paper prints 4 decimals) and ``rotation`` (3, 3) to 1e-3 (a printed
    matrix projected onto SO(3) moves by up to that), else None."""
    paper = load_paper()
    named = [(n, v["p"], v["R"]) for n, v in paper["poses"].items()]
    named += [(w["name"], w["p"], w["R"]) for w in paper["trajectory"]["waypoints"]]
    for name, p, R in named:
        if np.allclose(position, p, atol=1e-4) and np.allclose(rotation, R, atol=1e-3):
            return name
    return None
