"""The reading search of docs/method.md, "Readings": its declaration, its expansion into shared
run settings, and a tiny search run end to end on the test grid."""
import re

import pandas as pd
import pytest
import yaml

from pqrep.workflow import config
from pqrep.workflow import readings
from pqrep.audit import run_audit
from pqrep.cli import main

from workflow_helpers import ROOT, TEST_CONFIG, forked_snakemake, shared, snakemake

TINY = ROOT / "config" / "test_readings.yaml"


def tiny_cfg(**change):
    raw = config.merge(config.merge(config.read(config.DEFAULT_FILE), config.read(TEST_CONFIG)), config.read(TINY))
    raw["readings"].update(change)
    return config.validate(raw)


def test_the_full_space_of_spec_8():
    cfg = config.load(config.workflow_files([ROOT / "config" / "studies" / "readings.yaml"]))
    readings, assignment, families = config.reading_plan(cfg)
    # gamma, alpha, beta, explore, start, trace, lambda, error, semi
    assert len(readings) == 3 * 2 * 4 * 2 * 2 * 2 * 2 * 3 * 2 == 2304
    # 96 PQ and 96 Q(lambda) run settings, the paper variant's among them
    assert len({a["pq"] for a in assignment}) == 96 and len({a["qlambda"] for a in assignment}) == 96
    assert len(families["pq"]) == 95 and len(families["qlambda"]) == 95
    assert readings[0] == {"gamma": "0.9", "alpha": "0.5", "beta": "0.2", "explore": "others",
                           "start": "ground", "trace": "watkins", "lambda": "0.9", "error": "q",
                           "semi": "exceeds"}
    assert assignment[0] == {"pq": "paper", "qlambda": "paper"}  # the spec reading is the paper's runs
    # Q(lambda) ignores beta, PQ the trace: readings that differ only there share runs
    by = {tuple(r.values()): a for r, a in zip(readings, assignment)}
    spec = tuple(readings[0].values())
    assert by[spec[:2] + ("0.02",) + spec[3:]]["qlambda"] == "paper"
    assert by[spec[:5] + ("naive", "0.9", "q", "exceeds")]["pq"] == "paper"
    assert by[spec[:6] + ("1.0", "q", "exceeds")]["pq"] == "paper"  # PQ ignores lambda too
    # 3 ground truths: gamma alone changes the task's values
    variants = config.variants(cfg)
    assert len({(str(v["task"] | {"start": None}), v["gamma"]) for v in variants.values()}) == 3


def test_an_exclusion_removes_exactly_its_readings():
    spec = tiny_cfg()["readings"]
    everything = readings.expand({**spec, "exclude": []})
    kept = readings.expand(spec)
    gone = [r for r in everything if r not in kept]
    assert len(everything) == 16 and len(kept) == 12
    assert gone == [r for r in everything if r["gamma"] == "0.95" and r["beta"] == "0.1"]


@pytest.mark.parametrize("change, words", [
    ({"exclude": [{"gama": "0.9"}]}, "readings.exclude[0]: unknown decision 'gama'"),
    ({"exclude": [{"gamma": "0.8"}]}, "readings.exclude[0]: gamma has no option '0.8'"),
    ({"decisions": {"beta": {"0.2": {}}}}, "readings.decisions.beta.0.2: sets no config path"),
    ({"decisions": {"beta": {"0.2": {"learners.pq.betta": 0.2}}}}, "unknown parameter 'learners.pq.betta'"),
    ({"decisions": {"beta": {}}}, "readings.decisions.beta: no option"),
    ({"exclude": [{"gamma": "0.9"}, {"gamma": "0.95"}]}, "readings: every reading is excluded"),
])
def test_a_bad_declaration_stops_with_one_line(tmp_path, capsys, change, words):
    spec = yaml.safe_load(TINY.read_text())
    spec["readings"].update(change)
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(spec))
    assert main(["validate", str(TEST_CONFIG), str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err
    p = forked_snakemake(tmp_path / "work", "-n", "--configfile", str(TEST_CONFIG), str(bad))
    lines = [line for line in p.stderr.splitlines() if line.startswith("pqrep:")]
    assert p.returncode != 0 and len(lines) == 1 and words in lines[0]


@pytest.fixture(scope="session")
def searched(tmp_path_factory, worker_id, kernels):
    with shared(tmp_path_factory, worker_id, "readings") as (work, made):
        if not made:
            # the search alone on the test grid: test.yaml's own families and claims set aside
            p = snakemake(work, "--cores", "2", "--configfile", str(TEST_CONFIG), str(TINY),
                          "--config", "ablations={}", "claims={}", config=None)
            assert p.returncode == 0
    return work


# what each claim's verdict reads, by the paper's claims: the decisions of the
# tiny search (gamma, beta, trace; error a measure) that can change it
TINY_DEPENDS = {1: ["gamma", "beta"], 2: ["gamma", "trace"], 3: ["gamma", "beta", "trace", "error"],
                4: ["gamma", "beta", "trace"], 5: ["gamma", "beta", "error"], 6: ["gamma", "beta"]}


def own_readings(full, names):
    """The distinct projections of the full readings on `names`, in order."""
    return list(dict.fromkeys(tuple(r[d] for d in names) for r in full))


def test_tiny_search_end_to_end(searched, done):
    t = pd.read_csv(searched / "results/tables/readings.csv", dtype=str, keep_default_na=False)
    full = readings.expand(tiny_cfg()["readings"])
    assert len(full) == 12 and list(t.columns[:4]) == ["gamma", "beta", "trace", "error"]
    summary = pd.read_csv(searched / "results/tables/readings_summary.csv", keep_default_na=False)
    for cid, names in TINY_DEPENDS.items():
        rows = t[t.claim == str(cid)]
        # each claim's rows are its own readings, once each; the rest of its cells empty
        assert [tuple(r) for r in rows[names].itertuples(index=False)] == own_readings(full, names)
        others = [d for d in ("gamma", "beta", "trace", "error") if d not in names]
        assert (rows[others] == "").all().all()
        s = summary[summary.claim == cid].iloc[0]
        assert s.decisions == " ".join(names) and s.readings == len(rows)
        assert s.holds + s.partly + s["does not hold"] + s["not measured"] == len(rows)
        # stated: trace watkins, error q; the default reading is the first options'
        text = rows[(rows.get("trace", "") != "naive") & (rows.get("error", "") != "v")]
        assert s["consistent readings"] == len(text) == (rows.consistent == "True").sum()
        default = rows[rows.default == "True"]
        assert len(default) == 1 and default[names].iloc[0].tolist() == [full[0][d] for d in names]
        assert s["default verdict"] == default.verdict.iloc[0]
    assert [len(own_readings(full, n)) for n in TINY_DEPENDS.values()] == [3, 4, 12, 6, 6, 3]
    variants = pd.read_csv(searched / "results/tables/reading_variants.csv", dtype=str, keep_default_na=False)
    # Q(lambda) ignores beta, PQ the trace
    assert (variants[variants.algo == "qlambda"].beta == "").all()
    assert (variants[variants.algo == "pq"].trace == "").all()
    assert len(variants) == 3 + 4
    png = (searched / "results/figures/readings.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000
    # the paper's figures from the runs of the full reading holding the most claims,
    # each claim read at its own row for that reading's options
    held = [sum(t[(t.claim == str(c)) & (t[n] == pd.Series([r[d] for d in n], index=n)).all(axis=1)]
                .verdict.eq("holds").sum() for c, n in TINY_DEPENDS.items()) for r in full]
    best = max(range(len(full)), key=lambda k: (held[k], -k))
    name = (searched / "results/figures/best/reading.txt").read_text()
    assert name.startswith(f"reading {best}: ") and f"holds {held[best]} of 6" in name
    for fig in ("fig4", "fig5", "fig6a", "fig6b", "fig7", "fig8", "fig9", "fig10"):
        assert (searched / f"results/figures/best/{fig}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # the search's claims table says, per claim, how many of its readings it holds
    # under and which reading comes closest to the middle of its rule's thresholds
    claims = pd.read_csv(searched / "results/tables/claims.csv", keep_default_na=False)
    stats_all = pd.read_csv(searched / "results/tables/readings.csv", dtype={"gamma": str, "beta": str},
                            keep_default_na=False)
    for row in claims[claims.id <= 6].to_dict("records"):
        s = summary[summary.claim == row["id"]].iloc[0]
        assert row["readings"] == f"holds under {s.holds} of {s.readings} ({s.partly} partly)"
        stats = stats_all[(stats_all.claim == row["id"]) & (stats_all.statistic != "")]
        if stats.empty:
            assert row["closest reading"] == ""
            continue
        middle = {1: 0.5, 2: 0.5, 3: 0.08, 4: 0.0, 5: 0.2, 6: 0.01}[row["id"]]
        closest = stats.loc[(stats.statistic.astype(float) - middle).abs().idxmin()]
        assert row["closest reading"].startswith(
            ", ".join(f"{d}={closest[d]}" for d in TINY_DEPENDS[row["id"]]) + " (statistic")
    assert (claims[claims.id > 6].readings == "").all()


def test_the_spec_reading_is_the_claims_table(searched, done):
    """Judged by the same functions on the same runs: the default reading's
    verdicts and figures are the claims table's, word for word."""
    t = pd.read_csv(searched / "results/tables/readings.csv", keep_default_na=False)
    claims = pd.read_csv(done / "results/tables/claims.csv", keep_default_na=False)
    spec = t[t.default.astype(str) == "True"].sort_values("claim")
    assert (spec.reading == 0).all()
    paper = claims[claims.id <= 6].sort_values("id")
    assert spec.verdict.tolist() == paper.verdict.tolist()
    assert spec.measured.tolist() == paper.measured.tolist()


def test_a_measure_option_reads_the_metric_the_config_names(searched, done):
    """error v (readings.measures: value_error_v) under the spec's run decisions:
    claim 5's statistic is PQ's directed value_error_v of the paper's runs."""
    t = pd.read_csv(searched / "results/tables/readings.csv", dtype={"gamma": str, "beta": str},
                    keep_default_na=False)
    row = t[(t.gamma == "0.9") & (t.beta == "0.2") & (t.error == "v") & (t.claim == 5)]
    assert len(row) == 1 and row.trace.item() == ""  # claim 5 reads no Q(lambda): trace makes no reading
    s = pd.read_csv(done / "results/tables/summary.csv")
    want = s[(s.variant == "paper") & (s.regime == "directed") & (s.algo == "pq")
             & (s.episode == 80) & (s.metric == "value_error_v")]["mean"].item()
    assert float(row.episode.item()) == 80 and float(row.statistic.item()) == pytest.approx(want, abs=1e-12)


def test_the_search_passes_the_audit(searched):
    audit = run_audit(searched / "results")
    assert audit.ok, audit.report()


def test_variance_shares_by_hand():
    """A full 2 x 2 factorial whose statistic is 10 * A + B: A's options move it
    by 10, B's by 1, so A holds 100 / 101 of the variance and B 1 / 101."""
    from pqrep.judge.readings import shares
    rows = [{"A": a, "B": b, "claim": 1, "statistic": 10 * a + b, "verdict": "holds" if a else "partly"}
            for a in (0, 1) for b in (0, 1)]
    sh = shares(pd.DataFrame(rows), ["A", "B"])
    share = sh.groupby("decision").variance_share.first()
    assert share["A"] == pytest.approx(100 / 101) and share["B"] == pytest.approx(1 / 101)
    holds = sh.set_index(["decision", "option"]).holds
    assert holds[("A", 1)] == 1.0 and holds[("A", 0)] == 0.0 and holds[("B", 0)] == 0.5


def test_a_claim_that_holds_under_no_reading_says_why():
    """Claim 2 never holds: its highest learned share is below the rule's band;
    the steps it took say whether they alone rule it out.  Claim 6: the fewest
    lowering writes of any reading."""
    from pqrep.judge.readings import summary_table
    base = {"low": 0.0, "high": 0.1, "measured": "", "consistent": True}
    rows = [{**base, "gamma": g, "claim": 2, "reading": k, "episode": 1280, "statistic": 0.01 * (k + 1),
             "steps": steps, "verdict": "does not hold", "default": k == 0}
            for k, (g, steps) in enumerate([("0.9", 1500.0), ("0.99", 2500.0)])]
    rows += [{**base, "gamma": g, "claim": 6, "reading": k, "episode": 5120, "statistic": share, "steps": 1.0,
              "verdict": "partly", "default": k == 0}
             for k, (g, share) in enumerate([("0.9", 0.004), ("0.99", 0.002)])]
    brief, _ = summary_table(pd.DataFrame(rows), ["gamma"], {2: "half", 6: "monotone"}, 10_000)
    why = brief.set_index("claim")["why it holds under none"]
    assert why[2] == ("under every reading Q(λ) had learned at most 2.0% of the states by episode 1,280 (the "
                      "rule asks 35%-65%); it took at most 2,500 environment steps (mean over seeds), enough to "
                      "visit at most 25% of the 10,000 states, so too few steps rule it out")
    assert why[6] == ("under every reading some write lowers a value whose Q* > 0: at least 0.200% of PQ's "
                      "backups (the rule holds only at none)")
    brief = brief.set_index("claim")
    assert brief.loc[2, "default verdict"] == "does not hold" and brief.loc[6, "consistent readings"] == 2


def test_each_claim_is_counted_over_the_decisions_it_reads():
    """SPEC 8's space: claim 1 reads PQ's learned share (gamma, alpha, beta,
    explore, start: 96 readings), claim 2 Q(lambda)'s (no beta; trace and
    lambda: 96), claim 3 both learners' value errors (no semi: 1,152), claim 4
    both accuracies (no error, with semi: 768), claim 5 PQ's directed error
    and semi-optimal accuracy (576), claim 6 PQ's writes (96); consistent with
    the text: explore others, start ground, trace watkins, error q or greedy,
    semi exceeds."""
    from pqrep.judge import readings as judge_readings
    cfg = config.load(config.workflow_files([ROOT / "config" / "studies" / "readings.yaml"]))
    full, assignment, _ = config.reading_plan(cfg)
    spec = cfg["readings"]
    run = list(spec["decisions"])
    ignores = judge_readings.ignored(full, assignment, run)
    assert ignores == {"pq": {"trace", "lambda"}, "qlambda": {"beta"}}
    pq = ["gamma", "alpha", "beta", "explore", "start"]
    want = {1: pq, 2: ["gamma", "alpha", "explore", "start", "trace", "lambda"], 3: run + ["error"],
            4: run + ["semi"], 5: pq + ["error", "semi"], 6: pq}
    for cid, names in want.items():
        assert judge_readings.depends_on(cid, ignores, run, spec["measures"]) == names
    counts = [len(own_readings(full, n)) for n in want.values()]
    assert counts == [96, 96, 1152, 768, 576, 96]
    stated = spec["stated"]
    text = [sum(judge_readings.consistent(dict(zip(n, r)), stated) for r in own_readings(full, n))
            for n in want.values()]
    # gamma 3 x alpha 2 x beta 4 (x lambda 2) (x error 2 of 3) (x semi 1 of 2), the stated options one each
    assert text == [24, 12, 96, 48, 48, 24]


def test_consistent_and_held_by_reading_by_hand():
    from pqrep.judge.readings import consistent, held_by_reading
    stated = {"error": ["q", "greedy"], "trace": ["watkins"]}
    assert consistent({"gamma": "0.99", "error": "greedy", "trace": ""}, stated)
    assert not consistent({"gamma": "0.9", "error": "v"}, stated)
    assert not consistent({"trace": "naive", "error": ""}, stated)
    full = [{"a": a, "b": b} for a in ("x", "y") for b in ("u", "v")]
    table = pd.DataFrame([
        {"a": "x", "b": "", "claim": 1, "verdict": "holds"},
        {"a": "y", "b": "", "claim": 1, "verdict": "partly"},
        {"a": "x", "b": "u", "claim": 2, "verdict": "does not hold"},
        {"a": "x", "b": "v", "claim": 2, "verdict": "holds"},
        {"a": "y", "b": "u", "claim": 2, "verdict": "holds"},
        {"a": "y", "b": "v", "claim": 2, "verdict": "holds"}])
    assert held_by_reading(table, full).tolist() == [1, 2, 1, 1]


def test_a_claim_read_wrongly_stops_the_search(monkeypatch):
    """Claim 2 reads Q(λ)'s learned share, which the trace changes: told it read
    PQ's alone (which ignores the trace), the search would fold two readings
    with different verdicts into one, and stops instead."""
    import dataclasses

    from pqrep.judge import paper
    from pqrep.judge import readings as judge_readings
    rows = [{"variant": v, "regime": "self", "algo": "qlambda", "metric": "pct_learned", "episode": 1280,
             "mean": share, "ci_low": share, "ci_high": share, "n": 5}
            for v, share in (("paper", 0.5), ("r_naive", 0.1))]
    summary = pd.DataFrame(rows)
    full = [{"trace": "watkins"}, {"trace": "naive"}]
    assignment = [{"pq": "paper", "qlambda": "paper"}, {"pq": "paper", "qlambda": "r_naive"}]
    args = (summary, full, assignment, {}, ["trace"], {"trace": ["watkins"]}, {"trace": "watkins"})
    table = judge_readings.judge(*args)
    two = table[table.claim == 2]
    assert two.trace.tolist() == ["watkins", "naive"] and two.verdict.tolist() == ["holds", "does not hold"]
    assert two.consistent.tolist() == [True, False] and two["default"].tolist() == [True, False]
    assert (table[table.claim == 1].trace == "").all() and (table.claim == 1).sum() == 1
    wrong = dataclasses.replace(paper.CLAIMS[2], learners=("pq",))
    monkeypatch.setitem(judge_readings.CLAIMS, 2, wrong)
    with pytest.raises(RuntimeError, match=re.escape(
            "readings: claim 2 differs between readings 0 and 1, which differ only in decisions it is taken "
            "not to depend on")):
        judge_readings.judge(*args)
