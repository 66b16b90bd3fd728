# SPEC section 6 and 7: the claims table, the manifest of every artefact, and
# `pqrep audit` as a rule (`snakemake audit`; not part of `all`).


rule claims:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        summary="results/tables/summary.csv",
    output:
        csv=report("results/tables/claims.csv", caption="../report/claims.rst", category="Claims"),
        md="results/tables/claims.md",
        prov=prov("results/tables/claims.csv"),
    params:
        states=STATES,
        code=code("claims.py", "scale.py", "config.py", "stages.py"),
    log:
        "logs/claims.log",
    run:
        with job(rule, input, output, params, wildcards, log):
            stages.claims(input.summary, params.states, output.csv, output.md)


rule manifest:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        prov=[prov(p) for p in ARTEFACTS],
        truth=[f"results/ground_truth/{v}.npz" for v in VARIANTS],
    output:
        "results/manifest.json",
    params:
        about={"repo": str(BASE), "config_file": str(CONFIG_FILE.resolve()), "config": CFG},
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
        config_file=str(CONFIG_FILE.resolve()),
        rerun=config.get("audit_rerun", 2),
    log:
        "logs/audit.log",
    conda:
        ENV
    script:
        "../scripts/audit.py"
