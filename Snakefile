# pqrep: one command replicates every figure of PQ-learning (Zhu & Levinson).
#
#   snakemake --cores all                                 # config/config.yaml: the paper
#   snakemake --cores all --configfile config/config.yaml config/studies/*.yaml  # every study
#   snakemake --cores all --config gamma=0.95             # one value changed
#
# The config files are read again by pqrep.workflow.config (a safe YAML
# loader that refuses a key given twice), merged in order as Snakemake merges
# them (their studies united: a family declared twice stops with one line),
# the --config values put on top, and validated against
# workflow/schemas/config.schema.yaml before any job starts.  The plan
# (pqrep.workflow.plan) is built once from it.  Each rule in workflow/rules/
# writes its files; the plan says which jobs the config asks for and what
# each reads (its parameters, the runs a table or figure reads).
import os
import sys
from pathlib import Path

from snakemake.utils import min_version

min_version("9.0")

BASE = Path(workflow.basedir)
sys.path.insert(0, str(BASE / "src"))
os.environ.setdefault("NUMBA_CACHE_DIR", str(BASE / ".numba_cache"))
os.environ.setdefault("SOURCE_DATE_EPOCH", "0")  # byte-stable figures
# jobs import pqrep from this checkout first, whatever else is installed
os.environ.update(PYTHONPATH=os.pathsep.join(p for p in (str(BASE / "src"), os.environ.get("PYTHONPATH")) if p))

from pqrep import layout  # noqa: E402
from pqrep.layout import PAPER  # noqa: E402
from pqrep.errors import Error  # noqa: E402
from pqrep.workflow import config as configuration  # noqa: E402
from pqrep.workflow import config_files  # noqa: E402
from pqrep.workflow import plan as planning  # noqa: E402


configfile: str(BASE / "config" / "config.yaml")  # the default; --configfile FILE ... selects others


# Snakemake has merged its own `config` already; it is replaced by the validated
# one, read from the default file, those given and the user's own studies (config/local/)
CONFIG_FILES = configuration.workflow_files(workflow.config_settings.configfiles)
try:
    CONFIG_OVERRIDES = configuration.overrides(workflow.config_settings.config)
    PLAN = planning.build(configuration.load(CONFIG_FILES, CONFIG_OVERRIDES))
except configuration.ConfigError as e:
    sys.exit(f"pqrep: config error: {e}")
except Error as e:
    sys.exit(f"pqrep: plan error: {e}")
config.clear()
config.update(PLAN.cfg)
if workflow.is_main_process:  # a local run: its stages in as many worker processes as cores
    from pqrep.learners import registry  # noqa: E402
    from pqrep.workflow.stages import workers  # noqa: E402

    try:  # each worker knows the learners this config adds (learner_files)
        workers.configure(workflow.resource_settings.cores or 1, setup=(registry.add, (registry.added_files(),)))
    except Error as e:
        sys.exit(f"pqrep: {e}")
# the manifest's parameter: the config files from the checkout's root on
# (config/...; a file outside it by its absolute path), so that moving the
# checkout reruns nothing
ABOUT = {"config_files": [config_files.relative_to_checkout(f, BASE) for f in CONFIG_FILES],
         "config_overrides": CONFIG_OVERRIDES, "config": PLAN.cfg}


report: "workflow/report/workflow.rst"  # the report's front page


wildcard_constraints:
    **planning.wildcards(),


include: "workflow/rules/common.smk"
include: "workflow/rules/ground_truth.smk"
include: "workflow/rules/learn.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/ablations.smk"
include: "workflow/rules/tasks.smk"
include: "workflow/rules/readings.smk"
include: "workflow/rules/explorer.smk"
include: "workflow/rules/claims.smk"
include: "workflow/rules/diagnosis.smk"
include: "workflow/rules/article.smk"
include: "workflow/rules/audit.smk"


onstart:
    # a job killed while writing leaves only a hidden temporary file (outputs
    # are renamed into place when complete); sweep them before new jobs start
    for partial in Path(layout.RESULTS).rglob(".*.tmp"):
        partial.unlink()


rule all:
    input:
        made_files(),  # every job each .smk file names with made()
        rules.manifest.output.manifest,
    default_target: True
    localrule: True
