"""Where the parameters enter the library: each learner's parameters merged
once (its declared defaults, what is given, what its algo fixes) and checked
by the config's own schema (the bounds its LEARNER declares, gamma's in the
schema file), so a bad value is one line naming it, never a numba crash or a
silently wrong result.  The library called outside a config (the tests, the
benchmarks) gets the config's defaults: the schema is their one home."""
import functools
from pathlib import Path

import yaml
from jsonschema import Draft202012Validator

from pqrep.errors import Error
from pqrep.learners import registry

# the config's schema (pqrep.workflow.schema), read as data: the home of gamma and the regimes' bounds
SCHEMA_PATH = Path(__file__).resolve().parents[1] / "workflow" / "schemas" / "config.schema.yaml"
REGIMES = ("self", "directed")  # their codes in learners.common are their indices


class ParamError(Error, ValueError):
    """A parameter out of its bounds; the message names it."""


@functools.cache
def config_schema() -> dict:
    """The config schema's properties, as its file holds them."""
    return yaml.safe_load(SCHEMA_PATH.read_text())["properties"]


def _problem(schema: dict, values: dict, what: str) -> str | None:
    """The first thing wrong with `values` under `schema` (JSON schema), one line naming the field."""
    errors = sorted(Draft202012Validator(schema).iter_errors(values), key=lambda e: list(map(str, e.path)))
    if not errors:
        return None
    e = errors[0]
    if e.validator == "additionalProperties":
        unknown = sorted(set(e.instance) - set(schema["properties"]))[0]
        return f"unknown parameter {unknown!r} for {what}"
    return f"{'.'.join(map(str, e.path))}: {e.message}"


def learner_params(algo: str, given: dict) -> dict:
    """The full parameter dict of learner `algo`, merged here alone: gamma and
    its family's declared defaults, then `given`, then what the algo fixes
    (pq_sp, pq_tp, q); checked against the bounds its learner declares."""
    known = registry.algos()
    if algo not in known:
        raise ParamError(f"unknown algorithm {algo!r}; known: {', '.join(known)}")
    family, fixed = known[algo]
    bounds = {"gamma": config_schema()["gamma"], **registry.families()[family]["params"]}
    p = {name: b["default"] for name, b in bounds.items()}
    problem = _problem({"type": "object", "additionalProperties": False, "properties": bounds},
                       given, f"algorithm {algo!r}")
    if problem:
        raise ParamError(problem)
    return {**p, **given, **fixed}


def regime_params(regime: str, epsilon: float, explore: str = "others", teacher: str = "optimal",
                  teacher_error: float = 0.0) -> tuple[int, float]:
    """(regime code of learners.common, epsilon), checked against the
    schema's block of the regime (the teacher's options only where the block
    has them: the directed regime's; the self regime ignores them); explore
    "any" sets the code's EXPLORE_ANY flag (2)."""
    if regime not in REGIMES:
        raise ParamError(f"unknown regime {regime!r}; known: {', '.join(REGIMES)}")
    block = config_schema()["regimes"]["properties"][regime]
    given = {"epsilon": epsilon, "explore": explore, "teacher": teacher, "teacher_error": teacher_error}
    problem = _problem(block, {k: v for k, v in given.items() if k in block["properties"]}, f"regime {regime!r}")
    if problem:
        raise ParamError(problem)
    return REGIMES.index(regime) + 2 * (explore == "any"), float(epsilon)


def _checked(name: str, value: object, schema: dict) -> object:
    problem = _problem({"type": "object", "properties": {name: schema}}, {name: value}, name)
    if problem:
        raise ParamError(problem)
    return value


def checkpoints(episodes: list[int]) -> list[int]:
    """The checkpoints, as the schema bounds run.checkpoints, and increasing
    (which no schema says; the config is checked here too)."""
    ck = _checked("checkpoints", list(episodes), config_schema()["run"]["properties"]["checkpoints"])
    if any(b <= a for a, b in zip(ck, ck[1:])):
        raise ParamError(f"checkpoints: must increase, got {ck!r}")
    return ck


def seed(k: int) -> int:
    return _checked("seed", k, config_schema()["run"]["properties"]["seeds"]["items"])


def snapshot_episodes(run: dict) -> list[int]:
    """The episodes a run keeps a snapshot at: the checkpoints and its last."""
    return sorted(set(run["checkpoints"]) | {run["episodes"]})
