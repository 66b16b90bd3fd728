"""The plan's functions one by one (pqrep.workflow.plan), on a tiny config
written here, the test config and its two studies: what each spec holds,
read by hand from the config, counted by a plain loop over it, or built
from pqrep.layout's paths.  Fast: planning only, no snakemake."""
import re

import pytest
import yaml

from pqrep import layout
from pqrep.judge import targets as paper_targets
from pqrep.learners import registry
from pqrep.workflow import code_versions, config, plan
from pqrep.workflow.plan import Family
from pqrep.workflow.runs import Run

from workflow_helpers import ROOT, TEST_CONFIG

TOY = ROOT / "tests" / "learners" / "sarsa.py"

# the paper variant: 20 x 10 bins, three learners, directed only, seeds 0 and 3;
# gammas: 7 variants sweeping gamma with q and pq_sp in both regimes;
# res: two resolutions, its reference given; quiet: one variant, drawn nowhere
TINY = {
    "task": {"d_bin": 25, "theta_bin": 10, "max_steps": 50},
    "run": {"algos": ["pq", "q", "qlambda"], "regimes": ["directed"], "seeds": [0, 3],
            "episodes": 1500, "checkpoints": [10, 1280]},
    "maps": {"seed": 3, "directed_episode": 1280},
    "study": "tiny",
    "ablations": {
        "gammas": {"algos": ["q", "pq_sp"], "regimes": ["self", "directed"],
                   "variants": {f"g{k}": {"gamma": g} for k, g in enumerate([0.5, 0.6, 0.7, 0.75, 0.8, 0.85, 0.95], 1)}},
        "res": {"algos": ["pq"], "reference": ["pq"], "metrics": ["value_error"],
                "compute_metric": "return_gap", "variants": {"r1": {"task.d_bin": 50}, "r2": {"task.d_bin": 100}}},
        "quiet": {"algos": ["pq"], "reference": [], "figures": False, "variants": {"q1": {"task.theta_bin": 5}}},
    },
}


@pytest.fixture(scope="module")
def tiny_cfg(tmp_path_factory):
    path = tmp_path_factory.mktemp("tiny") / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY))
    return config.load([config.DEFAULT_FILE, path])


@pytest.fixture(scope="module")
def tiny(tiny_cfg):
    return plan.build(tiny_cfg)


@pytest.fixture(scope="module")
def test_run():
    return plan.build(config.load([config.DEFAULT_FILE, TEST_CONFIG]))


@pytest.fixture(scope="module")
def readings():
    """The test config's reading search alone (as the test suite runs it)."""
    cfg = config.load([config.DEFAULT_FILE, TEST_CONFIG, ROOT / "config" / "test_readings.yaml"],
                      {"ablations": {}, "claims": {}})
    return plan.build(cfg)


@pytest.fixture(scope="module")
def tasks():
    """The test config with the tasks study (config/studies/tasks.yaml)."""
    return plan.build(config.load([config.DEFAULT_FILE, TEST_CONFIG, ROOT / "config" / "studies" / "tasks.yaml"]))


# --- the families ------------------------------------------------------------

def test_each_declared_family_becomes_one_family_of_the_plan(tiny_cfg):
    p = plan.build(tiny_cfg)
    assert p.cfg is tiny_cfg
    assert p.families == {
        "gammas": Family("gammas", "tiny", ("g1", "g2", "g3", "g4", "g5", "g6", "g7"), "gamma", False, True),
        "res": Family("res", "tiny", ("r1", "r2"), "task.d_bin", True, True),
        "quiet": Family("quiet", "tiny", ("q1",), "task.theta_bin", True, False)}
    assert p.drawn == ["gammas", "res"] and p.sweeps == ["gammas", "res"] and p.scales == ["res"]


def test_a_family_given_by_config_override_is_its_own_study():
    """--config ablations=... is taken whole, without the files' `study:`."""
    cfg = config.load([config.DEFAULT_FILE, TEST_CONFIG],
                      {"ablations": {"mine": {"algos": ["pq"], "variants": {"m1": {"gamma": 0.95}}}}, "claims": {}})
    assert "study" not in cfg["ablations"]["mine"]
    assert plan.build(cfg).families == {"mine": Family("mine", "mine", ("m1",), "gamma", False, True)}


@pytest.mark.parametrize("variants, swept", [
    ({"a": {"gamma": 0.5}, "b": {"gamma": 0.6}}, "gamma"),
    ({"a": {"task.slip": 0.1}}, "task.slip"),
    ({"a": {"gamma": 0.5}, "b": {"task.slip": 0.1}}, None),  # two parameters
    ({"a": {"gamma": 0.5, "task.slip": 0.1}}, None),  # one variant setting two
    ({"a": {"gamma": 0.5}, "b": {}}, None),  # one variant setting none
    ({"a": {}}, None),
])
def test_a_family_sweeps_the_one_parameter_every_variant_sets(variants, swept):
    assert plan._swept({"variants": variants}) == swept


@pytest.mark.parametrize("variants, changes", [
    ({"a": {"task.d_bin": 12.5}}, True),
    ({"a": {"gamma": 0.5}, "b": {"task.theta_bin": 2.5}}, True),
    ({"a": {"task.slip": 0.1}}, False),
    ({"a": {}}, False),
])
def test_a_family_changes_the_resolution_when_a_variant_sets_a_bin(variants, changes):
    assert plan._changes_resolution({"variants": variants}) is changes


def test_a_title_lists_six_variants_at_most():
    assert plan.variant_list(["a", "b", "c", "d", "e", "f"]) == "a, b, c, d, e, f"
    assert plan.variant_list(["a", "b", "c", "d", "e", "f", "g"]) == "7 variants, a, b ... g"
    assert plan.variant_list(["v1", "v2", "v3"], most=2) == "3 variants, v1, v2 ... v3"
    assert plan.variant_list(["v1", "v2"], most=2) == "v1, v2"


def test_an_ablation_draws_the_paper_s_runs_of_the_learners_it_varies(tiny):
    """No reference given: each of its learners the paper runs (q), never
    another in its place (pq_sp is not pq), in the family's order."""
    assert tiny.ablation_spec("gammas") == {
        "family": "gammas", "regimes": ["directed"],  # the family's self is not the paper's
        "curves": [("paper", "q")] + [(f"g{k}", a) for k in range(1, 8) for a in ("q", "pq_sp")],
        "metrics": ["pct_learned", "value_error", "acc_semi"], "compute_metric": "value_error",
        "title": "Ablation gammas: 7 variants, g1, g2 ... g7 beside the paper's settings"}


def test_a_family_draws_the_schema_s_defaults_where_it_gives_none(tiny, readings):
    """What a family leaves out it takes from the schema file's defaults of a
    family block: the metrics it draws, and whether it lies outside the
    paper's text; the reading search's families (made after validating) too."""
    text = yaml.safe_load((ROOT / "src" / "pqrep" / "workflow" / "schemas" / "config.schema.yaml").read_text())
    block = text["properties"]["ablations"]["additionalProperties"]["properties"]
    defaults = {k: p["default"] for k, p in block.items() if "default" in p}
    assert set(defaults) == {"figures", "outside_text", "metrics", "compute_metric"}
    spec = tiny.ablation_spec("gammas")
    assert (spec["metrics"], spec["compute_metric"]) == (defaults["metrics"], defaults["compute_metric"])
    searched = [f for f in readings.cfg["ablations"] if f.startswith("readings_")]
    assert searched
    for f in searched:
        assert {k: readings.cfg["ablations"][f][k] for k in defaults} == {**defaults, "figures": False}
    assert readings.diagnosis_spec()["outside"] == []


def test_an_ablation_s_given_reference_keeps_the_paper_s_learners(tiny, test_run):
    assert tiny.ablation_spec("res") == {
        "family": "res", "curves": [("paper", "pq"), ("r1", "pq"), ("r2", "pq")], "regimes": ["directed"],
        "metrics": ["value_error"], "compute_metric": "return_gap",
        "title": "Ablation res: r1, r2 beside the paper's settings"}
    # an empty reference: the family alone, and the title says nothing of the paper
    quiet = tiny.ablation_spec("quiet")
    assert quiet["curves"] == [("q1", "pq")] and quiet["title"] == "Ablation quiet: q1"
    # one variant: the test config's baselines, beside the paper's PQ
    assert test_run.ablation_spec("baselines")["curves"] == [("paper", "pq"), ("baselines", "q"),
                                                             ("baselines", "dyna_q"), ("baselines", "psweep")]


def test_a_sweep_reads_the_swept_value_of_each_curve_s_variant(tiny, test_run):
    """gamma: the schema's 0.9 for the paper, each variant's own; slip: 0 and 0.1."""
    gammas = [0.5, 0.6, 0.7, 0.75, 0.8, 0.85, 0.95]
    assert tiny.sweep_spec("gammas") == {
        "family": "gammas", "parameter": "gamma", "regimes": ["directed"],
        "points": [(0.9, "paper", "q")]
                  + [(g, f"g{k}", a) for k, g in enumerate(gammas, 1) for a in ("q", "pq_sp")]}
    assert test_run.sweep_spec("noise") == {
        "family": "noise", "parameter": "task.slip", "regimes": ["directed"],
        "points": [(0, "paper", "pq"), (0, "paper", "qlambda"), (0.1, "slip_0.1", "pq"), (0.1, "slip_0.1", "qlambda")]}


def test_a_sweep_never_joins_two_learners(tmp_path):
    """A family of PQ with spatial propagation alone over beta, PQ its
    reference: the figure draws PQ beside it, the sweep takes pq_sp's points alone."""
    sp = {**TINY, "ablations": {"sp": {"algos": ["pq_sp"], "reference": ["pq"], "variants": {
        "b1": {"learners.pq.beta": 0.1}, "b2": {"learners.pq.beta": 0.5}}}}}
    path = tmp_path / "sp.yaml"
    path.write_text(yaml.safe_dump(sp))
    built = plan.build(config.load([config.DEFAULT_FILE, path]))
    assert built.ablation_spec("sp")["curves"] == [("paper", "pq"), ("b1", "pq_sp"), ("b2", "pq_sp")]
    assert built.sweep_spec("sp")["points"] == [(0.1, "b1", "pq_sp"), (0.5, "b2", "pq_sp")]


def test_a_reference_the_paper_does_not_run_is_refused_in_one_line(tmp_path):
    bad = {**TINY, "ablations": {"res": {**TINY["ablations"]["res"], "reference": ["dyna_q", "pq"]}}}
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(bad))
    with pytest.raises(config.ConfigError) as e:
        config.load([config.DEFAULT_FILE, path])
    assert str(e.value) == ("ablations.res.reference: 'dyna_q' is not run by the paper variant "
                            "(run.algos: pq, q, qlambda); add it to run.algos or leave it out")


def test_a_scale_family_counts_each_variant_s_states(tiny):
    """500 / d_bin x 100 / theta_bin bins: 10 x 10 and 5 x 10; q1: 20 x 20."""
    assert tiny.scale_spec("res") == {"family": "res", "points": [("r1", "pq", 100), ("r2", "pq", 50)],
                                      "regimes": ["directed"], "also_differ": []}
    assert tiny.scale_spec("quiet") == {"family": "quiet", "points": [("q1", "pq", 400)], "regimes": ["directed"],
                                        "also_differ": []}


def test_a_scale_family_whose_variants_differ_in_more_than_size_says_so():
    """Exponents fitted over variants that also change gamma are not of size
    alone: the spec names what else differs, the figure's title says it;
    ground_truth.* (a check of the ground truth, no run's setting) is not counted."""
    from pqrep.workflow.stages.figures import scale_title
    raw = {"ablations": {"grow": {"algos": ["pq"], "variants": {
        "g1": {}, "g2": {"task.d_bin": 25, "gamma": 0.95, "ground_truth.require_positive": False}}}}}
    built = plan.build(config.validate(raw))
    spec = built.scale_spec("grow")
    assert spec["also_differ"] == ["gamma"]
    assert scale_title(spec) == ("grow: cost against the number of states\n(its variants also differ in gamma: "
                                 "the exponents are not of size alone)")
    assert scale_title({**spec, "also_differ": []}) == "grow: cost against the number of states"


# --- the paper's figures -----------------------------------------------------

def test_a_curve_figure_draws_the_paper_variant_s_learners(tiny):
    """The tiny config: directed only (figures 8 to 10), seeds 0 and 3, snapshots
    at its checkpoints and its last episode."""
    assert list(tiny.curves) == ["fig8", "fig9", "fig10"]
    spec = tiny.curve_spec("fig9")
    assert spec == {"variant": "paper", "regime": "directed", "metrics": ["value_error"],
                    "title": "Figure 9. Averaged value errors by directed-learning", "algos": ["pq", "q", "qlambda"],
                    "n_seeds": 2,
                    "marks": paper_targets.marks("fig9", "directed", ["pq", "q", "qlambda"], ["value_error"],
                                                 [10, 1280, 1500])}
    assert spec["marks"]  # claim 5's rule on PQ, read at its first checkpoint
    assert tiny.curve_spec("fig10")["metrics"] == ["acc_optimal", "acc_semi"]


def test_a_map_figure_names_its_episode_seed_and_grid(tiny, test_run):
    """fig6b of the tiny config: 1,280 episodes of seed 3 on 20 x 10 bins, Q(lambda)
    then PQ (figure 6's rows, whatever the config's order)."""
    assert tiny.map_spec("fig6b") == {"episode": 1280,
                                      "title": "Figure 6(b). Teacher-directed learning in 1,280 episodes, seed 3",
                                      "labels": ["Q(λ)", "PQ"], "n_d": 20, "n_theta": 10}
    assert tiny.map_runs("fig6b") == [Run("paper", "directed", a, 3) for a in ("qlambda", "pq")]
    assert test_run.map_spec("fig6a")["title"] == "Figure 6(a). Self-learning in 80 episodes, seed 0"
    assert test_run.map_runs("fig6a") == [Run("paper", "self", a, 0) for a in ("qlambda", "pq")]


# --- the studies ---------------------------------------------------------------

def test_the_tasks_study_lists_the_robot_first_then_every_other_task(tasks):
    """config/studies/tasks.yaml: its robot variant stands for the paper's robot."""
    spec = tasks.tasks_spec()
    study = yaml.safe_load((ROOT / "config" / "studies" / "tasks.yaml").read_text())["ablations"]
    others = [n for fam, s in study.items() if fam != "tasks_robot" for n in s["variants"]]
    assert [s["variant"] for s in spec] == ["robot", *others]
    assert [s["label"] for s in spec] == ["robot (paper)", *others]
    for s in spec:
        assert s["task"] == tasks.variants[s["variant"]]["task"] and s["beta"] == 0.2  # the schema's beta


def test_without_a_robot_variant_the_tasks_table_reads_the_paper_s(tmp_path):
    cfg = config.load([config.DEFAULT_FILE, TEST_CONFIG], {
        "ablations": {"lake": {"algos": ["pq"], "variants": {"lake": {
            "task.name": "frozenlake", "gamma": 0.99, "ground_truth.require_positive": False,
            "learners.pq.beta": 0.3}}}}, "claims": {}})
    spec = plan.build(cfg).tasks_spec()
    assert [(s["variant"], s["label"], s["beta"]) for s in spec] == [("paper", "robot (paper)", 0.2),
                                                                    ("lake", "lake", 0.3)]
    assert spec[1]["task"]["name"] == "frozenlake" and "name" not in spec[0]["task"]


def test_the_best_reading_reads_every_assigned_run_at_the_maps_seed(readings):
    """Every learner's run settings (the families readings_<algo>, and the paper's)
    in both regimes at seed 0; the truths by gamma: the paper's at 0.9, at 0.95
    the first variant's of that gamma."""
    spec = readings.best_reading_spec()
    pairs = [("paper", "pq"), ("paper", "qlambda")]
    for algo in ("pq", "qlambda"):
        pairs += [(v, algo) for v in readings.families[f"readings_{algo}"].variants]
    assert spec["runs"] == {f"{v}/{r}/{a}": layout.run_path(v, r, a, 0)
                            for v, a in sorted(pairs) for r in ("directed", "self")}
    assert list(spec["runs"]) == sorted(spec["runs"])
    first_at = {}
    for name, v in readings.variants.items():
        first_at.setdefault(v["gamma"], name)
    truths = {v: layout.truth_path(first_at[readings.variants[v]["gamma"]]) for v, _ in pairs}
    assert spec["truths"] == dict(sorted(truths.items()))
    assert sorted(set(spec["truths"].values())) == [layout.truth_path("paper"), layout.truth_path(first_at[0.95])]
    assert (spec["seed"], spec["n_seeds"], spec["grid"]) == (0, 2, [20, 20])
    assert list(spec["curves"]) == ["fig4", "fig5", "fig7", "fig8", "fig9", "fig10"]
    assert spec["maps"]["fig6b"] == ("directed", 20, "Figure 6(b). Teacher-directed learning")
    assert len(spec["readings"]) == 12 and len(spec["assignment"]) == 12  # 16 less 4
    # what the job reads of the reading plan, nothing more (its params rerun it)
    assert set(spec) == {"readings", "assignment", "decisions", "measures", "curves", "maps", "map_algos", "seed",
                         "n_seeds", "grid", "runs", "truths"}


def test_the_article_reads_the_tables_of_the_studies_it_has(test_run, readings, tasks):
    t = layout.table_path
    base = [t("claims.csv"), t("summary.csv"), t("diagnosis.csv"), t("both_learned.csv"), t("diagnosis_outside.csv")]
    # the paper's beta family (the test config has it; the reading search's alone has none)
    assert test_run.written_tables() == base + [t("ablation_beta.csv"), t("scale_scale.csv")]
    assert readings.written_tables() == base + [t("readings.csv"), t("readings_summary.csv"),
                                                t("readings_shares.csv"), t("readings_best.csv")]
    assert tasks.written_tables() == base + [t("tasks.csv"), t("tasks_claims.csv"), t("ablation_beta.csv"),
                                             t("scale_scale.csv")]


# --- code versions and wildcards ----------------------------------------------

LEARN = "pqrep.workflow.stages.learn"


def test_a_shipped_learner_s_code_is_the_learn_stage_and_its_family_s_module(test_run):
    """pq_sp runs pq's file; q runs qlambda's; the registry's declarations are not
    hashed again (the learner's file holds its own)."""
    pq = code_versions.version(LEARN, "pqrep.learners.pq", declarations=False)
    assert test_run.learn_code("pq") == test_run.learn_code("pq_sp") == pq
    assert test_run.learn_code("q") == code_versions.version(LEARN, "pqrep.learners.qlambda", declarations=False)
    assert pq != code_versions.version(LEARN, "pqrep.learners.pq") and test_run.learn_code("q") != pq


@pytest.fixture()
def toy():
    registry.add([TOY])
    yield
    registry._FAMILIES.pop("sarsa", None)  # the other tests' registry is the shipped one


def test_an_added_learner_s_code_is_the_learn_stage_and_its_file(toy, test_run):
    code = test_run.learn_code("sarsa")
    assert code == code_versions.version(LEARN, files=(TOY,), declarations=False)
    assert code not in (code_versions.version(LEARN, declarations=False),
                        code_versions.version(LEARN, files=(TOY,)))


def test_the_wildcards_take_the_names_the_config_takes(toy):
    w = plan.wildcards()
    for name in ("paper", "beta_0.1", "Scale_X2", "r_pq_6cabe4e83a", "a+b-c", "0"):
        assert re.fullmatch(w["variant"], name)
    for name in ("_x", ".x", "a/b", "a b", ""):
        assert not re.fullmatch(w["variant"], name)
    assert [r for r in ("self", "directed", "selfdirected", "self|directed") if re.fullmatch(w["regime"], r)] \
        == ["self", "directed"]
    known = ["pq", "pq_sp", "pq_tp", "qlambda", "q", "dyna_q", "psweep", "sarsa"]  # the toy, once added
    assert [a for a in [*known, "pq_", "sarsa2"] if re.fullmatch(w["algo"], a)] == known
    assert re.fullmatch(w["seed"], "12") and not re.fullmatch(w["seed"], "1a")


# --- the properties (mutmut 3 leaves decorated functions unmutated: tested all the same) ---

def test_the_computed_runs_are_those_that_are_their_own_source(test_run, tiny):
    for p in (test_run, tiny):
        assert p.computed == [r for r in p.runs if p.source[r] == r]
        assert set(p.source.values()) == set(p.computed)
    # tiny: q1's runs differ from the paper's by theta_bin only; the paper's 3 learners x 2 seeds,
    # gammas 7 x 2 algos x 2 regimes x 2 seeds, res 2 x 2 seeds, quiet 1 x 2 seeds: nothing shared
    assert len(tiny.computed) == len(tiny.runs) == 6 + 56 + 4 + 2


def test_a_teacher_or_failure_variant_is_not_the_paper_s_runs():
    """The schema's defaults, with a family of both regimes: a directed run's
    setting holds its teacher's options, a self run's none (self-learning
    ignores them, and shares the paper's runs); a task's `failure` is in its
    runs' setting and its ground truth's."""
    cfg = config.validate({"ablations": {"teach": {"algos": ["pq"], "variants": {
        "wrong": {"regimes.directed.teacher_error": 0.2}, "random": {"regimes.directed.teacher": "random"},
        "right": {"regimes.directed.teacher_error": 0}, "stay": {"task.failure": "stay"}}}}})
    p = plan.build(cfg)

    def source(variant, regime):
        return p.source[Run(variant, regime, "pq", 0)].variant
    spec = p.run_spec(Run("wrong", "directed", "pq", 0))
    assert (spec["teacher"], spec["teacher_error"]) == ("optimal", 0.2)
    assert not {"teacher", "teacher_error"} & set(p.run_spec(Run("wrong", "self", "pq", 0)))
    assert [source(v, "directed") for v in ("wrong", "random", "right", "stay")] == ["wrong", "random", "paper", "stay"]
    assert [source(v, "self") for v in ("wrong", "random", "right", "stay")] == ["paper", "paper", "paper", "stay"]
    assert p.truth_of["wrong"] == "paper" and p.truth_of["stay"] == "stay"


def test_variants_that_differ_only_in_their_start_states_share_one_ground_truth():
    """Where an episode starts changes no value of V* (issue 40): the ground
    start of uniform states reads the paper's ground truth (whose episodes start
    on the ground); a task that differs in more has its own."""
    cfg = config.validate({"ablations": {"start": {"algos": ["pq"], "variants": {
        "states": {"task.start": "states"}, "states_stay": {"task.start": "states", "task.failure": "stay"}}}}})
    p = plan.build(cfg)
    assert p.variants["paper"]["task"]["start"] == "ground"
    assert p.truth_of["states"] == "paper" and p.truth_of["states_stay"] == "states_stay"
    assert sorted(p.truths) == ["paper", "states_stay"]
    assert p.run_spec(Run("states", "self", "pq", 0))["task"]["start"] == "states"


def test_every_variant_keeps_snapshots_at_its_checkpoints_and_last_episode(tiny, test_run):
    assert tiny.episodes["paper"] == [10, 1280, 1500] and tiny.episodes["g7"] == [10, 1280, 1500]
    # the test config's last episode, 80, is a checkpoint already
    assert all(e == [10, 20, 40, 80] for e in test_run.episodes.values()) and len(test_run.episodes) == 8


def test_the_tasks_study_adds_a_ground_truth_per_standard_task(tasks):
    """Its robot variant reads the paper's truth; each standard task its own;
    claims 12 and 13 name no variant: the tasks table's."""
    assert tasks.truths == ["paper", "slip_0.1", "continuous", "scale_x2", "frozenlake", "frozenlake_slippery",
                            "cliffwalking", "taxi", "mountaincar"]
    assert tasks.task_variants == ["robot", "frozenlake", "frozenlake_slippery", "cliffwalking", "taxi",
                                   "mountaincar"]
    assert tasks.claims[12] == tasks.claims[13] == {"family": "tasks"}
