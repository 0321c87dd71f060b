"""The reports: the paper report (render), the studies report (studies), their facts
(comparison, study_facts, methods, provenance), the shared markup, the workflow jobs (jobs) and a
synthetic results set for tests and previews (synthetic). Templates:
ikbench/rendering/templates/.
"""
