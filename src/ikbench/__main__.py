"""``python -m ikbench``: the command line (see :mod:`ikbench.cli`)."""

import sys

from ikbench.cli import main

sys.exit(main())
