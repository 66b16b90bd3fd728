"""The claims table: one row per claim, verdicts that follow from the numbers."""
import pandas as pd
import pytest

from pqrep.judge import claims, verdicts
from pqrep.measure.aggregate import SUMMARY_COLUMNS

EPISODES = [10, 20, 40, 80, 160, 320, 640, 1280, 2560, 5120]


def summary(values):
    """A hand-made summary.csv: values[(regime, algo, metric)] = {episode: mean}, or
    values[(variant, regime, algo, metric)] for another variant; CI = mean -+ 0.01."""
    rows = []
    for key, by_episode in values.items():
        variant, regime, algo, metric = key if len(key) == 4 else ("paper", *key)
        for e in EPISODES:
            m = by_episode.get(e, by_episode.get("all"))
            if m is None:
                continue
            rows.append({"variant": variant, "regime": regime, "algo": algo, "episode": e,
                         "metric": metric, "n": 5, "mean": m, "std": 0.01,
                         "ci_low": m - 0.01, "ci_high": m + 0.01})
    return pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))


STATES = {"paper": 10_000, "scale_x1": 10_000, "scale_x2": 40_000, "scale_x4": 160_000}
# what config/studies/beyond.yaml and tasks.yaml tell claims 7 to 13 (plan.claims)
DECLARED = {7: {"variant": "baselines", "family": "baselines"}, 8: {"variant": "baselines", "family": "baselines"},
            9: {"variant": "slip_0.1", "family": "noise"}, 10: {"variant": "continuous", "family": "continuous"},
            11: {"variants": ["scale_x1", "scale_x2", "scale_x4"], "family": "scale"},
            12: {"family": "tasks"}, 13: {"family": "tasks"}}


# the claims every config judges (they read the paper variant alone) and those DECLARED
ALWAYS = [1, 2, 3, 4, 5, 6, 14, 18, 19]
IDS = [*range(1, 15), 18, 19]


def verdict(cid, values):
    t = claims.table(summary(values), STATES, DECLARED)
    assert t.id.tolist() == IDS
    return t.set_index("id").loc[cid, "verdict"]


@pytest.mark.parametrize("by_episode, expected", [
    ({160: 0.9}, verdicts.HOLDS), ({160: 0.3, 320: 0.6}, verdicts.PARTLY), ({160: 0.3, 320: 0.4, 640: 0.45}, verdicts.FAILS),
])
def test_claim_1(by_episode, expected):
    assert verdict(1, {("self", "pq", "pct_learned"): by_episode}) == expected


@pytest.mark.parametrize("share, expected", [(0.5, verdicts.HOLDS), (0.25, verdicts.PARTLY), (0.05, verdicts.FAILS)])
def test_claim_2(share, expected):
    assert verdict(2, {("self", "qlambda", "pct_learned"): {1280: share}}) == expected


@pytest.mark.parametrize("pq, ql, expected", [(0.05, 0.4, verdicts.HOLDS), (0.05, 0.9, verdicts.PARTLY),
                                              (0.5, 0.9, verdicts.FAILS)])
def test_claim_3(pq, ql, expected):
    assert verdict(3, {("self", "pq", "value_error"): {5120: pq},
                       ("self", "qlambda", "value_error"): {5120: ql}}) == expected


@pytest.mark.parametrize("opt, semi, expected", [((0.9, 0.7), (0.95, 0.8), verdicts.HOLDS),
                                                 ((0.9, 0.7), (0.85, 0.85), verdicts.PARTLY),
                                                 ((0.7, 0.7), (0.8, 0.85), verdicts.FAILS)])
def test_claim_4(opt, semi, expected):
    """The same accuracies at 2560 and 5120, both learners 50% learned: two checkpoints counted."""
    at = (2560, 5120)
    values = {("self", a, "pct_learned"): {"all": 0.5} for a in ("pq", "qlambda")}
    for metric, (pq, ql) in (("acc_optimal", opt), ("acc_semi", semi)):
        values[("self", "pq", metric)] = {e: pq for e in at}
        values[("self", "qlambda", metric)] = {e: ql for e in at}
    assert verdict(4, values) == expected
    values = {k: ({5120: v[5120]} if 5120 in v else v) for k, v in values.items()}
    assert verdict(4, values) == (verdicts.PARTLY if expected == verdicts.HOLDS else expected)  # one counted


@pytest.mark.parametrize("acc, err, expected", [(0.95, 0.1, verdicts.HOLDS), (0.95, 0.5, verdicts.PARTLY),
                                                (0.5, 0.5, verdicts.FAILS)])
def test_claim_5(acc, err, expected):
    assert verdict(5, {("directed", "pq", "acc_semi"): {80: acc},
                       ("directed", "pq", "value_error"): {80: err}}) == expected


@pytest.mark.parametrize("dec, over, expected", [(0.0, 0.0, verdicts.HOLDS), (50.0, 0.0, verdicts.PARTLY),
                                                (0.0, 3.0, verdicts.PARTLY), (5000.0, 3.0, verdicts.FAILS)])
def test_claim_6(dec, over, expected):
    values = {(r, "pq", m): {5120: v} for r in ("self", "directed")
              for m, v in (("decreases", dec), ("overshoots", over), ("backups", 100_000.0))}
    assert verdict(6, values) == expected


def test_unmeasured_when_the_run_is_missing():
    assert verdict(3, {("self", "pq", "value_error"): {5120: 0.05}}) == verdicts.UNMEASURED


def test_the_table_holds_the_paper_claims_and_those_declared():
    values = summary({("self", "pq", "value_error"): {5120: 0.05}})
    assert claims.table(values, STATES, {}).id.tolist() == ALWAYS
    t = claims.table(values, STATES, {9: DECLARED[9]}).set_index("id")
    assert t.index.tolist() == [1, 2, 3, 4, 5, 6, 9, 14, 18, 19]
    # the figure column and the rule name the variant and family the config gave
    assert t.loc[9, "figure"] == "sweep_noise" and "variant slip_0.1" in t.loc[9, "rule"]
    assert t.loc[3, "verdict"] == verdicts.UNMEASURED and t.loc[3, "measured"] == ""


def test_a_claim_reads_the_variant_its_config_names():
    """Renaming a variant keeps its claim measured: the claim is told the new name."""
    values = {("directed", "pq", "value_error"): {5120: 0.1}, ("slip_x", "directed", "pq", "value_error"): {5120: 0.25}}
    t = claims.table(summary(values), STATES, {9: {"variant": "slip_x", "family": "noise"}}).set_index("id")
    assert t.loc[9, "verdict"] == verdicts.HOLDS and "PQ in slip_x 25.0%" in t.loc[9, "measured"]
    # its sentence quotes the paper and its fairness names the variant, as its rule does
    assert t.loc[9, "sentence"] == claims.RECORDS[9].sentence
    assert "(variant slip_x)" in t.loc[9, "fair"] and "{" not in t.loc[9, "fair"]


def test_measured_text_and_markdown():
    t = claims.table(summary({("self", "pq", "pct_learned"): {160: 0.9}}), STATES, DECLARED)
    row = t.set_index("id").loc[1]
    assert row.episode == 160 and row.measured == "PQ 90.0% [89.0, 91.0] (n=5)"
    md = claims.markdown(t)
    assert md.count("\n") == 2 + len(IDS) and "**holds**" in md


def test_renaming_a_variant_stops_validation_naming_the_claim(tmp_path):
    """config/test.yaml's claim 9 reads variant slip_0.1: renamed in its family
    alone, the config is refused with one line naming the claim."""
    from pqrep.workflow import config
    from workflow_helpers import TEST_CONFIG
    text = TEST_CONFIG.read_text()
    assert text.count("slip_0.1") == 2  # the variant and claim 9
    renamed = tmp_path / "renamed.yaml"
    renamed.write_text(text.replace("slip_0.1: {task.slip: 0.1}", "noisy: {task.slip: 0.1}"))
    with pytest.raises(config.ConfigError) as e:
        config.load([config.DEFAULT_FILE, renamed])
    assert str(e.value).startswith("claims.9.variant: 'slip_0.1' is no variant of this config")
    # renamed in both places, the claim is measured on the new name
    renamed.write_text(text.replace("slip_0.1", "noisy"))
    assert config.load([config.DEFAULT_FILE, renamed])["claims"][9] == {"variant": "noisy"}


def test_claims_of_the_test_run(done):
    t = pd.read_csv(done / "results/tables/claims.csv")
    # the paper's six and its statements 14, 18, 19, and the five config/test.yaml declares (its
    # continuous family has no Q(lambda) for claim 10); each declared one measured
    assert t.id.tolist() == [1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 14, 17, 18, 19]
    assert (t.set_index("id").loc[[7, 8, 9, 11, 17], "verdict"] != verdicts.UNMEASURED).all()
    assert set(t.verdict) <= {verdicts.HOLDS, verdicts.PARTLY, verdicts.FAILS, verdicts.UNMEASURED}
    assert (done / "results/tables/claims.md").read_text().startswith("| # |")


@pytest.mark.parametrize("pq, ps, expected", [((0.1, 0.1), (0.3, 0.3), verdicts.HOLDS), ((0.1, 0.5), (0.3, 0.3), verdicts.PARTLY),
                                              ((0.5, 0.5), (0.3, 0.3), verdicts.FAILS)])
def test_claim_7(pq, ps, expected):
    values = {}
    for regime, a, b in (("self", pq[0], ps[0]), ("directed", pq[1], ps[1])):
        values[(regime, "pq", "value_error")] = {5120: a}
        values[("baselines", regime, "psweep", "value_error")] = {5120: b}
    assert verdict(7, values) == expected


@pytest.mark.parametrize("errors, expected", [((0.3, 0.2), verdicts.HOLDS), ((0.5, 0.2), verdicts.PARTLY),
                                              ((0.5, 0.4), verdicts.FAILS)])
def test_claim_8(errors, expected):
    """PQ at 1,000 and 2,000 backups; prioritized sweeping's 40% at 1,000 and
    20% at 4,000, so 30% at 2,000 (linear in log backups)."""
    assert verdict(8, {("directed", "pq", "value_error"): dict(zip((2560, 5120), errors)),
                       ("directed", "pq", "backups"): {2560: 1000.0, 5120: 2000.0},
                       ("baselines", "directed", "psweep", "value_error"): {2560: 0.4, 5120: 0.2},
                       ("baselines", "directed", "psweep", "backups"): {2560: 1000.0, 5120: 4000.0}}) == expected


@pytest.mark.parametrize("noisy, ql, expected", [(0.25, 0.9, verdicts.HOLDS), (0.15, 0.9, verdicts.PARTLY),
                                                (0.1, 0.05, verdicts.FAILS)])
def test_claim_9(noisy, ql, expected):
    assert verdict(9, {("directed", "pq", "value_error"): {5120: 0.1},
                       ("slip_0.1", "directed", "pq", "value_error"): {5120: noisy},
                       ("slip_0.1", "directed", "qlambda", "value_error"): {5120: ql}}) == expected


@pytest.mark.parametrize("pq, ql, expected", [((0.1, 0.1), (0.5, 0.5), verdicts.HOLDS), ((0.1, 0.6), (0.5, 0.5), verdicts.PARTLY),
                                              ((0.6, 0.6), (0.5, 0.5), verdicts.FAILS)])
def test_claim_10(pq, ql, expected):
    values = {("self", "pq", "value_error"): {5120: 0.05}}  # the paper's, for the checkpoints
    for regime, a, b in (("self", pq[0], ql[0]), ("directed", pq[1], ql[1])):
        values[("continuous", regime, "pq", "value_error")] = {5120: a}
        values[("continuous", regime, "qlambda", "value_error")] = {5120: b}
    assert verdict(10, values) == expected


@pytest.mark.parametrize("backups, learned, expected", [
    ((1.0, 2.0, 4.0), 0.95, verdicts.HOLDS),     # k = 0.5, learned everywhere
    ((1.0, 8.0, 64.0), 0.95, verdicts.PARTLY),   # k = 1.5
    ((1.0, 2.0, 4.0), 0.5, verdicts.PARTLY),     # never 90% learned
    ((1.0, 8.0, 64.0), 0.5, verdicts.FAILS),
])
def test_claim_11(backups, learned, expected):
    values = {}
    for v, b in zip(("scale_x1", "scale_x2", "scale_x4"), backups):
        values[(v, "directed", "pq", "backups")] = {5120: b}
        values[(v, "directed", "pq", "memory_bytes")] = {5120: 2.0**20}
        values[(v, "directed", "pq", "pct_learned")] = {5120: learned}
    assert verdict(11, values) == expected


def test_claim_11_fits_the_exponents_over_the_states():
    values = {(v, "directed", "pq", m): {5120: x}
              for v, b, mem in (("scale_x1", 1000.0, 2.0**20), ("scale_x2", 2000.0, 2.0**22))
              for m, x in (("backups", b), ("memory_bytes", mem), ("pct_learned", 0.95))}
    t = claims.table(summary(values), STATES, DECLARED).set_index("id")
    # 2x the backups and 4x the memory for 4x the states
    assert t.loc[11, "measured"] == ("PQ at 10,000, 40,000 states: backups k = 0.50 (1,000, 2,000), "
                                     "memory k = 1.00 (1.0 MB, 4.0 MB); 90% learned at "
                                     "episode 5,120, 5,120 (backups by then: 1,000, 2,000)")
    assert t.loc[11, "verdict"] == verdicts.HOLDS


READINGS = pd.DataFrame([{"claim": 1, "readings": 8, "holds": 3, "partly": 1, claims.READING_CLOSEST: "rho 0.9"},
                         {"claim": 3, "readings": 4, "holds": 0, "partly": 4, claims.READING_CLOSEST: "beta 0.5"}])


def test_a_reading_search_adds_its_counts_to_the_paper_s_claims():
    """readings_summary.csv names claims 1 and 3: their rows say how many
    readings they hold under and the closest; every other row is empty."""
    t = claims.table(summary({("self", "pq", "pct_learned"): {160: 0.9}}), STATES, {9: DECLARED[9]}, None, READINGS)
    assert t.columns.tolist() == [*claims.COLUMNS, "readings", "closest reading"]
    assert t.id.tolist() == [1, 2, 3, 4, 5, 6, 9, 14, 18, 19]
    assert t.readings.tolist() == ["holds under 3 of 8 (1 partly)", "", "holds under 0 of 4 (4 partly)", *[""] * 7]
    assert t["closest reading"].tolist() == ["rho 0.9", "", "beta 0.5", *[""] * 7]
    md = claims.markdown(t).splitlines()
    assert md[0].endswith("| verdict | rule | readings | closest reading |")
    assert md[1] == "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    assert md[2].startswith("| 1 | fig4 | ") and md[2].endswith("| holds under 3 of 8 (1 partly) | rho 0.9 |")
    assert md[-1].endswith("**not measured** | " + t.rule.iloc[-1] + " |  |  |")


def test_markdown_without_a_reading_search_and_an_episode_never_read():
    """Claim 9 unmeasured (no rows of its variant): read at the last checkpoint,
    160, with nothing measured; with no checkpoint at all, no episode."""
    t = claims.table(summary({("self", "pq", "pct_learned"): {160: 0.9}}), STATES, {9: DECLARED[9]})
    assert t.columns.tolist() == list(claims.COLUMNS)
    row = t.set_index("id").loc[9]
    assert (row.claim, row.episode) == ("The paper's named limit: PQ's learning might be noise sensitive", 160)
    assert claims.table(summary({}), STATES, {9: DECLARED[9]}).set_index("id").loc[9, "episode"] == ""
    md = claims.markdown(t)
    lines = md.split("\n")
    assert lines[0] == "| # | figure | the paper claims | episode | we measured (mean [95% CI]) | verdict | rule |"
    assert lines[1] == "| --- | --- | --- | --- | --- | --- | --- |"
    assert lines[2 + 6] == (f"| 9 | sweep_noise | {row.claim} | 160 |  | **not measured** | {row.rule} |")
    assert md.endswith(" |\n") and len(lines) == 2 + 10 + 1


CELL = 'style="border-bottom:1px solid #d0d7de;padding:4px 6px;vertical-align:top;text-align:left"'


def test_html_escapes_each_cell_and_badges_each_verdict():
    """Written out by hand: the head names, a verdict's colour (grey for one
    not among the four), and &, < escaped."""
    frame = pd.DataFrame([{"id": 3, "figure": "fig5", "claim": "PQ < Q(λ) & more", "episode": 5120,
                           "measured": "PQ 5.0%", "verdict": verdicts.HOLDS, "rule": "r",
                           "sentence": '"less than 8%" (section 3.2)', "fair": "8% is the paper's"},
                          {"id": 9, "figure": "sweep", "claim": "c", "episode": "", "measured": "",
                           "verdict": "<odd>", "rule": "s", "sentence": "", "fair": "ours"}])

    def badge(colour, text):
        return (f'<span class="verdict" style="background:{colour};color:#fff;border-radius:4px;padding:1px 6px;'
                f'white-space:nowrap">{text}</span>')

    def cells(*texts):
        return "".join(f"<td {CELL}>{t}</td>" for t in texts)

    head = "".join(f"<th {CELL}>{h}</th>" for h in ("#", "figure", "the paper claims", "episode",
                                                     "we measured (mean [95% CI])", "verdict", "rule",
                                                     "the paper's sentence", "why the rule is fair to it"))
    assert claims.html(frame) == (
        f'<table class="claims" style="border-collapse:collapse;font-size:13px"><thead><tr>{head}</tr></thead><tbody>'
        f'<tr class="claim" data-verdict="holds">'
        + cells("3", "fig5", "PQ &lt; Q(λ) &amp; more", "5120", "PQ 5.0%", badge("#1a7f37", "holds"), "r",
                "&quot;less than 8%&quot; (section 3.2)", "8% is the paper&#x27;s")
        + '</tr><tr class="claim" data-verdict="&lt;odd&gt;">'
        + cells("9", "sweep", "c", "", "", badge("#57606a", "&lt;odd&gt;"), "s", "", "ours")
        + "</tr></tbody></table>\n")
    assert claims.html(frame, ("id", "verdict")).count("<td ") == 4


def test_html_page_holds_every_column_under_its_title():
    t = claims.table(summary({("self", "pq", "pct_learned"): {160: 0.9}}), STATES, {}, None, READINGS)
    page = claims.html_page(t, "Claims & more")
    assert page.startswith('<!DOCTYPE html>\n<html><head><meta charset="utf-8"><title>Claims &amp; more</title>'
                           '</head><body style="font-family:sans-serif;background:#fff;color:#1f2328;margin:16px">'
                           "<h1 style='font-size:18px'>Claims &amp; more</h1><table ")
    assert page.endswith("</tbody></table>\n</body></html>\n")
    assert (f"<th {CELL}>rule</th><th {CELL}>the paper's sentence</th><th {CELL}>why the rule is fair to it</th>"
            f"<th {CELL}>readings</th><th {CELL}>the reading closest to the paper</th>") in page
    assert page.count('<tr class="claim"') == len(ALWAYS) and "holds under 3 of 8 (1 partly)" in page


def test_what_each_claim_is_told_to_compare():
    """Claims 7 to 11 and 15 to 17 name the variants the config tells them;
    12 and 13 read the standard tasks; the others the paper variant alone."""
    assert claims.TOLD == {7: "variant", 8: "variant", 9: "variant", 10: "variant", 11: "variants",
                           15: "variant", 16: "variants", 17: "variants"}
    assert claims.PAPER_IDS == set(ALWAYS) and claims.TASK_IDS == {12, 13}
    assert not claims.PAPER_IDS & set(claims.TOLD) and not claims.TASK_IDS & set(claims.TOLD)


def test_the_article_groups_each_claim_by_the_module_of_its_record():
    """The written replication's groups of claims (the paper's, its other
    statements, those beyond it) are read from where the records live."""
    from pqrep import writeup
    from pqrep.judge import beyond, paper, statements
    from pqrep.judge import tasks as task_judge
    frame = pd.DataFrame([{c: cid if c == "id" else "" for c in claims.COLUMNS} for cid in claims.RECORDS])
    ctx = writeup.context({"claims": frame, "summary": summary({})}, {"run": {"seeds": [0]}})
    ids = {group: [c["id"] for c in ctx[group]] for group in ("paper_claims", "statement_claims", "beyond_claims")}
    assert ids == {"paper_claims": sorted(paper.CLAIMS), "statement_claims": sorted(statements.CLAIMS),
                   "beyond_claims": sorted({**beyond.CLAIMS, **task_judge.CLAIMS})}


def test_a_claim_the_config_may_not_declare_is_refused_naming_those_it_may():
    """The config's refusal lists every claim that compares variants and
    every claim of the standard tasks, as the records say."""
    from pqrep.workflow import config
    with pytest.raises(config.ConfigError) as e:
        config.validate({"claims": {1: {"variant": "paper"}}})
    listed = [int(x) for x in str(e.value).split("they are ")[1].rstrip(")").replace(" and", ",").split(", ")]
    assert listed == sorted(claims.TOLD) + sorted(claims.TASK_IDS)


def test_the_statements_told_their_variants_in_the_table():
    """Claims 15 to 17 declared: their figure, rule and fairness name the
    family and the variants the config gave; measured on their rows."""
    values = {("long", r, "pq", "value_error"): {e: err for e, err in zip(EPISODES[-4:], (0.4, 0.2, 0.1, 0.05))}
              for r in ("self", "directed")}
    values[("directed", "pq", "value_error")] = {5120: 0.1}
    values[("blind", "directed", "pq", "value_error")] = {5120: 0.15}
    for v, o in (("paper", 3.0), ("beta_0.5", 0.0)):
        for r in ("self", "directed"):
            values[(v, r, "pq", "overshoots")] = {5120: o}
            values[(v, r, "pq", "backups")] = {5120: 1000.0}
    declared = {15: {"variant": "long", "family": "horizon"}, 16: {"variants": ["blind"], "family": "teacher"},
                17: {"variants": ["beta_0.5"], "family": "beta"}}
    t = claims.table(summary(values), STATES, declared).set_index("id")
    assert t.index.tolist() == [1, 2, 3, 4, 5, 6, 14, 15, 16, 17, 18, 19]
    assert t.loc[[15, 16, 17], "figure"].tolist() == ["ablation_horizon", "ablation_teacher", "ablation_beta"]
    assert t.loc[[15, 16, 17], "verdict"].tolist() == [verdicts.HOLDS] * 3
    assert t.loc[15, "rule"].startswith("variant long, at its last checkpoint")
    assert "(variant long)" in t.loc[15, "fair"] and "variants beta_0.5)" in t.loc[17, "fair"]
    assert t.loc[16, "measured"] == ("PQ with the optimal teacher 10.0% [9.0, 11.0] (n=5); "
                                     "blind 15.0% [14.0, 16.0] (n=5)")
    assert not any("{" in t.loc[cid, c] for cid in (15, 16, 17) for c in ("figure", "rule", "sentence", "fair"))


def test_the_paper_s_claims_over_more_seeds():
    """Variant seeds30's rows judged as the paper variant's: claim 1 holds
    over them (60%) where it did not over the paper's five seeds (40%);
    claim 14 reads seeds30's own number of states."""
    values = {("self", "pq", "pct_learned"): {160: 0.4},
              ("seeds30", "self", "pq", "pct_learned"): {160: 0.6},
              ("seeds30", "self", "pq", "strayed_states"): {160: 100.0}}
    frame = summary(values)
    frame.loc[frame.variant == "seeds30", "n"] = 30
    before = claims.table(frame, STATES, {})
    seeds = claims.more_seeds(frame, before, "seeds30", {"seeds30": 1000})
    assert seeds.columns.tolist() == list(claims.SEEDS_COLUMNS)
    assert seeds.id.tolist() == ALWAYS
    row = seeds.set_index("id").loc[1]
    assert (row.seeds, row["paper's seeds"], row.verdict, row["verdict over them"], row.changed) == (
        30, 5, verdicts.HOLDS, verdicts.FAILS, True)
    assert row.measured == "PQ 60.0% [59.0, 61.0] (n=30)"
    one_four = seeds.set_index("id").loc[14]
    assert one_four.verdict == verdicts.HOLDS and "(100 of 1,000)" in one_four.measured
    assert not seeds.set_index("id").loc[2, "changed"]  # not measured over either: no change
    md = claims.seeds_markdown(seeds).splitlines()
    assert md[2] == f"| 1 | {claims.RECORDS[1].words} | does not hold | **holds** | 30 | {row.measured} | yes |"
    with pytest.raises(ValueError, match="summary.csv has no rows of variant 'seeds5' \\(more_seeds\\)"):
        claims.more_seeds(frame, before, "seeds5", {})
