# pqrep: one command replicates every figure of PQ-learning (Zhu & Levinson).
#
#   snakemake --cores all                                  # config/config.yaml
#   snakemake --cores all --config file=config/test.yaml   # another config
#
# The config is read by pqrep.config with a safe YAML loader and validated
# against workflow/schemas/config.schema.yaml before any job starts.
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

CONFIG_FILE = Path(config.get("file", BASE / "config" / "config.yaml"))
try:
    CFG = C.load(CONFIG_FILE)
except C.ConfigError as e:
    sys.exit(f"pqrep: config error: {e}")
VARIANTS = C.variants(CFG)
RUNS = [run for name, v in VARIANTS.items() for run in C.runs(name, v)]
FAMILIES = sorted(CFG["ablations"])


include: "workflow/rules/common.smk"
include: "workflow/rules/ground_truth.smk"
include: "workflow/rules/learn.smk"
include: "workflow/rules/metrics.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/ablations.smk"


# every artefact with a provenance record (with the ground truths, which carry
# their own parameters, the manifest's contents)
ARTEFACTS = (
    [run_path(*run, ext=ext) for run in RUNS for ext in ("npz", "csv")]
    + ["results/tables/metrics.csv", "results/tables/claims.csv"]
    + [f for f in FIGURES if f.endswith(".png")]
    + [f"results/figures/ablation_{fam}.png" for fam in FAMILIES]
    + [f"results/figures/sweep_{fam}.png" for fam in SWEEPS]
    + [f"results/figures/scale_{fam}.png" for fam in SCALES]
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
        "results/manifest.json",
    default_target: True
    localrule: True
