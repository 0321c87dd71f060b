"""The stated rule that chooses which single mechanisms to combine, from held-out results only.

Rule: take the single run variants (no ``combines``) that are *supported* (paired score
difference to the protocol with its interval below 0; the score of a run variant is held out:
nothing is fitted), most negative difference first (ties: the lower interval end, then the
name); add each unless it changes a part of the protocol an added one already changes (the
stop rule, an objective key, a solver's hyperparameter: :func:`ikbench.discrepancy.hypotheses.
mechanism_parts`), since two settings of one part are alternatives, not a combination. The
result is the best setting of every part that has a supported one. A combination of fewer
than two is none.

A configured combination (config key ``combines``) is a config edit like any hypothesis and
may be chosen after some run's numbers were seen (config.yaml's was, by hand, on an earlier
run); it is checked against the rule applied to the same run's singles (:func:`follows_rule`),
and the report says it was not declared before its runs.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import pandas as pd

__all__ = ["rule_choice", "follows_rule"]


def rule_choice(rows: pd.DataFrame, parts: Mapping[str, Sequence[str]],
                combines: Mapping[str, Sequence[str]]) -> list[str]:  # fmt: skip
    """The variants the rule combines (module docstring), in the order taken. ``rows``: the
    paired table (variant, supported, delta, delta_low); ``parts``: variant -> the parts it
    changes; ``combines``: combination -> its singles (those rows are not candidates)."""
    singles = rows[rows["supported"].astype(bool) & ~rows["variant"].isin(list(combines))]
    singles = singles.sort_values(["delta", "delta_low", "variant"], kind="stable")
    taken, used = [], set()
    for name in singles["variant"]:
        mine = set(parts.get(name, ()))
        if mine and not mine & used:
            taken.append(str(name))
            used |= mine
    return taken if len(taken) >= 2 else []


def follows_rule(combination: Sequence[str], choice: Sequence[str]) -> bool:
    """Whether a configured combination is the rule's choice (as a set of variants)."""
    return bool(choice) and set(combination) == set(choice)
