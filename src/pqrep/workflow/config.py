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

import yaml
from jsonschema import Draft202012Validator, validators

from pqrep.tasks import standard
from pqrep.learners import params
from pqrep.learners import family
from pqrep.tasks.task import make_grid

SCHEMA_PATH = Path(__file__).parent / "schemas" / "config.schema.yaml"
# the Snakefile's `configfile:`, which every other config file is merged over
DEFAULT_FILE = Path(__file__).resolve().parents[3] / "config" / "config.yaml"
from pqrep.layout import PAPER  # noqa: F401  (the name the plan and the judges use)
SAFE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")  # a safe path component
VARIANT_KEYS = ("task", "ground_truth", "gamma", "learners", "regimes", "run")  # what ablations may override


class ConfigError(ValueError):
    pass


def _with_defaults(cls):
    check_properties = cls.VALIDATORS["properties"]

    def fill(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for key, sub in properties.items():
                if "default" in sub:
                    instance.setdefault(key, copy.deepcopy(sub["default"]))
        yield from check_properties(validator, properties, instance, schema)

    return validators.extend(cls, {"properties": fill})


_Validator = _with_defaults(Draft202012Validator)


@functools.lru_cache(maxsize=1)
def _schema_validator():
    """Parsed once: every variant is validated against it (defaults are deep-copied)."""
    return _Validator(schema())


def schema():
    return yaml.safe_load(SCHEMA_PATH.read_text())


def _dotted(parts):
    return ".".join(str(p) for p in parts) or "config"


def _message(error):
    where = _dotted(error.absolute_path)
    if error.validator == "additionalProperties":
        extra = sorted(set(error.instance) - set(error.schema.get("properties", {})))
        return f"{_dotted([*error.absolute_path, extra[0]])}: unknown key"
    return f"{where}: {error.message}"


def _validate_schema(cfg, prefix=""):
    errors = sorted(_schema_validator().iter_errors(cfg), key=lambda e: list(map(str, e.absolute_path)))
    if errors:
        raise ConfigError(prefix + _message(errors[0]))


class _UniqueKeyLoader(yaml.SafeLoader):
    """yaml.SafeLoader (no tags that build objects or run code) that refuses a
    key given twice in one mapping, which plain YAML would silently overwrite."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"the key {key!r} is given twice", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep)


def read(path):
    """One YAML config file as a mapping, read safely (nothing in it is run)."""
    try:
        raw = yaml.load(Path(path).read_text(), Loader=_UniqueKeyLoader)
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such config file") from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark else ""
        raise ConfigError(f"{path}: not a valid config{where}: {getattr(e, 'problem', None) or e}") from None
    if raw is None:
        return {}
    if not isinstance(raw, dict):
        raise ConfigError(f"{path}: config: must be a mapping of keys to values")
    return raw


STUDY_KEYS = ("ablations", "readings", "claims")  # what a study declares: families, a search, claims


def merge(base, over):
    """`over` merged into a copy of `base` key by key, as Snakemake merges its
    config files (the studies are united apart, by unite_studies)."""
    out = copy.deepcopy(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _declares_study(raw):
    return any(raw.get(k) for k in STUDY_KEYS)


def unite_studies(files):
    """The studies of config files given together: (path, raw) each, the
    default file first.  The families and reading search of the files after
    the first are united (the default file's count only when no other file
    declares a study); a name declared twice is refused with one line naming
    both files.  Each family, and the reading search, is tagged with the
    `study` of the file that declares it (its top-level `study:`, else the
    file's name)."""
    declaring = [(p, r) for p, r in files[1:] if _declares_study(r)] or files[:1]
    ablations, owner, readings, claims = {}, {}, None, {}
    for path, raw in declaring:
        for cid, names in (raw.get("claims") or {}).items():
            if f"claims.{cid}" in owner:
                raise ConfigError(f"claims.{cid}: declared in {owner[f'claims.{cid}']} and in {path}")
            owner[f"claims.{cid}"] = path
            claims[cid] = names
        study = str(raw.get("study", Path(path).stem))
        for name, spec in (raw.get("ablations") or {}).items():
            if name in owner:
                raise ConfigError(f"ablations.{name}: declared in {owner[name]} and in {path}")
            owner[name] = path
            ablations[name] = {**spec, "study": study} if isinstance(spec, dict) else spec
        if raw.get("readings") is not None:
            if readings is not None:
                raise ConfigError(f"readings: declared in {owner['readings']} and in {path}")
            owner["readings"] = path
            readings = {**raw["readings"], "study": study} if isinstance(raw["readings"], dict) else raw["readings"]
    return ablations, readings, claims


def _yaml_leaves(value):
    """--config values: Snakemake reads nested ones as strings (its YAML
    BaseLoader); each string is read again as a YAML scalar."""
    if isinstance(value, dict):
        return {k: _yaml_leaves(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_yaml_leaves(v) for v in value]
    if isinstance(value, str):
        try:
            return yaml.safe_load(value) if value else value
        except yaml.YAMLError:
            return value
    return value


def overrides(values):
    """`--config KEY=VALUE ...` as Snakemake parsed them, checked and typed."""
    values = {str(k): _yaml_leaves(v) for k, v in dict(values or {}).items()}
    if "file" in values:
        raise ConfigError("--config file=...: not read any more; select a config with --configfile FILE")
    return values


def workflow_files(paths):
    """The files a workflow given `--configfile PATHS` reads: the default, then those."""
    return [DEFAULT_FILE, *paths]


def load(paths, overrides_=None):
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


def validate(raw):
    """The config with defaults filled in; raises ConfigError naming the field."""
    if not isinstance(raw, dict):
        raise ConfigError("config: must be a mapping of keys to values")
    cfg = copy.deepcopy(raw)
    _option_names_as_text(cfg)
    _claim_ids(cfg)
    _validate_schema(cfg)
    _check_variant(cfg)
    _check_maps(cfg)
    if "readings" in cfg:
        _add_reading_families(cfg)
    _check_claims(cfg, variants(cfg))  # variants() checks every ablation
    return cfg


def _check_claims(cfg, variants_):
    """Each claim beyond the paper that a study declares names variants of
    this config: a renamed variant stops here, with one line naming the claim."""
    from pqrep.judge import beyond
    tasks = [n for n, v in variants_.items() if v["task"].get("name", "robot") != "robot"]
    for cid, names in cfg["claims"].items():
        where = f"claims.{cid}"
        if cid in (12, 13):
            if not tasks:
                raise ConfigError(f"{where}: judges the standard tasks, and the config runs none")
            continue
        if cid not in beyond.NAMES:
            raise ConfigError(f"{where}: no claim {cid} beyond the paper (they are 7 to 13)")
        key = beyond.NAMES[cid]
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


def reading_plan(cfg):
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
        if variants_:
            cfg["ablations"][name] = {"algos": [algo], "variants": variants_, "figures": False,
                                      "study": cfg["readings"].get("study", "readings")}


def _check_variant(v, prefix=""):
    task = v["task"]
    try:
        make_grid(task["d_bin"], task["theta_bin"])
        if task.get("name", "robot") != "robot":
            standard.check(task["name"], {k: x for k, x in task.items() if k != "name"})
    except ValueError as e:
        raise ConfigError(f"{prefix}task.{e}") from None
    run = v["run"]
    ck = run["checkpoints"]
    if any(b <= a for a, b in zip(ck, ck[1:])):
        raise ConfigError(f"{prefix}run.checkpoints: must increase, got {ck}")
    if ck[-1] > run["episodes"]:
        raise ConfigError(f"{prefix}run.checkpoints: {ck[-1]} is beyond run.episodes ({run['episodes']})")
    for algo in run["algos"]:
        try:
            params.learner_params(algo, learner_params(v, algo))
        except ValueError as e:
            raise ConfigError(f"{prefix}learners.{family(algo)}: {e}") from None


def _check_maps(cfg):
    m, run = cfg["maps"], cfg["run"]
    if m["seed"] not in run["seeds"]:
        raise ConfigError(f"maps.seed: {m['seed']} is not among run.seeds {run['seeds']}")
    for regime in run["regimes"]:
        if m[f"{regime}_episode"] not in run["checkpoints"]:
            raise ConfigError(f"maps.{regime}_episode: {m[f'{regime}_episode']} is not a checkpoint")


def _override(base, dotted, value, where):
    keys = dotted.split(".")
    if keys[0] not in VARIANT_KEYS:
        raise ConfigError(f"{where}: unknown parameter {dotted!r} (an ablation may set "
                          f"{', '.join(VARIANT_KEYS)})")
    node = base
    for k in keys[:-1]:
        if not isinstance(node.get(k), dict):
            raise ConfigError(f"{where}: unknown parameter {dotted!r}")
        node = node[k]
    if keys[-1] not in node and keys[:-1] != ["task"]:  # a task's own: the schema checks them
        raise ConfigError(f"{where}: unknown parameter {dotted!r}")
    node[keys[-1]] = value


def _variant(base, overrides, where, extra):
    """A copy of `base` with `overrides` (dotted path -> value), validated."""
    v = copy.deepcopy(base)
    for dotted, value in overrides.items():
        _override(v, str(dotted), value, where)
    _validate_schema({**v, **extra}, prefix=f"{where}: ")
    _check_variant(v, prefix=f"{where}: ")
    return v


def variants(cfg):
    """name -> variant: the paper's and one per ablation variant.  A variant holds
    task, gamma, learners, regimes, run (algos, regimes, seeds, episodes,
    checkpoints) and `family`, the ablation family it belongs to (None: paper)."""
    base = {k: copy.deepcopy(cfg[k]) for k in VARIANT_KEYS}
    out = {PAPER: {**base, "family": None}}
    for fam, spec in cfg["ablations"].items():
        if not SAFE_NAME.match(fam):
            raise ConfigError(f"ablations.{fam}: not a safe name (letters, digits, _ . + -)")
        for name, overrides in spec["variants"].items():
            where = f"ablations.{fam}.variants.{name}"
            if not SAFE_NAME.match(name):
                raise ConfigError(f"{where}: not a safe name (letters, digits, _ . + -)")
            if name in out:
                raise ConfigError(f"{where}: the variant name {name!r} is used twice")
            v = copy.deepcopy(base)
            for k in ("algos", "regimes", "seeds"):
                if k in spec:
                    v["run"][k] = list(spec[k])
            out[name] = {**_variant(v, overrides, where, {"maps": cfg["maps"]}), "family": fam}
    return out


def learner_params(variant, algo):
    """The parameters of `algo` in a variant: its family's block and gamma."""
    return {**variant["learners"][family(algo)], "gamma": variant["gamma"]}
