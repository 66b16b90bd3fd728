from pqrep.audit import run_audit
from pqrep.artefacts import save_text
from pqrep.workflow.stages.jobs import script_context

with script_context(snakemake):
    result = run_audit("results", rerun=snakemake.params.rerun)
    save_text(snakemake.output[0], result.report() + "\n")
    if not result.ok:
        raise ValueError(f"audit failed: see {snakemake.output[0]}")
