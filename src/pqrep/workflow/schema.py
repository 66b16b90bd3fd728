"""The config's schema (schemas/config.schema.yaml), with what the learners
declare filled in (pqrep.learners.registry: one `learners` block per family
and the algos a list may name) and the metrics (pqrep.measure.metrics).
Validating fills the defaults in; an error names the field."""
import copy
import functools
from pathlib import Path

import yaml
from jsonschema import Draft202012Validator, validators

from pqrep.errors import Error
from pqrep.learners import registry
from pqrep.learners.params import REGIMES
from pqrep.measure.metrics import METRICS

SCHEMA_PATH = Path(__file__).parent / "schemas" / "config.schema.yaml"


class SchemaError(Error, ValueError):
    """One line that names the field."""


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


def _schema_validator():
    """Every variant is validated against it (defaults are deep-copied)."""
    return _validator(tuple(registry.families()))


@functools.lru_cache(maxsize=4)
def _validator(_families):
    """Parsed once for each set of learners known."""
    return _Validator(schema())


def schema() -> dict:
    """The schema file, with what the learners declare filled in (one
    `learners` block per family, and the algos each list may name) and the
    metrics a family may draw."""
    s = yaml.safe_load(SCHEMA_PATH.read_text())
    s["properties"]["learners"]["properties"] = registry.schema_blocks()
    s["$defs"]["algo"]["enum"] = list(registry.algos())
    s["$defs"]["metric"]["enum"] = list(METRICS)
    s["$defs"]["regime"]["enum"] = list(REGIMES)
    return s


def family_defaults() -> dict:
    """The defaults the schema gives an ablation family's block (a family
    the config makes after validating takes them from here)."""
    block = schema()["properties"]["ablations"]["additionalProperties"]["properties"]
    return {k: copy.deepcopy(p["default"]) for k, p in block.items() if "default" in p}


def add_learner_files(cfg: dict) -> None:
    """Add the learners of cfg's `learner_files` to the registry."""
    files = cfg.get("learner_files", [])  # read before validating (the schema needs the learners): no default yet
    if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
        raise SchemaError("learner_files: must be a list of file paths")
    for k, path in enumerate(files):
        try:
            registry.add([path])
        except registry.RegistryError as e:
            raise SchemaError(f"learner_files.{k}: {e}") from None


def _dotted(parts):
    return ".".join(str(p) for p in parts) or "config"


def _message(error):
    where = _dotted(error.absolute_path)
    if error.validator == "additionalProperties":
        extra = sorted(set(error.instance) - set(error.schema.get("properties", {})))
        key = _dotted([*error.absolute_path, extra[0]])
        algos = registry.algos()
        if list(error.absolute_path) == ["learners"] and extra[0] in algos:  # learners.q: q is qlambda's
            fam = algos[extra[0]][0]
            return f"{key}: unknown key ({extra[0]} is a learner of the family {fam}: set learners.{fam}.*)"
        return f"{key}: unknown key"
    return f"{where}: {error.message}"


def validate(cfg: dict) -> None:
    """Defaults filled into cfg; SchemaError naming the first field that fails."""
    errors = sorted(_schema_validator().iter_errors(cfg), key=lambda e: list(map(str, e.absolute_path)))
    if errors:
        raise SchemaError(_message(errors[0]))
