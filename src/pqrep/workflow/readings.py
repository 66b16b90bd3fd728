"""The reading search of docs/method.md, "Readings": the paper's open choices declared as
decisions with named options, crossed into readings, each judged on claims 1
to 6 by the claims table's own functions.

A config declares it (boba's and multiverse's shape: decisions are data):

    readings:
      decisions:            # decision -> option -> the config paths it sets
        gamma: {"0.9": {gamma: 0.9}, "0.99": {gamma: 0.99}}
        beta:  {"0.2": {learners.pq.beta: 0.2}, "0.02": {learners.pq.beta: 0.02}}
      measures:             # decisions that change no run, only what is measured
        error: {q: value_error, v: value_error_v, greedy: value_error_greedy}
      exclude:              # readings that take all the options of one entry are dropped
        - {gamma: "0.99", beta: "0.02"}
      stated:               # the options the paper's text states; a decision not named is open
        error: [q, greedy]

The first option of each decision is the `spec` reading's.  A reading's runs
are those of the variant its options make; readings that differ only in what
a learner ignores share that learner's runs (the run settings are told apart
by everything a run depends on, config.run_spec), and the setting of the
paper variant itself is the paper's runs.  Pure Python: the Snakefile reads it
to plan.
"""
import copy
import hashlib
import itertools
import json
from collections.abc import Callable

from pqrep.errors import Error
from pqrep.layout import PAPER
from pqrep.judge.paper import PAPER_ALGOS

READING_ALGOS = PAPER_ALGOS  # the two learners the paper's claims compare
FAMILY = "readings_{algo}"  # the ablation family that holds a learner's run settings


class ReadingsError(Error, ValueError):
    pass


def options(spec: dict) -> dict[str, list]:
    """decision -> its option names, run decisions first, then measures."""
    return {**{d: list(o) for d, o in spec["decisions"].items()},
            **{d: list(o) for d, o in spec.get("measures", {}).items()}}


def check(spec: dict, set_path: Callable) -> None:
    """Refuse a declaration that cannot be read: one line naming it.
    `set_path(dotted, value, where)` applies an override, raising on an unknown path."""
    where = "readings"
    opts = options(spec)
    if not spec["decisions"]:
        raise ReadingsError(f"{where}.decisions: no decision declared")
    for name, kind in (("decisions", spec["decisions"]), ("measures", spec.get("measures", {}))):
        for decision, choices in kind.items():
            if not choices:
                raise ReadingsError(f"{where}.{name}.{decision}: no option")
            for option, target in choices.items():
                if name == "decisions":
                    if not target:
                        raise ReadingsError(f"{where}.decisions.{decision}.{option}: sets no config path")
                    for dotted, value in target.items():
                        set_path(str(dotted), value, f"{where}.decisions.{decision}.{option}")
                elif not isinstance(target, str):
                    raise ReadingsError(f"{where}.measures.{decision}.{option}: must name a metric")
    for decision, stated in spec.get("stated", {}).items():
        if decision not in opts:
            raise ReadingsError(f"{where}.stated.{decision}: unknown decision (declared: {', '.join(opts)})")
        for option in stated:
            if str(option) not in opts[decision]:
                raise ReadingsError(f"{where}.stated.{decision}: no option {option!r} "
                                    f"(its options: {', '.join(opts[decision])})")
    for k, rule in enumerate(spec.get("exclude", [])):
        for decision, option in rule.items():
            if decision not in opts:
                raise ReadingsError(f"{where}.exclude[{k}]: unknown decision {decision!r} "
                                    f"(declared: {', '.join(opts)})")
            if str(option) not in opts[decision]:
                raise ReadingsError(f"{where}.exclude[{k}]: {decision} has no option {option!r} "
                                    f"(its options: {', '.join(opts[decision])})")
    if not expand(spec):
        raise ReadingsError(f"{where}: every reading is excluded")


def expand(spec: dict) -> list[dict]:
    """The readings: one dict decision -> option each, in declaration order
    (the first is `spec`), less those an exclusion names."""
    opts = options(spec)
    rules = [{d: str(o) for d, o in rule.items()} for rule in spec.get("exclude", [])]
    out = []
    for combo in itertools.product(*opts.values()):
        reading = dict(zip(opts, combo))
        if not any(all(reading[d] == o for d, o in rule.items()) for rule in rules):
            out.append(reading)
    return out


def overrides(spec: dict, reading: dict) -> dict:
    """The config paths a reading sets (its run decisions' options)."""
    out = {}
    for decision, choices in spec["decisions"].items():
        out.update(choices[reading[decision]])
    return out


def setting_name(algo: str, run_spec: dict) -> str:
    """A short stable name for a learner's run setting (a safe path component)."""
    digest = hashlib.sha256(json.dumps(run_spec, sort_keys=True).encode()).hexdigest()[:10]
    return f"r_{algo}_{digest}"


def run_settings(spec: dict, make_variant: Callable, run_spec_of: Callable,
                 paper_spec: Callable) -> tuple[dict, list]:
    """(families, assignment): the ablation families holding every distinct run
    setting (name -> overrides, one family per learner), and for each reading
    (by index) and learner the variant whose runs it reads.
    `make_variant(overrides)` gives a variant; `run_spec_of(variant, algo)`
    what one of its runs depends on (its name left out); `paper_spec(algo)`
    the paper variant's, whose runs a reading with the same setting shares."""
    families = {algo: {} for algo in READING_ALGOS}
    assignment = []
    seen = {}
    for reading in expand(spec):
        sets = overrides(spec, reading)
        variant = make_variant(sets)
        chosen = {}
        for algo in READING_ALGOS:
            key = json.dumps(run_spec_of(variant, algo), sort_keys=True)
            if key == json.dumps(paper_spec(algo), sort_keys=True):
                chosen[algo] = PAPER
                continue
            if key not in seen:
                seen[key] = setting_name(algo, json.loads(key))
                families[algo][seen[key]] = copy.deepcopy(sets)
            chosen[algo] = seen[key]
        assignment.append(chosen)
    return families, assignment
