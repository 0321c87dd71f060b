"""ikbench: a reproducible benchmark of inverse-kinematics solvers."""

__version__ = "0.1.0"
