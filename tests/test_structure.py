"""The package's shape (docs/design.md, "The layers"): functions of a readable
length, public functions typed, no module named like the standard library's
nor imported under a one-letter alias, and imports that never climb back up
a layer."""
import ast
import sys

from workflow_helpers import ROOT

PACKAGE = ROOT / "src" / "pqrep"
MODULES = sorted(PACKAGE.rglob("*.py"))
# a function a reader holds in view: the plain PQ of figures 1 to 3
# (learners/pq_figures.py) is the longest, one function as the paper writes it
MOST_FUNCTION_LINES = 80
# numba compiles these from their arguments' types; a Python annotation would be ignored
JIT = {"njit", "jit", "kernel", "intrinsic"}
# top down: each may import from those below it (and from itself), never from one above
LAYERS = ["cli", "prune", "audit", "workflow", "plots", "judge", "docs", "provenance", "measure", "learners",
          "tasks", "artefacts", "layout", "jit", "numba_cache"]


def public_functions(tree):
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            yield node.name, node
        elif isinstance(node, ast.ClassDef):
            yield from ((f"{node.name}.{f.name}", f) for f in node.body if isinstance(f, ast.FunctionDef))


def jitted(decorator):
    while isinstance(decorator, ast.Call):
        decorator = decorator.func
    return getattr(decorator, "id", getattr(decorator, "attr", None)) in JIT


def untyped(function):
    args = [a for a in (*function.args.posonlyargs, *function.args.args, *function.args.kwonlyargs)
            if a.arg not in ("self", "cls")]
    args += [a for a in (function.args.vararg, function.args.kwarg) if a is not None]
    return function.returns is None or any(a.annotation is None for a in args)


def function_lengths(tree):
    """name -> lines of every function (methods and nested ones too)."""
    return {node.name: node.end_lineno - node.lineno + 1 for node in ast.walk(tree)
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))}


def test_no_function_is_over_80_lines():
    long = {f"{p.relative_to(PACKAGE)}:{name}": n for p in MODULES
            for name, n in function_lengths(ast.parse(p.read_text())).items() if n > MOST_FUNCTION_LINES}
    assert not long
    assert function_lengths(ast.parse("def f():\n    x = 1\n\n    return x\n")) == {"f": 4}  # the count sees one


def test_every_public_function_is_typed():
    found = [f"{p.relative_to(PACKAGE)}:{name}" for p in MODULES
             for name, f in public_functions(ast.parse(p.read_text()))
             if not name.split(".")[-1].startswith("_") and not any(jitted(d) for d in f.decorator_list)
             and untyped(f)]
    assert not found


def test_no_module_shadows_the_standard_library():
    assert not [p for p in MODULES if p.stem in sys.stdlib_module_names]


def layer(module):
    parts = module.split(".")
    return LAYERS.index(parts[1]) if len(parts) > 1 and parts[1] in LAYERS else None


def module_name(path, package=PACKAGE):
    parts = ("pqrep", *path.relative_to(package).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imported(path, package=PACKAGE):
    """The pqrep modules `path` imports, in every form (`import pqrep.x`,
    `from pqrep import x`, `from pqrep.x import y`, `from . import x`,
    `from .x import y`), at the top or inside a function."""
    names = {module_name(p, package) for p in package.rglob("*.py")}
    here = module_name(path, package)
    parent = here if path.name == "__init__.py" else here.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative: from the package `level - 1` above this one
                up = parent.split(".")[: len(parent.split(".")) - node.level + 1]
                base = ".".join([*up, *([base] if base else [])])
            modules = {f"{base}.{a.name}" for a in node.names} & names
            found |= modules if len(modules) == len(node.names) else {base, *modules}
    return {m for m in found if m in names and m != here}


IMPORTS = {module_name(p): imported(p) for p in MODULES}


def test_every_import_form_is_seen(tmp_path):
    package = tmp_path / "pqrep"
    (package / "judge").mkdir(parents=True)
    forms = {"a.py": "import pqrep.judge.paper\n", "b.py": "from pqrep import layout\n",
             "judge/c.py": "from . import verdicts\n", "judge/d.py": "from .paper import claim_1\n",
             "judge/e.py": "def f():\n    from ..layout import PAPER\n",
             "judge/f.py": "from pqrep.judge import paper as claims, verdicts\n",
             "judge/paper.py": "", "judge/verdicts.py": "", "judge/__init__.py": "", "layout.py": "",
             "__init__.py": ""}
    for name, text in forms.items():
        (package / name).write_text(text)
    seen = {name: imported(package / name, package) for name in forms if forms[name]}
    assert seen == {"a.py": {"pqrep.judge.paper"}, "b.py": {"pqrep.layout"},
                    "judge/c.py": {"pqrep.judge.verdicts"}, "judge/d.py": {"pqrep.judge.paper"},
                    "judge/e.py": {"pqrep.layout"}, "judge/f.py": {"pqrep.judge.paper", "pqrep.judge.verdicts"}}


def test_imports_never_climb_back_up_a_layer():
    climbs = [f"{here} imports {there}" for here, theirs in IMPORTS.items() for there in sorted(theirs)
              if layer(here) is not None and layer(there) is not None and layer(there) < layer(here)]
    assert not climbs


def circles(imports):
    """Every circle of imports (as the modules on it, sorted), found by a
    depth-first walk from each module."""
    found = set()

    def walk(path):
        for there in imports.get(path[-1], ()):
            if there == path[0]:
                found.add(tuple(sorted(path)))
            elif there not in path and there > path[0]:  # each circle from its least module
                walk([*path, there])
    for start in imports:
        walk([start])
    return sorted(found)


def test_circles_are_found():
    assert circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [("a", "b", "c")]
    assert circles({"a": {"b"}, "b": {"a", "c"}, "c": {"b"}}) == [("a", "b"), ("b", "c")]
    assert circles({"a": {"b"}, "b": set()}) == []


def test_no_modules_import_each_other():
    """Not even within a layer (across layers, one of the two would climb)."""
    assert not circles(IMPORTS)


def test_no_module_is_imported_under_a_one_letter_alias():
    short = [f"{p.relative_to(PACKAGE)}: {a.name} as {a.asname}" for p in MODULES
             for node in ast.walk(ast.parse(p.read_text())) if isinstance(node, (ast.Import, ast.ImportFrom))
             for a in node.names if a.asname and len(a.asname) == 1]
    assert not short
