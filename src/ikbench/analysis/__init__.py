"""From run tables to what a reader sees: statistics, the paper's tables and figures, the
report, the discrepancy section and the league page, with the paper's own numbers (paper) and
one study's results loaded once (study_results)."""
