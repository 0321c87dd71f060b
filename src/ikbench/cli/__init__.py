"""The command line ``ikbench``: :func:`ikbench.cli.dispatch.main` (the parser and the dispatch) and
one module per subcommand (solve, targets, verify)."""

from ikbench.cli.dispatch import main

__all__ = ["main"]
