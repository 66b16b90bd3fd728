"""docs/design.md's worked examples, run as written: its study file through
the config and the plan, and its metric and figure diffs applied to a copy
of the checkout.  When an edit of the code makes a diff no longer apply,
write the example again (make the edit in a copy, then `diff -ru`)."""
import math
import os
import re
import shutil
import subprocess
import sys

from pqrep.workflow import config, plan

from workflow_helpers import ENV, ROOT, SNAKEMAKE, TEST_CONFIG

DESIGN = ROOT / "docs" / "design.md"


def example(heading, language):
    """The first ```language block after the paragraph that starts with **heading.**"""
    text = DESIGN.read_text()
    start = text.index(f"**{heading}.**")
    found = re.compile(rf"^```{language}\n(.*?)^```$", re.M | re.S).search(text, start)
    assert found, f"docs/design.md: no {language} block after **{heading}.**"
    return found.group(1)


def checkout(dest, diff=None):
    """A copy of what the workflow runs from, with docs/design.md's `diff` applied."""
    dest.mkdir()
    shutil.copy(ROOT / "Snakefile", dest)
    for part in ("workflow", "src", "config", "profiles"):
        shutil.copytree(ROOT / part, dest / part, symlinks=True, ignore=shutil.ignore_patterns("__pycache__"))
    if diff:
        p = subprocess.run(["git", "apply", "-p1", "-"], input=diff, cwd=dest, capture_output=True, text=True)
        assert p.returncode == 0, f"docs/design.md's diff no longer applies: {p.stderr}"
    return dest


def test_the_study_example_plans_its_family(tmp_path):
    study = tmp_path / "discount.yaml"
    study.write_text(example("A study", "yaml"))
    built = plan.build(config.load([config.DEFAULT_FILE, TEST_CONFIG, study]))
    family = built.families["gamma"]
    assert family.study == "discount" and family.variants == ("gamma_0.95", "gamma_0.99")
    assert family.swept == "gamma"
    runs = [r for r in built.computed if r.variant in family.variants]
    # two variants x two algos x the test config's regimes (self, directed) and seeds (0, 1)
    assert len(runs) == 16 and {r.algo for r in runs} == {"pq", "qlambda"}
    assert {built.variants[v]["gamma"] for v in family.variants} == {0.95, 0.99}
    assert "gamma" in built.drawn and built.ablation_spec("gamma")["family"] == "gamma"



def test_the_study_example_adds_only_its_own_runs_to_a_finished_tree(done, tmp_path):
    study = tmp_path / "discount.yaml"
    study.write_text(example("A study", "yaml"))
    p = subprocess.run([SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "--directory", str(done), "-n",
                        "--configfile", str(TEST_CONFIG), str(study)],
                       capture_output=True, text=True, timeout=300, env={**os.environ, **ENV})
    assert p.returncode == 0, (p.stdout + p.stderr)[-3000:]
    jobs = planned(p.stdout + p.stderr)
    # its 16 runs, the ground truths of its two discounts, its two variants' tables
    # and its figures, and the tables that list every family; no job of another family
    assert jobs == {"learn": 16, "ground_truth": 2, "variant_tables": 2, "ablation": 1, "sweep": 1,
                    "aggregate": 1, "claims": 1, "article": 1, "article_pdf": 1, "manifest": 1, "all": 1}


METRIC_CHECK = """
import math, sys
import numpy as np
from pqrep.measure import aggregate, metrics
from pqrep.workflow import config
from test_metrics import hand_case
assert metrics.__file__.startswith(sys.argv[1]), metrics.__file__
Qh, Q_true, V_true, terminal = hand_case()
# the learned states' errors of tests/test_metrics.py: 90/100, 0/50, 95/95, 50/200, 100/200, 10/10
print(metrics.metrics(Qh, Q_true, V_true, terminal)["value_error_max"])
print(metrics.metrics(0 * Qh, Q_true, V_true, terminal)["value_error_max"])
run = {"episodes": np.array([1, 2]), "Q": np.stack([0 * Qh, Qh]),
       **{c: np.zeros(2, dtype=np.int64) for c in metrics.COUNTERS}}
rows = metrics.run_rows(run, Q_true, V_true, terminal)
print(dict(zip(metrics.RUN_COLUMNS, rows[1]))["value_error_max"])
print("value_error_max" in aggregate.WIDE_COLUMNS)
config.validate({"ablations": {"x": {"metrics": ["value_error_max"], "variants": {"a": {}}}}})
print("valid")
"""


def test_the_metric_example_measures_every_snapshot(tmp_path):
    repo = checkout(tmp_path / "repo", example("A metric", "diff"))
    src = str(repo / "src")
    p = subprocess.run([sys.executable, "-c", METRIC_CHECK, src], capture_output=True, text=True,
                       env={**os.environ, **ENV, "PYTHONPATH": os.pathsep.join([src, str(ROOT / "tests")])})
    assert p.returncode == 0, p.stderr[-3000:]
    found, none_learned, in_row, in_tables, valid = p.stdout.split()
    assert float(found) == 1.0 and math.isnan(float(none_learned)) and float(in_row) == 1.0
    assert in_tables == "True" and valid == "valid"


def planned(out):
    return {m[0]: int(m[1]) for m in re.findall(r"^(\w+)\s+(\d+)$", out, re.M) if m[0] != "total"}


def test_the_figure_example_draws_from_the_tables_alone(done, tmp_path):
    repo = checkout(tmp_path / "repo", example("A figure", "diff"))
    work = tmp_path / "work"
    shutil.copytree(done, work, symlinks=True)
    base = [SNAKEMAKE, "-s", str(repo / "Snakefile"), "--directory", str(work), "--configfile", str(TEST_CONFIG)]
    env = {**os.environ, **ENV}
    p = subprocess.run([*base, "-n"], capture_output=True, text=True, timeout=300, env=env)
    assert p.returncode == 0, (p.stdout + p.stderr)[-3000:]
    jobs = planned(p.stdout + p.stderr)
    assert jobs["fig_backups"] == 1 and jobs["manifest"] == 1 and jobs["curve_figure"] == 6
    assert not {"learn", "ground_truth", "aggregate", "claims"} & set(jobs)
    p = subprocess.run([*base, "--cores", "2", "results/figures/backups.png"], capture_output=True, text=True,
                       timeout=300, env=env)
    assert p.returncode == 0, (p.stdout + p.stderr)[-3000:]
    assert planned(p.stdout + p.stderr) == {"fig_backups": 1}  # asked for alone: its tables are up to date
    png = work / "results" / "figures" / "backups.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    assert (work / "results" / "figures" / "backups.pdf").is_file()


CLAIM_CHECK = """
import sys
import pandas as pd
from pqrep.judge import beyond, claims
from pqrep.workflow import config, plan
default, test, study = sys.argv[2:5]
built = plan.build(config.load([default, test, study]))
told = built.claims[20]
rows = [("gamma_0.95", "directed", algo, e, "value_error", 2, m, 0.01, low, high, False)
        for e in (20, 40) for algo, m, low, high in (("pq", 0.10, 0.08, 0.12), ("qlambda", 0.50, 0.45, 0.55))]
summary = pd.DataFrame(rows, columns=["variant", "regime", "algo", "episode", "metric", "n", "mean", "std",
                                      "ci_low", "ci_high", "few_learned"])
episode, measured, verdict, rule = beyond.CLAIMS[20].judge(summary, built.states, told)
worse = summary.assign(ci_low=summary.ci_low.where(summary.algo != "qlambda", 0.11))
print(told["variant"], told["family"], claims.TOLD[20], episode, verdict, beyond.CLAIMS[20].judge(worse, built.states, told)[2])
print(measured)
"""


def test_the_claim_example_is_planned_and_judged(tmp_path):
    """docs/design.md's claim: its diff applied to a copy, the study of
    **A study** declaring it is planned, and it is judged on a summary made
    here: PQ's interval below Q(λ)'s at the last checkpoint holds; overlapping,
    it does not."""
    repo = checkout(tmp_path / "repo", example("A claim", "diff"))
    study = tmp_path / "discount.yaml"
    study.write_text(example("A study", "yaml") + example("A claim", "yaml"))
    src = str(repo / "src")
    p = subprocess.run([sys.executable, "-c", CLAIM_CHECK, src, str(repo / "config" / "config.yaml"),
                        str(TEST_CONFIG), str(study)], capture_output=True, text=True,
                       env={**os.environ, **ENV, "PYTHONPATH": src})
    assert p.returncode == 0, p.stderr[-3000:]
    first, measured = p.stdout.splitlines()
    assert first == "gamma_0.95 gamma variant 40 holds does not hold"
    assert measured == "PQ 10.0% [8.0, 12.0] (n=2) vs Q(λ) 50.0% [45.0, 55.0] (n=2)"
