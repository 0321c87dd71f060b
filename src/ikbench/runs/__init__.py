"""Producing and storing runs: per-run random streams, the Monte Carlo shard, gather, the LM
baseline, the trajectory task, wrapper-PSO tuning, study pose sets, the league's queries and
shards, kernel warm-up, run-table schemas, shard checks and atomic writers."""
