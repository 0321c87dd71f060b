"""The paper study, and every study built like it: the studies of a config
(:mod:`~ikbench.paper.studies`) and their job specs (:mod:`~ikbench.paper.specs`), pose sets,
the Monte Carlo shard (:mod:`~ikbench.paper.montecarlo`), the shards on disk and their gather,
the LM baseline, the wrapper-PSO tuning, the trajectory task, and the paper's own numbers
(:mod:`~ikbench.paper.numbers`)."""
