# The paper report: report/report.html (self-contained) and report/report.tex, and
# report/report.pdf compiled from it (a target only where pdflatex is installed: targets.smk).
# Outputs are marked with report() so that `snakemake --report report.html` shows them too.


rule report:
    """report/report.html and report/report.tex."""
    input:
        tables=rules.tables.output,
        figures=rules.figures.output,
        runs=f"{PAPER_ROOT}/runs.parquet",
        lm=f"{PAPER_ROOT}/lm.parquet",
        trajectory=paper_trajectory,
        stats=stats_files(PAPER_ROOT),
        discrepancy=DISCREPANCY_TARGETS,
        benchmarks=paper_benchmarks,
    output:
        html=report("report/report.html", caption="../report/report.rst", category="Report"),
        tex="report/report.tex",
    log:
        f"{PAPER_ROOT}/logs/report.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/report.tsv"
    params:
        code=REPORT_CODE,
        spec=job_spec("report"),
    script:
        "../scripts/job.py"


rule report_pdf:
    """report/report.pdf: pdflatex on report/report.tex (which includes the figure PDFs)."""
    input:
        tex=rules.report.output.tex,
        figures=rules.figures.output.pdf,
    output:
        pdf="report/report.pdf",
    log:
        f"{PAPER_ROOT}/logs/report_pdf.log",
    params:
        code=code_params("report_pdf"),
    script:
        "../scripts/job.py"


# ------------------------------------------------------------------------------ studies report
# report/studies.html and .tex, and report/studies.pdf compiled from them (a target only where
# pdflatex is installed: targets.smk). Their logs and benchmark live under report/, so `studies`
# writes nothing in the paper's results/.
rule studies_report:
    """report/studies.html and .tex: one section per study group."""
    input:
        results=studies_report_inputs,
    output:
        html=report("report/studies.html", caption="../report/studies.rst", category="Studies"),
        tex="report/studies.tex",
        figures=directory("report/studies-figures"),
    log:
        "report/logs/studies.log",
    benchmark:
        "report/benchmarks/studies.tsv"
    params:
        code=code_params("studies_report"),
        spec=job_spec("studies_report"),
    script:
        "../scripts/job.py"


rule studies_pdf:
    """report/studies.pdf: pdflatex on report/studies.tex (which includes its figure PDFs)."""
    input:
        tex=rules.studies_report.output.tex,
        figures=rules.studies_report.output.figures,
    output:
        pdf="report/studies.pdf",
    log:
        "report/logs/studies_pdf.log",
    params:
        code=code_params("studies_pdf"),
    script:
        "../scripts/job.py"
