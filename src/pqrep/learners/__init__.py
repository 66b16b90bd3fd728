"""The learners, one file each, and the names the config and artefacts use.

Importing this module does not import numba: the Snakefile reads it to plan.
"""
import importlib

# algo name -> (learner family: the file pqrep/learners/<family>.py and the
# config block learners.<family>, parameters the algo fixes)
ALGOS = {
    "pq": ("pq", {}),
    "pq_sp": ("pq", {"temporal": False}),  # spatial propagation only
    "pq_tp": ("pq", {"spatial": False}),  # temporal propagation only
    "qlambda": ("qlambda", {}),
    "q": ("qlambda", {"lambda": 0.0}),  # one-step Q-learning
    "dyna_q": ("dyna_q", {}),
    "psweep": ("psweep", {}),
}

# docs/method.md, "Learners"; config/config.yaml repeats them
DEFAULTS = {
    "pq": {"alpha": 0.5, "gamma": 0.9, "beta": 0.2, "threshold": 1e-3,
           "spatial": True, "temporal": True},
    "qlambda": {"alpha": 0.5, "gamma": 0.9, "lambda": 0.9, "trace": "replacing",
                "naive": False},
    "dyna_q": {"alpha": 0.5, "gamma": 0.9, "n": 10},
    "psweep": {"alpha": 0.5, "gamma": 0.9, "n": 10, "threshold": 1e-3},
}


def family(algo):
    return ALGOS[algo][0]


def learner_class(algo):
    """The class `Learner` of pqrep/learners/<family>.py."""
    return importlib.import_module(f"pqrep.learners.{family(algo)}").Learner
