"""The run table and the curve table: explicit Parquet schemas with units, atomic writes.

One row of the run table is one Monte Carlo run (solver x pose x run index) of one study; the
curve table holds the same keys and the best-so-far trace of that run. Units live in the
field metadata (key b"unit") so that a Parquet reader sees them without this package. A joint
vector (``q``) is in rad on a chain of revolute joints; a file written for a chain with a
prismatic joint carries its chain's units instead (:func:`with_joint_units`): one unit per
element of ``q`` ("rad,m,rad", chain order), and "rad and m" for ``start_distance``, a norm
over the joints.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
import pyarrow as pa

from ikbench.storage.atomic import write_arrow
from ikbench.storage.parquet_read import read_arrow

if TYPE_CHECKING:  # pandas is imported where a frame is read: a Monte Carlo job writes rows
    import pandas as pd

__all__ = ["RUNS_SCHEMA", "CURVES_SCHEMA", "BATCH_SCHEMA", "KEY_COLUMNS", "JOINT_VECTORS",
           "JOINT_NORMS", "with_joint_units", "joint_units", "write_table",
           "write_rows", "read_table"]  # fmt: skip

KEY_COLUMNS = ("study", "solver", "pose", "run")
JOINT_VECTORS = ("q",)  # fields holding one value per joint, chain order
JOINT_NORMS = ("start_distance",)  # fields holding a norm over the joints


def _field(name: str, type_: pa.DataType, unit: str, doc: str, nullable: bool = False):
    return pa.field(
        name, type_, nullable=nullable, metadata={b"unit": unit.encode(), b"doc": doc.encode()}
    )


_KEYS = [
    _field("study", pa.string(), "", "study name (the paper reproduction is 'paper')"),
    _field("solver", pa.string(), "", "registered solver name, e.g. PSO or JADE+LM"),
    _field("pose", pa.string(), "", "configured pose name"),
    _field("run", pa.int32(), "", "run index i; paired across solvers of a pose"),
]

RUNS_SCHEMA = pa.schema(
    _KEYS
    + [
        _field(
            "seed", pa.uint64(), "", "64-bit id of the run's SeedSequence (master seed, pose, run)"
        ),
        _field("hyperparameters", pa.string(), "", "JSON object of the hyperparameters used"),
        _field(
            "f_pose",
            pa.float64(),
            "1",
            "sqrt(||e_p||^2 + ||R_d - R||_F^2) of the best q (e_p in m)",
        ),
        _field("fitness", pa.float64(), "1", "search fitness of the best q (penalty included)"),
        _field("position_mm", pa.float64(), "mm", "||p_d - p(q)||"),
        _field("rotation_deg", pa.float64(), "deg", "geodesic angle between R_d and R(q)"),
        _field("mse", pa.float64(), "1", "mean of the 16 squared entries of T_d - T(q) (eq. 27)"),
        _field("sigma_min", pa.float64(), "m/rad", "smallest singular value of J(q)"),
        _field(
            "q",
            pa.list_(pa.float64()),
            "rad",
            "best joint vector, chain order (a chain with a prismatic joint: one unit per "
            "joint, m for the prismatic ones)",
        ),
        _field(
            "evaluations",
            pa.int64(),
            "1",
            "objective evaluations used, initial population included",
        ),
        _field("iterations", pa.int32(), "1", "iterations run"),
        _field("stop_reason", pa.string(), "", "max_iterations | stagnation | tolerance"),
        _field("time_s", pa.float64(), "s", "wall time of the whole solve call"),
        _field("search_s", pa.float64(), "s", "wall time of the search alone (within time_s)"),
        _field("branch", pa.string(), "", "analytic-IK branch nearest to q ('' if none)"),
        _field(
            "ik_distance_rad",
            pa.float64(),
            "rad",
            "joint distance to the nearest exact solution; null when there is none (the pose "
            "is unreachable, or the arm has no UR closed form)",
            nullable=True,
        ),  # fmt: skip
        _field(
            "start_distance",
            pa.float64(),
            "rad",
            "||q - home||, home = robot.home or home_deg (where LM and the trajectory start; "
            "ikbench.paper.redundancy); rad and m on a chain with a prismatic joint",
        ),
        _field(
            "centre_distance",
            pa.float64(),
            "1",
            "max_i |q_i - c_i| / h_i, c the joint-limit centre, h the half range (1 = on a limit)",
        ),
    ]
)

CURVES_SCHEMA = pa.schema(
    _KEYS
    + [
        _field(
            "best_fitness", pa.list_(pa.float64()), "1", "best-so-far fitness after each iteration"
        ),
        _field(
            "best_f_pose",
            pa.list_(pa.float64()),
            "1",
            "f_pose of the best-so-far after each iteration",
        ),
        _field(
            "evaluations", pa.list_(pa.int64()), "1", "cumulative evaluations after each iteration"
        ),
    ]
)


BATCH_SCHEMA = pa.schema(
    [
        _field("query", pa.int64(), "", "query index (row of the targets; seeds its restarts)"),
        _field("status", pa.string(), "", "solved | unsolved | invalid"),
        _field("success", pa.bool_(), "", "both per-axis errors <= epsilon"),
        _field(
            "q",
            pa.list_(pa.float64()),
            "rad",
            "answer, chain order (NaN for an invalid target; a chain with a prismatic joint: "
            "one unit per joint, m for the prismatic ones)",
        ),
        _field(
            "position_error_m",
            pa.float64(),
            "m",
            "largest per-axis position error (null for an invalid target)",
            nullable=True,
        ),
        _field(
            "orientation_error_rad",
            pa.float64(),
            "rad",
            "largest per-axis rotation error (null for an invalid target)",
            nullable=True,
        ),
        _field("attempts", pa.int64(), "1", "LM attempts (1 + restarts)"),
        _field("evaluations", pa.int64(), "1", "FK + Jacobian evaluations"),
        _field("time_s", pa.float64(), "s", "the query's solve on its worker"),
        _field("message", pa.string(), "", "why the target is invalid ('' otherwise)"),
    ]
)  # one row per query of ikbench.solve_batch (ikbench solve --targets)


def with_joint_units(schema: pa.Schema, units: Sequence[str]) -> pa.Schema:
    """``schema`` for a chain whose joints have ``units`` (chain order; the model's units,
    :func:`ikbench.kinematics.units.si_units`): unchanged when every joint has the schema's
    unit of ``q`` (rad); else the unit of each :data:`JOINT_VECTORS` field is one unit per
    joint, comma-separated ("rad,m,rad"), and that of each :data:`JOINT_NORMS` field names the
    units it mixes ("rad and m")."""
    recorded = joint_units(schema)
    if "q" not in schema.names or (len(recorded) == 1 and set(units) <= set(recorded)):
        return schema
    mixed = " and ".join(sorted(set(units), reverse=True))  # "rad and m"
    for names, unit in ((JOINT_VECTORS, ",".join(units)), (JOINT_NORMS, mixed)):
        for name in (n for n in names if n in schema.names):
            i = schema.get_field_index(name)
            field = schema.field(i)
            schema = schema.set(i, field.with_metadata({**field.metadata, b"unit": unit.encode()}))
    return schema


def joint_units(schema: pa.Schema) -> tuple[str, ...]:
    """The units a schema records for ``q``: one per joint, as :func:`with_joint_units` wrote
    them, or the one unit of every joint (("rad",) for the static schemas); () without q or
    without a recorded unit. So ``with_joint_units(schema, joint_units(written))`` gives
    ``written``'s units."""
    unit = (schema.field("q").metadata or {}).get(b"unit") if "q" in schema.names else None
    return tuple(unit.decode().split(",")) if unit else ()


def write_table(frame: pd.DataFrame, path: str | os.PathLike, schema: pa.Schema) -> None:
    """Write ``frame`` to Parquet with ``schema`` atomically (ikbench.storage.atomic).

    Raises KeyError naming any missing column; a killed writer leaves no file at ``path``.
    """
    missing = [name for name in schema.names if name not in frame.columns]
    if missing:
        raise KeyError(f"table is missing column(s) {missing} required by the schema")
    table = pa.Table.from_pandas(frame[schema.names], schema=schema, preserve_index=False)
    write_arrow(table, path)


def write_rows(rows: Sequence[Mapping], path: str | os.PathLike, schema: pa.Schema) -> None:
    """Write ``rows`` (one mapping per row, holding every field of ``schema``) to Parquet with
    ``schema`` atomically, without pandas: what a Monte Carlo job writes (pandas' import is a
    fifth of the job's fixed cost; :func:`_column`). Raises KeyError naming any missing field;
    a killed writer leaves no file at ``path``."""
    missing = sorted({name for row in rows[:1] for name in schema.names if name not in row})
    if missing:
        raise KeyError(f"rows are missing field(s) {missing} required by the schema")
    columns = [_column([row[field.name] for row in rows], field.type) for field in schema]
    write_arrow(pa.Table.from_arrays(columns, schema=schema), path)


_NUMPY_TYPES = {pa.int32(): "int32", pa.int64(): "int64", pa.uint64(): "uint64",
                pa.float64(): "float64"}  # fmt: skip


def _column(values: list, type_: pa.DataType) -> pa.Array:
    """One field's values (None for a null) as an Arrow array of ``type_`` (a type of
    :data:`_NUMPY_TYPES`, a string, or a list of one of those), built from its buffers.

    Hand-built because pyarrow's own conversion (``pa.array``, ``Table.from_pylist``) imports
    pandas whenever it is installed, even for a numpy array; ``Array.from_buffers`` does not.
    A list field is also ~20x faster so (one concatenation instead of a conversion per row)."""
    if pa.types.is_list(type_):
        lengths = np.fromiter((len(v) for v in values), dtype=np.int32, count=len(values))
        flat = np.concatenate(values) if values else np.empty(0)
        child = np.ascontiguousarray(flat, dtype=_NUMPY_TYPES[type_.value_type])
        child = pa.Array.from_buffers(type_.value_type, len(child), [None, pa.py_buffer(child)])
        return pa.Array.from_buffers(type_, len(values), [None, pa.py_buffer(_offsets(lengths))],
                                     children=[child])  # fmt: skip
    null = np.fromiter((v is None for v in values), dtype=bool, count=len(values))
    validity = pa.py_buffer(np.packbits(~null, bitorder="little")) if null.any() else None
    if pa.types.is_string(type_):
        encoded = [b"" if v is None else v.encode("utf-8") for v in values]
        lengths = np.fromiter(map(len, encoded), dtype=np.int32, count=len(encoded))
        return pa.StringArray.from_buffers(len(encoded), pa.py_buffer(_offsets(lengths)),
                                           pa.py_buffer(b"".join(encoded)), validity,
                                           int(null.sum()))  # fmt: skip
    filled = [0 if v is None else v for v in values] if validity is not None else values
    data = np.ascontiguousarray(filled, dtype=_NUMPY_TYPES[type_])
    return pa.Array.from_buffers(type_, len(data), [validity, pa.py_buffer(data)],
                                 int(null.sum()))  # fmt: skip


def _offsets(lengths):
    """Arrow offsets (n + 1,) int32 of n values' lengths."""
    offsets = np.zeros(lengths.shape[0] + 1, dtype=np.int32)
    np.cumsum(lengths, out=offsets[1:])
    return offsets


def read_table(paths, schema: pa.Schema | None = None) -> pd.DataFrame:
    """Read (checked: ikbench.storage.parquet_read) and concatenate Parquet files into one
    DataFrame (keys sorted, index reset)."""
    import pandas as pd

    paths = [paths] if isinstance(paths, (str, os.PathLike)) else list(paths)
    tables = [read_arrow(p, schema=schema) for p in paths]
    frame = pa.concat_tables(tables).to_pandas() if tables else pd.DataFrame()
    keys = [k for k in KEY_COLUMNS if k in frame.columns]
    return frame.sort_values(keys, kind="stable").reset_index(drop=True) if keys else frame
