"""The paper report: Tables 2-20 (:mod:`ikbench.report.tables`), Figures 3-8 and ours
(:mod:`ikbench.report.figures`), the facts of its sections (comparison, findings, methods,
provenance), the inputs every builder reads (:mod:`~ikbench.report.inputs`) and report.html /
report.tex (:mod:`~ikbench.report.paper_report`)."""
