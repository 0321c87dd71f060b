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
  - lint: "Shell command directly uses variable PYTHON from outside of the rule"
    where: "rule .*"
    reason: >-
      PYTHON is the interpreter running Snakemake (sys.executable), so every job runs in the same
      environment. As a param it would be recorded with the job: moving the checkout or its venv
      would then rerun the whole study (results must be relocatable).
  - lint: "Shell command directly uses variable PROGRESS_EVERY from outside of the rule"
    where: "rule montecarlo"
    reason: >-
      protocol.progress_every only sets how often a job logs progress; as a param, changing it
      would rerun every Monte Carlo job although no number changes (the schema promises that it
      reruns nothing, and a test holds it to that).
