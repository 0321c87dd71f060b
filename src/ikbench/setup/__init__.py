"""From a config file to job specs: loading and schema validation (config), every check before
the DAG (checks), the resolved studies with the discrepancy hypotheses (studies, hypotheses), the
league's settings (league_spec), each job's spec (jobspecs) and its code inputs (code_inputs)."""
