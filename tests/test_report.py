"""The HTML report as a reader sees it: rendered by headless Chromium, the
landing page must say what was replicated and show every claim's verdict, and
the figures must list in the paper's order with their captions."""
import os
import re
import shutil
import subprocess

import pandas as pd
import pytest

BROWSER = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--virtual-time-budget=10000"]


@pytest.fixture(scope="module")
def browser():
    if BROWSER is None:
        if os.environ.get("PQREP_REQUIRE_BROWSER"):
            pytest.fail("PQREP_REQUIRE_BROWSER is set but no chromium is installed")
        pytest.skip("no chromium here (make test installs it where it may: apt-get as root)")
    return BROWSER


def rendered(browser, page, tmp_path, then=None):
    """The DOM after the report's scripts ran; `then`: JavaScript run after
    load, as a reader's click would (the report's own `app` object)."""
    html = page.read_text()
    if then:
        script = f"<script>window.addEventListener('load', () => setTimeout(() => {{ {then} }}, 200));</script>"
        cut = html.rindex("</body>")
        html = html[:cut] + script + html[cut:]
    copy = tmp_path / "report.html"
    copy.write_text(html)
    p = subprocess.run([browser, *FLAGS, f"--user-data-dir={tmp_path / 'profile'}", "--dump-dom",
                        copy.as_uri()], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "</html>" in p.stdout, p.stderr[-2000:]
    return p.stdout


def text(html):
    return re.sub(r"\s+", " ", re.sub(r"<[^>]+>", " ", html))


def test_landing_page_says_what_this_is_and_shows_every_verdict(done, browser, tmp_path):
    dom = rendered(browser, done / "results/report.html", tmp_path)
    words = text(dom)
    assert "pqrep: a replication of PQ-learning" in words
    assert "make replicate" in words and "snakemake --configfile FILE" in words
    claims = pd.read_csv(done / "results/tables/claims.csv")
    rows = re.findall(r'<tr class="claim" data-verdict="([^"]+)">(.*?)</tr>', dom, re.S)
    assert [v for v, _ in rows] == claims.verdict.tolist()
    for (verdict, row), claim in zip(rows, claims.itertuples()):
        cells = [text(c).strip() for c in re.findall(r"<td[^>]*>(.*?)</td>", row, re.S)]
        assert cells[:3] == [str(claim.id), claim.claim, verdict]
    assert {"holds", "partly", "does not hold"} <= set(claims.verdict)  # the test run has each


def test_figures_list_in_the_papers_order_with_captions(done, browser, tmp_path):
    dom = rendered(browser, done / "results/report.html", tmp_path,
                   then="app.showCategory('Figures of the paper')")
    listed = re.findall(r"<td[^>]*>(\d\d[ab]?)</td><td[^>]*>(Figure [^<]+)</td>", dom)
    assert [n for n, _ in listed] == ["04", "05", "06a", "06b", "07", "08", "09", "10"]
    assert listed[0][1] == "Figure 4. Learning efficiency by self-learning"
    assert listed[3][1] == "Figure 6(b). Teacher-directed learning"


def test_claims_page_is_in_the_report(done, browser, tmp_path):
    dom = rendered(browser, done / "results/report.html", tmp_path, then="app.showCategory('Claims')")
    assert "the paper's claims, with verdicts" in text(dom)


def test_the_report_names_the_large_tables_instead_of_embedding_them(done):
    report = (done / "results/report.html").read_text()
    embedded = re.findall(r"filename=([^;]+);base64", report)
    assert "claims.csv" in embedded and not {"metrics.csv", "summary.csv"} & set(embedded)
    assert "results/tables/metrics.csv" in report and "results/tables/summary.csv" in report


def test_each_family_s_captions_name_the_family(done):
    """The captions of a family's figures and tables name it (their rules have
    no wildcard: the name comes from the rule's spec)."""
    from pqrep.workflow import config, plan
    from workflow_helpers import TEST_CONFIG
    built = plan.build(config.load([config.DEFAULT_FILE, TEST_CONFIG]))
    report = (done / "results/report.html").read_text()
    assert built.drawn and "family ." not in report and "Family :" not in report
    for family in built.drawn:
        assert f"Ablation family {family}." in report and f"Ablation family {family} per unit of compute." in report
    for family in built.sweeps:
        assert f"Ablation family {family}: final metrics" in report
    for family in built.scales:
        assert f"Family {family}: cost against the number of states." in report
