# The IK-solver league (config key `league`): `snakemake -c2 league` -> report/league.html.
# Rules only wire files to the league's jobs; every spec comes from ikbench.league.settings.
#   results/league/{robot}/queries.parquet                 the robot's paired queries
#   results/league/{robot}/shards/{solver}/{shard}.parquet one job: a solver on a range of them
#   results/league/{robot}/throughput.parquet              TRAC-IK and solve_batch, queries/s
#   results/league/runs.parquet                            every robot's shards (robot column)
#   results/league/*.csv, league_ecdf.png                  tables and figure; report/league.html


rule league_queries:
    """A robot's paired queries: paper poses, the workspace set (study robot), random ones."""
    output:
        queries=f"{LEAGUE}/{{robot}}/queries.parquet",
    log:
        f"{LEAGUE}/logs/{{robot}}/queries.log",
    wildcard_constraints:
        robot=ikrule.name_regex(LEAGUE_ROBOTS),
    params:
        code=code_params("league_queries"),
        spec=job_spec("league_queries"),
    script:
        "../scripts/job.py"


rule league_shard:
    """One solver on queries [k * queries_per_shard, (k + 1) * queries_per_shard) of its list."""
    input:
        queries=f"{LEAGUE}/{{robot}}/queries.parquet",
        compiled=COMPILED,
    output:
        shard=f"{LEAGUE}/{{robot}}/shards/{{league_solver}}/{{shard}}.parquet",
    log:
        f"{LEAGUE}/logs/{{robot}}/shards/{{league_solver}}/{{shard}}.log",
    benchmark:
        f"{LEAGUE}/benchmarks/{{robot}}/shards/{{league_solver}}/{{shard}}.tsv"
    wildcard_constraints:
        robot=ikrule.name_regex(LEAGUE_ROBOTS),
        league_solver=ikrule.name_regex(LEAGUE_SOLVERS),
    threads: league_shard_threads
    params:
        code=code_params("league_shard", "league_solver"),
        spec=job_spec("league_shard"),
    script:
        "../scripts/job.py"


rule league_throughput:
    """TRAC-IK one call at a time and one process per core, solve_batch on the same cores."""
    input:
        queries=f"{LEAGUE}/{{robot}}/queries.parquet",
        compiled=COMPILED,
    output:
        throughput=f"{LEAGUE}/{{robot}}/throughput.parquet",
    log:
        f"{LEAGUE}/logs/{{robot}}/throughput.log",
    benchmark:
        f"{LEAGUE}/benchmarks/{{robot}}/throughput.tsv"
    wildcard_constraints:
        robot=ikrule.name_regex(LEAGUE_ROBOTS),
    threads: LEAGUE_THROUGHPUT_WORKERS
    params:
        code=code_params("league_throughput", solvers=["TRAC-IK"]),
        spec=job_spec("league_throughput"),
    script:
        "../scripts/job.py"


rule league_gather:
    """results/league/runs.parquet: every robot's shards, checked complete."""
    input:
        shards=league_shards,
    output:
        runs=f"{LEAGUE}/runs.parquet",
    log:
        f"{LEAGUE}/logs/gather.log",
    params:
        code=code_params("league_gather"),
        spec=job_spec("league_gather"),
    script:
        "../scripts/job.py"


rule league_page:
    """League tables per robot, goal check, paired tests, ECDF figure and report/league.html."""
    input:
        runs=f"{LEAGUE}/runs.parquet",
        throughput=league_throughputs,
    output:
        html="report/league.html",
        table=f"{LEAGUE}/league_table.csv",
        figure=f"{LEAGUE}/league_ecdf.png",
    log:
        f"{LEAGUE}/logs/page.log",
    params:
        code=code_params("league_page"),
        spec=job_spec("league_page"),
    script:
        "../scripts/job.py"


rule league:
    """The league: `snakemake -c2 league`."""
    default_target: False
    input:
        "report/league.html",
        REBUILD_TARGETS["league"],
