"""The directed regime's teacher (docs/method.md, "Regimes"): the action
teacher[s] it directs in each state, fixed for the whole run.  `optimal` is
pi* of the ground truth, wrong at a share `error` of the non-terminal states;
`random` knows nothing.  Its draws come from a stream of their own, seeded by
the run's seed and TAG, so the learner's stream (pqrep.jit) is the same
whatever the teacher."""
import numpy as np

TAG = int.from_bytes(b"teacher", "big")  # the teacher's stream: numpy's default_rng([seed, TAG])


def teacher_actions(policy: np.ndarray, terminal: np.ndarray, seed: int, teacher: str = "optimal",
                    error: float = 0.0, n_actions: int = 4) -> np.ndarray:
    """int64 [S]: the teacher's action in each state.  `optimal`: draw u
    (uniform [0, 1)) and k (integer in [0, A - 1)) for every state; where
    u < error and the state is not terminal, the action is k + (k >= pi*(s)),
    one of the other actions; elsewhere pi*(s).  `random`: an integer in
    [0, A) for every state (`error` ignored)."""
    rng = np.random.default_rng([seed, TAG])
    S = len(policy)
    if teacher == "random":
        return rng.integers(0, n_actions, size=S, dtype=np.int64)
    policy = np.asarray(policy, dtype=np.int64)
    wrong = (rng.random(S) < error) & ~np.asarray(terminal, dtype=bool)
    k = rng.integers(0, n_actions - 1, size=S, dtype=np.int64)
    return np.where(wrong, k + (k >= policy), policy)
