"""What every subcommand shares: the user error that ends it with one line (exit status 2) and
the config it reads (``--config``, else ./config/config.yaml, else the packaged paper config)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ikbench import config as config_module

__all__ = ["CliError", "DEFAULT_CONFIG", "config_source", "load_config"]

DEFAULT_CONFIG = "config/config.yaml"
PACKAGED_CONFIG = "data/config.yaml"


class CliError(Exception):
    """A user error, reported through ``parser.error`` (exit status 2)."""


def config_source(given: str | None) -> tuple[Path, str]:
    """(path, description) of the config to use: ``given``, else ./config/config.yaml, else the
    packaged paper config."""
    if given is not None:
        return Path(given), str(given)
    if Path(DEFAULT_CONFIG).is_file():
        return Path(DEFAULT_CONFIG), DEFAULT_CONFIG
    packaged = resources.files("ikbench").joinpath(PACKAGED_CONFIG)
    return Path(str(packaged)), f"packaged paper config ({packaged})"


def load_config(path: str | Path) -> dict:
    """The config at ``path``, validated against the schema with its defaults filled
    (:func:`ikbench.config.load_config`); :class:`CliError` with the one-line message if it is
    missing, not a regular UTF-8 file within the bounds of :mod:`ikbench.yaml_bounds`,
    malformed or invalid."""
    path = Path(path)
    if not path.exists():
        raise CliError(f"config file not found: {path}")
    try:
        return config_module.load_config(path)
    except config_module.ConfigError as exc:
        raise CliError(str(exc)) from None
