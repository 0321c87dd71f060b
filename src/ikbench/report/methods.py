"""The methods section's data, generated from the config and the solvers' own declarations.

Protocol, objective and penalty, LM settings and statistics come from the (validated) config;
each solver's hyperparameters from config ``solvers.<name>.hyperparameters`` (the solver's
defaults where the config has none), its one-line description from the class attribute
``SUMMARY`` and its implementation choices from ``DESIGN_CHOICES``, a tuple of (choice, value,
why) strings. Docstrings are not read: editing one changes nothing in the report.
"""

from __future__ import annotations

from ikbench.paper.numbers import load_paper

__all__ = ["methods_context", "solver_documentation", "choice_rows"]


def solver_documentation(name: str) -> dict:
    """{'defaults': dict, 'choices': ((choice, value, why), ...), 'summary': str} of a
    registered solver (empty if the solver package does not know it)."""
    try:
        from ikbench.solvers import get_solver

        solver = get_solver(name)
    except ValueError:  # a name the registry does not know: the section says nothing of it
        return {"defaults": {}, "choices": (), "summary": ""}
    kind = type(solver)
    defaults = dict(getattr(solver, "defaults", {}) or {})
    choices = tuple(tuple(entry) for entry in getattr(kind, "DESIGN_CHOICES", ()))
    return {"defaults": defaults, "choices": choices, "summary": getattr(kind, "SUMMARY", "")}


def choice_rows(choices, hyperparameters: dict) -> list[tuple[str, str, str]]:
    """(choice, value, why) rows for the methods table: a choice that names hyperparameters
    ("boundary", or "w_max, w_min") shows the study's values of them (configured or default),
    the others their declared value."""
    rows = []
    for choice, value, why in choices:
        names = [name.strip() for name in choice.split(",")]
        if all(name in hyperparameters for name in names):
            value = ", ".join(str(hyperparameters[name]) for name in names)
        rows.append((choice, value, why))
    return rows


def _study(config: dict, name: str):
    try:
        from ikbench.paper.studies import study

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
        hyperparameters = {**doc["defaults"], **configured}
        solvers.append({
            "name": name, "hyperparameters": hyperparameters,
            "tuning_box": (solver_cfg.get(name) or {}).get("tuning") or {},
            "choices": choice_rows(doc["choices"], hyperparameters), "summary": doc["summary"],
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
