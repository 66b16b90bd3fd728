"""Checks of every parameter where it enters the library: a ValueError that
names the parameter, never a numba crash or a silently wrong result."""
from pqrep.learners import ALGOS, DEFAULTS

TRACES = ("replacing", "accumulating")

REGIMES = ("self", "directed")


def _number(name, x):
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise ValueError(f"{name} must be a number, got {x!r}")
    return float(x)


def _flag(name, x):
    if not isinstance(x, bool):
        raise ValueError(f"{name} must be true or false, got {x!r}")
    return x


def learner_params(algo, given):
    """The full parameter dict of learner `algo`: defaults, then `given`, then
    what the algo fixes (pq_sp, pq_tp); unknown keys are refused."""
    if algo not in ALGOS:
        raise ValueError(f"unknown algorithm {algo!r}; known: {', '.join(ALGOS)}")
    family, fixed = ALGOS[algo]
    p = dict(DEFAULTS[family])
    unknown = sorted(set(given) - set(p))
    if unknown:
        raise ValueError(f"unknown parameter {unknown[0]!r} for algorithm {algo!r}")
    p.update(given)
    p.update(fixed)
    if not 0 < _number("gamma", p["gamma"]) < 1:
        raise ValueError(f"gamma must lie in (0, 1), got {p['gamma']!r}")
    if not 0 < _number("alpha", p["alpha"]) <= 1:
        raise ValueError(f"alpha must lie in (0, 1], got {p['alpha']!r}")
    if "threshold" in p and not _number("threshold", p["threshold"]) > 0:
        raise ValueError(f"threshold must be > 0, got {p['threshold']!r}")
    if "n" in p:
        n = _number("n", p["n"])
        if not (n == float("inf") or (n >= 1 and n == int(n))):
            raise ValueError(f"n must be a whole number >= 1 or .inf, got {p['n']!r}")
    if "beta" in p:
        if not _number("beta", p["beta"]) > 0:
            raise ValueError(f"beta must be > 0, got {p['beta']!r}")
        _flag("spatial", p["spatial"])
        _flag("temporal", p["temporal"])
    if "lambda" in p:
        if not 0 <= _number("lambda", p["lambda"]) <= 1:
            raise ValueError(f"lambda must lie in [0, 1], got {p['lambda']!r}")
        if p["trace"] not in TRACES:
            raise ValueError(f"trace must be one of {', '.join(TRACES)}, got {p['trace']!r}")
        _flag("naive", p["naive"])
    return p


EXPLORES = ("others", "any")  # docs/method.md, "Readings": explore among the other three actions, or all four


def regime_params(regime, epsilon, explore="others"):
    """(regime code of learners.common, epsilon); explore "any" sets the
    code's EXPLORE_ANY flag (2)."""
    if regime not in REGIMES:
        raise ValueError(f"unknown regime {regime!r}; known: {', '.join(REGIMES)}")
    if not 0 <= _number("epsilon", epsilon) <= 1:
        raise ValueError(f"epsilon must lie in [0, 1], got {epsilon!r}")
    if explore not in EXPLORES:
        raise ValueError(f"explore must be one of {', '.join(EXPLORES)}, got {explore!r}")
    return REGIMES.index(regime) + 2 * (explore == "any"), float(epsilon)


def checkpoints(episodes):
    ck = list(episodes)
    if not ck or any(isinstance(e, bool) or not isinstance(e, int) or e < 1 for e in ck):
        raise ValueError(f"checkpoints must be positive integers, got {ck!r}")
    if any(b <= a for a, b in zip(ck, ck[1:])):
        raise ValueError(f"checkpoints must increase, got {ck!r}")
    return ck


def seed(k):
    if isinstance(k, bool) or not isinstance(k, int) or k < 0:
        raise ValueError(f"seed must be a non-negative integer, got {k!r}")
    return k


def snapshot_episodes(run):
    """The episodes a run keeps a snapshot at: the checkpoints and its last."""
    return sorted(set(run["checkpoints"]) | {run["episodes"]})
