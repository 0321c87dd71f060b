"""The league's peers: solvers roboticists use, behind the same Solver interface (TRAC-IK,
least-squares LM, LM with restarts, the analytic floor) and their shared restart loop."""
