# The IK-solver league (config key `league`): `snakemake -c2 league` -> report/league.html.
# Rules only wire files to the league's jobs; every spec comes from ikbench.setup.league_spec.
#   results/league/queries.parquet                 the paired queries (rule league_queries)
#   results/league/shards/{solver}/{shard}.parquet one job: a solver on a range of queries
#   results/league/runs.parquet                    all shards (rule league_gather)
#   results/league/*.csv, league_ecdf.png          tables and figure; report/league.html


rule league_queries:
    """The paired queries: paper poses, the workspace set and the random configurations."""
    input:
        src=code_inputs("league_queries"),
    output:
        queries=f"{LEAGUE}/queries.parquet",
    log:
        f"{LEAGUE}/logs/queries.log",
    params:
        spec=job_spec("league_queries"),
    script:
        "../scripts/job.py"


rule league_shard:
    """One solver on queries [k * queries_per_shard, (k + 1) * queries_per_shard) of its list."""
    input:
        queries=f"{LEAGUE}/queries.parquet",
        compiled=COMPILED,
        src=code_inputs("league_shard", "league_solver"),
    output:
        shard=f"{LEAGUE}/shards/{{league_solver}}/{{shard}}.parquet",
    log:
        f"{LEAGUE}/logs/shards/{{league_solver}}/{{shard}}.log",
    benchmark:
        f"{LEAGUE}/benchmarks/shards/{{league_solver}}/{{shard}}.tsv"
    wildcard_constraints:
        league_solver=ikspec.name_regex(LEAGUE_SOLVERS),
    threads: LEAGUE_THREADS
    params:
        spec=job_spec("league_shard"),
    script:
        "../scripts/job.py"


rule league_gather:
    """results/league/runs.parquet: every shard, checked complete."""
    input:
        shards=league_shards,
        src=code_inputs("league_gather"),
    output:
        runs=f"{LEAGUE}/runs.parquet",
    log:
        f"{LEAGUE}/logs/gather.log",
    params:
        spec=job_spec("league_gather"),
    script:
        "../scripts/job.py"


rule league_page:
    """League table, goal check, paired tests, ECDF figure and report/league.html."""
    input:
        runs=f"{LEAGUE}/runs.parquet",
        src=code_inputs("league_page"),
    output:
        html="report/league.html",
        table=f"{LEAGUE}/league_table.csv",
        figure=f"{LEAGUE}/league_ecdf.png",
    log:
        f"{LEAGUE}/logs/page.log",
    params:
        spec=job_spec("league_page"),
    script:
        "../scripts/job.py"


rule league:
    """The league: `snakemake -c2 league`."""
    default_target: False
    input:
        "report/league.html",
        REBUILD_TARGETS["league"],
