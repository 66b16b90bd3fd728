# SPEC section 8: a reading search, when the config declares one (readings:):
# every reading judged on claims 1 to 6 from the summary, by the claims
# table's own functions; its run settings are the ablation families
# readings_pq and readings_qlambda (config.reading_plan).

READINGS_OUTPUTS = []
READINGS_ARTEFACTS = []  # the outputs whose provenance records the manifest reads
READINGS_SUMMARY = ["results/tables/readings_summary.csv"] if "readings" in CFG else []  # for the claims
if "readings" in CFG:
    READINGS, ASSIGNMENT, _ = C.reading_plan(CFG)
    READING_PLAN = {"readings": READINGS, "assignment": ASSIGNMENT,
                    "run_decisions": list(CFG["readings"]["decisions"]),
                    "decisions": list(CFG["readings"]["decisions"]) + list(CFG["readings"].get("measures", {})),
                    "measures": CFG["readings"].get("measures", {})}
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

    BEST = ["fig4", "fig5", "fig6a", "fig6b", "fig7", "fig8", "fig9", "fig10"]
    READINGS_OUTPUTS += [f"results/figures/best/{f}.png" for f in BEST]
    READINGS_ARTEFACTS = ["results/tables/readings.csv", "results/figures/best/fig4.png"]
    MAP_SEED = CFG["maps"]["seed"]

    rule best_reading:
        # the paper's figures from the runs of the reading holding the most claims
        localrule: True
        input:
            **TABLES,
            table="results/tables/readings.csv",
            # the seed-0 snapshots of every reading variant, for figure 6
            runs=sorted({run_path(v, r, a, MAP_SEED) for chosen in ASSIGNMENT for a, v in chosen.items()
                         for r in PAPER_RUN["regimes"]}),
            truths=sorted({f"results/ground_truth/{v}.npz" for chosen in ASSIGNMENT for v in chosen.values()}),
        output:
            figures=[report(f"results/figures/best/{f}.png", category="Readings",
                            labels={"shows": f"best reading: {f}"}) for f in BEST],
            pdfs=[f"results/figures/best/{f}.pdf" for f in BEST],
            name="results/figures/best/reading.txt",
            prov=prov("results/figures/best/fig4.png"),
        params:
            plan={**READING_PLAN, "curves": {f: c for f, c in CURVES.items()},
                  "maps": {f: m for f, m in MAPS.items()}, "seed": MAP_SEED,
                  "n_seeds": len(PAPER_RUN["seeds"]), "grid": [GRID.n_d, GRID.n_theta]},
            code=code("readings_judge.py", "figures.py", "stages.py"),
        log:
            "logs/best_reading.log",
        run:
            with job(rule, input, output, params, wildcards, log):
                stages.best_reading(input.summary, input.metrics, input.table, params.plan,
                                    "results/figures/best")
