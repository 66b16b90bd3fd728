"""Each rule's code version, derived from the source rather than listed by
hand: the sha256 of every module of pqrep that the rule's stage imports,
transitively, read from the files themselves (every `import` statement, at the
top of a module or inside a function), with the packages they lie in.

A learner's own file is loaded by name (pqrep.learners.registry), which no
import statement shows, so the learn rule names it beside its stage (or, for
a learner outside pqrep, its file).
Snakemake reruns a job whose code version changed: restyling a figure reruns
the figure rules, never a learning run."""
import ast
import functools
import hashlib
from pathlib import Path

from pqrep.learners import registry

ROOT = Path(__file__).resolve().parents[1]  # src/pqrep
PACKAGE = ROOT.name


def module_file(name: str, root: Path = ROOT) -> Path | None:
    """The file of module `name` (pqrep.a.b), or None when it is no module of pqrep."""
    parts = name.split(".")
    if parts[0] != PACKAGE:
        return None
    base = root.joinpath(*parts[1:])
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


def _packages(name: str) -> list[str]:
    """pqrep.a.b -> pqrep, pqrep.a: what importing pqrep.a.b runs first."""
    parts = name.split(".")
    return [".".join(parts[:k]) for k in range(1, len(parts))]


def imported(path: Path, root: Path = ROOT) -> list[str]:
    """The modules of pqrep that the file at `path` imports, anywhere in it."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.append(node.module)
            # `from pqrep.x import y`: y may be a module of its own
            found += [f"{node.module}.{a.name}" for a in node.names
                      if module_file(f"{node.module}.{a.name}", root)]
    return [name for name in found if module_file(name, root)]


def closure(modules: tuple[str, ...], root: Path = ROOT) -> list[Path]:
    """Every file that importing `modules` reads, sorted."""
    seen, todo = set(), list(modules)
    while todo:
        name = todo.pop()
        path = module_file(name, root)
        if path is None:
            raise ValueError(f"{name}: no module of {PACKAGE} under {root}")
        if path in seen:
            continue
        seen.add(path)
        todo += _packages(name) + imported(path, root)
    return sorted(seen)


@functools.lru_cache(maxsize=64)
def version(*modules: str, root: Path = ROOT, files: tuple[Path, ...] = (), declarations: bool = True) -> str:
    """The code version of a rule whose stage imports `modules`: 16 hex
    digits.  `files`: files outside pqrep the stage runs too (a learner a
    config adds with learner_files), with what they import of pqrep.  A
    stage that reads the learner registry (labels, colours) depends on every
    learner's declaration too, unless `declarations` is False (the learn
    rule: its learner's file, declaration and all, is hashed already)."""
    paths = closure(modules + tuple(m for f in files for m in imported(Path(f), root)), root)
    h = hashlib.sha256()
    for path in paths:
        h.update(str(path.relative_to(root)).encode() + b"\0" + path.read_bytes())
    for path in files:
        h.update(Path(path).name.encode() + b"\0" + Path(path).read_bytes())
    if declarations and root / "learners" / "registry.py" in paths:  # it reads the learners' declarations
        h.update(repr(sorted((f, d["params"], d["algos"]) for f, d in registry.families().items())).encode())
    return h.hexdigest()[:16]
