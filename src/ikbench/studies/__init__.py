"""The studies beyond the paper (config key ``studies``, target ``snakemake -c2 studies``):
batch IK of a study's poses (:mod:`~ikbench.studies.batch_ik`) and the studies report with its
facts and figures (:mod:`~ikbench.studies.studies_report`)."""
