# Every paper table (2-20, 15b, 15c) of the paper study as CSV, booktabs LaTeX and an HTML
# fragment with the paper's values beside ours (ikbench.tables) -> results/tables/.

from ikbench.tables import table_stems

TABLE_STEMS = table_stems()
PACKAGE_DATA = [str(ikc.package_dir() / "data" / "paper.yaml")]
TABLES_SRC = ikc.python_sources(["ikbench.report.jobs", "ikbench.tables"]) + PACKAGE_DATA
# The config sections the report side reads (the studies section is left out, so adding a
# study does not rerun the paper's tables, figures or report).
REPORT_CONFIG_KEYS = ("robot", "poses", "trajectory", "objective", "lm", "solvers", "protocol",
                      "tuning", "statistics", "report")  # fmt: skip


def report_config(wildcards):
    """The config sections of REPORT_CONFIG_KEYS as canonical JSON (a rule param)."""
    return ikc.to_json({k: config[k] for k in REPORT_CONFIG_KEYS if k in config})


def paper_trajectory(wildcards):
    return [f"{PAPER_ROOT}/trajectory.parquet"] if TRAJECTORY_SOLVERS else []


def paper_tuning(wildcards):
    return [tuning_file(s) for s in TUNING_SOLVERS]


rule tables:
    """Tables 2-20 of the paper study."""
    input:
        runs=f"{PAPER_ROOT}/runs.parquet",
        lm=f"{PAPER_ROOT}/lm.parquet",
        trajectory=paper_trajectory,
        tuning=paper_tuning,
        stats=stats_files(PAPER_ROOT),
        src=TABLES_SRC,
    output:
        csv=[f"{PAPER_ROOT}/tables/{s}.csv" for s in TABLE_STEMS],
        tex=[f"{PAPER_ROOT}/tables/{s}.tex" for s in TABLE_STEMS],
        html=[
            report(f"{PAPER_ROOT}/tables/{s}.html", caption="../report/table.rst",
                   category="Tables", labels={"table": s})
            for s in TABLE_STEMS
        ],  # fmt: skip
    params:
        config=report_config,
        outdir=f"{PAPER_ROOT}/tables",
    log:
        f"{PAPER_ROOT}/logs/tables.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/tables.tsv"
    shell:
        "{PYTHON:q} -m ikbench.report.jobs tables --config {params.config:q}"
        " --outdir {params.outdir:q} --runs {input.runs:q} --lm {input.lm:q}"
        " --trajectory '{input.trajectory}' --stats {input.stats:q} --tuning {input.tuning:q}"
        " > {log:q} 2>&1"


PAPER_TARGETS.extend(f"{PAPER_ROOT}/tables/{s}.{ext}" for s in TABLE_STEMS for ext in ("csv", "tex", "html"))
