# The manifest of every artefact (docs/method.md, Artefacts), and `pqrep
# audit` as a rule (`snakemake audit`; not part of `all`).
from pqrep.layout import truth_path
from pqrep.provenance import provenance_path
from pqrep.workflow.stages import lazy
from pqrep.workflow.stages.jobs import job

manifest_stage = lazy("manifest")


rule manifest:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        prov=[provenance_path(p) for p in PLAN.artefacts()],
        truth=[truth_path(v) for v in PLAN.truths],
    output:
        "results/manifest.json",
    params:
        about=ABOUT,
        code=PLAN.code("manifest"),
    log:
        "logs/manifest.log",
    run:
        with job(rule, input, output, params, wildcards, log):
            manifest_stage.manifest(input.prov, input.truth, output[0], params.about)


rule audit:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        "results/manifest.json",
    output:
        "logs/audit.txt",
    params:
        rerun=PLAN.cfg["audit_rerun"],
    log:
        "logs/audit.log",
    conda:
        "../envs/pqrep.yaml"
    script:
        "../scripts/audit.py"
