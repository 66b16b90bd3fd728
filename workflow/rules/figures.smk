# SPEC section 5: one rule per figure of the paper, drawn from the tables
# (curves) or the snapshots (maps) only.  Restyling one figure = editing its
# entry below, which reruns that rule alone.
PAPER = VARIANTS[C.PAPER]
PAPER_RUN = PAPER["run"]
TABLES = {"summary": "results/tables/summary.csv", "metrics": "results/tables/metrics.csv"}

CURVES = {
    "fig4": ("self", ["pct_learned"], "Figure 4. Learning efficiency by self-learning"),
    "fig5": ("self", ["value_error"], "Figure 5. Averaged value errors by self-learning"),
    "fig7": ("self", ["acc_optimal", "acc_semi"], "Figure 7. Prediction accuracy by self-learning"),
    "fig8": ("directed", ["pct_learned"], "Figure 8. Learning efficiency by directed-learning"),
    "fig9": ("directed", ["value_error"], "Figure 9. Averaged value errors by directed-learning"),
    "fig10": ("directed", ["acc_optimal", "acc_semi"], "Figure 10. Prediction accuracy by directed-learning"),
}
MAPS = {
    "fig6a": ("self", CFG["maps"]["self_episode"], "Figure 6(a). Self-learning"),
    "fig6b": ("directed", CFG["maps"]["directed_episode"], "Figure 6(b). Teacher-directed learning"),
}
# figure 6's rows, top to bottom: ground truth, Q(lambda), PQ
MAP_ALGOS = [a for a in ("qlambda", "pq") if a in PAPER_RUN["algos"]]

FIGURES = []


def figure_labels(fig, title):
    """The report lists figures by their labels, sorted as text: 04, 05, 06a, ... 10."""
    number = fig.removeprefix("fig")
    return {"figure": number.zfill(2 + number[-1].isalpha()), "caption": title}
for fig, (regime, metrics, title) in CURVES.items():
    if regime not in PAPER_RUN["regimes"]:
        continue
    FIGURES += [f"results/figures/{fig}.png", f"results/figures/{fig}.pdf"]

    rule:
        name:
            fig
        localrule: True
        input:
            **TABLES,
        output:
            png=report(f"results/figures/{fig}.png", caption=f"../report/{fig}.rst",
                       category="Figures of the paper", labels=figure_labels(fig, title)),
            pdf=f"results/figures/{fig}.pdf",
            prov=prov(f"results/figures/{fig}.png"),
        params:
            spec={"variant": C.PAPER, "regime": regime, "metrics": metrics, "title": title,
                  "algos": PAPER_RUN["algos"], "n_seeds": len(PAPER_RUN["seeds"])},
            code=CODE["figures"],
        log:
            f"logs/figures/{fig}.log",
        run:
            with job(rule, input, output, params, wildcards, log):
                stages.curves(input.summary, input.metrics, params.spec, output.png, output.pdf)


GRID = make_grid(PAPER["task"]["d_bin"], PAPER["task"]["theta_bin"])
for fig, (regime, episode, title) in MAPS.items():
    if regime not in PAPER_RUN["regimes"]:
        continue
    FIGURES += [f"results/figures/{fig}.png", f"results/figures/{fig}.pdf"]

    rule:
        name:
            fig
        localrule: True
        input:
            truth=f"results/ground_truth/{C.PAPER}.npz",
            runs=[run_path(C.PAPER, regime, a, CFG["maps"]["seed"]) for a in MAP_ALGOS],
        output:
            png=report(f"results/figures/{fig}.png", caption=f"../report/{fig}.rst",
                       category="Figures of the paper", labels=figure_labels(fig, title)),
            pdf=f"results/figures/{fig}.pdf",
            prov=prov(f"results/figures/{fig}.png"),
        params:
            spec={"episode": episode, "title": f"{title} in {episode} episodes, seed {CFG['maps']['seed']}",
                  "labels": [{"qlambda": "Q(λ)", "pq": "PQ"}[a] for a in MAP_ALGOS],
                  "n_d": GRID.n_d, "n_theta": GRID.n_theta},
            code=CODE["figures"],
        log:
            f"logs/figures/{fig}.log",
        run:
            with job(rule, input, output, params, wildcards, log):
                stages.maps(input.truth, input.runs, params.spec, output.png, output.pdf)
