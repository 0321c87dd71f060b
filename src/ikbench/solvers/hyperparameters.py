"""Hyperparameter declarations: the one place a solver's hyperparameters are written.

A solver class declares ``HYPERPARAMETERS = (Hyperparameter(name, default, meaning, ...), ...)``.
From the declarations come, with nothing written twice:

* the class's ``defaults`` (name -> default) and ``choices`` (name -> allowed strings), set by
  :class:`ikbench.solvers.base.Solver` when the class is created;
* the type and range check of every value :meth:`Solver.resolve` accepts (:meth:`Hyperparameter.
  check`; a solver's own ``check`` keeps only the checks that involve several values);
* the JSON schema of the solver's config section ``solvers.<name>.hyperparameters``
  (:meth:`Hyperparameter.schema`, :mod:`ikbench.solvers.solver_schema`), defaults included, so
  validating a config fills in every declared default;
* the rows of ``ikbench solvers NAME`` and the values of the report's Methods table.

Kinds: "number" (a float; an int is accepted), "integer", "boolean", "choice" (one of
``choices``, strings) and "any" (no check here: the solver's ``check`` must; LM's ``q0``). The kind
follows from the default's type unless given. Bounds: ``minimum`` / ``maximum`` (inclusive),
``exclusive_minimum`` / ``exclusive_maximum``, for numbers and integers only.

Hand-written because the checks must run on every ``resolve`` of a solve call (a few
microseconds, memoised by ``Solver.resolve``), and the same declaration must print as a schema,
a table row and an error message naming the solver and the key.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "Hyperparameter",
    "DeclarationError",
    "KINDS",
    "UNDECLARED",
    "declared",
    "from_defaults",
    "design_choices",
]

KINDS = ("number", "integer", "boolean", "choice", "any")
NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
MEANING_LIMIT = 200  # characters of a one-line meaning
UNDECLARED = "(not declared)"  # the meaning of an entry derived from a plain `defaults` dict
_SCHEMA_TYPES = {"number": "number", "integer": "integer", "boolean": "boolean"}
# bound field -> its JSON-schema keyword
_BOUNDS = {"minimum": "minimum", "maximum": "maximum", "exclusive_minimum": "exclusiveMinimum",
           "exclusive_maximum": "exclusiveMaximum"}  # fmt: skip


class DeclarationError(ValueError):
    """A hyperparameter declared badly (raised when the solver class is created)."""


def _kind_of(default: Any, choices) -> str:
    if choices is not None:
        return "choice"
    if isinstance(default, bool):
        return "boolean"
    if isinstance(default, int):
        return "integer"
    if isinstance(default, float):
        return "number"
    return "any"


def _number(value) -> bool:
    return isinstance(value, int | float | np.number) and not isinstance(value, bool | np.bool_)


@dataclass(frozen=True)
class Hyperparameter:
    """One hyperparameter: its name, default, one-line meaning, kind, bounds and choices."""

    name: str
    default: Any
    meaning: str
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: float | None = None
    exclusive_maximum: float | None = None
    choices: tuple[str, ...] | None = None
    kind: str = field(default="")

    def __post_init__(self) -> None:
        if self.choices is not None:
            object.__setattr__(self, "choices", tuple(self.choices))
        if not self.kind:
            object.__setattr__(self, "kind", _kind_of(self.default, self.choices))

    # ------------------------------------------------------------------ the declaration
    def validate(self, who: str) -> None:
        """DeclarationError naming ``who`` and the key unless the declaration is usable: an
        identifier name, a known kind, a one-line meaning, bounds only on numbers (lower <=
        upper), choices only (and non-empty, distinct strings) on a choice, and a default that
        passes its own check."""
        where = f"{who}: hyperparameter {self.name!r}"
        if not isinstance(self.name, str) or not NAME.match(self.name):
            raise DeclarationError(f"{who}: hyperparameter name {self.name!r} is not an identifier")
        if self.kind not in KINDS:
            raise DeclarationError(f"{where}: kind {self.kind!r} is not one of {list(KINDS)}")
        meaning = self.meaning
        if not isinstance(meaning, str) or not meaning.strip() or "\n" in meaning:
            raise DeclarationError(f"{where}: its meaning must be one line of text")
        if len(meaning) > MEANING_LIMIT:
            raise DeclarationError(f"{where}: its meaning is over {MEANING_LIMIT} characters")
        bounds = {k: getattr(self, k) for k in _BOUNDS if getattr(self, k) is not None}
        if bounds and self.kind not in ("number", "integer"):
            raise DeclarationError(f"{where}: bounds {sorted(bounds)} need a number or integer")
        for key, value in bounds.items():
            if not _number(value) or not math.isfinite(float(value)):
                raise DeclarationError(f"{where}: {key} must be a finite number, got {value!r}")
        for inclusive, exclusive in (("minimum", "exclusive_minimum"),
                                     ("maximum", "exclusive_maximum")):  # fmt: skip
            if inclusive in bounds and exclusive in bounds:
                raise DeclarationError(f"{where}: give {inclusive} or {exclusive}, not both")
        lows = [v for k, v in bounds.items() if "minimum" in k]
        highs = [v for k, v in bounds.items() if "maximum" in k]
        if lows and highs and lows[0] > highs[0]:
            raise DeclarationError(f"{where}: its lower bound is above its upper bound")
        if (self.choices is not None) != (self.kind == "choice"):
            raise DeclarationError(f"{where}: choices go with kind 'choice' only")
        if self.choices is not None and (
            not self.choices
            or not all(isinstance(c, str) for c in self.choices)
            or len(set(self.choices)) != len(self.choices)
        ):
            raise DeclarationError(f"{where}: choices must be distinct strings")
        try:
            self.check(who, self.default)
        except ValueError as exc:
            raise DeclarationError(f"{where}: its default fails its own check ({exc})") from None

    # ------------------------------------------------------------------ values
    def check(self, who: str, value, where: str | None = None):
        """``value`` coerced to the kind (an integral float to int, an int to float); ValueError
        "<who> hyperparameter '<name>' must be ..., got <value>" otherwise (``where`` replaces
        the part before "must", e.g. a config key "lm.mu0")."""
        where = where or f"{who} hyperparameter {self.name!r}"
        if self.kind == "any":
            return value
        if self.kind == "choice":
            if value not in self.choices:
                raise ValueError(f"{where} must be one of {list(self.choices)}, got {value!r}")
            return value
        if self.kind == "boolean":
            if not isinstance(value, bool | np.bool_):
                raise ValueError(f"{where} must be true or false, got {value!r}")
            return bool(value)
        if not _number(value):
            word = "an integer" if self.kind == "integer" else "a number"
            raise ValueError(f"{where} must be {word}, got {value!r}")
        if not math.isfinite(float(value)):
            raise ValueError(f"{where} must be finite, got {value!r}")
        if self.kind == "integer":
            if float(value) != int(value):
                raise ValueError(f"{where} must be an integer, got {value!r}")
            value = int(value)
        else:
            value = float(value)
        if not self._within(value):
            raise ValueError(f"{where} must be {self.range_text()}, got {value!r}")
        return value

    def _within(self, value) -> bool:
        return not (
            (self.minimum is not None and value < self.minimum)
            or (self.maximum is not None and value > self.maximum)
            or (self.exclusive_minimum is not None and value <= self.exclusive_minimum)
            or (self.exclusive_maximum is not None and value >= self.exclusive_maximum)
        )

    def range_text(self) -> str:
        """The bounds as the error messages and ``ikbench solvers`` write them: ">= 0",
        "> 0", "in [0, 1]", "in (0, 1]"; "" without bounds."""
        low = (self.minimum, "[") if self.minimum is not None else (self.exclusive_minimum, "(")
        high = (self.maximum, "]") if self.maximum is not None else (self.exclusive_maximum, ")")
        if low[0] is not None and high[0] is not None:
            return f"in {low[1]}{low[0]:g}, {high[0]:g}{high[1]}"
        if low[0] is not None:
            return f"{'>=' if low[1] == '[' else '>'} {low[0]:g}"
        if high[0] is not None:
            return f"{'<=' if high[1] == ']' else '<'} {high[0]:g}"
        return ""

    def type_text(self) -> str:
        """The kind as a reader writes it: "number", "integer > 0", "clip | wrap | redraw"."""
        if self.kind == "choice":
            return " | ".join(self.choices)
        return " ".join(filter(None, (self.kind, self.range_text())))

    def schema(self) -> dict:
        """The JSON-schema property of this hyperparameter (type, bounds, enum, default and the
        meaning as its description); kind "any" is unconstrained."""
        node: dict[str, Any] = {"description": self.meaning}
        if self.kind in _SCHEMA_TYPES:
            node["type"] = _SCHEMA_TYPES[self.kind]
        if self.kind == "choice":
            node.update(type="string", enum=list(self.choices))
        for key, keyword in _BOUNDS.items():
            if getattr(self, key) is not None:
                node[keyword] = getattr(self, key)
        if self.kind != "any":
            node["default"] = self.default
        return node


def declared(declarations: Iterable[Hyperparameter], who: str) -> tuple[Hyperparameter, ...]:
    """The declarations as a tuple, each validated, names distinct; DeclarationError naming
    ``who`` otherwise."""
    if isinstance(declarations, Hyperparameter) or not isinstance(declarations, tuple | list):
        raise DeclarationError(f"{who}: HYPERPARAMETERS must be a tuple of Hyperparameter")
    found = tuple(declarations)
    for item in found:
        if not isinstance(item, Hyperparameter):
            raise DeclarationError(
                f"{who}: HYPERPARAMETERS holds {type(item).__name__}, not a Hyperparameter"
            )
        item.validate(who)
    names = [h.name for h in found]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise DeclarationError(f"{who}: hyperparameter(s) {twice} declared twice")
    return found


def from_defaults(
    defaults: Mapping[str, Any], choices: Mapping[str, tuple], inherited: Iterable = ()
) -> tuple:
    """Declarations of a class written with a plain ``defaults`` dict (and ``choices``): a name
    a parent class declared (``inherited``) keeps that declaration with the new default; any
    other gets its kind from the default's type, no bounds (its ``check`` holds them) and the
    meaning :data:`UNDECLARED`. Accepted for built-in classes written before declarations; a
    plugin must declare."""
    parent = {h.name: h for h in inherited}
    return tuple(
        dataclasses.replace(parent[name], default=default)
        if name in parent
        else Hyperparameter(name, default, UNDECLARED, choices=choices.get(name))
        for name, default in defaults.items()
    )


def design_choices(choices, declarations: Iterable[Hyperparameter], who: str) -> tuple:
    """A class's ``DESIGN_CHOICES`` (the Methods table's rows) checked: each entry is a
    (choice, why) pair whose choice names declared hyperparameters ("boundary", "w_max,
    w_min"; their values are the study's, written nowhere else) or a (choice, value, why)
    triple whose choice names none (a convention that is no hyperparameter, with its value);
    all strings. DeclarationError naming ``who`` otherwise."""
    names = {h.name for h in declarations}
    if not isinstance(choices, tuple | list):
        raise DeclarationError(f"{who}: DESIGN_CHOICES must be a tuple of tuples")
    for entry in choices:
        if not (isinstance(entry, tuple | list) and len(entry) in (2, 3)
                and all(isinstance(x, str) and x.strip() for x in entry)):  # fmt: skip
            raise DeclarationError(
                f"{who}: DESIGN_CHOICES entry {entry!r} must be (choice, why) or "
                "(choice, value, why) strings"
            )
        named = [n.strip() for n in entry[0].split(",")]
        if len(entry) == 2 and not set(named) <= names:
            raise DeclarationError(
                f"{who}: DESIGN_CHOICES entry {entry[0]!r} names no declared hyperparameter(s) "
                f"{sorted(set(named) - names)}; give (choice, value, why)"
            )
        if len(entry) == 3 and set(named) & names:
            raise DeclarationError(
                f"{who}: DESIGN_CHOICES entry {entry[0]!r} writes the value of a declared "
                "hyperparameter; give (choice, why): the value is the study's"
            )
    return tuple(tuple(entry) for entry in choices)
