"""Logging of the workflow's job entry points (python -m ikbench.<module>)."""

from __future__ import annotations

import logging
import sys

__all__ = ["setup_logging"]

FORMAT = "%(asctime)s %(name)s %(levelname)s %(message)s"


def setup_logging() -> None:
    """Log INFO lines with a timestamp and the logger's name to stdout (the rules redirect it
    into the job's log file); replaces any handler set up before."""
    logging.basicConfig(level=logging.INFO, format=FORMAT, stream=sys.stdout, force=True)
