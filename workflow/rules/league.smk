# The IK-solver league (config key `league`): `snakemake -c2 league` -> report/league.html.
# Rules only wire files to ikbench.analysis.league; every spec comes from ikbench.setup.league_spec.
#   results/league/queries.parquet                 the paired queries (rule league_queries)
#   results/league/shards/{solver}/{shard}.parquet one job: a solver on a range of queries
#   results/league/runs.parquet                    all shards (rule league_gather)
#   results/league/*.csv, league_ecdf.png          tables and figure; report/league.html


rule league_queries:
    """The paired queries: paper poses, the workspace set and the random configurations."""
    input:
        src=iksrc.job_sources("league_queries"),
    output:
        f"{LEAGUE}/queries.parquet",
    log:
        f"{LEAGUE}/logs/queries.log",
    params:
        spec=ikspec.to_json(league_spec.queries_spec(config)),
    shell:
        "{PYTHON:q} -m ikbench.jobs.league_queries --spec {params.spec:q} --out {output:q}"
        " > {log:q} 2>&1"


rule league_shard:
    """One solver on queries [k * queries_per_shard, (k + 1) * queries_per_shard) of its list."""
    input:
        queries=f"{LEAGUE}/queries.parquet",
        compiled=COMPILED,
        src=league_sources,
    output:
        f"{LEAGUE}/shards/{{league_solver}}/{{shard}}.parquet",
    log:
        f"{LEAGUE}/logs/shards/{{league_solver}}/{{shard}}.log",
    benchmark:
        f"{LEAGUE}/benchmarks/shards/{{league_solver}}/{{shard}}.tsv"
    wildcard_constraints:
        league_solver=ikspec.name_regex(LEAGUE_SOLVERS),
    threads: LEAGUE_THREADS
    params:
        spec=league_shard_params,
    shell:
        "{PYTHON:q} -m ikbench.jobs.league_shard --spec {params.spec:q} --queries {input.queries:q}"
        " --progress-every 1000 --out {output:q} > {log:q} 2>&1"


rule league_gather:
    """results/league/runs.parquet: every shard, checked complete."""
    input:
        shards=league_shards,
        src=iksrc.job_sources("league_gather"),
    output:
        f"{LEAGUE}/runs.parquet",
    log:
        f"{LEAGUE}/logs/gather.log",
    params:
        spec=ikspec.to_json(league_spec.gather_spec(config)),
    shell:
        "{PYTHON:q} -m ikbench.jobs.league_gather --spec {params.spec:q} --shards {input.shards:q}"
        " --out {output:q} > {log:q} 2>&1"


rule league_page:
    """League table, goal check, paired tests, ECDF figure and report/league.html."""
    input:
        runs=f"{LEAGUE}/runs.parquet",
        src=iksrc.job_sources("league_page"),
    output:
        html="report/league.html",
        table=f"{LEAGUE}/league_table.csv",
        figure=f"{LEAGUE}/league_ecdf.png",
    log:
        f"{LEAGUE}/logs/page.log",
    params:
        spec=ikspec.to_json(league_spec.summary_spec(config)),
        outdir=league_table_folder,
    script:
        "../scripts/league_page.py"


rule league:
    """The league: `snakemake -c2 league`."""
    default_target: False
    input:
        "report/league.html",
        REBUILD_TARGETS["league"],
