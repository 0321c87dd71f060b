"""The workflow's jobs: one module per rule, each importing at top level exactly what its job
runs (so the static import closure of the module is the job's code, ikbench.setup.code_inputs).

Shell rules run ``python -m ikbench.jobs.<module> ...`` (each module's ``main``); the report-side
rules run ``workflow/scripts/<module>.py`` (Snakemake's ``script:``), which calls the module's
``run`` with the rule's params, inputs and outputs inside :func:`ikbench.jobs.entry.logged_to`.

    rule                module                    rule                module
    compile             compile                   stats               stats
    poses               poses                     tables              tables (script)
    montecarlo          montecarlo (+ solver)     figures             figures (script)
    gather              gather                    report              report (script, + solvers)
    lm                  lm                        report_pdf          pdf
    tune                tune (+ solver)           studies_report      studies_report (script)
    trajectory          trajectory (+ solver)     studies_pdf         pdf
    trajectory_gather   trajectory_gather         discrepancy_<x>     discrepancy_<x> (script)
    league_queries      league_queries            league_page         league_page (script)
    league_shard        league_shard (+ solver)   league_gather       league_gather

"+ solver": a solver is looked up by name (ikbench.solvers.registry), so the job's code also
holds that solver's modules (registry.solver_modules).
"""
