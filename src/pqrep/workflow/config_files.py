"""Reading config files: each read safely (nothing in it runs, no key given
twice), merged in order, their studies united (a family, search or claim
declared twice stops with one line naming both files), and `--config` values
parsed.  pqrep.workflow.config validates what comes out."""
import copy
from pathlib import Path

import yaml

from pqrep.errors import Error

# the Snakefile's `configfile:`, which every other config file is merged over
CHECKOUT = Path(__file__).resolve().parents[3]  # the checkout this package is installed from
DEFAULT_FILE = CHECKOUT / "config" / "config.yaml"
# a user's own studies: every command reads them with the files it is given
LOCAL = CHECKOUT / "config" / "local"
LOCAL_KEYS = ("study", "ablations", "readings", "claims", "learner_files")  # what a local file may hold


class ConfigError(Error, ValueError):
    """One line that names the field or the file."""


MERGE_TAG = "tag:yaml.org,2002:merge"  # `<<: *name`: a mapping's keys taken from an anchored one


class _UniqueKeyLoader(yaml.SafeLoader):
    """yaml.SafeLoader (no tags that build objects or run code) that refuses a
    key given twice in one mapping, which plain YAML would silently overwrite.
    Merge keys (`<<: *name`) are YAML's own: the keys written beside one
    override those it brings in."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        seen = set()
        for key_node, _ in node.value:
            if key_node.tag == MERGE_TAG:
                continue
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"the key {key!r} is given twice", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep)


def read(path: str | Path) -> dict:
    """One YAML config file as a mapping, read safely (nothing in it is run);
    a user's study (config/local/) holds a study's keys alone."""
    raw = _read(path)
    extra = [k for k in raw if k not in LOCAL_KEYS]
    if is_local(path) and extra:
        raise ConfigError(f"{path}: {extra[0]}: a study of config/local/ holds only {', '.join(LOCAL_KEYS)} "
                          "(give other values in a file of --configfile)")
    return raw


def _read(path: str | Path) -> dict:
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


def merge(base: dict, over: dict) -> dict:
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


def unite_studies(files: list[tuple[Path, dict]]) -> tuple[dict, dict, dict]:
    """The studies of config files given together: (path, raw) each, the
    default file first.  The families and reading search of the files after
    the first are united (the default file's count only when no other file
    declares a study); a name declared twice is refused with one line naming
    both files.  Each family, and the reading search, is tagged with the
    `study` of the file that declares it (its top-level `study:`, else the
    file's name)."""
    named = [(p, r) for p, r in files[1:] if _declares_study(r) and not is_local(p)]
    # the user's own studies (config/local/) add to what the command runs
    declaring = (named or files[:1]) + [(p, r) for p, r in files[1:] if _declares_study(r) and is_local(p)]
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


def overrides(values: dict) -> dict:
    """`--config KEY=VALUE ...` as Snakemake parsed them, checked and typed."""
    values = {str(k): _yaml_leaves(v) for k, v in dict(values or {}).items()}
    if "file" in values:
        raise ConfigError("--config file=...: not read any more; select a config with --configfile FILE")
    return values


def local_files() -> list[Path]:
    """The user's study files, config/local/*.yaml, in name order."""
    return sorted(LOCAL.glob("*.yaml")) if LOCAL.is_dir() else []


def is_local(path: Path | str) -> bool:
    """A file of config/local/ (a user's study)."""
    return Path(path).resolve().parent == LOCAL.resolve()


def workflow_files(paths: list[Path | str]) -> list[Path]:
    """The files a workflow given `--configfile PATHS` reads: the default, then
    those, then the user's own studies (config/local/) not among them."""
    given = {Path(p).resolve() for p in paths}
    return [DEFAULT_FILE, *map(Path, paths), *(f for f in local_files() if f.resolve() not in given)]


def relative_to_checkout(path: Path | str, checkout: Path | str = CHECKOUT) -> str:
    """A config file's path from the checkout's root on (config/studies/x.yaml),
    or its absolute path when it lies outside the checkout; from_checkout
    reads it back."""
    path, checkout = Path(path).resolve(), Path(checkout).resolve()
    return path.relative_to(checkout).as_posix() if path.is_relative_to(checkout) else str(path)


def from_checkout(path: str, checkout: Path | str = CHECKOUT) -> Path:
    """A config file named by relative_to_checkout, as a path."""
    return Path(checkout) / path
