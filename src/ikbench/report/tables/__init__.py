"""Every paper table (2-20, plus companions 15b and 15c), ours beside the paper's.

:mod:`ikbench.report.tables.table_registry` lists them (`TABLES`: number, stem, builder);
:mod:`ikbench.report.tables.build_tables` builds them all (`build_tables`) and writes each as CSV,
booktabs LaTeX and an HTML fragment (`write_tables`: results/tables/table-NN.{csv,tex,html}). This
file imports nothing, so a module that uses one table module does not depend on every builder.
"""
