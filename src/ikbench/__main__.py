"""``python -m ikbench``: the command line (see :mod:`ikbench.cli`)."""

import sys

from ikbench.cli import main

if __name__ == "__main__":
    sys.exit(main())
