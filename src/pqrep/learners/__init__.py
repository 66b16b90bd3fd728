"""The learners, one file each, and the names the config and artefacts use."""
from pqrep.learners.pq import PQ
from pqrep.learners.qlambda import QLambda

# algo name -> (learner, parameters it fixes)
ALGOS = {
    "pq": (PQ, {}),
    "pq_sp": (PQ, {"temporal": False}),  # spatial propagation only
    "pq_tp": (PQ, {"spatial": False}),  # temporal propagation only
    "qlambda": (QLambda, {}),
}

# SPEC section 3; config/config.yaml repeats them
DEFAULTS = {
    PQ: {"alpha": 0.5, "gamma": 0.9, "beta": 0.2, "threshold": 1e-3,
         "spatial": True, "temporal": True},
    QLambda: {"alpha": 0.5, "gamma": 0.9, "lambda": 0.9, "trace": "replacing",
              "naive": False},
}
