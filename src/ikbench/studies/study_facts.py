"""The facts of the studies report, computed from each study's run table.

Two kinds of section:

* variants: a group of studies over the same poses that differ in the objective (the penalty
  ablation). Per variant and solver: median f_pose, position and rotation error, sigma_min of
  the final solutions, the share of runs ending near a singularity (sigma_min below a
  threshold: :func:`near_singular_threshold` unless a generated study sets one), the objective
  ranking per pose, and how close the variant's mean f_pose lies to the paper's Tables 8/10/12
  (median |log10(ours / paper)| over solver x pose).
* workspace: a study over many (generated) poses: success rate per solver against the pose's
  conditioning (sigma_min of its best-conditioned exact solution, from poses.yaml), and a
  ranking over poses (poses as Friedman blocks, the per-pose median f_pose as the value);
  where the study has a ``batch_ik`` section, the batch-IK solve of its poses
  (:func:`batch_ik_facts`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ikbench.config import schema_default, success_limits
from ikbench.paper.numbers import load_paper, paper_poses, paper_summary
from ikbench.report.comparison import kendall_tau
from ikbench.statistics.ranks import friedman, mean_ranks

__all__ = [
    "near_singular_threshold",
    "variant_facts",
    "workspace_facts",
    "batch_ik_facts",
    "over_poses_runs",
    "success",
]


def near_singular_threshold() -> float:
    """sigma_min (m/rad) below which a run ends near a singularity: the schema's default
    ill-conditioning threshold of a generated pose set."""
    return float(schema_default("$defs", "generated_poses", "sigma_threshold"))


def success(runs: pd.DataFrame, config: dict) -> pd.Series:
    """Per-run success: position and rotation errors within the configured thresholds."""
    mm, deg = success_limits(config)
    return (runs["position_mm"] <= mm) & (runs["rotation_deg"] <= deg)


def _order(ranks: pd.DataFrame) -> list[str]:
    rows = ranks.dropna(subset=["mean_rank"]).sort_values(["mean_rank", "solver"])
    return list(rows["solver"])


def _paper_distance(runs: pd.DataFrame) -> tuple[float, int]:
    """Median |log10(our mean f_pose / the paper's)| over the paper's (pose, solver) pairs."""
    logs = []
    for pose in load_paper()["summary"]:
        for solver, paper_mean in paper_summary(pose)[["solver", "mean"]].itertuples(index=False):
            ours = runs[(runs.pose == pose) & (runs.solver == solver)]["f_pose"]
            if len(ours) and ours.mean() > 0:
                logs.append(abs(np.log10(ours.mean() / paper_mean)))
    return (float(np.median(logs)) if logs else float("nan")), len(logs)


def variant_facts(studies: dict, runs: dict[str, pd.DataFrame], config: dict,
                  threshold: float) -> dict:  # fmt: skip
    """Facts of a variants section; studies maps name -> ikbench.paper.studies.Study; threshold:
    sigma_min (m/rad) of "ends near a singularity"."""
    per_solver, rankings, variants = [], [], []
    paper_ranks = load_paper()["friedman"]
    for name, study in studies.items():
        frame = runs.get(name, pd.DataFrame())
        if frame.empty:
            variants.append({"name": name, "title": study.title, "runs": 0, "distance": np.nan,
                             "pairs": 0, "near": np.nan, "tau": np.nan})  # fmt: skip
            continue
        frame = frame.assign(success=success(frame, config), near=frame["sigma_min"] < threshold)
        grouped = frame.groupby("solver", sort=False)
        table = grouped.agg(
            f_pose=("f_pose", "median"), position_mm=("position_mm", "median"),
            rotation_deg=("rotation_deg", "median"), sigma_min=("sigma_min", "median"),
            near=("near", "mean"), success=("success", "mean"), runs=("f_pose", "size"),
        ).reset_index()  # fmt: skip
        per_solver.extend({"variant": name, **row} for row in table.to_dict("records"))
        taus = []
        ranks = mean_ranks(frame, "f_pose")
        for pose in [p for p in study.poses]:
            order = _order(ranks[ranks.pose == pose])
            theirs = paper_ranks.get(pose, {}).get("objective", {}).get("ranks", {})
            paper_order = sorted(theirs, key=theirs.get)
            tau = kendall_tau(order, paper_order) if paper_order else np.nan
            taus.append(tau)
            rankings.append({"variant": name, "pose": pose, "order": order, "tau": tau,
                             "paper_order": paper_order})  # fmt: skip
        distance, pairs = _paper_distance(frame)
        variants.append({
            "name": name, "title": study.title,
            "runs": int(frame.groupby(["pose", "solver"]).size().min()),
            "distance": distance, "pairs": pairs, "near": float(frame["near"].mean()),
            "tau": float(np.nanmean(taus)) if np.isfinite(taus).any() else np.nan,
            "penalty": study.objective.get("penalty", ""),
            "residual": (study.objective.get("residual") or {}).get("kind", ""),
        })  # fmt: skip
    scored = [v for v in variants if np.isfinite(v["distance"])]
    closest = min(scored, key=lambda v: v["distance"]) if scored else None
    base = _base_variant(studies, config, [r["variant"] for r in rankings])
    changes = _ranking_changes(rankings, base)
    return {"variants": variants, "per_solver": per_solver, "rankings": rankings,
            "closest": closest, "threshold": threshold, "base": base, "changes": changes,
            "paper_poses": paper_poses(),
            "summary_tables": load_paper()["report"]["references"]["summary_tables"]}  # fmt: skip


def _base_variant(studies: dict, config: dict, ranked: list[str]) -> str:
    """The variant rankings are compared with: the one whose penalty and residual are the
    config's top-level objective (the paper study's), else the first ranked variant."""
    top = config["objective"]
    for name, study in studies.items():
        own = study.objective
        same_residual = own["residual"]["kind"] == top["residual"]["kind"]
        if name in ranked and own["penalty"] == top["penalty"] and same_residual:
            return name
    return ranked[0] if ranked else ""


def _ranking_changes(rankings: list[dict], base: str) -> list[dict]:
    """Per (variant, pose): Kendall tau of its objective order against the first variant's."""
    base_orders = {r["pose"]: r["order"] for r in rankings if r["variant"] == base}
    return [
        {"variant": r["variant"], "pose": r["pose"],
         "tau": kendall_tau(r["order"], base_orders.get(r["pose"], [])),
         "same_best": bool(r["order"]) and bool(base_orders.get(r["pose"]))
         and r["order"][0] == base_orders[r["pose"]][0]}
        for r in rankings if r["variant"] != base
    ]  # fmt: skip


def over_poses_runs(runs: pd.DataFrame, label: str = "all poses") -> pd.DataFrame:
    """A runs-like frame with one 'run' per pose (blocks = poses) whose f_pose is the solver's
    median f_pose on that pose; poses missing a solver are dropped by the rank tests."""
    medians = runs.groupby(["pose", "solver"])["f_pose"].median().reset_index()
    index = {pose: i for i, pose in enumerate(dict.fromkeys(medians["pose"]))}
    return pd.DataFrame(
        {"pose": label, "solver": medians["solver"], "run": medians["pose"].map(index),
         "f_pose": medians["f_pose"]}
    )  # fmt: skip


def workspace_facts(study, runs: pd.DataFrame, poses: dict, config: dict, alpha: float,
                    bins: int = 4) -> dict:  # fmt: skip
    """Facts of a workspace section; poses is the study's pose-set records (poses.yaml);
    alpha: significance level of the Friedman test (config statistics.alpha)."""
    if runs.empty:
        return {"title": study.title, "name": study.name, "empty": True}
    sigma = {name: float(entry.get("sigma_min_best", np.nan)) for name, entry in poses.items()}
    ill = {name: bool(entry.get("ill_conditioned", False)) for name, entry in poses.items()}
    frame = runs.assign(success=success(runs, config), sigma_best=runs["pose"].map(sigma),
                        ill=runs["pose"].map(ill).fillna(False))  # fmt: skip
    per_pose = frame.groupby(["pose", "solver"]).agg(
        success=("success", "mean"), sigma_best=("sigma_best", "first"), ill=("ill", "first"),
        f_pose=("f_pose", "median"),
    ).reset_index()  # fmt: skip
    solvers = list(dict.fromkeys(frame["solver"]))
    blocks = over_poses_runs(frame)
    test = friedman(blocks, "f_pose", alpha)
    ranks = mean_ranks(blocks, "f_pose")
    rank_of = dict(zip(ranks["solver"], ranks["mean_rank"], strict=True))
    table = []
    for solver in solvers:
        rows = frame[frame.solver == solver]
        ill_rows, well_rows = rows[rows.ill], rows[~rows.ill]
        table.append({
            "solver": solver, "success": float(rows["success"].mean()),
            "success_ill": float(ill_rows["success"].mean()) if len(ill_rows) else np.nan,
            "success_well": float(well_rows["success"].mean()) if len(well_rows) else np.nan,
            "median_f_pose": float(rows["f_pose"].median()),
            "mean_rank": rank_of.get(solver, np.nan),
        })  # fmt: skip
    best_success = max(table, key=lambda r: (r["success"], -r["median_f_pose"]))
    row = test.iloc[0] if len(test) else {}
    return {
        "title": study.title, "name": study.name, "empty": False,
        "n_poses": int(frame["pose"].nunique()),
        "n_ill": int(sum(ill.get(p, False) for p in frame["pose"].unique())),
        "runs": int(frame.groupby(["pose", "solver"]).size().min()), "solvers": solvers,
        "table": table, "per_pose": per_pose, "order": _order(ranks),
        "chi2": float(row.get("chi2", np.nan)), "p": float(row.get("p", np.nan)),
        "cd": float(row.get("nemenyi_cd", np.nan)), "blocks": int(row.get("n_blocks", 0)),
        "ranks": rank_of, "best_success": best_success, "bins": bins,
        "sigma_threshold": study.generate["sigma_threshold"],
    }  # fmt: skip


def batch_ik_facts(batch: pd.DataFrame, poses: dict, settings: dict) -> dict:
    """Facts of a study's batch-IK table (studies.batch_ik.COLUMNS) for the workspace section:
    success over all, well- and ill-conditioned poses (ill-conditioning from poses.yaml), the
    median per-query solve (ms) and attempts, the whole call (s), cores and poses per second;
    settings: the study's batch_ik section (epsilon, max_attempts)."""
    ill = batch["pose"].map({n: bool(e.get("ill_conditioned", False)) for n, e in poses.items()})
    ill = ill.fillna(False).astype(bool)
    wall = float(batch["wall_s"].iat[0])

    def rate(rows: pd.Series) -> float:
        return float(rows.mean()) if len(rows) else np.nan

    return {
        "n": len(batch), "solved": int(batch["success"].sum()),
        "success": rate(batch["success"]), "success_well": rate(batch["success"][~ill]),
        "success_ill": rate(batch["success"][ill]),
        "median_ms": float(batch["time_s"].median() * 1e3),
        "median_attempts": float(batch["attempts"].median()),
        "wall_s": wall, "workers": int(batch["workers"].iat[0]),
        "per_s": len(batch) / wall if wall > 0 else np.nan,
        "epsilon": float(settings["epsilon"]), "max_attempts": int(settings["max_attempts"]),
    }  # fmt: skip
