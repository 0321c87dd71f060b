# Helpers of the analysis and report stages (stats, tables, figures, discrepancy, report):
# file lists, source inputs and params. Included from the Snakefile after common.smk; no rule is
# defined here.

from ikbench.setup.hypotheses import PREFIX, heldout_spec, hypothesis_names, stage_spec
from ikbench.analysis.figures.registry import figure_stems
from ikbench.analysis.stats import STATS_TABLES
from ikbench.analysis.tables.registry import table_stems

TABLE_STEMS = table_stems()
FIGURE_STEMS = figure_stems()
# The report documents each solver the paper study runs (its defaults and the "Choices" of its
# module docstring): its code inputs hold those solvers' modules.
REPORT_SRC = iksrc.job_sources("report", STUDIES[ikstudy.PAPER].solvers)
# The config sections each report-side job reads (ikc.config_view also drops the keys that
# only shape logs). The studies section is left out of the paper's, so adding a study does
# not rerun the paper's tables, figures or report; report (the title) only reaches the report.
TABLES_CONFIG_KEYS = ("robot", "poses", "trajectory", "statistics")
FIGURES_CONFIG_KEYS = ("robot", "poses", "trajectory")
REPORT_CONFIG_KEYS = ("robot", "poses", "trajectory", "objective", "lm", "solvers", "protocol",
                      "tuning", "statistics", "report")  # fmt: skip
ECDF_TARGETS = ikspec.to_json(config["report"]["ecdf_targets"])


def stats_files(root, suffix=".parquet"):
    """The statistics files of the study at root."""
    return [f"{root}/stats/{name}{suffix}" for name in STATS_TABLES]


def paper_benchmarks(wildcards):
    """The benchmark files of the paper study's jobs (the report lists their wall times)."""
    bench = f"{PAPER_ROOT}/benchmarks"
    shards = ikshards.shards_of(STUDIES[ikstudy.PAPER])
    files = [
        f"{bench}/montecarlo/{Path(s.runs).relative_to(f'{PAPER_ROOT}/shards').with_suffix('.tsv')}"
        for s in shards
    ]
    files += [f"{bench}/{name}.tsv" for name in ("gather", "lm", "stats", "tables", "figures")]
    files += [f"{bench}/tune/{ikstudy.base_solver(s)}.tsv" for s in TUNING_SOLVERS]
    files += [f"{bench}/trajectory/{s}.tsv" for s in TRAJECTORY_SOLVERS]
    return files + [f"{bench}/discrepancy/{name}.tsv" for name in ("heldout", "score", "figure")]


def tables_config(wildcards):
    """The config sections the tables read, as canonical JSON (a rule param)."""
    return ikspec.to_json(ikc.config_view(config, TABLES_CONFIG_KEYS))


def figures_config(wildcards):
    return ikspec.to_json(ikc.config_view(config, FIGURES_CONFIG_KEYS))


def report_config(wildcards):
    return ikspec.to_json(ikc.config_view(config, REPORT_CONFIG_KEYS))


def studies_config(wildcards):
    """The report's config sections plus `studies` (the studies report reads both)."""
    return ikspec.to_json(ikc.config_view(config, REPORT_CONFIG_KEYS + ("studies",)))


def paper_trajectory(wildcards):
    return [f"{PAPER_ROOT}/trajectory.parquet"] if TRAJECTORY_SOLVERS else []


def paper_tuning(wildcards):
    return [tuning_file(s) for s in TUNING_SOLVERS]


def folder_of(files):
    """The directory of a file, or of the first file of a list of inputs or outputs."""
    return str(Path(files if isinstance(files, str) else files[0]).parent)


def tables_folder(wildcards, output):
    return folder_of(output.csv)


def figures_folder(wildcards, output):
    return folder_of(output.png)


def input_tables_folder(wildcards, input):
    return folder_of(input.tables)


def input_figures_folder(wildcards, input):
    return folder_of(input.figures)


def input_discrepancy_folder(wildcards, input):
    return folder_of(input.discrepancy)


def studies_report_inputs(wildcards):
    """Run, curve, statistics and pose-set files of every extra study."""
    files = []
    for name in EXTRA_STUDIES:
        root = ikstudy.study_root(name)
        files += [
            f"{root}/runs.parquet",
            f"{root}/curves.parquet",
            f"{root}/poses.yaml",
        ]
        files += stats_files(root)
    return files


def studies_roots(wildcards):
    """{study: results folder} of every extra study for the studies job."""
    return {name: ikstudy.study_root(name) for name in EXTRA_STUDIES}


# ------------------------------------------------------------------------------ discrepancy
DISCREPANCY = f"{PAPER_ROOT}/discrepancy"
HYPOTHESES = hypothesis_names(config)
DISCREPANCY_OUT = {
    "heldout": f"{DISCREPANCY}/heldout.csv",
    "heldout_cells": f"{DISCREPANCY}/heldout_cells.csv",
    "power": f"{DISCREPANCY}/power.csv",
    "bands": f"{DISCREPANCY}/bands.csv",
    "scores": f"{DISCREPANCY}/paired.csv",
    "score_cells": f"{DISCREPANCY}/paired_cells.csv",
    "png": f"{DISCREPANCY}/budget.png",
    "pdf": f"{DISCREPANCY}/budget.pdf",
}


def hypothesis_runs(wildcards):
    return [f"{ikstudy.study_root(name)}/runs.parquet" for name in HYPOTHESES]


def hypothesis_pairs(wildcards, input):
    """{hypothesis name: its runs.parquet} for the score job."""
    return {
        name.removeprefix(PREFIX): path
        for name, path in zip(HYPOTHESES, input.hypotheses, strict=True)
    }
