# pqrep: one command replicates every figure of PQ-learning (Zhu & Levinson).
#
#   snakemake --cores all                                 # config/config.yaml
#   snakemake --cores all --configfile config/test.yaml   # another config, merged over it
#   snakemake --cores all --config gamma=0.95             # one value changed
#
# The config files are read again by pqrep.config (a safe YAML loader that
# refuses a key given twice), merged in order as Snakemake merges them (but
# `ablations` is taken whole from the last file that declares it), the
# --config values put on top, and the result validated against
# workflow/schemas/config.schema.yaml before any job starts.
import os
import sys
from pathlib import Path

from snakemake.utils import min_version

min_version("9.0")

BASE = Path(workflow.basedir)
sys.path.insert(0, str(BASE / "src"))
os.environ.setdefault("NUMBA_CACHE_DIR", str(BASE / ".numba_cache"))
os.environ.setdefault("SOURCE_DATE_EPOCH", "0")  # byte-stable figures
# jobs import pqrep from this checkout, whatever else is installed
os.environ.update(PYTHONPATH=str(BASE / "src"))

from pqrep import config as C  # noqa: E402



configfile: str(BASE / "config" / "config.yaml")  # the default; --configfile FILE ... selects others


# Snakemake has merged its own `config` already; it is replaced by the validated one
CONFIG_FILES = [BASE / "config" / "config.yaml", *workflow.config_settings.configfiles]
try:
    CONFIG_OVERRIDES = C.overrides(workflow.config_settings.config)
    CFG = C.load(CONFIG_FILES, CONFIG_OVERRIDES)
except C.ConfigError as e:
    sys.exit(f"pqrep: config error: {e}")
config.clear()
config.update(CFG)
VARIANTS = C.variants(CFG)
RUNS = [run for name, v in VARIANTS.items() for run in C.runs(name, v)]
FAMILIES = sorted(CFG["ablations"])


report: "workflow/report/workflow.rst"  # the report's front page


include: "workflow/rules/common.smk"
include: "workflow/rules/ground_truth.smk"
include: "workflow/rules/learn.smk"
include: "workflow/rules/metrics.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/ablations.smk"
include: "workflow/rules/readings.smk"
include: "workflow/rules/tasks.smk"


# every artefact with a provenance record (with the ground truths, which carry
# their own parameters, the manifest's contents)
ARTEFACTS = (
    [run_path(*run) for run in RUNS]  # a run's record covers its .npz and .csv
    + ["results/tables/metrics.csv", "results/tables/claims.csv"]
    + [f for f in FIGURES if f.endswith(".png")]
    + [f"results/figures/ablation_{fam}.png" for fam in FAMILIES]
    + [f"results/figures/sweep_{fam}.png" for fam in SWEEPS]
    + [f"results/figures/scale_{fam}.png" for fam in SCALES]
    + READINGS_ARTEFACTS
    + (["results/tables/tasks.csv"] if TASK_VARIANTS else [])
)


include: "workflow/rules/audit.smk"


onstart:
    # a job killed while writing leaves only a hidden temporary file (outputs
    # are renamed into place when complete); sweep them before new jobs start
    for partial in Path("results").rglob(".*.tmp"):
        partial.unlink()


rule all:
    input:
        "results/tables/metrics.csv",
        "results/tables/summary.csv",
        "results/tables/claims.csv",
        FIGURES,
        ABLATION_OUTPUTS,
        READINGS_OUTPUTS,
        TASKS_OUTPUTS,
        "results/manifest.json",
    default_target: True
    localrule: True
