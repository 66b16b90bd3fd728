"""The learners, one file each; each declares its name, parameters, label
and colour in its own `LEARNER` literal (see registry).

Importing this package does not import numba: the Snakefile reads it to plan.
"""
from pqrep.learners.registry import family, learner_class  # noqa: F401
