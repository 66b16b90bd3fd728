# The manifest of every artefact (docs/method.md, Artefacts), and `pqrep
# audit` as a rule (`snakemake audit`; not part of `all`).
from pqrep.workflow.stages.jobs import job

R = PLAN.rules["manifest"]
manifest_stage = R.call  # in Snakemake's own process: it reads the fingerprints the jobs took


rule manifest:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        **R.inputs,
    output:
        **record_outputs(R),
    params:
        about=ABOUT,
        code=R.code,
    log:
        R.log,
    benchmark:
        R.benchmark
    run:
        with job(rule, input, output, params, wildcards, log):
            manifest_stage(input.prov, input.truth, output.manifest, params.about, str(BASE))


R = PLAN.rules["audit"]


rule audit:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        **R.inputs,
    output:
        **record_outputs(R),
    params:
        rerun=PLAN.cfg["audit_rerun"],
    log:
        R.log,
    benchmark:
        R.benchmark
    conda:
        "../envs/pqrep.yaml"
    script:
        "../scripts/audit.py"
