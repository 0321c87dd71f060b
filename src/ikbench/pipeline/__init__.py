"""The workflow's glue: the rule table (:mod:`~ikbench.pipeline.rules`: every rule's job as
``"module:function"``), every rule's spec (:mod:`~ikbench.pipeline.rule_specs`), the one way a
rule reaches its code (:mod:`~ikbench.pipeline.entry`), each job's code files and digest
(:mod:`~ikbench.pipeline.code_inputs`, :mod:`~ikbench.pipeline.code_fingerprints`) and every
check of a config before the DAG is built (:mod:`~ikbench.pipeline.checks`)."""
