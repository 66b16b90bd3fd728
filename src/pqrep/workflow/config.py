"""The replication's configuration: read safely, validated against the schema
(defaults filled in), then checked for what a schema cannot say, and expanded
into variants: `paper` (the config itself) and one per declared ablation.

Every problem is a ConfigError whose one-line message names the field.
"""
import copy
import functools
import json
import re
from pathlib import Path

from pqrep.layout import PAPER  # noqa: F401  (the name the plan and the judges use)
from pqrep.learners import params
from pqrep.learners.registry import family
from pqrep.tasks import standard
from pqrep.tasks.task import check_failure, make_grid
from pqrep.workflow import schema
from pqrep.workflow.config_files import (DEFAULT_FILE, STUDY_KEYS, ConfigError, merge, overrides, read,  # noqa: F401
                                         unite_studies, workflow_files)

SAFE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")  # a safe path component
VARIANT_KEYS = ("task", "ground_truth", "gamma", "learners", "regimes", "run")  # what ablations may override


def is_robot(task: dict) -> bool:
    """Whether a config's `task` block is the robot's (the task when it names none)."""
    return task.get("name", "robot") == "robot"


def _validate_schema(cfg, prefix=""):
    try:
        schema.validate(cfg)
    except schema.SchemaError as e:
        raise ConfigError(prefix + str(e)) from None


def _add_learner_files(cfg):
    try:
        schema.add_learner_files(cfg)
    except schema.SchemaError as e:
        raise ConfigError(str(e)) from None


def load(paths: Path | str | list, overrides_: dict | None = None) -> dict:
    """The config of one or several YAML files, merged in order (see merge;
    their studies united, see unite_studies), then `overrides_` (from
    `--config`) on top; validated, defaults filled in."""
    paths = [paths] if isinstance(paths, (str, Path)) else list(paths)
    files = [(path, read(path)) for path in paths]
    raw = {}
    for _, r in files:
        raw = merge(raw, {k: v for k, v in r.items() if k not in (*STUDY_KEYS, "study")})
    raw["ablations"], readings, raw["claims"] = unite_studies(files)
    if readings is not None:
        raw["readings"] = readings
    overrides_ = overrides_ or {}
    # --config ablations=... or readings=... says which studies run: taken whole
    raw = merge(raw, {k: v for k, v in overrides_.items() if k not in STUDY_KEYS})
    raw.update({k: copy.deepcopy(v) for k, v in overrides_.items() if k in STUDY_KEYS})
    try:
        return validate(raw)
    except ConfigError as e:
        field = str(e).split(":")[0].split(".")[0]
        if field in overrides_:
            raise ConfigError(f"{e} (set by --config)") from None
        raise


def validate(raw: dict) -> dict:
    """The config with defaults filled in; raises ConfigError naming the field."""
    if not isinstance(raw, dict):
        raise ConfigError("config: must be a mapping of keys to values")
    cfg = copy.deepcopy(raw)
    _option_names_as_text(cfg)
    _claim_ids(cfg)
    _add_learner_files(cfg)
    _validate_schema(cfg)
    _check_variant(cfg)
    _check_maps(cfg)
    if "readings" in cfg:
        _add_reading_families(cfg)
    _check_claims(cfg, variants(cfg))  # variants() checks every ablation
    _check_references(cfg)
    return cfg


def _check_references(cfg):
    """A family's `reference` names learners the paper variant runs: the paper's
    own runs are what it draws beside the family."""
    paper = cfg["run"]["algos"]
    for name, fam in cfg["ablations"].items():
        missing = [a for a in fam.get("reference") or [] if a not in paper]
        if missing:
            raise ConfigError(f"ablations.{name}.reference: {missing[0]!r} is not run by the paper variant "
                              f"(run.algos: {', '.join(paper)}); add it to run.algos or leave it out")


def _check_claims(cfg, variants_):
    """Each claim that a study declares names variants of this config: a
    renamed variant stops here, with one line naming the claim."""
    from pqrep.judge import claims
    tasks = [n for n, v in variants_.items() if not is_robot(v["task"])]
    for cid, names in cfg["claims"].items():
        where = f"claims.{cid}"
        if cid in claims.TASK_IDS:
            if not tasks:
                raise ConfigError(f"{where}: judges the standard tasks, and the config runs none")
            continue
        if cid not in claims.TOLD:
            told = ", ".join(map(str, sorted(claims.TOLD))) + ", " + " and ".join(map(str, sorted(claims.TASK_IDS)))
            raise ConfigError(f"{where}: no claim {cid} that compares variants (they are {told})")
        key = claims.TOLD[cid]
        given = names.get(key)
        if given is None:
            raise ConfigError(f"{where}.{key}: missing (the {key} the claim compares)")
        for name in [given] if key == "variant" else given:
            if name not in variants_ or name == PAPER:
                raise ConfigError(f"{where}.{key}: {name!r} is no variant of this config "
                                  f"(renamed? the claim compares the variants its study declares)")


def _claim_ids(cfg):
    """Claims are named by number (`9:` in YAML, "9" from --config)."""
    claims = cfg.get("claims")
    if isinstance(claims, dict):
        try:
            cfg["claims"] = {int(k): v for k, v in claims.items()}
        except ValueError:
            raise ConfigError(f"claims: a claim is named by its number, got {sorted(map(str, claims))}") from None


def _option_names_as_text(cfg):
    """Options of a reading search are named by text (YAML reads `0.9:` as a number)."""
    spec = cfg.get("readings")
    if isinstance(spec, dict):
        for kind in ("decisions", "measures"):
            if isinstance(spec.get(kind), dict):
                spec[kind] = {d: {str(o): t for o, t in opts.items()} if isinstance(opts, dict) else opts
                              for d, opts in spec[kind].items()}


def _run_setting(v, algo):
    """What every run of `algo` in variant v depends on, whatever its name."""
    fam = family(algo)
    return {"algo": algo, "task": v["task"], "gamma": v["gamma"], "learners": {fam: v["learners"][fam]},
            "regimes": {r: v["regimes"][r] for r in v["run"]["regimes"]},
            **{k: v["run"][k] for k in ("seeds", "episodes", "checkpoints")}}


def reading_plan(cfg: dict) -> tuple[list[dict], list, dict]:
    """(readings, assignment, families): the readings of cfg's search
    (decision -> option each), for each the variant whose runs each learner
    reads, and the run settings as ablation families.  Made once per search
    (validating the config and planning the workflow both ask)."""
    # in declaration order: the first option of each decision is the spec reading
    key = json.dumps([cfg["readings"], cfg["maps"], *(cfg[k] for k in VARIANT_KEYS)])
    return copy.deepcopy(_reading_plan(key))


@functools.lru_cache(maxsize=4)
def _reading_plan(key):
    from pqrep.workflow import readings
    spec, maps, *parts = json.loads(key)
    cfg = {"readings": spec, "maps": maps, **dict(zip(VARIANT_KEYS, parts))}
    base = {k: copy.deepcopy(cfg[k]) for k in VARIANT_KEYS}
    made = {}

    def make_variant(sets):
        key = json.dumps(sets, sort_keys=True)
        if key not in made:
            made[key] = _variant(base, sets, "readings", {"maps": cfg["maps"]})
        return made[key]

    spec = cfg["readings"]
    try:
        readings.check(spec, lambda dotted, value, where: _override(copy.deepcopy(base), dotted, value, where))
        families, assignment = readings.run_settings(spec, make_variant, _run_setting,
                                              lambda algo: _run_setting(base, algo))
    except readings.ReadingsError as e:
        raise ConfigError(str(e)) from None
    return readings.expand(spec), assignment, families


def _add_reading_families(cfg):
    """Every distinct run setting of the reading search becomes a variant of
    the family readings_<algo>, which runs that learner alone."""
    from pqrep.workflow import readings
    _, _, families = reading_plan(cfg)
    for algo, variants_ in families.items():
        name = readings.FAMILY.format(algo=algo)
        if name in cfg["ablations"]:
            raise ConfigError(f"ablations.{name}: the name is the reading search's")
        if variants_:  # made after validating: the schema's defaults of a family filled in here
            cfg["ablations"][name] = {**schema.family_defaults(), "algos": [algo], "variants": variants_,
                                      "figures": False, "study": cfg["readings"].get("study", "readings")}


def _check_variant(v, prefix=""):
    task = v["task"]
    try:
        make_grid(task["d_bin"], task["theta_bin"])
        if not is_robot(task):
            standard.check(task["name"], {k: x for k, x in task.items() if k != "name"})
        else:
            check_failure(task["failure"], task["dynamics"])
    except ValueError as e:
        raise ConfigError(f"{prefix}task.{e}") from None
    run = v["run"]
    ck = run["checkpoints"]
    try:
        params.checkpoints(ck)
    except params.ParamError as e:
        raise ConfigError(f"{prefix}run.{e}") from None
    if ck[-1] > run["episodes"]:
        raise ConfigError(f"{prefix}run.checkpoints: {ck[-1]} is beyond run.episodes ({run['episodes']})")


def _check_maps(cfg):
    m, run = cfg["maps"], cfg["run"]
    if m["seed"] not in run["seeds"]:
        raise ConfigError(f"maps.seed: {m['seed']} is not among run.seeds {run['seeds']}")
    for regime in run["regimes"]:
        if m[f"{regime}_episode"] not in run["checkpoints"]:
            raise ConfigError(f"maps.{regime}_episode: {m[f'{regime}_episode']} is not a checkpoint")


def _family_hint(keys: list[str]) -> str:
    """learners.q.alpha: q's parameters are its family's, learners.qlambda."""
    if len(keys) > 2 and keys[0] == "learners":
        try:
            fam = family(keys[1])
        except KeyError:
            return ""
        if fam != keys[1]:
            return f" ({keys[1]} is a learner of the family {fam}: set learners.{fam}.{'.'.join(keys[2:])})"
    return ""


def _override(base, dotted, value, where):
    keys = dotted.split(".")
    if keys[0] not in VARIANT_KEYS:
        raise ConfigError(f"{where}: unknown parameter {dotted!r} (an ablation may set "
                          f"{', '.join(VARIANT_KEYS)})")
    node = base
    for k in keys[:-1]:
        if not isinstance(node.get(k), dict):
            raise ConfigError(f"{where}: unknown parameter {dotted!r}{_family_hint(keys)}")
        node = node[k]
    if keys[-1] not in node and keys[:-1] != ["task"]:  # a task's own: the schema checks them
        raise ConfigError(f"{where}: unknown parameter {dotted!r}")
    node[keys[-1]] = value


def _variant(base, sets, where, extra):
    """A copy of `base` with `sets` (dotted path -> value), validated."""
    v = copy.deepcopy(base)
    for dotted, value in sets.items():
        _override(v, str(dotted), value, where)
    _validate_schema({**v, **extra}, prefix=f"{where}: ")
    _check_variant(v, prefix=f"{where}: ")
    return v


def variants(cfg: dict) -> dict[str, dict]:
    """name -> variant: the paper's and one per ablation variant.  A variant holds
    task, gamma, learners, regimes, run (algos, regimes, seeds, episodes,
    checkpoints) and `family`, the ablation family it belongs to (None: paper)."""
    base = {k: copy.deepcopy(cfg[k]) for k in VARIANT_KEYS}
    out = {PAPER: {**base, "family": None}}
    for fam, spec in cfg["ablations"].items():
        if not SAFE_NAME.match(fam):
            raise ConfigError(f"ablations.{fam}: not a safe name (letters, digits, _ . + -)")
        for name, sets in spec["variants"].items():
            where = f"ablations.{fam}.variants.{name}"
            if not SAFE_NAME.match(name):
                raise ConfigError(f"{where}: not a safe name (letters, digits, _ . + -)")
            if name in out:
                raise ConfigError(f"{where}: the variant name {name!r} is used twice")
            v = copy.deepcopy(base)
            for k in ("algos", "regimes", "seeds"):
                if k in spec:
                    v["run"][k] = list(spec[k])
            out[name] = {**_variant(v, sets, where, {"maps": cfg["maps"]}), "family": fam}
    return out
