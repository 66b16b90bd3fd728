# SPEC section 6 and 7: the claims table, the manifest of every artefact, and
# `pqrep audit` as a rule (`snakemake audit`; not part of `all`).


rule claims:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        summary="results/tables/summary.csv",
        tasks=TASK_TABLES,
        readings=READINGS_SUMMARY,
    output:
        csv=report("results/tables/claims.csv", caption="../report/claims.rst", category="Claims",
                   labels={"table": "the same, as CSV"}),
        md="results/tables/claims.md",
        html=report("results/tables/claims.html", caption="../report/claims.rst", category="Claims",
                    labels={"table": "the paper's claims, with verdicts"}),
        landing="results/tables/claims_landing.html",
        prov=prov("results/tables/claims.csv"),
    params:
        states=STATES,
        code=code("claims.py", "scale.py", "config.py", "stages.py", "tasks_table.py", "readings_judge.py"),
    log:
        "logs/claims.log",
    run:
        with job(rule, input, output, params, wildcards, log):
            stages.claims(input.summary, params.states, output, input.tasks, input.readings)


rule manifest:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        prov=[prov(p) for p in ARTEFACTS],
        truth=[f"results/ground_truth/{v}.npz" for v in VARIANTS],
    output:
        "results/manifest.json",
    params:
        about={"repo": str(BASE), "config_files": [str(Path(f).resolve()) for f in CONFIG_FILES],
               "config_overrides": CONFIG_OVERRIDES, "config": CFG},
        code=code("provenance.py", "stages.py"),
    log:
        "logs/manifest.log",
    run:
        with job(rule, input, output, params, wildcards, log):
            stages.manifest(input.prov, input.truth, output[0], params.about)


rule audit:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        "results/manifest.json",
    output:
        "logs/audit.txt",
    params:
        rerun=CFG["audit_rerun"],
    log:
        "logs/audit.log",
    conda:
        ENV
    script:
        "../scripts/audit.py"
