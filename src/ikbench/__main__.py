"""``python -m ikbench``: the command line (see :mod:`ikbench.cli.solve`)."""

import sys

from ikbench.cli.solve import main

if __name__ == "__main__":
    sys.exit(main())
