"""The IK-solver league: every registered solver on TRAC-IK's protocol, paired queries.

Config section ``league`` (ikbench/data/config.schema.yaml); target ``snakemake -c2 league``.
:mod:`ikbench.league.settings` turns the config into job specs,
:mod:`~ikbench.league.queries` draws the queries, :mod:`~ikbench.league.query_shard` solves a
shard of them, :mod:`~ikbench.league.collect` gathers the shards,
:mod:`~ikbench.league.league_stats` computes the league table, success-versus-time ECDFs and the
paired rank tests, and :mod:`~ikbench.league.page` writes report/league.html.

A time limit makes the results depend on the machine's speed (and load): the queries, seeds and
start configurations are the config's, the success rates and times are the machine's.
"""
