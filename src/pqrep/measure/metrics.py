"""The paper's measures of a learned Q table (docs/method.md, "Metrics")."""
import numpy as np

from pqrep.layout import RUN_COUNTERS
from pqrep.tasks.interface import read_only

METRICS = ("pct_learned", "value_error", "value_error_all", "acc_optimal", "acc_semi",
           "value_error_v", "value_error_greedy", "return_gap", "acc_semi_at_least", "value_error_signed",
           "above_optimum", "failed_positive", "failed_negative", "map_error")
OPTIMAL_TOL = 1e-9
SEMI_OPTIMAL = 0.9  # semi-optimal (paper): Q* of the chosen action "exceeded 90%" of V*


def _means(samples):
    """The mean of each sample (NaN for an empty one)."""
    return [float(np.mean(x)) if x.size else float("nan") for x in samples]


def _shares(masks, counts):
    return [float(m.sum() / n) if n else float("nan") for m, n in zip(masks, counts)]


def snapshot_metrics(Q: np.ndarray, Q_true: np.ndarray, V_true: np.ndarray, terminal: np.ndarray,
                     table: dict | None = None) -> dict[str, list[float]]:
    """The measures of each snapshot Q[k] (Q: [K, S, A]), as lists over k.
    Relative errors are taken over the pairs with Q* > 0 of non-terminal
    states, in state-then-action order.  `table` (see return_table) gives
    return_gap; without it, it is NaN."""
    K, S, A = Q.shape
    N = ~terminal
    V_hat = Q.max(axis=2)
    learned = N & (V_hat > 0)  # [K, S]: V(s) > 0
    flat = Q.reshape(K, S * A)
    pairs = np.flatnonzero((N[:, None] & (Q_true > 0)).ravel())  # (s, a) with Q* > 0, s in N
    qt = Q_true.ravel()[pairs]
    signed = (flat[:, pairs] - qt) / qt  # [K, pairs]
    errors = np.abs(signed)
    in_learned = learned[:, pairs // A]
    a_hat = Q.argmax(axis=2)  # ties to the lowest index
    q_chosen = np.take_along_axis(Q_true[None], a_hat[:, :, None], axis=2)[:, :, 0]  # Q*(s, a_hat)
    n_learned, n_states = learned.sum(axis=1), int(N.sum())
    # two other readings of "the averaged value error" (docs/method.md, "Readings: the paper's open choices"), over learned states:
    # of V (where V* > 0), and of Q at the greedy action (where Q*(s, a_hat) > 0)
    v_rel = np.abs(V_hat - V_true) / np.where(V_true > 0, V_true, np.nan)
    q_hat = np.take_along_axis(Q, a_hat[:, :, None], axis=2)[:, :, 0]  # Q(s, a_hat)
    greedy_rel = np.abs(q_hat - q_chosen) / np.where(q_chosen > 0, q_chosen, np.nan)
    # the failing pairs (Q* < 0: in the robot task, the actions that lose sight of the goal)
    failing = flat[:, np.flatnonzero((N[:, None] & (Q_true < 0)).ravel())]
    return {
        "pct_learned": [n / n_states for n in n_learned.tolist()],
        "value_error": _means(e[m] for e, m in zip(errors, in_learned)),
        "value_error_all": _means(errors),
        "acc_optimal": _shares(learned & (q_chosen >= V_true - OPTIMAL_TOL), n_learned),
        # figs. 7, 10: "exceeded 90%", strictly (acc_semi_at_least: the rule read as >= 90%)
        "acc_semi": _shares(learned & (q_chosen > SEMI_OPTIMAL * V_true + OPTIMAL_TOL), n_learned),
        "value_error_v": _means(v[m] for v, m in zip(v_rel, learned & (V_true > 0))),
        "value_error_greedy": _means(g[m] for g, m in zip(greedy_rel, learned & (q_chosen > 0))),
        "return_gap": [return_gap(a, table) if table else float("nan") for a in a_hat],
        "acc_semi_at_least": _shares(learned & (q_chosen >= SEMI_OPTIMAL * V_true - OPTIMAL_TOL), n_learned),
        "value_error_signed": _means(e[m] for e, m in zip(signed, in_learned)),
        "above_optimum": _shares(flat[:, pairs] > qt + OPTIMAL_TOL * np.maximum(1.0, qt), [pairs.size] * K),
        "failed_positive": _shares(failing > 0, [failing.shape[1]] * K),
        "failed_negative": _shares(failing < 0, [failing.shape[1]] * K),
        "map_error": map_error(Q[:, N], Q_true[N]),
    }


def map_error(Q: np.ndarray, Q_true: np.ndarray) -> list[float]:
    """Fig. 6's gray maps compared, per snapshot (Q: [K, states, A] and
    Q_true: [states, A], the non-terminal states): each value as gray
    g(q) = 255 clip(q / M, 0, 1), M the largest Q*, and the mean over the
    pairs of |g(Q) - g(Q*)| / 255; 0 for identical maps, 1 for opposite
    ones.  Unlike the figure, M is the ground truth's alone (the figure
    takes the largest value of all maps it draws) and gray is not rounded
    to whole levels.  NaN when no Q* is positive (no scale)."""
    M = float(Q_true.max()) if Q_true.size else 0.0
    if M <= 0:
        return [float("nan")] * len(Q)
    gray = np.clip(Q / M, 0.0, 1.0)  # g / 255
    gap = np.abs(gray - np.clip(Q_true / M, 0.0, 1.0)).reshape(len(Q), -1)  # state-then-action order
    return _means(gap)


# --- the greedy policy's return ------------------------------------

def return_table(truth: dict[str, np.ndarray], starts: np.ndarray, slip: float, gamma: float,
                 horizon: int) -> dict:
    """What return_gap needs, from a ground truth's arrays (layout.TRUTH_KEYS)
    and the task's start states (the run's own: variants that differ only in
    where episodes start share one ground truth)."""
    outcomes = None
    if truth["outcome_prob"].size:
        outcomes = (truth["outcome_next"], truth["outcome_reward"], truth["outcome_prob"])
    return {"next": read_only(truth["next"]), "reward": read_only(truth["reward"]), "outcomes": outcomes,
            "slip": slip, "starts": read_only(starts), "gamma": gamma, "horizon": int(horizon),
            "optimum": float(np.mean(truth["V"][starts]))}


def return_gap(policy: np.ndarray, table: dict) -> float:
    """(J* - J(policy)) / |J*|: J is the expected discounted return of an
    episode from a start drawn uniformly from the task's starts, cut after
    `horizon` steps as the learners' episodes are, and J* the mean V* of the
    starts.  0 is optimal; NaN when J* is 0."""
    J = greedy_return(policy, table)
    optimum = table["optimum"]
    return (optimum - J) / abs(optimum) if optimum != 0 else float("nan")


def greedy_return(policy: np.ndarray, table: dict) -> float:
    """J(policy), computed on the task's table: exactly for a deterministic
    table (pqrep.measure.returns: returns over 2^k steps, doubled), by carrying the
    distribution over states step by step for a stochastic one."""
    if table["outcomes"] is None and table["slip"] == 0:
        from pqrep.measure.returns import deterministic_return
        return deterministic_return(policy, table["next"], table["reward"], table["starts"],
                                    table["gamma"], table["horizon"])
    return _stochastic_return(policy, table)


def _stochastic_return(policy, table):
    """The distribution over states carried step by step (measure.returns.carry,
    compiled), the expected reward of each step summed."""
    from pqrep.measure.returns import carry
    S, A = table["next"].shape
    rows = np.arange(S)
    if table["outcomes"] is not None:
        onext, oreward, oprob = (x[rows, policy] for x in table["outcomes"])  # [S, K]
    else:  # slip p: the chosen action with 1 - p, each other with p / (A - 1)
        p = table["slip"]
        oprob = np.where(np.arange(A)[None, :] == policy[:, None], 1 - p, p / (A - 1))
        onext, oreward = table["next"], table["reward"]
    expected = (oprob * oreward).sum(axis=1)
    d = np.bincount(table["starts"], minlength=S) / len(table["starts"])
    J, scale = 0.0, 1.0
    onext, oprob = (read_only(np.ascontiguousarray(onext, dtype=np.int64)),
                    read_only(np.ascontiguousarray(oprob, dtype=np.float64)))
    for _ in range(table["horizon"]):
        J += scale * float(d @ expected)
        d = carry(d, onext, oprob, S)
        scale *= table["gamma"]
    return J


def metrics(Qh: np.ndarray, Q_true: np.ndarray, V_true: np.ndarray, terminal: np.ndarray,
            table: dict | None = None) -> dict[str, float]:
    """pct_learned, value errors (figs. 5, 9), decision accuracies (figs. 7,
    10), the greedy policy's return gap, the pairs above their optimum, the
    failing pairs' signs and the value map's error (fig. 6) of one Q table."""
    return {name: values[0]
            for name, values in snapshot_metrics(Qh[None], Q_true, V_true, terminal, table).items()}


COUNTERS = (*RUN_COUNTERS, "cpu_seconds", "memory_bytes")  # a run's, per checkpoint
RUN_COLUMNS = ("episode", *COUNTERS, *METRICS)


def run_rows(run: dict[str, np.ndarray], Q_true: np.ndarray, V_true: np.ndarray, terminal: np.ndarray,
             table: dict | None = None) -> list[list]:
    """One row per checkpoint of a run's snapshots: its counters and metrics."""
    m = snapshot_metrics(run["Q"], Q_true, V_true, terminal, table)
    return [[int(episode), *(run[c][k].item() for c in COUNTERS), *(m[c][k] for c in METRICS)]
            for k, episode in enumerate(run["episodes"])]
