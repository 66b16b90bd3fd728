"""How a learner's cost grows with the number of states (scale),
from summary.csv: at the last checkpoint its CPU seconds and memory (the
bytes of its arrays in use, `memory_bytes`), the first checkpoint at which
the mean share of learned states reaches 90%, and the exponent k of
cost ~ states**k fitted over the family's resolutions."""
import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

LEARNED = 0.9  # "episodes to reach 90% learned states"
COLUMNS = ("regime", "algo", "variant", "states", "episode", "cpu_seconds", "cpu_low", "cpu_high",
           "memory_mb", "episodes_to_90", "cpu_exponent", "memory_exponent")


def _rows(summary, variant, regime, algo, metric):
    return summary[(summary.variant == variant) & (summary.regime == regime) & (summary.algo == algo)
                   & (summary.metric == metric)].sort_values("episode")


def episodes_to(summary: pd.DataFrame, variant: str, regime: str, algo: str,
                share: float = LEARNED) -> float:
    """The first checkpoint whose mean share of learned states is >= share (NaN: never)."""
    r = _rows(summary, variant, regime, algo, "pct_learned")
    hit = r[r["mean"] >= share]
    return float(hit.episode.iloc[0]) if len(hit) else math.nan


def exponent(states: Sequence[float], values: Sequence[float]) -> float:
    """k of values ~ states**k, least squares on the logs (NaN with fewer than two points)."""
    x, y = np.asarray(states, dtype=float), np.asarray(values, dtype=float)
    ok = np.isfinite(y) & (y > 0)
    if ok.sum() < 2:
        return math.nan
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0])


def table(summary: pd.DataFrame, points: list[tuple], regimes: list[str]) -> pd.DataFrame:
    """`points`: (variant, algo, states) of the family.  One row per (regime,
    algo, variant), with the algo's exponents over its variants repeated."""
    rows = []
    for regime in regimes:
        for algo in dict.fromkeys(a for _, a, _ in points):
            mine = []
            for variant, _, states in sorted((p for p in points if p[1] == algo), key=lambda p: p[2]):
                cpu = _rows(summary, variant, regime, algo, "cpu_seconds")
                mem = _rows(summary, variant, regime, algo, "memory_bytes")
                if cpu.empty or mem.empty:
                    raise ValueError(f"summary has no rows for {variant}/{regime}/{algo}")
                last, m = cpu.iloc[-1], mem.iloc[-1]
                mine.append({"regime": regime, "algo": algo, "variant": variant, "states": states,
                             "episode": int(last.episode), "cpu_seconds": last["mean"],
                             "cpu_low": last.ci_low, "cpu_high": last.ci_high,
                             "memory_mb": m["mean"] / 2**20,
                             "episodes_to_90": episodes_to(summary, variant, regime, algo)})
            k_cpu = exponent([r["states"] for r in mine], [r["cpu_seconds"] for r in mine])
            k_mem = exponent([r["states"] for r in mine], [r["memory_mb"] for r in mine])
            rows += [{**r, "cpu_exponent": k_cpu, "memory_exponent": k_mem} for r in mine]
    return pd.DataFrame(rows, columns=list(COLUMNS))
