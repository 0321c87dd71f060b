# The paper report (issue 5): report/report.html (self-contained) and report/report.tex, which
# the job compiles into report/report.pdf when pdflatex is installed (the log says when not).
# Outputs are marked with report() so that `snakemake --report report.html` shows them too.

REPORT_SRC = (
    ikc.python_sources(["ikbench.report.jobs", "ikbench.report.render"])
    + PACKAGE_DATA
    + sorted(str(p) for p in (ikc.package_dir() / "report" / "templates").glob("*.j2"))
)


rule report:
    """report/report.html and report/report.tex (+ report.pdf when pdflatex exists)."""
    input:
        tables=rules.tables.output,
        figures=rules.figures.output,
        runs=f"{PAPER_ROOT}/runs.parquet",
        lm=f"{PAPER_ROOT}/lm.parquet",
        trajectory=paper_trajectory,
        stats=stats_files(PAPER_ROOT),
        src=REPORT_SRC,
    output:
        html=report("report/report.html", caption="../report/report.rst", category="Report"),
        tex="report/report.tex",
    params:
        config=report_config,
        tables=f"{PAPER_ROOT}/tables",
        figures=f"{PAPER_ROOT}/figures",
        benchmarks=f"{PAPER_ROOT}/benchmarks",
    log:
        f"{PAPER_ROOT}/logs/report.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/report.tsv"
    shell:
        "{PYTHON:q} -m ikbench.report.jobs report --config {params.config:q}"
        " --html {output.html:q} --tex {output.tex:q} --tables-dir {params.tables:q}"
        " --figures-dir {params.figures:q} --runs {input.runs:q} --lm {input.lm:q}"
        " --trajectory '{input.trajectory}' --stats {input.stats:q}"
        " --benchmark-root {params.benchmarks:q} > {log:q} 2>&1"


PAPER_TARGETS.extend(["report/report.html", "report/report.tex"])


# ------------------------------------------------------------------------------ studies report
STUDIES_SRC = (
    ikc.python_sources(["ikbench.report.jobs", "ikbench.report.studies"])
    + PACKAGE_DATA
    + sorted(str(p) for p in (ikc.package_dir() / "report" / "templates").glob("*.j2"))
)


def studies_report_inputs(wildcards):
    """Run, curve, statistics and pose-set files of every extra study."""
    files = []
    for name in EXTRA_STUDIES:
        root = ikc.study_root(name)
        files += [f"{root}/runs.parquet", f"{root}/curves.parquet", f"{root}/poses.yaml"]
        files += stats_files(root)
    return files


def studies_roots(wildcards):
    return " ".join(f"{name}={ikc.study_root(name)}" for name in EXTRA_STUDIES)


def studies_config(wildcards):
    """The report's config sections plus `studies` (the studies report reads both)."""
    keys = REPORT_CONFIG_KEYS + ("studies",)
    return ikc.to_json({k: config[k] for k in keys if k in config})


rule studies_report:
    """report/studies.html and .tex (+ .pdf when pdflatex exists): one section per study group."""
    input:
        results=studies_report_inputs,
        src=STUDIES_SRC,
    output:
        html=report("report/studies.html", caption="../report/studies.rst", category="Studies"),
        tex="report/studies.tex",
        figures=directory("report/studies-figures"),
    params:
        config=studies_config,
        roots=studies_roots,
    log:
        f"{PAPER_ROOT}/logs/studies_report.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/studies_report.tsv"
    shell:
        "{PYTHON:q} -m ikbench.report.jobs studies --config {params.config:q}"
        " --html {output.html:q} --tex {output.tex:q} --roots {params.roots} > {log:q} 2>&1"


if EXTRA_STUDIES:
    STUDY_TARGETS.extend(["report/studies.html", "report/studies.tex"])
