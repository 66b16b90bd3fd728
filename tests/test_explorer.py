"""The reading search's page (results/explorer.html) as a reviewer uses it, in
headless Chromium driven through Debian's chromium-driver: the counts under
two or three filters against those computed here from readings.csv, a hovered
point's tooltip against its row, a clicked point's learning curves against
summary.csv, no network request and no console error."""
import math
import os
import re
import shutil
import time

import pandas as pd
import pytest

from pqrep.judge.verdicts import FAILS, HOLDS, PARTLY, UNMEASURED
from pqrep.plots import explorer, explorer_tables
from pqrep.workflow.stages.explorer import explorer_page

from test_readings import TINY, searched  # noqa: F401  (the tiny search, run once per session)
from workflow_helpers import ROOT

DRIVER = shutil.which("chromedriver")
BROWSER = shutil.which("chromium") or shutil.which("chromium-browser")
DECISIONS = ["gamma", "beta", "trace", "error"]  # config/test_readings.yaml's
COUNTS = re.compile(r"claim (\d+): of ([\d,]+) readings, holds under ([\d,]+), partly ([\d,]+), "
                    r"does not hold ([\d,]+)(?:, not measured ([\d,]+))?")


@pytest.fixture(scope="module")
def chrome():
    if DRIVER is None or BROWSER is None:
        if os.environ.get("PQREP_REQUIRE_BROWSER"):
            pytest.fail("PQREP_REQUIRE_BROWSER is set but chromium or chromium-driver is not installed")
        pytest.skip("no chromium or chromium-driver here (make test installs them where it may: apt-get as root)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = BROWSER
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                 "--window-size=1400,1800", "--disable-background-networking", "--disable-component-update",
                 "--no-first-run"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    yield driver
    driver.quit()


def opened(chrome, page, claims=6):
    """The page opened from disk with the network off, once every claim's
    counts are drawn; with the seconds that took."""
    chrome.execute_cdp_cmd("Network.enable", {})
    chrome.execute_cdp_cmd("Network.emulateNetworkConditions", {"offline": True, "latency": 0,
                                                                "downloadThroughput": 0, "uploadThroughput": 0})
    chrome.get_log("browser"), chrome.get_log("performance")  # what earlier pages logged
    t0 = time.perf_counter()
    chrome.get(page.as_uri())
    wait(chrome, lambda: len(counts(chrome)) == claims)
    return time.perf_counter() - t0


def wait(chrome, ready, seconds=60):
    from selenium.webdriver.support.ui import WebDriverWait
    WebDriverWait(chrome, seconds, poll_frequency=0.1).until(lambda _: ready())


def counts(chrome):
    """claim -> (readings, holds, partly, does not hold, not measured), as the page shows them."""
    lines = chrome.execute_script(
        "return Array.from(document.querySelectorAll('#vis g[class*=counts] text')).map(t => t.textContent)")
    found = [COUNTS.fullmatch(line) for line in lines]
    return {int(m[1]): tuple(int((v or "0").replace(",", "")) for v in m.groups()[1:]) for m in found if m}


def expected(table, chosen):
    """The counts computed here: per claim, its rows whose cells take the
    chosen option or are empty (the claim does not depend on the decision)."""
    keep = pd.Series(True, index=table.index)
    for d, option in chosen.items():
        keep &= table[d].isin([option, ""])
    out = {}
    for cid, rows in table[keep].groupby("claim"):
        v = rows.verdict.value_counts()
        out[int(cid)] = (len(rows), *(int(v.get(x, 0)) for x in (HOLDS, PARTLY, FAILS, UNMEASURED)))
    return out


def choose(chrome, chosen):
    from selenium.webdriver.support.ui import Select
    for d, option in chosen.items():
        name = "shown" if d == "shown" else f"choose_{d}"
        Select(chrome.find_element("css selector", f"select[name={name}]")).select_by_visible_text(option)


def shown_or_timeout(chrome, want):
    try:
        wait(chrome, lambda: counts(chrome) == want, seconds=20)
    except Exception:  # a timeout: the assertion below shows the difference
        pass
    return counts(chrome)


def hover(chrome, point):
    """The tooltip's rows (key -> value) over a point."""
    from selenium.webdriver.common.action_chains import ActionChains
    ActionChains(chrome).move_to_element(point).perform()
    wait(chrome, lambda: chrome.execute_script(
        "const t = document.getElementById('vg-tooltip-element'); return t && t.classList.contains('visible')"))
    return dict(chrome.execute_script("""return Array.from(document.querySelectorAll('#vg-tooltip-element tr'))
        .map(r => [r.querySelector('.key').textContent, r.querySelector('.value').textContent])"""))


def severe(chrome):
    return [e for e in chrome.get_log("browser") if e["level"] == "SEVERE"]


def requests(chrome):
    """The URLs the page asked for (the DevTools protocol's performance log)."""
    import json
    events = [json.loads(e["message"])["message"] for e in chrome.get_log("performance")]
    return [e["params"]["request"]["url"] for e in events if e["method"] == "Network.requestWillBeSent"]


def read(searched, name, text=()):  # noqa: F811
    return pd.read_csv(searched / "results/tables" / name, dtype={c: str for c in text}, keep_default_na=False,
                       na_values={c: [""] for c in ("episode", "statistic", "low", "high", "steps")})


def hand_tables():
    """Two claims over two decisions, by the per-claim convention: claim 1
    depends on gamma alone (its trace cell empty), claim 2 on both; a naive
    trace is taken as not consistent with the paper's text."""
    def row(k, cid, gamma, trace, stat, verdict):
        return {"gamma": gamma, "trace": trace, "reading": k, "claim": cid, "episode": 100, "statistic": stat,
                "low": stat - 0.05, "high": stat + 0.05, "steps": 1e4, "measured": "", "verdict": verdict,
                "consistent": trace != "naive", "default": gamma == "0.9" and trace in ("", "watkins")}
    table = pd.DataFrame([row(0, 1, "0.9", "", 0.6, HOLDS), row(2, 1, "0.95", "", 0.3, FAILS),
                          row(0, 2, "0.9", "watkins", 0.5, HOLDS), row(1, 2, "0.9", "naive", 0.7, PARTLY),
                          row(2, 2, "0.95", "watkins", 0.9, FAILS), row(3, 2, "0.95", "naive", 0.95, FAILS)])
    variants = pd.DataFrame({"variant": ["paper", "g95", "paper", "qn", "qg", "qgn"],
                             "algo": ["pq"] * 2 + ["qlambda"] * 4, "gamma": ["0.9", "0.95", "0.9", "0.9", "0.95", "0.95"],
                             "trace": ["", "", "watkins", "naive", "watkins", "naive"]})
    summary = pd.DataFrame([{"variant": v, "regime": "self", "algo": a, "episode": e, "metric": "pct_learned", "n": 2,
                             "mean": m, "std": 0.01, "ci_low": m - 0.02, "ci_high": m + 0.02}
                            for v, a in zip(variants.variant, variants.algo) for e, m in ((10, 0.2), (100, 0.6))])
    brief = pd.DataFrame({"claim": [1, 2], "the paper claims": ["most states", "about half"]})
    shares = pd.DataFrame({"claim": [1, 2, 2], "decision": ["gamma", "gamma", "trace"], "share": [100.0, 80.0, 20.0]})
    return table, variants, brief, summary, shares


def test_a_claim_counts_its_own_readings_an_empty_cell_matching_every_option(chrome, tmp_path):
    table, variants, brief, summary, shares = hand_tables()
    page = tmp_path / "explorer.html"
    page.write_text(explorer.explorer_html(table, variants, brief, summary, {"gamma": ["0.9", "0.95"],
                                           "trace": ["watkins", "naive"]}, {}, shares))
    opened(chrome, page, claims=2)
    points = chrome.find_elements("css selector", "#vis g[class*=points] path")
    lower = [p for p in points if {"claim: 1;", "reading: 2;"} <= set(re.findall(r"\w+: \d+;", p.get_attribute(
        "aria-label")))]  # claim 1's lower reading
    words = explorer.DECISION_WORDS
    assert hover(chrome, lower[0]) == {"claim": "1", "reading": "2", words["gamma"]: "0.95", words["trace"]: explorer.OPEN,
                                    "statistic [95% interval]": "30.0% [25.0%, 35.0%]", "verdict": FAILS,
                                    "consistent with the paper's text": "yes", "the default reading": "no"}
    # claim -> (readings, holds, partly, does not hold, not measured), by hand
    assert counts(chrome) == {1: (2, 1, 0, 1, 0), 2: (4, 1, 1, 2, 0)}
    choose(chrome, {"trace": "naive"})  # claim 1 keeps both its readings
    assert shown_or_timeout(chrome, {1: (2, 1, 0, 1, 0), 2: (2, 0, 1, 1, 0)}) == {1: (2, 1, 0, 1, 0), 2: (2, 0, 1, 1, 0)}
    choose(chrome, {"gamma": "0.9"})
    assert shown_or_timeout(chrome, {1: (1, 1, 0, 0, 0), 2: (1, 0, 1, 0, 0)}) == {1: (1, 1, 0, 0, 0), 2: (1, 0, 1, 0, 0)}
    choose(chrome, {"gamma": "any", "trace": "any", "shown": "consistent with the paper's text"})
    assert shown_or_timeout(chrome, {1: (2, 1, 0, 1, 0), 2: (2, 1, 0, 1, 0)}) == {1: (2, 1, 0, 1, 0), 2: (2, 1, 0, 1, 0)}
    choose(chrome, {"shown": "the default reading"})
    assert shown_or_timeout(chrome, {1: (1, 1, 0, 0, 0), 2: (1, 1, 0, 0, 0)}) == {1: (1, 1, 0, 0, 0), 2: (1, 1, 0, 0, 0)}
    assert severe(chrome) == []


def test_the_page_is_one_file_that_opens_offline_without_errors(searched, chrome):  # noqa: F811
    page = searched / "results/explorer.html"
    html = page.read_text()
    assert page.stat().st_size < 10_000_000
    assert not re.search(r"<script[^>]+src=|<link[^>]+href=", html)  # every script inlined
    seconds = opened(chrome, page)
    print(f"\nexplorer.html ({page.stat().st_size:,} bytes) opened in {seconds:.2f} s")
    assert [u for u in requests(chrome) if not u.startswith(("file:", "data:", "blob:"))] == []
    assert severe(chrome) == []
    # every view drawn: six specification curves, six variance panels, the chosen reading's curves
    drawn = chrome.execute_script("""return {
        curves: Array.from(document.querySelectorAll('#vis g[class*=points] path')).length,
        shares: Array.from(document.querySelectorAll('#vis g.mark-rect[class*=shares] path')).length,
        lines: Array.from(document.querySelectorAll('#vis g.mark-line path')).length}""")
    table = read(searched, "readings.csv", DECISIONS)
    assert drawn["curves"] == table.statistic.notna().sum()
    # a bar per claim and decision it depends on (a decision its rows take options of)
    assert drawn["shares"] == sum((rows[d] != "").any() for _, rows in table.groupby("claim") for d in DECISIONS)
    assert drawn["lines"] >= 2
    # it fits a window 1,280 pixels wide: its widest view ends inside it
    right = chrome.execute_script("return Math.max(...Array.from(document.querySelectorAll('#vis svg'))"
                                  ".map(s => s.getBoundingClientRect().right))")
    assert 0 < right <= 1280


def test_the_counts_follow_the_filters(searched, chrome):  # noqa: F811
    table = read(searched, "readings.csv", DECISIONS)
    opened(chrome, searched / "results/explorer.html")
    assert counts(chrome) == expected(table, {})
    for chosen in ({"gamma": "0.9"}, {"gamma": "0.9", "trace": "naive"},
                   {"gamma": "0.9", "trace": "naive", "error": "v"}):
        choose(chrome, chosen)
        want = expected(table, chosen)
        assert shown_or_timeout(chrome, want) == want
    assert severe(chrome) == []


def test_a_hovered_point_tells_its_reading(searched, chrome):  # noqa: F811
    table = read(searched, "readings.csv", DECISIONS)
    opened(chrome, searched / "results/explorer.html")
    shown = hover(chrome, chrome.find_elements("css selector", "#vis g[class*=points] path")[-1])
    row = table[(table.reading == int(shown["reading"])) & (table.claim == int(shown["claim"]))].iloc[0]
    assert {d: shown[explorer.DECISION_WORDS[d]] for d in DECISIONS} == {d: row[d] or explorer.OPEN for d in DECISIONS}
    digits = 3 if row.claim == 6 else 1
    assert shown["statistic [95% interval]"] == explorer_tables.stated(row.statistic, row.low, row.high, digits)
    assert shown["verdict"] == row.verdict
    assert severe(chrome) == []


def test_a_clicked_point_shows_its_learning_curves(searched, chrome):  # noqa: F811
    table = read(searched, "readings.csv", DECISIONS)
    variants = read(searched, "reading_variants.csv", ["variant", "algo", "gamma", "beta", "trace"])
    summary = pd.read_csv(searched / "results/tables/summary.csv")
    opened(chrome, searched / "results/explorer.html")
    # claim 5's points (PQ's directed value error): the last reading drawn
    groups = chrome.find_elements("css selector", "#vis g[class*=points]")
    points = [g.find_elements("css selector", "path") for g in groups]
    claim5 = [p for p in points if p and "directed" in p[0].get_attribute("aria-label")][0]
    claim5[-1].click()
    label = claim5[-1].get_attribute("aria-label")
    k = int(re.search(r"reading: (\d+)", label)[1])
    wait(chrome, lambda: f"chosen reading {k} (claim 5)" in chrome.page_source)
    row = table[(table.reading == k) & (table.claim == 5)].iloc[0]
    # PQ's directed runs under this reading: its variant by reading_variants.csv
    pq = variants[variants.algo == "pq"]
    for d in ("gamma", "beta", "trace"):
        pq = pq[pq[d].isin([row[d], ""])]
    metric = {"q": "value_error", "v": "value_error_v"}[row.error]
    want = summary[(summary.variant == pq.variant.iloc[0]) & (summary.algo == "pq") & (summary.regime == "directed")
                   & (summary.metric == metric)].set_index("episode")["mean"]
    label = f"learner: PQ; metric: {explorer_tables.TITLES[metric]}, directed learning;"
    lines = chrome.execute_script("""return Array.from(document.querySelectorAll('#vis g.mark-symbol path'))
        .map(p => p.getAttribute('aria-label')).filter(l => l && l.includes(arguments[0]))""", label)
    drawn = {int(re.search(r"episode: ([\d,]+)", s)[1].replace(",", "")): float(re.search(r"interval \(%\): ([\d.]+)", s)[1])
             for s in lines}
    assert drawn.keys() == set(want.index)
    assert all(math.isclose(drawn[e], 100 * want[e], rel_tol=1e-5) for e in drawn)  # inlined to 6 digits
    assert severe(chrome) == []


def test_the_rule_writes_the_same_bytes_again(searched, tmp_path):  # noqa: F811
    import yaml
    from pqrep.workflow import readings as reading_space
    spec = yaml.safe_load(TINY.read_text())["readings"]
    tables = searched / "results/tables"
    again = tmp_path / "explorer.html"
    explorer_page({"table": tables / "readings.csv", "variants": tables / "reading_variants.csv",
                   "summary": tables / "readings_summary.csv", "curves": tables / "summary.csv"},
                  {"options": reading_space.options(spec), "measures": spec["measures"]}, again)
    assert again.read_bytes() == (searched / "results/explorer.html").read_bytes()


def test_the_report_holds_the_page(searched, tmp_path):  # noqa: F811
    """The report embeds the page as it is (a reader opens it from there)."""
    import base64
    from workflow_helpers import snakemake
    report = tmp_path / "report.html"
    snakemake(searched, "--configfile", str(ROOT / "config" / "test.yaml"), str(TINY), "--config", "ablations={}",
              "claims={}", "--report", str(report), config=None)
    embedded = re.search(r'"data:text/html;[^"]*filename=explorer\.html;base64,([^"]+)"', report.read_text())
    assert embedded and base64.b64decode(embedded[1]) == (searched / "results/explorer.html").read_bytes()
