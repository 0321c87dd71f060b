# The discrepancy stage (report section "Why the numbers differ"): budget families cut on the
# paper study's curves, fitted on the means and judged on held-out statistics; the hypotheses
# of config key discrepancy.hypotheses (each a study discrepancy/<h> run by the Monte Carlo and
# gather rules under results/discrepancy/<h>/, or, if it changes nothing but the stop rule,
# replayed from the paper study's curves) scored paired beside the protocol on the same
# runs; the calibration of every decision on tables of known truth (held-aside runs, the study
# discrepancy/_heldaside run by the same rules); and the budget-band figure.


rule discrepancy_heldout:
    """Budget families (k = 0, 1, 5, 15 and the paper's times) and the mean-matched protocol
    fitted on the means, judged on std, best and the rank statistics, with bootstrap
    intervals."""
    input:
        curves=f"{PAPER_ROOT}/curves.parquet",
        runs=f"{PAPER_ROOT}/runs.parquet",
    output:
        heldout=DISCREPANCY_OUT["heldout"],
        cells=DISCREPANCY_OUT["heldout_cells"],
        bands=DISCREPANCY_OUT["bands"],
    log:
        f"{PAPER_ROOT}/logs/discrepancy/heldout.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/discrepancy/heldout.tsv"
    params:
        code=code_params("discrepancy_heldout"),
        spec=job_spec("discrepancy_heldout"),
    script:
        "../scripts/job.py"


rule discrepancy_replay:
    """A stop-rule hypothesis' runs: the paper study's runs stopped by its rule, from their
    curves (ikbench.discrepancy.replay; which hypotheses: ikbench.discrepancy.replayable)."""
    input:
        curves=f"{PAPER_ROOT}/curves.parquet",
    output:
        runs="{replayed}/replayed.parquet",
    log:
        "{replayed}/logs/replay.log",
    benchmark:
        "{replayed}/benchmarks/replay.tsv"
    wildcard_constraints:
        replayed=ikrule.name_regex(ikstudy.study_root(name) for name in REPLAYED),
    params:
        code=code_params("discrepancy_replay"),
        spec=job_spec("discrepancy_replay"),
    script:
        "../scripts/job.py"


rule discrepancy_score:
    """The hypotheses beside the protocol on the same run indices, paired, with intervals."""
    input:
        runs=f"{PAPER_ROOT}/runs.parquet",
        hypotheses=hypothesis_runs,
    output:
        scores=DISCREPANCY_OUT["scores"],
        cells=DISCREPANCY_OUT["score_cells"],
    log:
        f"{PAPER_ROOT}/logs/discrepancy/score.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/discrepancy/score.tsv"
    params:
        code=code_params("discrepancy_score"),
        spec=job_spec("discrepancy_score"),
    script:
        "../scripts/job.py"


rule discrepancy_calibration:
    """Every decision of the stage on known-truth tables from the held-aside runs: true- and
    false-positive rates with intervals."""
    input:
        curves=f"{PAPER_ROOT}/curves.parquet",
        runs=f"{PAPER_ROOT}/runs.parquet",
        heldaside=f"{ikstudy.study_root(HELDASIDE)}/curves.parquet",
        hypotheses=hypothesis_runs,
    output:
        rates=DISCREPANCY_OUT["calibration"],
        cells=DISCREPANCY_OUT["calibration_cells"],
        trials=DISCREPANCY_OUT["calibration_trials"],
        truths=DISCREPANCY_OUT["calibration_truths"],
    log:
        f"{PAPER_ROOT}/logs/discrepancy/calibration.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/discrepancy/calibration.tsv"
    params:
        code=code_params("discrepancy_calibration"),
        spec=job_spec("discrepancy_calibration"),
    script:
        "../scripts/job.py"


rule discrepancy_figure:
    """Our mean and std with bootstrap bands along the budget axis against the paper's values,
    and the budgets fitted per solver."""
    input:
        bands=DISCREPANCY_OUT["bands"],
        cells=DISCREPANCY_OUT["heldout_cells"],
    output:
        png=DISCREPANCY_OUT["png"],
        pdf=DISCREPANCY_OUT["pdf"],
    log:
        f"{PAPER_ROOT}/logs/discrepancy/figure.log",
    benchmark:
        f"{PAPER_ROOT}/benchmarks/discrepancy/figure.tsv"
    params:
        code=code_params("discrepancy_figure"),
    script:
        "../scripts/job.py"
