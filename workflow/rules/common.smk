# Shared by the rules: paths, wildcard constraints, code hashes.
import hashlib
import re
from types import SimpleNamespace

from pqrep import stages
from pqrep.learners import ALGOS, family
from pqrep.provenance import provenance_path as prov
from pqrep.task import make_grid, n_states

ENV = "../envs/pqrep.yaml"  # the audit script's: `snakemake --sdm conda audit`
SRC = BASE / "src" / "pqrep"


wildcard_constraints:
    variant=r"[A-Za-z0-9][A-Za-z0-9_.+-]*",
    regime="|".join(["self", "directed"]),
    algo="|".join(ALGOS),
    seed=r"\d+",
    family=r"[A-Za-z0-9][A-Za-z0-9_.+-]*",


def code(*files):
    """sha256 of library files: a param of each computing rule, so that a change
    to the code a job runs reruns that job (Snakemake does not see imports)."""
    h = hashlib.sha256()
    for f in files:
        h.update(f.encode() + b"\0" + (SRC / f).read_bytes())
    return h.hexdigest()[:16]


def learner_files(fam):
    """learners/<fam>.py and the learner modules it imports, recursively."""
    files, todo = [], [fam]
    while todo:
        f = f"learners/{todo.pop()}.py"
        if f not in files:
            files.append(f)
            todo += re.findall(r"^from pqrep\.learners\.(\w+) import", (SRC / f).read_text(), re.M)
    return sorted(files)


CODE_TASK = ("task.py", "gym_tasks.py", "ground_truth.py", "io.py", "stages.py")
CODE = {
    "ground_truth": code(*CODE_TASK),
    "learn": {algo: code(*CODE_TASK, "params.py", "run.py", "learners/__init__.py", "metrics.py", "rollout.py",
                         *learner_files(family(algo)))
              for algo in ALGOS},
    "aggregate": code("aggregate.py", "metrics.py", "io.py", "stages.py"),
    "figures": code("figures.py", "io.py"),
}


def job(rule, input, output, params, wildcards, log):
    """`with job(rule, input, output, params, wildcards, log) as progress:` in
    a run: block (see stages.job_context).  The rules run in Snakemake's own
    process, in threads with the default profile: numba and the kernels load
    once for the whole workflow, not once per job."""
    smk = SimpleNamespace(rule=rule, input=input, output=output, params=params,
                          wildcards=wildcards, log=log)
    return stages.job_context(smk)


def run_path(variant, regime, algo, seed, ext="npz"):
    return f"results/runs/{variant}/{regime}/{algo}/seed{seed}.{ext}"


ABLATION_METRICS = ["pct_learned", "value_error", "acc_semi"]


def ablation_spec(w):
    """A family's curves: the paper's own runs of the learners it varies (the
    reference), then every (variant, algo) of the family."""
    names = [n for n, v in VARIANTS.items() if v["family"] == w.family]
    run = VARIANTS[names[0]]["run"]
    paper_algos = VARIANTS[C.PAPER]["run"]["algos"]
    reference = CFG["ablations"][w.family].get("reference")
    if reference is None:
        reference = dict.fromkeys(a if a in paper_algos else family(a) for a in run["algos"])
    reference = [a for a in reference if a in paper_algos]
    curves = [(C.PAPER, a) for a in reference] + [(n, a) for n in names for a in run["algos"]]
    regimes = [r for r in run["regimes"] if r in VARIANTS[C.PAPER]["run"]["regimes"]]
    fam = CFG["ablations"][w.family]
    return {"family": w.family, "curves": curves, "regimes": regimes,
            "metrics": fam.get("metrics", ABLATION_METRICS),
            "compute_metric": fam.get("compute_metric", "value_error"),
            "title": f"Ablation {w.family}: {variant_list(names)}"
                     + (" beside the paper's settings" if reference else "")}


def variant_list(names, most=6):
    """A title's list of variants; a sweep's hundred would run off the figure."""
    if len(names) <= most:
        return ", ".join(names)
    return f"{len(names)} variants, {', '.join(names[:2])} ... {names[-1]}"


def swept_parameter(fam):
    """The one parameter every variant of a family overrides, or None."""
    keys = {tuple(o) for o in CFG["ablations"][fam]["variants"].values()}
    return keys.pop()[0] if len(keys) == 1 and len(next(iter(keys))) == 1 else None


SWEEPS = [fam for fam in FAMILIES if swept_parameter(fam)]


def changes_resolution(fam):
    return any(k in ("task.d_bin", "task.theta_bin")
               for o in CFG["ablations"][fam]["variants"].values() for k in o)


# families that change the resolution also get cost against the number of states
SCALES = [fam for fam in FAMILIES if changes_resolution(fam)]


# variant -> its number of states (the scale figures and claim 11)
STATES = {n: n_states(v["task"]) for n, v in VARIANTS.items()}


def scale_spec(w):
    """(variant, algo, states) of the family's runs, and its regimes."""
    names = [n for n, v in VARIANTS.items() if v["family"] == w.family]
    points = [(n, a, STATES[n]) for n in names for a in VARIANTS[n]["run"]["algos"]]
    return {"family": w.family, "points": points, "regimes": VARIANTS[names[0]]["run"]["regimes"]}


def sweep_spec(w):
    """(value, variant, algo) of the family's runs and of its paper reference."""
    key = swept_parameter(w.family)
    spec = ablation_spec(w)
    points = []
    for name, algo in spec["curves"]:
        node = VARIANTS[name]
        for k in key.split("."):
            node = node[k]
        points.append((node, name, algo))
    return {"family": w.family, "parameter": key, "points": points, "regimes": spec["regimes"]}


def tasks_spec(w):
    """The tasks rule's variants, in the order of its truths: the paper's robot
    and every variant of another task (tasks.smk), each with its label, task
    and PQ's beta (for the smoothness diagnostic)."""
    return [{"variant": n, "label": n if n != C.PAPER else "robot (paper)", "task": VARIANTS[n]["task"],
             "beta": VARIANTS[n]["learners"]["pq"]["beta"]} for n in [C.PAPER, *TASK_VARIANTS]]
