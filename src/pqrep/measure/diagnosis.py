"""Why a learner learns what it learns (docs/method.md, "Diagnosis"): from
summary.csv, the episodes between checkpoints, their mean length and how
they ended, the states visited and Q(λ)'s trace cuts; from the snapshots,
the value errors of two learners over the states both have learned, so that
they are compared on the same states."""
import numpy as np
import pandas as pd

COLUMNS = ("regime", "algo", "episode", "episodes", "episode_length", "success_share", "failure_share",
           "cut_share", "trace_cuts_per_episode", "visited_share", "learned_share")
BOTH_COLUMNS = ("regime", "episode", "seeds", "both_learned_share", "pq_error_both", "qlambda_error_both",
                "pq_error", "qlambda_error", "pq_signed", "qlambda_signed")
OUTSIDE_COLUMNS = ("variant", "episode", "learned_share", "learned_low", "learned_high", "episode_length",
                   "success_share", "failure_share", "visited_share")


def _means(summary: pd.DataFrame, variant: str, regime: str, algo: str) -> pd.DataFrame:
    """episode x metric: the mean over seeds of one learner's rows."""
    rows = summary[(summary.variant == variant) & (summary.regime == regime) & (summary.algo == algo)]
    return rows.pivot_table(index="episode", columns="metric", values="mean", aggfunc="first").sort_index()


def _column(means: pd.DataFrame, name: str) -> np.ndarray:
    return means[name].to_numpy(dtype=float) if name in means else np.full(len(means), np.nan)


def episodes_table(summary: pd.DataFrame, variant: str, regimes: list[str], algos: list[str],
                   states: int) -> pd.DataFrame:
    """One row per (regime, algo, checkpoint): over the episodes since the
    previous checkpoint, their mean length in steps and the shares that
    ended in success, failure or the length cap, Q(λ)'s trace cuts per
    episode; at the checkpoint, the shares of the states visited and learned
    (means over seeds; a cumulative counter's mean differences)."""
    out = []
    for regime in regimes:
        for algo in algos:
            m = _means(summary, variant, regime, algo)
            if m.empty:
                continue
            episode = m.index.to_numpy(dtype=float)
            n = np.diff(np.r_[0.0, episode])

            def per_episode(name, m=m, n=n):
                return np.diff(np.r_[0.0, _column(m, name)]) / n

            frame = pd.DataFrame({"regime": regime, "algo": algo, "episode": m.index.astype(int), "episodes": n.astype(int),
                                  "episode_length": per_episode("steps"), "success_share": per_episode("successes"),
                                  "failure_share": per_episode("failures"), "cut_share": per_episode("cuts"),
                                  "trace_cuts_per_episode": per_episode("trace_cuts"),
                                  "visited_share": _column(m, "visited") / states,
                                  "learned_share": _column(m, "pct_learned")})
            out.append(frame)
    return pd.concat(out, ignore_index=True)[list(COLUMNS)] if out else pd.DataFrame(columns=list(COLUMNS))


def relative_errors(Q: np.ndarray, Q_true: np.ndarray, states: np.ndarray) -> tuple[float, float]:
    """(mean |Q - Q*| / Q*, mean (Q - Q*) / Q*) over the pairs of `states`
    (a mask over the states) whose Q* > 0; NaN for none."""
    pairs = states[:, None] & (Q_true > 0)
    if not pairs.any():
        return float("nan"), float("nan")
    rel = (Q[pairs] - Q_true[pairs]) / Q_true[pairs]
    return float(np.abs(rel).mean()), float(rel.mean())


def both_learned(pq: list[dict], qlambda: list[dict], Q_true: np.ndarray, terminal: np.ndarray) -> list[dict]:
    """Per checkpoint, over seed pairs (PQ's and Q(λ)'s runs of one seed):
    the share of the non-terminal states both learners have learned (V > 0),
    and each learner's value error over the pairs (Q* > 0) of those states;
    means over the seeds where both learned some state."""
    live = ~terminal
    rows = []
    for k, episode in enumerate(pq[0]["episodes"]):
        shares, errors = [], []
        for a, b in zip(pq, qlambda, strict=True):
            both = live & (a["Q"][k].max(axis=1) > 0) & (b["Q"][k].max(axis=1) > 0)
            shares.append(both.sum() / live.sum())
            if both.any():
                errors.append((relative_errors(a["Q"][k], Q_true, both)[0], relative_errors(b["Q"][k], Q_true, both)[0]))
        pq_e, ql_e = (float(np.mean([e[i] for e in errors])) if errors else float("nan") for i in (0, 1))
        rows.append({"episode": int(episode), "seeds": len(errors), "both_learned_share": float(np.mean(shares)),
                     "pq_error_both": pq_e, "qlambda_error_both": ql_e})
    return rows


def outside_table(summary: pd.DataFrame, variants: list[str], reference: str, regime: str, algo: str,
                  episode: int, states: int) -> pd.DataFrame:
    """The variants outside the paper's text beside the paper's own runs
    (`reference`) of one learner at the first checkpoint >= `episode`: its
    learned share with its interval, and over the episodes up to then their
    mean length, the shares ending in success and failure, the states visited."""
    rows = []
    for v in [reference, *variants]:
        r = summary[(summary.variant == v) & (summary.regime == regime) & (summary.algo == algo)]
        later = sorted(e for e in r.episode.unique() if e >= episode)
        if not later:
            continue
        e = later[0]
        at = r[r.episode == e].set_index("metric")

        def mean(name, at=at):
            return float(at.loc[name, "mean"]) if name in at.index else float("nan")

        learned = at.loc["pct_learned"] if "pct_learned" in at.index else None
        rows.append({"variant": v, "episode": int(e),
                     "learned_share": mean("pct_learned"),
                     "learned_low": float(learned.ci_low) if learned is not None else float("nan"),
                     "learned_high": float(learned.ci_high) if learned is not None else float("nan"),
                     "episode_length": mean("steps") / e, "success_share": mean("successes") / e,
                     "failure_share": mean("failures") / e, "visited_share": mean("visited") / states})
    return pd.DataFrame(rows, columns=list(OUTSIDE_COLUMNS))
