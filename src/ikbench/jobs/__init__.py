"""The workflow's jobs: one module per rule, ``ikbench.jobs.<rule>``, each with
``run(spec, inputs, outputs)`` and doing the job's file I/O only (the logic lives in the rest of
the package). Every rule reaches its module the same way: the script workflow/scripts/job.py
calls :func:`ikbench.pipeline.entry.run_rule`. Each module imports at top level exactly what its
job runs, so the static import closure of the module is the job's code
(:mod:`ikbench.pipeline.code_inputs`)."""
