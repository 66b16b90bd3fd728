"""The paper's measures of a learned Q table (SPEC section 4)."""
import numpy as np

METRICS = ("pct_learned", "value_error", "value_error_all", "acc_optimal", "acc_semi")
OPTIMAL_TOL = 1e-9
SEMI_OPTIMAL = 0.9  # semi-optimal: Q* of the chosen action >= 90% of V*


def _mean_relative_error(Qh, Q_true, states):
    q, qt = Qh[states], Q_true[states]
    pos = qt > 0
    if not pos.any():
        return float("nan")
    return float(np.mean(np.abs(q[pos] - qt[pos]) / qt[pos]))


def _share(mask):
    return float(mask.mean()) if mask.size else float("nan")


def metrics(Qh, Q_true, V_true, terminal):
    """pct_learned, value errors (figs. 5, 9) and decision accuracies (figs. 7, 10)."""
    N = np.flatnonzero(~terminal)
    learned = N[Qh[N].max(axis=1) > 0]  # V(s) > 0
    a_hat = np.argmax(Qh[learned], axis=1)  # ties to the lowest index
    q_chosen = Q_true[learned, a_hat]
    v = V_true[learned]
    return {
        "pct_learned": learned.size / N.size,
        "value_error": _mean_relative_error(Qh, Q_true, learned),
        "value_error_all": _mean_relative_error(Qh, Q_true, N),
        "acc_optimal": _share(q_chosen >= v - OPTIMAL_TOL),
        "acc_semi": _share(q_chosen >= SEMI_OPTIMAL * v),
    }


COUNTERS = ("steps", "backups", "decreases", "cpu_seconds", "memory_bytes")
RUN_COLUMNS = ("episode", *COUNTERS, *METRICS)


def run_rows(run, Q_true, V_true, terminal):
    """One row per checkpoint of a run's snapshots: its counters and metrics."""
    rows = []
    for k, episode in enumerate(run["episodes"]):
        m = metrics(run["Q"][k], Q_true, V_true, terminal)
        rows.append([int(episode), *(run[c][k].item() for c in COUNTERS), *(m[c] for c in METRICS)])
    return rows
