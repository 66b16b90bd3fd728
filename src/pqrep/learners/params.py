"""Checks of every parameter where it enters the library: a ValueError that
names the parameter, never a numba crash or a silently wrong result."""
import math

from pqrep.learners import registry

REGIMES = ("self", "directed")
GAMMA = 0.9  # the config's default discount (docs/method.md, "Ground truth")


def _number(name, x):
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise ValueError(f"{name} must be a number, got {x!r}")
    return float(x)


def _problem(name, x, bounds):
    """What is wrong with parameter `name` = x under its declared bounds (the
    JSON-schema keywords of its learner's LEARNER), or None."""
    if "anyOf" in bounds:
        if all(_problem(name, x, b) for b in bounds["anyOf"]):
            return _problem(name, x, bounds["anyOf"][0]) + " (or " + " or ".join(
                f"{b['const']!r}" for b in bounds["anyOf"][1:] if "const" in b) + ")"
        return None
    if "const" in bounds:
        return None if x == bounds["const"] else f"{name} must be {bounds['const']!r}, got {x!r}"
    if "enum" in bounds:
        return None if x in bounds["enum"] else f"{name} must be one of {', '.join(map(str, bounds['enum']))}, got {x!r}"
    kind = bounds.get("type")
    if kind == "boolean":
        return None if isinstance(x, bool) else f"{name} must be true or false, got {x!r}"
    if isinstance(x, bool) or not isinstance(x, (int, float)) or math.isnan(x):
        return f"{name} must be a number, got {x!r}"
    if kind == "integer" and not float(x).is_integer():
        return f"{name} must be a whole number, got {x!r}"
    lo = bounds.get("exclusiveMinimum", bounds.get("minimum"))
    hi = bounds.get("exclusiveMaximum", bounds.get("maximum"))
    below = lo is not None and (x <= lo if "exclusiveMinimum" in bounds else x < lo)
    above = hi is not None and (x >= hi if "exclusiveMaximum" in bounds else x > hi)
    if not (below or above):
        return None
    left = "(" if "exclusiveMinimum" in bounds else "["
    right = ")" if "exclusiveMaximum" in bounds else "]"
    if hi is None:
        return f"{name} must be {'>' if left == '(' else '>='} {lo}, got {x!r}"
    return f"{name} must lie in {left}{lo}, {hi}{right}, got {x!r}"


def learner_params(algo: str, given: dict) -> dict:
    """The full parameter dict of learner `algo`: defaults, then `given`, then
    what the algo fixes (pq_sp, pq_tp, q); unknown keys are refused, and each
    value is checked against the bounds its learner declares."""
    known = registry.algos()
    if algo not in known:
        raise ValueError(f"unknown algorithm {algo!r}; known: {', '.join(known)}")
    family, fixed = known[algo]
    declared = registry.families()[family]["params"]
    p = {"gamma": GAMMA, **registry.defaults(family)}
    unknown = sorted(set(given) - set(p))
    if unknown:
        raise ValueError(f"unknown parameter {unknown[0]!r} for algorithm {algo!r}")
    p.update(given)
    p.update(fixed)
    if not 0 < _number("gamma", p["gamma"]) < 1:
        raise ValueError(f"gamma must lie in (0, 1), got {p['gamma']!r}")
    for name, bounds in declared.items():
        problem = _problem(name, p[name], bounds)
        if problem:
            raise ValueError(problem)
    return p


EXPLORES = ("others", "any")  # docs/method.md, "Readings": explore among the other three actions, or all four


def regime_params(regime: str, epsilon: float, explore: str = "others") -> tuple[int, float]:
    """(regime code of learners.common, epsilon); explore "any" sets the
    code's EXPLORE_ANY flag (2)."""
    if regime not in REGIMES:
        raise ValueError(f"unknown regime {regime!r}; known: {', '.join(REGIMES)}")
    if not 0 <= _number("epsilon", epsilon) <= 1:
        raise ValueError(f"epsilon must lie in [0, 1], got {epsilon!r}")
    if explore not in EXPLORES:
        raise ValueError(f"explore must be one of {', '.join(EXPLORES)}, got {explore!r}")
    return REGIMES.index(regime) + 2 * (explore == "any"), float(epsilon)


def checkpoints(episodes: list[int]) -> list[int]:
    ck = list(episodes)
    if not ck or any(isinstance(e, bool) or not isinstance(e, int) or e < 1 for e in ck):
        raise ValueError(f"checkpoints must be positive integers, got {ck!r}")
    if any(b <= a for a, b in zip(ck, ck[1:])):
        raise ValueError(f"checkpoints must increase, got {ck!r}")
    return ck


def seed(k: int) -> int:
    if isinstance(k, bool) or not isinstance(k, int) or k < 0:
        raise ValueError(f"seed must be a non-negative integer, got {k!r}")
    return k


def snapshot_episodes(run: dict) -> list[int]:
    """The episodes a run keeps a snapshot at: the checkpoints and its last."""
    return sorted(set(run["checkpoints"]) | {run["episodes"]})
