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


def verdict(cid, values):
    t = claims.table(summary(values), STATES, DECLARED)
    assert t.id.tolist() == list(range(1, 14))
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
    assert verdict(4, {("self", "pq", "acc_optimal"): {5120: opt[0]},
                       ("self", "qlambda", "acc_optimal"): {5120: opt[1]},
                       ("self", "pq", "acc_semi"): {5120: semi[0]},
                       ("self", "qlambda", "acc_semi"): {5120: semi[1]}}) == expected


@pytest.mark.parametrize("acc, err, expected", [(0.95, 0.1, verdicts.HOLDS), (0.95, 0.5, verdicts.PARTLY),
                                                (0.5, 0.5, verdicts.FAILS)])
def test_claim_5(acc, err, expected):
    assert verdict(5, {("directed", "pq", "acc_semi"): {80: acc},
                       ("directed", "pq", "value_error"): {80: err}}) == expected


@pytest.mark.parametrize("dec, expected", [(0.0, verdicts.HOLDS), (50.0, verdicts.PARTLY), (5000.0, verdicts.FAILS)])
def test_claim_6(dec, expected):
    values = {(r, "pq", m): {5120: v} for r in ("self", "directed")
              for m, v in (("decreases", dec), ("backups", 100_000.0))}
    assert verdict(6, values) == expected


def test_unmeasured_when_the_run_is_missing():
    assert verdict(3, {("self", "pq", "value_error"): {5120: 0.05}}) == verdicts.UNMEASURED


def test_the_table_holds_the_paper_claims_and_those_declared():
    values = summary({("self", "pq", "value_error"): {5120: 0.05}})
    assert claims.table(values, STATES, {}).id.tolist() == [1, 2, 3, 4, 5, 6]
    t = claims.table(values, STATES, {9: DECLARED[9]}).set_index("id")
    assert t.index.tolist() == [1, 2, 3, 4, 5, 6, 9]
    # the figure column and the rule name the variant and family the config gave
    assert t.loc[9, "figure"] == "sweep_noise" and "variant slip_0.1" in t.loc[9, "rule"]
    assert t.loc[3, "verdict"] == verdicts.UNMEASURED and t.loc[3, "measured"] == ""


def test_a_claim_reads_the_variant_its_config_names():
    """Renaming a variant keeps its claim measured: the claim is told the new name."""
    values = {("directed", "pq", "value_error"): {5120: 0.1}, ("slip_x", "directed", "pq", "value_error"): {5120: 0.15}}
    t = claims.table(summary(values), STATES, {9: {"variant": "slip_x", "family": "noise"}}).set_index("id")
    assert t.loc[9, "verdict"] == verdicts.HOLDS and "PQ in slip_x 15.0%" in t.loc[9, "measured"]


def test_measured_text_and_markdown():
    t = claims.table(summary({("self", "pq", "pct_learned"): {160: 0.9}}), STATES, DECLARED)
    row = t.set_index("id").loc[1]
    assert row.episode == 160 and row.measured == "PQ 90.0% [89.0, 91.0] (n=5)"
    md = claims.markdown(t)
    assert md.count("\n") == 15 and "**holds**" in md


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
    # the paper's six and the four config/test.yaml declares (its continuous family has
    # no Q(lambda) for claim 10); each declared one measured
    assert t.id.tolist() == [1, 2, 3, 4, 5, 6, 7, 8, 9, 11]
    assert (t.set_index("id").loc[[7, 8, 9, 11], "verdict"] != verdicts.UNMEASURED).all()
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


@pytest.mark.parametrize("err, backups, expected", [(0.1, 100.0, verdicts.HOLDS), (0.1, 1e6, verdicts.PARTLY),
                                                    (0.5, 100.0, verdicts.FAILS)])
def test_claim_8(err, backups, expected):
    assert verdict(8, {("directed", "pq", "value_error"): {5120: err},
                       ("directed", "pq", "backups"): {5120: backups},
                       ("baselines", "directed", "psweep", "value_error"): {5120: 0.3},
                       ("baselines", "directed", "psweep", "backups"): {5120: 1000.0}}) == expected


@pytest.mark.parametrize("noisy, ql, expected", [(0.15, 0.9, verdicts.HOLDS), (0.5, 0.9, verdicts.PARTLY), (0.95, 0.9, verdicts.FAILS)])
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
                                     "memory k = 1.00 (1.0 MB, 4.0 MB); 90% learned at episode 5120, 5120")
    assert t.loc[11, "verdict"] == verdicts.HOLDS


READINGS = pd.DataFrame([{"claim": 1, "readings": 8, "holds": 3, "partly": 1, claims.READING_CLOSEST: "rho 0.9"},
                         {"claim": 3, "readings": 4, "holds": 0, "partly": 4, claims.READING_CLOSEST: "beta 0.5"}])


def test_a_reading_search_adds_its_counts_to_the_paper_s_claims():
    """readings_summary.csv names claims 1 and 3: their rows say how many
    readings they hold under and the closest; every other row is empty."""
    t = claims.table(summary({("self", "pq", "pct_learned"): {160: 0.9}}), STATES, {9: DECLARED[9]}, None, READINGS)
    assert t.columns.tolist() == [*claims.COLUMNS, "readings", "closest reading"]
    assert t.readings.tolist() == ["holds under 3 of 8 (1 partly)", "", "holds under 0 of 4 (4 partly)", "", "", "", ""]
    assert t["closest reading"].tolist() == ["rho 0.9", "", "beta 0.5", "", "", "", ""]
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
    assert (row.claim, row.episode) == ("Beyond the paper: PQ survives noisy transitions (slip 0.1), the paper's "
                                        "named limit", 160)
    assert claims.table(summary({}), STATES, {9: DECLARED[9]}).set_index("id").loc[9, "episode"] == ""
    md = claims.markdown(t)
    lines = md.split("\n")
    assert lines[0] == "| # | figure | the paper claims | episode | we measured (mean [95% CI]) | verdict | rule |"
    assert lines[1] == "| --- | --- | --- | --- | --- | --- | --- |"
    assert lines[-2] == (f"| 9 | sweep_noise | {row.claim} | 160 |  | **not measured** | {row.rule} |")
    assert md.endswith(" |\n") and len(lines) == 2 + 7 + 1


CELL = 'style="border-bottom:1px solid #d0d7de;padding:4px 6px;vertical-align:top;text-align:left"'


def test_html_escapes_each_cell_and_badges_each_verdict():
    """Written out by hand: the head names, a verdict's colour (grey for one
    not among the four), and &, < escaped."""
    frame = pd.DataFrame([{"id": 3, "figure": "fig5", "claim": "PQ < Q(λ) & more", "episode": 5120,
                           "measured": "PQ 5.0%", "verdict": verdicts.HOLDS, "rule": "r"},
                          {"id": 9, "figure": "sweep", "claim": "c", "episode": "", "measured": "",
                           "verdict": "<odd>", "rule": "s"}])

    def badge(colour, text):
        return (f'<span class="verdict" style="background:{colour};color:#fff;border-radius:4px;padding:1px 6px;'
                f'white-space:nowrap">{text}</span>')

    def cells(*texts):
        return "".join(f"<td {CELL}>{t}</td>" for t in texts)

    head = "".join(f"<th {CELL}>{h}</th>" for h in ("#", "figure", "the paper claims", "episode",
                                                     "we measured (mean [95% CI])", "verdict", "rule"))
    assert claims.html(frame) == (
        f'<table class="claims" style="border-collapse:collapse;font-size:13px"><thead><tr>{head}</tr></thead><tbody>'
        f'<tr class="claim" data-verdict="holds">'
        + cells("3", "fig5", "PQ &lt; Q(λ) &amp; more", "5120", "PQ 5.0%", badge("#1a7f37", "holds"), "r")
        + '</tr><tr class="claim" data-verdict="&lt;odd&gt;">'
        + cells("9", "sweep", "c", "", "", badge("#57606a", "&lt;odd&gt;"), "s")
        + "</tr></tbody></table>\n")
    assert claims.html(frame, ("id", "verdict")).count("<td ") == 4


def test_html_page_holds_every_column_under_its_title():
    t = claims.table(summary({("self", "pq", "pct_learned"): {160: 0.9}}), STATES, {}, None, READINGS)
    page = claims.html_page(t, "Claims & more")
    assert page.startswith('<!DOCTYPE html>\n<html><head><meta charset="utf-8"><title>Claims &amp; more</title>'
                           '</head><body style="font-family:sans-serif;background:#fff;color:#1f2328;margin:16px">'
                           "<h1 style='font-size:18px'>Claims &amp; more</h1><table ")
    assert page.endswith("</tbody></table>\n</body></html>\n")
    assert f"<th {CELL}>rule</th><th {CELL}>readings</th><th {CELL}>the reading closest to the paper</th>" in page
    assert page.count('<tr class="claim"') == 6 and "holds under 3 of 8 (1 partly)" in page
