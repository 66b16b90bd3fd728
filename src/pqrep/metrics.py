"""The paper's measures of a learned Q table (SPEC section 4)."""
import numpy as np

METRICS = ("pct_learned", "value_error", "value_error_all", "acc_optimal", "acc_semi",
           "value_error_v", "value_error_greedy")
OPTIMAL_TOL = 1e-9
SEMI_OPTIMAL = 0.9  # semi-optimal: Q* of the chosen action >= 90% of V*


def _means(samples):
    """The mean of each sample (NaN for an empty one)."""
    return [float(np.mean(x)) if x.size else float("nan") for x in samples]


def _shares(masks, counts):
    return [float(m.sum() / n) if n else float("nan") for m, n in zip(masks, counts)]


def snapshot_metrics(Q, Q_true, V_true, terminal):
    """The measures of each snapshot Q[k] (Q: [K, S, A]), as lists over k.
    Relative errors are taken over the pairs with Q* > 0 of non-terminal
    states, in state-then-action order."""
    K, S, A = Q.shape
    N = ~terminal
    V_hat = Q.max(axis=2)
    learned = N & (V_hat > 0)  # [K, S]: V(s) > 0
    pairs = np.flatnonzero((N[:, None] & (Q_true > 0)).ravel())  # (s, a) with Q* > 0, s in N
    qt = Q_true.ravel()[pairs]
    errors = np.abs(Q.reshape(K, S * A)[:, pairs] - qt) / qt  # [K, pairs]
    a_hat = Q.argmax(axis=2)  # ties to the lowest index
    q_chosen = np.take_along_axis(Q_true[None], a_hat[:, :, None], axis=2)[:, :, 0]  # Q*(s, a_hat)
    n_learned, n_states = learned.sum(axis=1), int(N.sum())
    # SPEC 8's other readings of "the averaged value error", over learned states:
    # of V (where V* > 0), and of Q at the greedy action (where Q*(s, a_hat) > 0)
    v_rel = np.abs(V_hat - V_true) / np.where(V_true > 0, V_true, np.nan)
    q_hat = np.take_along_axis(Q, a_hat[:, :, None], axis=2)[:, :, 0]  # Q(s, a_hat)
    greedy_rel = np.abs(q_hat - q_chosen) / np.where(q_chosen > 0, q_chosen, np.nan)
    return {
        "pct_learned": [n / n_states for n in n_learned.tolist()],
        "value_error": _means(e[m] for e, m in zip(errors, learned[:, pairs // A])),
        "value_error_all": _means(errors),
        "acc_optimal": _shares(learned & (q_chosen >= V_true - OPTIMAL_TOL), n_learned),
        "acc_semi": _shares(learned & (q_chosen >= SEMI_OPTIMAL * V_true), n_learned),
        "value_error_v": _means(v[m] for v, m in zip(v_rel, learned & (V_true > 0))),
        "value_error_greedy": _means(g[m] for g, m in zip(greedy_rel, learned & (q_chosen > 0))),
    }


def metrics(Qh, Q_true, V_true, terminal):
    """pct_learned, value errors (figs. 5, 9) and decision accuracies (figs. 7, 10)
    of one Q table."""
    return {name: values[0] for name, values in snapshot_metrics(Qh[None], Q_true, V_true, terminal).items()}


COUNTERS = ("steps", "backups", "decreases", "cpu_seconds", "memory_bytes")
RUN_COLUMNS = ("episode", *COUNTERS, *METRICS)


def run_rows(run, Q_true, V_true, terminal):
    """One row per checkpoint of a run's snapshots: its counters and metrics."""
    m = snapshot_metrics(run["Q"], Q_true, V_true, terminal)
    return [[int(episode), *(run[c][k].item() for c in COUNTERS), *(m[c][k] for c in METRICS)]
            for k, episode in enumerate(run["episodes"])]
