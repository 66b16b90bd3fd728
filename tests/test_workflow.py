"""The whole workflow on config/test.yaml in a temporary folder; the artefacts
of docs/method.md, "Artefacts" are checked, not just the exit code."""
import json
import re

import numpy as np
import pandas as pd
import pytest
from PIL import Image

from pqrep import layout
from pqrep.workflow import config, plan
from pqrep.measure import scale
from pqrep.measure.aggregate import LONG_COLUMNS, LONG_METRICS, SUMMARY_COLUMNS, SUMMARY_METRICS
from pqrep.measure.metrics import RUN_COLUMNS

from workflow_helpers import ROOT, TEST_CONFIG, snakemake

FIGURES = ["fig4", "fig5", "fig6a", "fig6b", "fig7", "fig8", "fig9", "fig10"]


@pytest.fixture(scope="module")
def cfg():
    return config.load(TEST_CONFIG)


def all_runs(cfg):
    """Every run a table reads, as (variant, regime, algo, seed)."""
    return [(r.variant, r.regime, r.algo, r.seed) for r in plan.build(cfg).runs]


def n_states(variant):
    return round(500 / variant["task"]["d_bin"]) * round(100 / variant["task"]["theta_bin"])


def test_ground_truth_artefacts(done, cfg):
    the_plan = plan.build(cfg)
    # scale_x1 is the paper's setting: its runs are the paper's, it needs no ground truth of its own
    assert "scale_x1" not in the_plan.truths and not (done / "results/ground_truth/scale_x1.npz").exists()
    for name in the_plan.truths:
        variant = the_plan.variants[name]
        S = n_states(variant)
        with np.load(done / f"results/ground_truth/{name}.npz") as z:
            assert z["next"].dtype == np.int64 and z["next"].shape == (S, 4)
            assert z["reward"].dtype == np.float64 and z["reward"].shape == (S, 4)
            assert z["terminal"].dtype == bool and z["terminal"].shape == (S,)
            assert z["V"].shape == (S,) and z["Q"].shape == (S, 4) and z["policy"].dtype == np.int64
            if not name.startswith("slip"):  # with slip, risky states may be worth < 0
                assert (z["V"][~z["terminal"]] > 0).all()
            assert z["next"].min() >= -2


def test_run_artefacts(done, cfg):
    runs = all_runs(cfg)
    # paper: 2 regimes x 2 algos x 2 seeds; beta: 2 variants x 2 seeds;
    # baselines: 3 algos x 2 seeds; noise: 2 algos x 2 seeds; continuous: 1 algo x 2 seeds;
    # scale: 2 variants x 2 algos x 1 seed
    assert len(runs) == 28
    # scale_x1's two runs have the paper's setting: computed once, under the paper's name
    computed = plan.build(cfg).computed
    assert len(computed) == 26 and not any(r.variant == "scale_x1" for r in computed)
    assert not (done / "results/runs/scale_x1").exists()
    K = len(cfg["run"]["checkpoints"])
    variants = config.variants(cfg)
    for variant, regime, algo, seed in [(r.variant, r.regime, r.algo, r.seed) for r in computed]:
        base = done / f"results/runs/{variant}/{regime}/{algo}/seed{seed}"
        S = n_states(variants[variant])
        with np.load(f"{base}.npz") as z:
            assert z["episodes"].tolist() == cfg["run"]["checkpoints"]
            assert z["Q"].shape == (K, S, 4) and z["Q"].dtype == np.float64
            # memory in use: Q and more, growing with the model
            assert z["memory_bytes"].dtype == np.int64 and z["memory_bytes"][0] > S * 4 * 8
            assert (np.diff(z["memory_bytes"]) >= 0).all()
            for key in layout.RUN_COUNTERS:
                assert z[key].dtype == np.int64 and z[key].shape == (K,)
                assert (np.diff(z[key]) >= 0).all()  # cumulative
            assert z["cpu_seconds"].shape == (K,) and (np.diff(z["cpu_seconds"]) >= 0).all()
            assert z["backups"][-1] >= z["steps"][-1] > 0
        table = pd.read_csv(f"{base}.csv")
        assert list(table.columns) == list(RUN_COLUMNS) and len(table) == K


def test_tables(done, cfg):
    runs = all_runs(cfg)
    K = len(cfg["run"]["checkpoints"])
    long = pd.read_csv(done / "results/tables/metrics.csv")
    assert list(long.columns) == list(LONG_COLUMNS)
    assert len(long) == len(runs) * K * len(LONG_METRICS)
    summary = pd.read_csv(done / "results/tables/summary.csv")
    assert list(summary.columns) == list(SUMMARY_COLUMNS)
    groups = {(v, r, a) for v, r, a, _ in runs}
    assert len(summary) == len(groups) * K * len(SUMMARY_METRICS)
    # a shared run's rows stand under each variant's name, with the same values
    shared = long[(long.regime == "directed") & (long.algo == "pq") & (long.seed == 0)]
    x1, paper = (shared[shared.variant == v].drop(columns="variant").reset_index(drop=True)
                 for v in ("scale_x1", "paper"))
    assert len(x1) == K * len(LONG_METRICS) and x1.equals(paper)
    # the summary's mean is the mean over seeds of metrics.csv
    row = summary[(summary.variant == "paper") & (summary.regime == "directed") & (summary.algo == "pq")
                  & (summary.episode == 80) & (summary.metric == "pct_learned")].iloc[0]
    seeds = long[(long.variant == "paper") & (long.regime == "directed") & (long.algo == "pq")
                 & (long.episode == 80) & (long.metric == "pct_learned")].value
    assert row.n == 2 and row["mean"] == pytest.approx(seeds.mean(), abs=1e-15)
    assert row.ci_low <= row["mean"] <= row.ci_high
    # what the paper shows on a small scale too: under directions PQ learns more states
    last = summary[(summary.variant == "paper") & (summary.regime == "directed")
                   & (summary.episode == 80) & (summary.metric == "pct_learned")].set_index("algo")
    assert last.loc["pq", "mean"] > last.loc["qlambda", "mean"]


def test_figures_are_valid_png_and_pdf(done):
    extra = [f"{kind}_{fam}" for kind in ("ablation", "compute")
             for fam in ("beta", "baselines", "noise", "continuous", "scale")]
    drawn = sorted(p.stem for p in (done / "results/figures").glob("*.png"))
    assert set(FIGURES + extra + ["sweep_beta", "sweep_noise", "sweep_continuous", "scale_scale"]) <= set(drawn)
    for name in drawn:
        # the PNG decodes whole, and is the PDF's one page drawn at the 150 dpi
        # the figures are saved at (a page's size in points, 72 to the inch)
        with Image.open(done / f"results/figures/{name}.png") as png:
            png.load()
            width, height = png.size
        pdf = (done / f"results/figures/{name}.pdf").read_bytes()
        assert pdf[:5] == b"%PDF-" and pdf.rstrip().endswith(b"%%EOF")
        assert len(re.findall(rb"/Type /Page\b", pdf)) == 1, name
        box = re.search(rb"/MediaBox \[\s*0 0 ([\d.]+) ([\d.]+)\s*\]", pdf)
        assert abs(width - float(box[1]) * 150 / 72) <= 1 and abs(height - float(box[2]) * 150 / 72) <= 1, name
    beta = pd.read_csv(done / "results/tables/ablation_beta.csv")
    # the paper's pq runs are the reference, beside the two beta variants
    assert sorted(set(beta.variant)) == ["beta_0.1", "beta_0.5", "paper"] and set(beta.algo) == {"pq"}
    base = pd.read_csv(done / "results/tables/ablation_baselines.csv")
    assert sorted(set(zip(base.variant, base.algo))) == [
        ("baselines", "dyna_q"), ("baselines", "psweep"), ("baselines", "q"), ("paper", "pq")]


def test_scale_table(done):
    t = pd.read_csv(done / "results/tables/scale_scale.csv")
    assert list(t.columns) == list(scale.COLUMNS)
    assert sorted(zip(t.algo, t.states)) == [("pq", 400), ("pq", 1600), ("qlambda", 400), ("qlambda", 1600)]
    assert (t.episode == 80).all() and (t.cpu_seconds > 0).all()
    for _, rows in t.groupby("algo"):  # each learner's exponent, from its own two points
        x = rows.sort_values("states")
        k = np.log(x.memory_mb.iloc[1] / x.memory_mb.iloc[0]) / np.log(4)
        assert rows.memory_exponent.nunique() == 1 and rows.memory_exponent.iloc[0] == pytest.approx(k)
    # Q(lambda)'s arrays are all tables over the states: memory exactly x4 for 4x the states
    ql = t[t.algo == "qlambda"].sort_values("states")
    assert ql.memory_mb.iloc[1] == pytest.approx(4 * ql.memory_mb.iloc[0])


def test_report(done):
    html = (done / "results/report.html").read_text(errors="replace")
    assert "fig4.png" in html and "summary.csv" in html


def test_nothing_to_do_after_a_run(done):
    p = snakemake(done, "-n")
    assert "Nothing to be done" in p.stdout + p.stderr


def test_lint_is_clean():
    p = snakemake(ROOT, "--lint", check=False)
    assert p.returncode == 0 and "in a good condition" in p.stdout + p.stderr, p.stdout + p.stderr


def test_every_computing_job_leaves_a_benchmark_outside_the_manifest(done, cfg):
    built = plan.build(cfg)
    found = {str(p.relative_to(done)) for p in (done / layout.BENCHMARKS).rglob("*") if p.is_file()}
    bench = layout.BENCHMARKS
    runs = {f"{bench}/learn/{r.variant}/{r.regime}/{r.algo}/seed{r.seed}.tsv" for r in built.computed}
    figures = {f"{bench}/curve_figure/{f}.tsv" for f in built.curves} | {f"{bench}/map_figure/{f}.tsv" for f in built.maps}
    families = {f"{bench}/{kind}/{f}.tsv" for kind, names in (("ablation", built.drawn), ("sweep", built.sweeps),
                                                              ("scale", built.scales)) for f in names}
    tables = {f"{bench}/variant_tables/{v}.tsv" for v in built.tabled}
    single = {f"{bench}/{r}/{r}.tsv" for r in ("aggregate", "claims", "diagnosis", "article", "article_pdf", "manifest")}
    # each of the 26 computed runs, each figure and family job, each variant's tables
    # and each rule of one job
    assert found == runs | figures | families | tables | single and len(found) == 26 + 8 + 9 + 8 + 6
    bench = pd.read_csv(done / f"{bench}/learn/paper/self/pq/seed0.tsv", sep="\t")
    assert len(bench) == 1 and bench["s"].iloc[0] > 0 and {"cpu_time", "max_rss"} <= set(bench.columns)
    manifest = json.loads((done / layout.MANIFEST).read_text())
    assert not [p for p in manifest["artefacts"] if p.startswith(layout.BENCHMARKS)]
