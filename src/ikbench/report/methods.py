"""The methods section's data, generated from the config and the solvers' own declarations.

Protocol, objective and penalty, LM settings and statistics come from the (validated) config;
each solver's hyperparameters from config ``solvers.<name>.hyperparameters`` (the solver's
declared defaults where the config has none), its one-line description from the class attribute
``SUMMARY`` and its implementation choices from ``DESIGN_CHOICES``: (choice, why) for a choice
that names hyperparameters (their values are the study's), (choice, value, why) for one that
is no hyperparameter; a declared hyperparameter no choice names gets its declared meaning. A
solver from a plugin is documented the same way, with its package and version. Docstrings are
not read: editing one changes nothing in the report.
"""

from __future__ import annotations

from ikbench.paper.numbers import load_paper
from ikbench.paper.specs import lm_settings

__all__ = ["methods_context", "solver_documentation", "choice_rows"]


def solver_documentation(name: str) -> dict:
    """{'defaults': dict, 'declarations': (Hyperparameter, ...), 'choices': the class's
    DESIGN_CHOICES, 'summary': str, 'origin': '' for a built-in solver, else its plugin's
    package and version} of a registered solver (empty if the registry does not know it)."""
    from ikbench.solvers.registry import get_solver, plugin_for

    try:
        solver = get_solver(name)
    except ValueError:  # a name the registry does not know: the section says nothing of it
        return {"defaults": {}, "declarations": (), "choices": (), "summary": "", "origin": ""}
    plugin = plugin_for(name)
    return {
        "defaults": dict(getattr(solver, "defaults", {}) or {}),
        "declarations": tuple(getattr(solver, "HYPERPARAMETERS", ())),
        "choices": tuple(tuple(entry) for entry in getattr(solver, "DESIGN_CHOICES", ())),
        "summary": getattr(solver, "SUMMARY", ""),
        "origin": "" if plugin is None else plugin.describe(),
    }


def _named(choice: str) -> list[str]:
    return [name.strip() for name in choice.split(",")]


def choice_rows(choices, hyperparameters: dict, declarations=()) -> list[tuple[str, str, str]]:
    """(choice, value, why) rows for the methods table. A (choice, why) pair names declared
    hyperparameters ("boundary", or "w_max, w_min") and shows the study's values of them
    (configured or declared default: the value is written nowhere else); a (choice, value, why)
    triple is a choice that is no hyperparameter, with its value. Then each declared
    hyperparameter no choice names: its value and its declared meaning."""
    rows, named = [], set()
    for entry in choices:
        choice, why = entry[0], entry[-1]
        names = _named(choice)
        if len(entry) == 2:
            value = ", ".join(str(hyperparameters.get(name, "—")) for name in names)
            named.update(names)
        else:
            value = entry[1]
        rows.append((choice, value, why))
    for declaration in declarations:
        if declaration.name not in named:
            value = hyperparameters.get(declaration.name, declaration.default)
            rows.append((declaration.name, str(value), declaration.meaning))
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
            "choices": choice_rows(doc["choices"], hyperparameters, doc["declarations"]),
            "summary": doc["summary"], "origin": doc["origin"],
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
        "lm": {
            **lm_settings(config),
            "timing_repeats": (config.get("lm") or {}).get("timing_repeats"),
        },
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
