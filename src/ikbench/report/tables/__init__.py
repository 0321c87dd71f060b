"""Every paper table (2-20, plus companions 15b and 15c), ours beside the paper's.

:mod:`ikbench.report.tables.table_catalog` lists them (number, pose; the workflow's outputs),
:mod:`ikbench.report.tables.table_registry` adds their builders (`TABLES`);
:mod:`ikbench.report.tables.build_tables` builds them all (`build_tables`) and writes each as CSV,
booktabs LaTeX and an HTML fragment (`write_tables`: results/tables/table-NN.{csv,tex,html}). This
file imports nothing, so a module that uses one table module does not depend on every builder.
"""
