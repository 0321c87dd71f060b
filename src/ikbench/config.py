"""The configuration file: loading and schema validation.

``config/config.yaml`` holds the whole protocol; the schema ``ikbench/data/config.schema.yaml``
(package data; ``workflow/schemas/config.schema.yaml`` links to it) describes, types and
defaults every key, and is the only place a default is written. :func:`validate_config` applies
it and fills the defaults exactly as ``snakemake.utils.validate`` does, so every function that
reads a config may index any defaulted key. The resolved studies are :mod:`ikbench.paper.studies`,
the job specs :mod:`ikbench.paper.specs`, the checks a schema cannot make
:mod:`ikbench.pipeline.checks`.
"""

from __future__ import annotations

import copy
import functools
import os
from collections.abc import Mapping
from importlib import resources
from pathlib import Path

import yaml

from ikbench import yaml_bounds
from ikbench.untrusted import clipped, read_bounded, shown
from ikbench.yaml_bounds import node_children, size_problem

__all__ = [
    "ConfigError",
    "SCHEMA_RESOURCE",
    "schema_path",
    "load_schema",
    "schema_default",
    "validate_config",
    "load_yaml",
    "load_config",
    "merged",
    "success_limits",
    "LOG_ONLY_KEYS",
    "config_view",
]

# Package data this module reads (a code input of every job that imports it).
DATA_FILES = ("config.schema.yaml",)
SCHEMA_RESOURCE = f"data/{DATA_FILES[0]}"
MESSAGE_LIMIT = 240


class ConfigError(ValueError):
    """A configuration that cannot be used; the message names the offending key."""


# ---------------------------------------------------------------------------- schema
def schema_path() -> Path:
    """The schema file shipped in the package (the Snakefile validates with the same file)."""
    return Path(str(resources.files("ikbench").joinpath(SCHEMA_RESOURCE)))


# libyaml's parser where PyYAML has it (its wheels do): the same values as yaml.safe_load,
# ~7x faster on the packaged schema (0.17 s -> 0.025 s, paid by every Snakemake start).
_FAST_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def package_yaml(resource: str):
    """The parsed YAML file ``resource`` of the package's own data ("data/paper.yaml"): trusted
    files shipped with ikbench, so read without the bounds a user's config gets."""
    text = resources.files("ikbench").joinpath(resource).read_text(encoding="utf-8")
    return yaml.load(text, Loader=_FAST_SAFE_LOADER)


@functools.cache
def _packaged_schema() -> dict:
    """The packaged schema parsed once per process (building the DAG asks for it once per job
    spec); callers get deep copies."""
    return package_yaml(SCHEMA_RESOURCE)


def load_schema(path: str | Path | None = None) -> dict:
    """The schema as a fresh mapping (the packaged one unless ``path`` is given)."""
    if path is None:
        return copy.deepcopy(_packaged_schema())
    with open(path, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def schema_default(*path: str):
    """The default the schema gives the key at ``path``, a chain of property names from the
    top level or a ``$defs`` entry: ``schema_default("statistics", "alpha")`` -> 0.05,
    ``schema_default("$defs", "generated_poses", "sigma_threshold")`` -> 0.01."""
    node = _packaged_schema()
    if path[0] == "$defs":
        node, path = node["$defs"][path[1]], path[2:]
    else:
        node = {"properties": node["properties"]}
    for key in path:
        node = node["properties"][key]
    return copy.deepcopy(node["default"])


def _key_path(error) -> str:
    parts = [str(p) for p in error.absolute_path]
    return ".".join(parts) if parts else "<top level>"


def _schema_message(error) -> str:
    """One short line for a schema error: an unknown key is named with the keys allowed
    there; a message longer than MESSAGE_LIMIT characters (jsonschema quotes the whole value)
    is rebuilt from bounded views of the value and of the schema's rule."""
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
    if len(message) > MESSAGE_LIMIT:  # rebuilt from bounded views of the value and the rule
        message = (
            f"{shown(error.instance)} is not allowed by the schema's {error.validator} "
            f"{shown(error.validator_value)}"
        )
    return f"config key {where}: {message}"


def validate_config(cfg: dict, schema: dict | None = None, set_defaults: bool = True) -> dict:
    """Validate ``cfg`` in place against the schema and fill its defaults. Returns ``cfg``;
    raises :class:`ConfigError` naming the key. A value that would expand beyond
    :data:`ikbench.yaml_bounds.MAX_YAML_VALUES` (YAML aliases) is refused first, naming its
    key, before the schema walks it. The packaged schema leaves each solver's hyperparameters
    to the solver; :func:`ikbench.solvers.solver_schema.validate` validates with its sections
    written from the solvers' declarations (what the workflow runs). The checks beyond the
    schema: :func:`ikbench.pipeline.checks.check_config`."""
    import jsonschema
    from jsonschema import Draft202012Validator, validators

    problem = size_problem(cfg)
    if problem:
        raise ConfigError(problem)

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
    return cfg


# ---------------------------------------------------------------------------- YAML files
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


def _read_text(path: str | os.PathLike, display: str) -> str:
    """The UTF-8 text of a config file, read with bounds (a regular file of at most
    MAX_YAML_BYTES); ConfigError naming the file otherwise."""
    data = read_bounded(path, yaml_bounds.MAX_YAML_BYTES, ConfigError, "config file", name=display)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            f"{display}: not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start}); "
            "a config file must be UTF-8"
        ) from None


def load_yaml(path: str | os.PathLike) -> dict:
    """The mapping of a YAML (or JSON) config file; ConfigError on a syntax error or a
    duplicate key (``file:line``; plain YAML loaders keep the last of two equal keys), when
    the document is not a mapping, or when it is not a regular UTF-8 file within the bounds of
    :mod:`ikbench.yaml_bounds` (size in bytes; size with every alias expanded, checked on the
    parsed nodes before any value is built)."""
    display = _display(path)
    loader = _StrictLoader(_read_text(path, display))
    loader.name = display
    try:
        node = loader.get_single_node()
        problem = None if node is None else size_problem(node, node_children)
        if problem:
            raise ConfigError(f"{display}: {problem}")
        document = None if node is None else loader.construct_document(node)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"{display}:{mark.line + 1}:{mark.column + 1}" if mark else display
        problem = exc.problem or exc.context or "not valid YAML"
        raise ConfigError(f"{where}: not valid YAML: {problem}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{display}: not valid YAML ({clipped(str(exc))})") from None
    except RecursionError:
        raise ConfigError(f"{display}: values nested too deeply") from None
    finally:
        loader.dispose()
    document = {} if document is None else document
    if not isinstance(document, dict):
        raise ConfigError(f"{display}: the config must be a mapping, got {type(document).__name__}")
    return document


def load_config(path: str | Path) -> dict:
    """The config file at ``path`` (:func:`load_yaml`), validated with its defaults filled
    (:func:`validate_config`)."""
    return validate_config(load_yaml(path))


# ---------------------------------------------------------------------------- views
def success_limits(config: Mapping) -> tuple[float, float]:
    """(position mm, rotation deg) of the success criterion: config ``statistics``
    success_position_mm / success_rotation_deg of a validated config."""
    section = config["statistics"]
    return float(section["success_position_mm"]), float(section["success_rotation_deg"])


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


def merged(base: Mapping, override: Mapping) -> dict:
    """A deep copy of ``base`` with ``override`` merged in: mappings key by key, recursively;
    any other value replaces the base's (the semantics of Snakemake's ``--config``)."""
    out = copy.deepcopy(dict(base))
    for key, value in (override or {}).items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = merged(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out
