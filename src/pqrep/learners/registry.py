"""The learners the workflow knows, read from the learners' own files.

Each learner's file declares itself in a dict literal `LEARNER`: its family
(the file's name and the config block `learners.<family>`), a description,
its parameters with their defaults and bounds (JSON-schema keywords), and
the algos it runs, each with the parameters it fixes, a label and a colour
for the figures.  The config's schema, the parameter checks, the defaults
and the figures' labels and colours all come from here.

The shipped learners are the files of this package that declare one; a
config adds others with `learner_files` (a learner living outside the
package, as the toy learner of the tests does).  The literal is read with
`ast`, without importing the file: the Snakefile plans without numba.
"""
import ast
import importlib
import importlib.util
import sys
import threading
from pathlib import Path

from pqrep.errors import Error

HERE = Path(__file__).resolve().parent
KEYS = {"family", "description", "params", "algos"}
ALGO_KEYS = {"fixes", "label", "colour"}
_IMPORTING = threading.Lock()  # the workflow's jobs are threads of one process


class RegistryError(Error, ValueError):
    """A learner's declaration that cannot be read; the message names its file."""


def declaration(path: Path) -> dict | None:
    """The `LEARNER = {...}` literal of the file at `path`, or None."""
    try:
        tree = ast.parse(Path(path).read_text(), str(path))
    except SyntaxError as e:
        raise RegistryError(f"{path}: not valid Python (line {e.lineno}: {e.msg})") from None
    for node in tree.body:
        if (isinstance(node, ast.Assign) and len(node.targets) == 1
                and isinstance(node.targets[0], ast.Name) and node.targets[0].id == "LEARNER"):
            try:
                return ast.literal_eval(node.value)
            except ValueError:
                raise RegistryError(f"{path}: LEARNER must be a literal (numbers, text, lists, dicts)") from None
    return None


def _checked(decl: dict, path: Path) -> dict:
    if not isinstance(decl, dict) or set(decl) != KEYS:
        raise RegistryError(f"{path}: LEARNER needs exactly the keys {', '.join(sorted(KEYS))}")
    if decl["family"] != path.stem:
        raise RegistryError(f"{path}: LEARNER family {decl['family']!r} must be the file's name {path.stem!r}")
    for name, p in decl["params"].items():
        if not isinstance(p, dict) or "default" not in p:
            raise RegistryError(f"{path}: parameter {name!r} needs a default")
    for algo, a in decl["algos"].items():
        if not isinstance(a, dict) or not {"label", "colour"} <= set(a) <= ALGO_KEYS:
            raise RegistryError(f"{path}: algo {algo!r} needs a label and a colour (and may fix parameters)")
        unknown = set(a.get("fixes", {})) - set(decl["params"])
        if unknown:
            raise RegistryError(f"{path}: algo {algo!r} fixes {sorted(unknown)[0]!r}, no parameter of {decl['family']}")
    return {**decl, "path": path}


def _shipped() -> dict[str, dict]:
    found = {}
    for path in sorted(HERE.glob("*.py")):
        decl = declaration(path)
        if decl is not None:
            found[path.stem] = _checked(decl, path)
    return found


_FAMILIES: dict[str, dict] = _shipped()


def add(paths: list) -> None:
    """Add the learners declared in the files at `paths` (a config's
    `learner_files`); a file already added is skipped."""
    for path in (Path(p).resolve() for p in paths):
        if path.stem in _FAMILIES and _FAMILIES[path.stem]["path"] == path:
            continue
        if not path.is_file():
            raise RegistryError(f"{path}: no such file")
        decl = declaration(path)
        if decl is None:
            raise RegistryError(f"{path}: declares no LEARNER")
        decl = _checked(decl, path)
        if path.stem in _FAMILIES:
            raise RegistryError(f"{path}: learner family {path.stem!r} is already {_FAMILIES[path.stem]['path']}")
        taken = set(decl["algos"]) & set(algos())
        if taken:
            raise RegistryError(f"{path}: algo {sorted(taken)[0]!r} is already a learner's")
        _FAMILIES[path.stem] = decl


def added_files() -> list[str]:
    """The files `add` took, in order: another process (a workflow's worker)
    adds them again to know the same learners."""
    return [str(d["path"]) for d in _FAMILIES.values() if d["path"].parent != HERE]


def families() -> dict[str, dict]:
    """family -> its declaration (and `path`, its file)."""
    return dict(_FAMILIES)


def algos() -> dict[str, tuple[str, dict]]:
    """algo -> (family, the parameters it fixes)."""
    return {algo: (fam, a.get("fixes", {})) for fam, d in _FAMILIES.items() for algo, a in d["algos"].items()}


def family(algo: str) -> str:
    return algos()[algo][0]


def defaults(fam: str) -> dict:
    return {name: p["default"] for name, p in _FAMILIES[fam]["params"].items()}


def labels() -> dict[str, str]:
    return {algo: a["label"] for d in _FAMILIES.values() for algo, a in d["algos"].items()}


def colours() -> dict[str, str]:
    return {algo: a["colour"] for d in _FAMILIES.values() for algo, a in d["algos"].items()}


def source(algo: str) -> Path:
    """The file of `algo`'s learner."""
    return _FAMILIES[family(algo)]["path"]


def shipped(algo: str) -> bool:
    return source(algo).parent == HERE


def schema_blocks() -> dict[str, dict]:
    """The config schema's `learners` properties: one block per family."""
    return {fam: {"description": d["description"], "type": "object", "additionalProperties": False,
                  "default": {}, "properties": d["params"]}
            for fam, d in _FAMILIES.items()}


def learner_class(algo: str) -> type:
    """The class `Learner` of the algo's file (imported on first use)."""
    fam = family(algo)
    if shipped(algo):
        return importlib.import_module(f"{__package__}.{fam}").Learner
    name = f"pqrep_learner_{fam}"
    with _IMPORTING:
        if name not in sys.modules:
            spec = importlib.util.spec_from_file_location(name, source(algo))
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            sys.modules[name] = module
    return sys.modules[name].Learner


def check_imports(algo: str) -> None:
    """RegistryError, one line, when the algo's file does not import or holds
    no class `Learner` (what a learn job would find out in a traceback)."""
    try:
        learner_class(algo)
    except AttributeError:
        raise RegistryError(f"{source(algo)}: defines no class Learner (docs/design.md, \"A learner\")") from None
    except Exception as e:  # whatever the file's own code raises on import
        sys.modules.pop(f"pqrep_learner_{family(algo)}", None)
        raise RegistryError(f"{source(algo)}: does not import: {type(e).__name__}: {e}") from None
