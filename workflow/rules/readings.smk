# SPEC section 8: a reading search, when the config declares one (readings:):
# every reading judged on claims 1 to 6 from the summary, by the claims
# table's own functions; its run settings are the ablation families
# readings_pq and readings_qlambda (config.reading_plan).

READINGS_OUTPUTS = []
if "readings" in CFG:
    READINGS, ASSIGNMENT, _ = C.reading_plan(CFG)
    READING_PLAN = {"readings": READINGS, "assignment": ASSIGNMENT,
                    "run_decisions": list(CFG["readings"]["decisions"]),
                    "decisions": list(CFG["readings"]["decisions"]) + list(CFG["readings"].get("measures", {}))}
    READINGS_OUTPUTS = ["results/tables/readings.csv", "results/tables/readings_summary.csv",
                        "results/tables/readings_summary.md", "results/tables/readings_shares.csv",
                        "results/tables/reading_variants.csv", "results/figures/readings.png",
                        "results/figures/readings.pdf"]

    rule readings:
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            summary="results/tables/summary.csv",
        output:
            table="results/tables/readings.csv",
            summary=report("results/tables/readings_summary.csv", caption="../report/readings.rst",
                           category="Readings", labels={"shows": "per claim: readings that hold"}),
            md="results/tables/readings_summary.md",
            landing="results/tables/readings_landing.html",
            shares="results/tables/readings_shares.csv",
            variants="results/tables/reading_variants.csv",
            png=report("results/figures/readings.png", caption="../report/readings.rst",
                       category="Readings", labels={"shows": "specification curves"}),
            pdf="results/figures/readings.pdf",
            prov=prov("results/tables/readings.csv"),
        params:
            plan=READING_PLAN,
            code=code("readings.py", "readings_judge.py", "claims.py", "figures.py", "stages.py"),
        log:
            "logs/readings.log",
        run:
            with job(rule, input, output, params, wildcards, log):
                stages.readings(input.summary, params.plan, output)
