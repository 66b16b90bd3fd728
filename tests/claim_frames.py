"""Small summary.csv frames built by hand for the claims' tests: the paper
variant's rows (or another variant's), each a mean and its 95% interval,
marked few_learned as aggregate.summary marks them."""
import math

import numpy as np
import pandas as pd

from pqrep.measure import aggregate


def summary(values: dict, n: int = 5) -> pd.DataFrame:
    """values[(regime, algo, metric)] = {episode: mean or (mean, ci_low, ci_high)};
    values[(variant, regime, algo, metric)] for a variant other than the paper's."""
    rows = []
    for key, by_episode in values.items():
        variant, regime, algo, metric = key if len(key) == 4 else ("paper", *key)
        for episode, value in by_episode.items():
            mean, low, high = value if isinstance(value, tuple) else (value, value - 0.01, value + 0.01)
            rows.append({"variant": variant, "regime": regime, "algo": algo, "episode": episode,
                         "metric": metric, "n": n, "mean": mean, "std": 0.0, "ci_low": low, "ci_high": high})
    frame = pd.DataFrame(rows, columns=list(aggregate.SUMMARY_COLUMNS))
    frame["few_learned"] = aggregate.few_learned(frame)
    return frame


def below(x: float) -> float:
    """The float just below x."""
    return float(np.nextafter(x, -math.inf))


def above(x: float) -> float:
    """The float just above x."""
    return float(np.nextafter(x, math.inf))
