"""The methods section's data, generated from the config and the solvers' own documentation.

Protocol, objective and penalty, LM settings and statistics come from the (validated) config;
each solver's hyperparameters from config ``solvers.<name>.hyperparameters`` (the solver's
defaults where the config has none) and its documented implementation choices from the
"Choices" section of the solver module's docstring (the class docstring if there is none).
"""

from __future__ import annotations

import inspect
import textwrap

from ikbench.analysis.paper import load_paper

__all__ = ["methods_context", "solver_documentation"]


def _choices_block(doc: str) -> str:
    """The 'Choices ...' paragraph of a docstring up to the next unindented line."""
    lines = doc.splitlines()
    for start, line in enumerate(lines):
        if line.strip().lower().startswith("choices"):
            block = [line]
            for following in lines[start + 1 :]:
                if following and not following[0].isspace():
                    break
                block.append(following)
            return textwrap.dedent("\n".join(block)).strip()
    return ""


def solver_documentation(name: str) -> dict:
    """{'defaults': dict, 'choices': str, 'summary': str} of a registered solver ('' if the
    solver package does not know it)."""
    try:
        from ikbench.solvers import get_solver

        solver = get_solver(name)
    except ValueError:  # a name the registry does not know: the section says nothing of it
        return {"defaults": {}, "choices": "", "summary": ""}
    module = inspect.getmodule(type(solver))
    module_doc = inspect.getdoc(module) or ""
    class_doc = inspect.getdoc(type(solver)) or ""
    choices = _choices_block(module_doc) or _choices_block(class_doc)
    summary = (module_doc or class_doc).strip().split("\n\n")[0].replace("\n", " ")
    defaults = dict(getattr(solver, "defaults", {}) or {})
    return {"defaults": defaults, "choices": choices, "summary": summary}


def _study(config: dict, name: str):
    try:
        from ikbench.setup.studies import study

        return study(config, name)
    except (ValueError, KeyError):  # a partial config still gets a methods section
        return None


def methods_context(config: dict, study_name: str = "paper") -> dict:
    """Protocol, objective, LM, statistics and solver descriptions of one study."""
    protocol = dict(config.get("protocol") or {})
    resolved = _study(config, study_name)
    if resolved is not None:
        protocol.update(
            runs=resolved.runs, poses=list(resolved.poses), solvers=list(resolved.solvers),
            population=resolved.population, max_iterations=resolved.max_iterations,
            stagnation=resolved.stagnation, hyperparameters=resolved.hyperparameters,
        )  # fmt: skip
        objective = resolved.objective
    else:
        objective = dict(config.get("objective") or {})
    solver_cfg = config.get("solvers") or {}
    solvers = []
    for name in protocol.get("solvers", []):
        doc = solver_documentation(name)
        configured = (solver_cfg.get(name) or {}).get("hyperparameters") or {}
        solvers.append({
            "name": name, "hyperparameters": {**doc["defaults"], **configured},
            "tuning_box": (solver_cfg.get(name) or {}).get("tuning") or {},
            "choices": doc["choices"], "summary": doc["summary"],
        })  # fmt: skip
    residual = objective.get("residual") or {}
    if isinstance(residual, str):
        residual = {"kind": residual}
    return {
        "study": study_name,
        "title": getattr(resolved, "title", study_name),
        "protocol": protocol,
        "objective": objective,
        "residual": residual,
        "lm": dict(config.get("lm") or {}),
        "statistics": dict(config.get("statistics") or {}),
        "trajectory": {
            k: v for k, v in (config.get("trajectory") or {}).items() if k != "waypoints"
        },
        "n_waypoints": len((config.get("trajectory") or {}).get("waypoints", [])),
        "tuning": dict(config.get("tuning") or {}),
        "solvers": solvers,
        "robot": config["robot"]["name"],
        "references": load_paper()["report"]["references"],
    }
