"""Ground truth by policy iteration, equation 2 of the paper (docs/method.md, "Ground truth").

Value iteration is kept beside it as an independent cross-check: both must
agree to 1e-8, and every non-terminal state must have V* > 0 (the paper's
second assumption), which is checked here rather than assumed.  With slip
(the noise) the values are expectations, and the assumption, made for
the noise-free task, is not required: states near the edge of sight can be
worth less than 0.
"""
import numpy as np

from pqrep.errors import Error
from pqrep.tasks.interface import Outcomes, Task

EVAL_TOL = 1e-10  # policy evaluation stops when max |V_new - V| < EVAL_TOL
TIE_TOL = 1e-9  # two action values within TIE_TOL count as a tie
AGREE_TOL = 1e-8  # PI and VI must agree to this


def backup(V: np.ndarray, nxt: np.ndarray, reward: np.ndarray, gamma: float, slip: float = 0.0,
           outcomes: Outcomes | None = None) -> np.ndarray:
    """Expected r + gamma V(s') for every (s, a); outcomes have value 0.  With
    slip p the chosen action is performed with probability 1 - p and each of
    the other three with p / 3.  A stochastic table's `outcomes` (next,
    reward, prob; each [S, A, K]) replace nxt and reward."""
    if outcomes is not None:
        onext, oreward, oprob = outcomes
        nxt, reward = onext, oreward
    B = reward + gamma * np.where(nxt >= 0, V[np.maximum(nxt, 0)], 0.0)
    if outcomes is not None:
        B = (oprob * B).sum(axis=2)
    if slip == 0:
        return B
    others = (B.sum(axis=1, keepdims=True) - B) / (B.shape[1] - 1)
    return (1 - slip) * B + slip * others


def policy_evaluation(policy: np.ndarray, nxt: np.ndarray, reward: np.ndarray, gamma: float,
                      V: np.ndarray, slip: float = 0.0, outcomes: Outcomes | None = None) -> np.ndarray:
    """Equation 2, top: V(s) <- r + gamma V(s') under the current policy."""
    rows = np.arange(len(policy))
    while True:
        V_new = backup(V, nxt, reward, gamma, slip, outcomes)[rows, policy]
        change = np.max(np.abs(V_new - V))
        V = V_new
        if change < EVAL_TOL:
            return V


def policy_improvement(policy: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """Equation 2, bottom: greedy action, the lowest index among the best,
    but the current action is kept when it is among the best."""
    best = Q >= Q.max(axis=1, keepdims=True) - TIE_TOL
    keep = best[np.arange(len(policy)), policy]
    return np.where(keep, policy, np.argmax(best, axis=1)).astype(np.int64)


def policy_iteration(nxt: np.ndarray, reward: np.ndarray, gamma: float, slip: float = 0.0,
                     outcomes: Outcomes | None = None) -> tuple[np.ndarray, np.ndarray]:
    S = nxt.shape[0]
    policy = np.zeros(S, dtype=np.int64)
    V = np.zeros(S)
    while True:
        V = policy_evaluation(policy, nxt, reward, gamma, V, slip, outcomes)
        new_policy = policy_improvement(policy, backup(V, nxt, reward, gamma, slip, outcomes))
        if np.array_equal(new_policy, policy):
            return V, policy
        policy = new_policy


def value_iteration(nxt: np.ndarray, reward: np.ndarray, gamma: float, tol: float = 1e-12,
                    slip: float = 0.0, outcomes: Outcomes | None = None) -> np.ndarray:
    V = np.zeros(nxt.shape[0])
    while True:
        V_new = backup(V, nxt, reward, gamma, slip, outcomes).max(axis=1)
        if np.max(np.abs(V_new - V)) < tol:
            return V_new
        V = V_new


class GroundTruthError(Error, ValueError):
    """A task whose optimal values break an assumption the run relies on; one line."""


def solve(task: Task, gamma: float, require_positive: bool = True) -> dict[str, np.ndarray]:
    """V*, Q*, pi* of the task, checked against value iteration; unless told
    otherwise, refuses a noise-free task where a non-terminal state has V* <= 0."""
    if not 0 < gamma < 1:
        raise ValueError(f"gamma must lie in (0, 1), got {gamma!r}")
    V, policy = policy_iteration(task.next, task.reward, gamma, task.slip, task.outcomes)
    Q = backup(V, task.next, task.reward, gamma, task.slip, task.outcomes)
    V_vi = value_iteration(task.next, task.reward, gamma, slip=task.slip, outcomes=task.outcomes)
    gap = np.max(np.abs(V - V_vi))
    if gap > AGREE_TOL:
        raise RuntimeError(f"policy iteration and value iteration differ by {gap:.3g}")
    bad = np.flatnonzero(~task.terminal & ~(V > 0))
    if bad.size and task.slip == 0 and task.outcomes is None and require_positive:
        raise GroundTruthError(
            f"{bad.size} non-terminal states have V* <= 0 (first: state {bad[0]}): the paper's "
            "second assumption fails for this task (ground_truth.require_positive: false allows it)")
    # with slip the assumption is not the paper's: a risky state may be worth < 0
    return {"V": V, "Q": Q, "policy": policy}
