# Helpers of the report side's rule files (stats, tables, figures, report): file lists, source
# inputs and params. Included by stats.smk; no rule is defined here.

from ikbench.figures import FIGURES
from ikbench.tables import table_stems

STATS_TABLES = [
    "normality", "levene", "friedman_objective", "friedman_time", "ranks_objective",
    "ranks_time", "wilcoxon_objective", "wilcoxon_time", "summary",
]  # fmt: skip
TABLE_STEMS = table_stems()
FIGURE_STEMS = [spec.stem for spec in FIGURES]
PACKAGE_DATA = [str(ikc.package_dir() / "data" / "paper.yaml")]
TEMPLATES = sorted(str(p) for p in (ikc.package_dir() / "report" / "templates").glob("*.j2"))
STATS_SRC = ikc.python_sources(["ikbench.report.jobs", "ikbench.stats"])
TABLES_SRC = ikc.python_sources(["ikbench.report.jobs", "ikbench.tables"]) + PACKAGE_DATA
FIGURES_SRC = ikc.python_sources(["ikbench.report.jobs", "ikbench.figures"]) + PACKAGE_DATA
REPORT_SRC = (
    ikc.python_sources(["ikbench.report.jobs", "ikbench.report.render"]) + PACKAGE_DATA + TEMPLATES
)
STUDIES_SRC = (
    ikc.python_sources(["ikbench.report.jobs", "ikbench.report.studies"]) + PACKAGE_DATA + TEMPLATES
)
# The config sections the report side reads (the studies section is left out, so adding a
# study does not rerun the paper's tables, figures or report).
REPORT_CONFIG_KEYS = ("robot", "poses", "trajectory", "objective", "lm", "solvers", "protocol",
                      "tuning", "statistics", "report")  # fmt: skip
ECDF_TARGETS = ikc.to_json(config["report"]["ecdf_targets"])


def stats_files(root, suffix=".parquet"):
    """The statistics files of the study at root."""
    return [f"{root}/stats/{name}{suffix}" for name in STATS_TABLES]


def report_config(wildcards):
    """The config sections of REPORT_CONFIG_KEYS as canonical JSON (a rule param)."""
    return ikc.to_json({k: config[k] for k in REPORT_CONFIG_KEYS if k in config})


def studies_config(wildcards):
    """The report's config sections plus `studies` (the studies report reads both)."""
    keys = REPORT_CONFIG_KEYS + ("studies",)
    return ikc.to_json({k: config[k] for k in keys if k in config})


def paper_trajectory(wildcards):
    return [f"{PAPER_ROOT}/trajectory.parquet"] if TRAJECTORY_SOLVERS else []


def paper_tuning(wildcards):
    return [tuning_file(s) for s in TUNING_SOLVERS]


def folder_of(files):
    """The directory of the first file of a list of inputs or outputs."""
    return str(Path(files[0]).parent)


def tables_folder(wildcards, output):
    return folder_of(output.csv)


def figures_folder(wildcards, output):
    return folder_of(output.png)


def input_tables_folder(wildcards, input):
    return folder_of(input.tables)


def input_figures_folder(wildcards, input):
    return folder_of(input.figures)


def studies_report_inputs(wildcards):
    """Run, curve, statistics and pose-set files of every extra study."""
    files = []
    for name in EXTRA_STUDIES:
        root = ikc.study_root(name)
        files += [f"{root}/runs.parquet", f"{root}/curves.parquet", f"{root}/poses.yaml"]
        files += stats_files(root)
    return files


def studies_roots(wildcards):
    """study=root pairs of every extra study for the studies job."""
    return " ".join(f"{name}={ikc.study_root(name)}" for name in EXTRA_STUDIES)
