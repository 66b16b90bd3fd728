# The manifest of every artefact (docs/method.md, Artefacts), and `pqrep
# audit` as a rule (`snakemake audit`; not part of `all`).
from pqrep.workflow.stages.jobs import job

manifest_stage = stage("manifest", "manifest")  # in Snakemake's own process: it reads the fingerprints the jobs took


rule manifest:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        # every job's provenance record; the ground truths carry their own parameters
        prov=[*expand(rules.learn.output.prov, zip, **PLAN.computing(PLAN.computed)), *made_files("prov")],
        truth=expand(rules.ground_truth.output.truth, variant=PLAN.truths),
    output:
        manifest="results/manifest.json",
    params:
        about=ABOUT,
        code=code("manifest"),
    log:
        "logs/manifest.log",
    benchmark:
        "results/benchmarks/manifest/manifest.tsv"
    run:
        with job(rule, input, output, params, wildcards, log):
            manifest_stage(input.prov, input.truth, output.manifest, params.about, str(BASE))


rule audit:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        manifest=rules.manifest.output.manifest,
    output:
        report="logs/audit.txt",
    params:
        rerun=PLAN.cfg["audit_rerun"],
    log:
        "logs/audit.log",
    benchmark:
        "results/benchmarks/audit/audit.tsv"
    conda:
        "../envs/pqrep.yaml"
    script:
        "../scripts/audit.py"
