"""A learner added from outside pqrep (tests/learners/sarsa.py): its file and
its twin, then a config that names it.  The registry knows it, the schema
takes it, the figures label it, and the workflow runs it end to end."""
import shutil

import pandas as pd
import pytest
import yaml

from pqrep.layout import RUN_COUNTERS
from pqrep.learners import params, registry
from twins.scripts import scripted_experience
from pqrep.workflow import config as configuration, schema
from test_learners_vs_twins import compare
from workflow_helpers import ROOT, TEST_CONFIG, snakemake

TOY = ROOT / "tests" / "learners" / "sarsa.py"


@pytest.fixture()
def toy():
    registry.add([TOY])
    yield
    registry._FAMILIES.pop("sarsa", None)  # the other tests' registry is the shipped one


def test_the_registry_reads_what_each_shipped_file_declares():
    assert list(registry.families()) == ["dyna_q", "pq", "psweep", "qlambda"]
    assert registry.algos()["pq_sp"] == ("pq", {"temporal": False})
    assert registry.algos()["q"] == ("qlambda", {"lambda": 0.0})
    assert registry.defaults("pq") == {"alpha": 0.5, "beta": 0.2, "threshold": 0.001,
                                       "spatial": True, "temporal": True}
    assert registry.labels()["qlambda"] == "Q(λ)" and registry.colours()["pq"] == "tab:red"
    blocks = schema.schema()["properties"]["learners"]["properties"]
    assert blocks["psweep"]["properties"]["n"]["anyOf"][1] == {"const": float("inf")}


def test_the_toy_learner_is_unknown_until_a_config_names_its_file():
    with pytest.raises(ValueError, match="unknown algorithm 'sarsa'"):
        params.learner_params("sarsa", {})


@pytest.mark.usefixtures("kernels")
def test_the_toy_kernel_equals_its_twin(toy, small_task, small_truth):
    from learners.sarsa_twin import sarsa_twin
    starts, actions = scripted_experience(small_task, small_truth, 40, 30, seed=1)
    Q, counters = compare(small_task, small_truth, "sarsa", {"alpha": 0.5}, sarsa_twin, starts, actions)
    assert (Q > 0).any()  # it did learn
    # what it does not count stays 0: how episodes end, trace cuts, the states visited
    counts = dict(zip(RUN_COUNTERS, counters.tolist()))
    assert [counts[c] for c in ("successes", "failures", "cuts", "trace_cuts", "visited")] == [0] * 5
    assert counts["steps"] > 0 and counts["backups"] == counts["steps"]
    with pytest.raises(ValueError, match=r"^alpha: 2 is greater than the maximum of 1$"):
        params.learner_params("sarsa", {"alpha": 2})


def test_a_bad_learner_file_stops_the_config_with_one_line(tmp_path):
    bad = tmp_path / "mine.py"
    bad.write_text("LEARNER = {'family': 'other', 'description': '', 'params': {}, 'algos': {}}\n")
    with pytest.raises(configuration.ConfigError,
                       match=r"^learner_files.0: .*mine.py: LEARNER family 'other' must be the file's name 'mine' \(set by --config\)$"):
        configuration.load([TEST_CONFIG], {"learner_files": [str(bad)]})
    with pytest.raises(configuration.ConfigError, match=r"^learner_files.0: .*nowhere.py: no such file \(set by --config\)$"):
        configuration.load([TEST_CONFIG], {"learner_files": [str(tmp_path / "nowhere.py")]})


def test_the_toy_learner_runs_through_the_workflow(toy, done, tmp_path):
    """The finished test-config folder, and a study that adds the toy: only
    its runs and what reads them are computed; its rows, figure and label are there."""
    work = tmp_path / "work"
    shutil.copytree(done, work, symlinks=True)
    study = tmp_path / "toy.yaml"
    study.write_text(yaml.safe_dump({
        "study": "toy", "learner_files": [str(TOY)],
        "ablations": {"toy": {"algos": ["sarsa"], "regimes": ["directed"], "reference": ["pq"],
                              "variants": {"toy": {"learners.sarsa.alpha": 0.25}}}}}))
    p = snakemake(work, "--cores", "2", "results/tables/ablation_toy.csv", "results/figures/ablation_toy.png",
                  "--configfile", str(TEST_CONFIG), str(study), config=None)
    log = (p.stdout + p.stderr).splitlines()
    learned = [log[k + 2] for k, line in enumerate(log) if line.strip() in ("rule learn:", "localrule learn:")]
    # the toy's two seeds, nothing of the test config again
    assert sorted(learned) == [f"    output: results/runs/toy/directed/sarsa/seed{seed}.npz, "
                               f"results/runs/toy/directed/sarsa/seed{seed}.csv, "
                               f"results/provenance/runs/toy/directed/sarsa/seed{seed}.npz.json" for seed in (0, 1)]
    for seed in (0, 1):
        assert (work / f"results/runs/toy/directed/sarsa/seed{seed}.npz").is_file()
    table = pd.read_csv(work / "results/tables/ablation_toy.csv")
    assert set(table.algo) >= {"sarsa", "pq"}
    # its variant's own tables: the summary of every variant is not asked for
    assert "localrule aggregate:" not in log and "localrule variant_tables:" in log
    summary = pd.read_csv(work / "results/tables/variants/toy/summary.csv")
    toy = summary[(summary.algo == "sarsa") & (summary.metric == "pct_learned")]
    assert len(toy) == 4 and toy["mean"].between(0, 1).all()
    assert (work / "results/figures/ablation_toy.png").stat().st_size > 10_000
    from pqrep.plots.style import learner_colour, learner_label
    assert (learner_label("sarsa"), learner_colour("sarsa")) == ("SARSA", "tab:olive")
