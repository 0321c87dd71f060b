# The `snakemake --lint` findings this workflow accepts, each with its reason. `make lint` (and
# so CI) fails on any other finding; .ci/snakemake-lint reads this file. `lint` and `where` are
# regular expressions matched against the finding's title and its rule ("rule NAME") or file.
accepted:
  - lint: "Specify a conda environment or container for each rule\\."
    where: "rule .*"
    reason: >-
      Every job runs in the one virtual environment that `make setup` builds from pyproject.toml
      and constraints.txt (pinned versions); a conda or container spec per rule would be a second,
      unpinned description of the same software. The executor profiles use that environment too.
