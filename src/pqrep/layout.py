"""Where the artefacts lie (docs/method.md, "Artefacts"), as the code outside
the workflow reads them: the audit, the plan's tables, `pqrep docs` and the
tests build paths here, and here is the one home of the arrays each file
holds.  The rules in workflow/rules/ write their own paths (the same ones:
the tests read a finished tree through this module)."""
from pathlib import Path

PAPER = "paper"  # the variant of the paper's own settings

RESULTS = "results"
LOGS = "logs"
TRUTH_PATH = f"{RESULTS}/ground_truth/{{variant}}.npz"
RUNS = f"{RESULTS}/runs"
RUN_PATH = f"{RUNS}/{{variant}}/{{regime}}/{{algo}}/seed{{seed}}.{{ext}}"
TABLES = f"{RESULTS}/tables"
FIGURES = f"{RESULTS}/figures"
ARTICLE_PDF = f"{RESULTS}/article.pdf"  # the article on paper
PROVENANCE = f"{RESULTS}/provenance"
# Snakemake's benchmark of each job (wall and CPU time, memory): they differ
# from run to run, so the manifest, the audit and the fingerprints never read them
BENCHMARKS = f"{RESULTS}/benchmarks"
MANIFEST = f"{RESULTS}/manifest.json"
REPORT = f"{RESULTS}/report.html"  # snakemake --report, made outside the DAG
EXPLORER = f"{RESULTS}/explorer.html"  # the reading search in a browser, one self-contained page
AUDIT = f"{LOGS}/audit.txt"  # what `snakemake audit` found

TRUTH_KEYS = ("next", "reward", "terminal", "coords", "outcome_next", "outcome_reward",
              "outcome_prob", "V", "Q", "policy")
# a run's cumulative counts, int64 [K] each (docs/method.md, "Learners"): the
# kernels' counters array holds them in this order (pqrep.learners.common)
RUN_COUNTERS = ("steps", "backups", "decreases", "overshoots", "successes", "failures", "cuts", "trace_cuts",
                "visited", "strayed_states", "negatives_raised")
RUN_KEYS = ("episodes", "Q", *RUN_COUNTERS, "cpu_seconds", "memory_bytes")


def truth_path(variant: str) -> str:
    return TRUTH_PATH.format(variant=variant)


def run_path(variant: str, regime: str, algo: str, seed: int | str, ext: str = "npz") -> str:
    return RUN_PATH.format(variant=variant, regime=regime, algo=algo, seed=seed, ext=ext)


def table_path(name: str) -> str:
    return f"{TABLES}/{name}"


def figure_path(name: str) -> str:
    return f"{FIGURES}/{name}"


def provenance_path(artefact: str | Path) -> str:
    """results/x/y.npz -> results/provenance/x/y.npz.json"""
    return str(Path(PROVENANCE, *Path(artefact).parts[1:])) + ".json"


def log_path(job: str) -> str:
    """logs/<job>.log: a job's progress."""
    return f"{LOGS}/{job}.log"


def benchmark_path(rule: str, job: str | None = None) -> str:
    """results/benchmarks/<rule>/<job>.tsv (a rule of one job: <rule>/<rule>.tsv)."""
    return f"{BENCHMARKS}/{rule}/{job or rule}.tsv"

# The written replication (workflow/rules/article.smk, pqrep.writeup): the
# article, docs/replication.md and the README's findings, rendered from the
# tables; `make docs` copies them.  And the commands' measured cost.
DOCS = f"{RESULTS}/docs"


def doc_path(name: str) -> str:
    return f"{DOCS}/{name}"


def command_cost_path(command: str) -> str:
    """`pqrep timed`'s measure of one whole command (make all, make replicate)."""
    return f"{BENCHMARKS}/command_{command}.tsv"
