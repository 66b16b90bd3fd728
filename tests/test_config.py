"""The configuration (pqrep.workflow.config) by its functions, without the
workflow: files loaded and merged, defaults filled in, the checks a schema
cannot make, the variants, and each problem's one line naming its field.
The expected values are the schema file's defaults, config/test.yaml's and
config/test_readings.yaml's values, and the messages as docs/design.md's
"one line naming the field" asks them."""
import re

import pytest
import yaml

from pqrep.workflow import config

from workflow_helpers import ROOT, TEST_CONFIG

TINY = ROOT / "config" / "test_readings.yaml"
SCHEMA = yaml.safe_load((ROOT / "src" / "pqrep" / "workflow" / "schemas" / "config.schema.yaml").read_text())
RUN_DEFAULTS = {k: p["default"] for k, p in SCHEMA["properties"]["run"]["properties"].items()}
UNKNOWN = "is no variant of this config (renamed? the claim compares the variants its study declares)"


def problem(raw):
    """The one line validating `raw` stops with."""
    with pytest.raises(config.ConfigError) as e:
        config.validate(raw)
    return str(e.value)


def write(path, text):
    path.write_text(text)
    return path


# loading: files in order, then --config

def test_one_file_loads_the_same_given_as_text_a_path_or_a_list():
    as_list = config.load([config.DEFAULT_FILE])
    assert config.load(str(config.DEFAULT_FILE)) == config.load(config.DEFAULT_FILE) == as_list
    # config/config.yaml declares the paper's two families and its `study: paper`, which tags them
    assert list(as_list["ablations"]) == ["beta", "switches"]
    assert {f["study"] for f in as_list["ablations"].values()} == {"paper"}
    assert "study" not in as_list and "readings" not in as_list and as_list["claims"] == {}


def test_a_later_file_overrides_an_earlier_one_key_by_key(tmp_path):
    """config/test.yaml's run (seeds 0 and 1, 80 episodes) with one later file's seeds."""
    one_seed = write(tmp_path / "one_seed.yaml", "run: {seeds: [1]}\nmaps: {seed: 1}\n")
    run = config.load([config.DEFAULT_FILE, TEST_CONFIG, one_seed])["run"]
    assert run["seeds"] == [1] and run["episodes"] == 80 and run["checkpoints"] == [10, 20, 40, 80]
    assert config.load([config.DEFAULT_FILE, one_seed, TEST_CONFIG])["run"]["seeds"] == [0, 1]


def test_config_values_merge_into_the_files_and_studies_are_taken_whole():
    cfg = config.load([config.DEFAULT_FILE, TEST_CONFIG], {"run": {"seeds": [0]}, "ablations": {}, "claims": {}})
    assert cfg["run"]["seeds"] == [0] and cfg["run"]["episodes"] == 80 and cfg["task"]["d_bin"] == 25
    assert cfg["ablations"] == {} and cfg["claims"] == {}
    # a family given by --config replaces the files' families, not joins them
    cfg = config.load(config.DEFAULT_FILE, {"ablations": {"x": {"variants": {"a": {"gamma": 0.5}}}}})
    assert list(cfg["ablations"]) == ["x"] and config.variants(cfg)["a"]["gamma"] == 0.5


@pytest.mark.parametrize("values, message", [
    ({"gamma": 2}, "gamma: 2 is greater than or equal to the maximum of 1"),
    ({"run": {"seeds": []}}, "run.seeds: [] should be non-empty"),
    ({"learners": {"pq": {"beta": 0}}}, "learners.pq.beta: 0 is less than or equal to the minimum of 0"),
    ({"ablations": {"x": {"variants": {"a": {"gamma": 2}}}}},
     "ablations.x.variants.a: gamma: 2 is greater than or equal to the maximum of 1"),
])
def test_a_bad_value_set_by_config_says_so(values, message):
    with pytest.raises(config.ConfigError) as e:
        config.load(config.DEFAULT_FILE, values)
    assert str(e.value) == message + " (set by --config)"


def test_a_bad_value_of_a_file_does_not_blame_config(tmp_path):
    bad = write(tmp_path / "bad.yaml", "gamma: 2\n")
    with pytest.raises(config.ConfigError) as e:
        config.load([config.DEFAULT_FILE, bad], {"run": {"seeds": [0]}})
    assert str(e.value) == "gamma: 2 is greater than or equal to the maximum of 1"


# validating: defaults, claims, reading options

def test_validate_fills_the_schema_s_defaults_into_a_copy():
    raw = {"gamma": 0.95, "run": {"seeds": [0, 3]}}
    cfg = config.validate(raw)
    assert raw == {"gamma": 0.95, "run": {"seeds": [0, 3]}}
    assert cfg["gamma"] == 0.95 and cfg["run"] == {**RUN_DEFAULTS, "seeds": [0, 3]}
    assert cfg["regimes"] == {"self": {"epsilon": 0.8, "explore": "others"},
                              "directed": {"epsilon": 0.4, "explore": "others", "teacher": "optimal",
                                           "teacher_error": 0}}
    assert cfg["task"]["failure"] == "end"
    assert cfg["ablations"] == {} and cfg["claims"] == {} and "readings" not in cfg


def test_the_default_config_runs_the_paper_s_two_learners():
    """run.algos' default (the schema file's) is judge.paper's PAPER_ALGOS."""
    from pqrep.judge import paper
    assert config.validate({})["run"]["algos"] == list(paper.PAPER_ALGOS)


def test_a_config_that_is_no_mapping_is_refused():
    assert problem([1, 2]) == "config: must be a mapping of keys to values"


def test_claims_are_named_by_their_number():
    raw = {"ablations": {"noise": {"variants": {"slip": {"task.slip": 0.1}}}}, "claims": {"9": {"variant": "slip"}}}
    assert config.validate(raw)["claims"] == {9: {"variant": "slip"}}
    assert problem({"claims": {"b": {}, "9": {}}}) == "claims: a claim is named by its number, got ['9', 'b']"
    assert problem({"claims": []}) == "claims: [] is not of type 'object'"


FROZEN = {"tasks": {"variants": {"frozen": {"task.name": "frozenlake"}}}}
# the claims told in the config what they compare (judge.claims.TOLD), then the standard tasks'
COMPARING = "that compares variants (they are 7, 8, 9, 10, 11, 15, 16, 17, 12 and 13)"
BETA = {"beta": {"variants": {"b1": {"learners.pq.beta": 0.1}, "b2": {"learners.pq.beta": 0.5}}}}


@pytest.mark.parametrize("ablations, claims, message", [
    ({}, {12: {}}, "claims.12: judges the standard tasks, and the config runs none"),
    ({}, {13: {}}, "claims.13: judges the standard tasks, and the config runs none"),
    (FROZEN, {12: {}, 9: {"variant": "nope"}}, f"claims.9.variant: 'nope' {UNKNOWN}"),
    ({}, {6: {"variant": "paper"}}, f"claims.6: no claim 6 {COMPARING}"),
    ({}, {14: {}}, f"claims.14: no claim 14 {COMPARING}"),  # the paper's hedge reads the paper variant alone
    ({}, {20: {}}, f"claims.20: no claim 20 {COMPARING}"),
    (BETA, {15: {"variants": ["b1", "b2"]}}, "claims.15.variant: missing (the variant the claim compares)"),
    (BETA, {17: {"variant": "b1"}}, "claims.17.variants: missing (the variants the claim compares)"),
    (BETA, {16: {"variants": ["b1", "b3"]}}, f"claims.16.variants: 'b3' {UNKNOWN}"),
    (BETA, {15: {"variant": "paper"}}, f"claims.15.variant: 'paper' {UNKNOWN}"),
    (BETA, {9: {}}, "claims.9.variant: missing (the variant the claim compares)"),
    (BETA, {11: {"variant": "b1"}}, "claims.11.variants: missing (the variants the claim compares)"),
    (BETA, {9: {"variant": "paper"}}, f"claims.9.variant: 'paper' {UNKNOWN}"),
    (BETA, {9: {"variant": "b3"}}, f"claims.9.variant: 'b3' {UNKNOWN}"),
    (BETA, {11: {"variants": ["b1", "b3"]}}, f"claims.11.variants: 'b3' {UNKNOWN}"),
    (BETA, {11: {"variants": ["paper", "b1"]}}, f"claims.11.variants: 'paper' {UNKNOWN}"),
])
def test_a_claim_naming_no_variant_of_the_config_stops_naming_the_claim(ablations, claims, message):
    assert problem({"ablations": ablations, "claims": claims}) == message


def test_claims_naming_variants_of_the_config_pass():
    claims = {9: {"variant": "b1"}, 11: {"variants": ["b1", "b2"]}, 15: {"variant": "b2"},
              16: {"variants": ["b1", "b2"]}, 17: {"variants": ["b2", "b1"]}}
    assert config.validate({"ablations": BETA, "claims": claims})["claims"] == claims
    assert config.validate({"ablations": FROZEN, "claims": {12: {}, 13: {}}})["claims"] == {12: {}, 13: {}}


def test_the_options_of_a_reading_search_are_named_by_text():
    """YAML reads `0.9:` as a number; the readings name their options as text."""
    spec = {"decisions": {"gamma": {0.9: {"gamma": 0.9}, 0.95: {"gamma": 0.95}}},
            "measures": {"error": {1: "value_error", 2: "value_error_v"}}}
    cfg = config.validate({"readings": spec})
    assert list(cfg["readings"]["decisions"]["gamma"]) == ["0.9", "0.95"]
    assert cfg["readings"]["measures"] == {"error": {"1": "value_error", "2": "value_error_v"}}
    readings, _, _ = config.reading_plan(cfg)
    assert readings == [{"gamma": g, "error": e} for g in ("0.9", "0.95") for e in ("1", "2")]
    # a decision that is no mapping is the schema's line, not a crash
    assert problem({"readings": {"decisions": {"gamma": [1]}}}) == \
        "readings.decisions.gamma: [1] is not of type 'object'"
    assert problem({"readings": [1]}) == "readings: [1] is not of type 'object'"


def test_a_measure_of_the_search_names_any_metric():
    """readings.measures: every metric a run's table holds (the schema's metric list)."""
    spec = {"decisions": {"gamma": {"0.9": {"gamma": 0.9}}},
            "measures": {"semi": {"strict": "acc_semi", "at_least": "acc_semi_at_least"}}}
    assert config.validate({"readings": spec})["readings"]["measures"] == spec["measures"]
    assert problem({"readings": {**spec, "measures": {"semi": {"x": "acc_semi_max"}}}}).startswith(
        "readings.measures.semi.x: 'acc_semi_max' is not one of ['pct_learned', ")


# what a run depends on, and the reading search's families

def test_a_run_setting_is_what_a_run_depends_on():
    """The paper variant of the default config (the schema's defaults): one
    learner family's block, the regimes the run has, the run's schedule."""
    cfg = config.validate({"run": {"regimes": ["directed"], "seeds": [2, 3]}, "maps": {"seed": 2}})
    v = config.variants(cfg)["paper"]
    assert config._run_setting(v, "pq_tp") == {
        "algo": "pq_tp", "task": {"d_bin": 5, "theta_bin": 1, "max_steps": 1000, "dynamics": "discrete",
                                  "slip": 0, "start": "ground", "failure": "end"},
        "gamma": 0.9, "learners": {"pq": {"alpha": 0.5, "beta": 0.2, "threshold": 0.001,
                                          "spatial": True, "temporal": True}},
        "regimes": {"directed": {"epsilon": 0.4, "explore": "others", "teacher": "optimal", "teacher_error": 0}},
        "seeds": [2, 3], "episodes": 5120, "checkpoints": RUN_DEFAULTS["checkpoints"]}


def tiny_search(**change):
    """config/test_readings.yaml's search over config/test.yaml, its families and claims set aside."""
    raw = {**config.read(TEST_CONFIG), "ablations": {}, "claims": {}}
    raw["readings"] = {**config.read(TINY)["readings"], **change}
    return raw


def test_the_reading_plan_is_a_fresh_copy_each_time():
    cfg = config.validate(tiny_search())
    first = config.reading_plan(cfg)
    first[0][0]["gamma"] = "changed"
    first[2]["pq"].clear()
    again = config.reading_plan(cfg)
    assert again[0][0] == {"gamma": "0.9", "beta": "0.2", "trace": "watkins", "error": "q"}
    assert again[2]["pq"] and again == config.reading_plan(cfg)


def test_each_learner_s_run_settings_become_a_family_of_its_own():
    """config/test_readings.yaml: gamma x beta for PQ (less gamma 0.95 with
    beta 0.1): 2 settings besides the paper's; gamma x trace for Q(lambda): 3."""
    cfg = config.validate(tiny_search())
    _, _, families = config.reading_plan(cfg)
    # and the schema's defaults of a family block, as a declared family has them
    defaults = {"outside_text": False, "metrics": ["pct_learned", "value_error", "acc_semi"],
                "compute_metric": "value_error"}
    assert cfg["ablations"] == {f"readings_{algo}": {**defaults, "algos": [algo], "variants": families[algo],
                                                     "figures": False, "study": "readings"}
                                for algo in ("pq", "qlambda")}
    assert sorted(v["learners.pq.beta"] for v in families["pq"].values()) == [0.1, 0.2]
    assert len(families["qlambda"]) == 3


def test_a_learner_no_reading_changes_has_no_family():
    """A search over PQ's beta alone: Q(lambda) runs the paper's setting only;
    the family is tagged with the search's own study when it names one."""
    raw = tiny_search(decisions={"beta": {"0.2": {"learners.pq.beta": 0.2}, "0.1": {"learners.pq.beta": 0.1}}},
                      measures={}, exclude=[], stated={})
    assert list(config.validate(raw)["ablations"]) == ["readings_pq"]
    raw["readings"]["study"] = "mine"
    assert config.validate(raw)["ablations"]["readings_pq"]["study"] == "mine"


def test_a_family_may_not_take_the_reading_search_s_name():
    raw = tiny_search()
    raw["ablations"] = {"readings_pq": {"variants": {"a": {}}}}
    assert problem(raw) == "ablations.readings_pq: the name is the reading search's"


@pytest.mark.parametrize("option, message", [
    ({"gamma": 2}, "readings: gamma: 2 is greater than or equal to the maximum of 1"),
    ({"gama": 0.95}, "readings.decisions.gamma.0.95: unknown parameter 'gama' (an ablation may set "
                     "task, ground_truth, gamma, learners, regimes, run)"),
])
def test_a_bad_option_of_the_search_stops_naming_the_search(option, message):
    decisions = {"gamma": {"0.9": {"gamma": 0.9}, "0.95": option}}
    assert problem(tiny_search(decisions=decisions, exclude=[], stated={})) == message


@pytest.mark.parametrize("change, message", [
    ({"decisions": {}, "measures": {}, "stated": {}}, "readings.decisions: no decision declared"),
    ({"exclude": [{"gamma": "0.9"}, {"gamma": "0.95"}]}, "readings: every reading is excluded"),
])
def test_a_search_that_cannot_be_read_is_the_config_s_one_line(change, message):
    assert problem(tiny_search(**change)) == message


# the checks no schema makes, at the top and in a variant

@pytest.mark.parametrize("raw, message", [
    ({"task": {"d_bin": 3}}, "task.d_bin = 3 must divide 500 into whole bins"),
    ({"task": {"name": "mountaincar", "position_bin": 0.07}}, "task.position_bin = 0.07 must divide 1.8"),
    ({"task": {"name": "frozenlake", "velocity_bin": 0.01}}, "task.velocity_bin: not a parameter of task frozenlake"),
    ({"task": {"failure": "stay", "dynamics": "continuous"}},
     "task.failure: stay applies to the discrete dynamics only, not to dynamics: continuous"),
    ({"task": {"name": "taxi", "failure": "stay"}}, "task.failure: applies to the robot task only, not to taxi"),
    ({"run": {"checkpoints": [20, 10]}}, "run.checkpoints: must increase, got [20, 10]"),
    ({"run": {"episodes": 100, "checkpoints": [10, 101]}}, "run.checkpoints: 101 is beyond run.episodes (100)"),
    ({"maps": {"seed": 7}}, "maps.seed: 7 is not among run.seeds [0, 1, 2, 3, 4]"),
    ({"maps": {"self_episode": 33}}, "maps.self_episode: 33 is not a checkpoint"),
    ({"maps": {"directed_episode": 33}}, "maps.directed_episode: 33 is not a checkpoint"),
])
def test_what_no_schema_says_stops_with_one_line_naming_the_field(raw, message):
    assert problem(raw).startswith(message)


def test_limits_that_are_met_exactly_pass():
    """The last checkpoint may be the last episode; the map of a regime not run need be no checkpoint;
    a standard task takes its own parameters."""
    run = {"episodes": 100, "checkpoints": [10, 100], "regimes": ["self"]}
    assert config.validate({"run": run, "maps": {"self_episode": 100, "directed_episode": 33}})["run"] == \
        {**RUN_DEFAULTS, **run}
    assert config.validate({"task": {"name": "frozenlake", "slippery": True}})["task"]["slippery"] is True


@pytest.mark.parametrize("sets, message", [
    ({"gama": 1}, "unknown parameter 'gama' (an ablation may set task, ground_truth, gamma, learners, regimes, run)"),
    ({"gamma.x": 1}, "unknown parameter 'gamma.x'"),
    ({"learners.pq.betta": 1}, "unknown parameter 'learners.pq.betta'"),
    ({"learners.pq.beta.x": 1}, "unknown parameter 'learners.pq.beta.x'"),
    ({"task.slip": {"a": 1}, "task.slip.b": 2}, "unknown parameter 'task.slip.b'"),  # below a task's value
    ({"gamma": 2}, "gamma: 2 is greater than or equal to the maximum of 1"),
    ({"task.d_bin": 3}, "task.d_bin = 3 must divide 500 into whole bins"),
    ({"task.slipp": 0.1}, "task.slipp: unknown key"),
    ({"learners.q.alpha": 0.1},
     "unknown parameter 'learners.q.alpha' (q is a learner of the family qlambda: set learners.qlambda.alpha)"),
    ({"task.failure": "stay", "task.dynamics": "continuous"},
     "task.failure: stay applies to the discrete dynamics only, not to dynamics: continuous"),
    ({"task.failure": "wait"}, "task.failure: 'wait' is not one of ['end', 'stay']"),
    ({"regimes.directed.teacher_error": 1.5}, "regimes.directed.teacher_error: 1.5 is greater than the maximum of 1"),
    ({"regimes.directed.teacher": "human"},
     "regimes.directed.teacher: 'human' is not one of ['optimal', 'random']"),
    ({"regimes.self.teacher": "random"}, "unknown parameter 'regimes.self.teacher'"),
    ({"run.checkpoints": [20, 10]}, "run.checkpoints: must increase, got [20, 10]"),
    ({"run.episodes": 100}, "run.checkpoints: 5120 is beyond run.episodes (100)"),
])
def test_a_bad_variant_stops_naming_the_variant_and_the_field(sets, message):
    assert problem({"ablations": {"x": {"variants": {"a": sets}}}}) == f"ablations.x.variants.a: {message}"


# the variants

def test_variants_are_the_paper_s_and_each_family_s_with_their_overrides():
    raw = {"ablations": {
        "noise": {"variants": {"slip_0.1": {"task.slip": 0.1}, "a.b+c-d_1": {}}},
        "mine": {"algos": ["pq_tp"], "regimes": ["self"], "seeds": [4],
                 "variants": {"frozen": {"task.name": "frozenlake", "task.slippery": True}}}}}
    cfg = config.validate(raw)
    out = config.variants(cfg)
    assert list(out) == ["paper", "slip_0.1", "a.b+c-d_1", "frozen"]
    assert [v["family"] for v in out.values()] == [None, "noise", "noise", "mine"]
    paper = out["paper"]
    assert paper["run"] == RUN_DEFAULTS and paper["task"]["slip"] == 0
    assert out["slip_0.1"]["task"] == {**paper["task"], "slip": 0.1}
    assert out["slip_0.1"]["run"] == paper["run"] and out["slip_0.1"]["learners"] == paper["learners"]
    assert out["frozen"]["run"] == {**RUN_DEFAULTS, "algos": ["pq_tp"], "regimes": ["self"], "seeds": [4]}
    assert out["frozen"]["task"] == {**paper["task"], "name": "frozenlake", "slippery": True}
    assert set(paper) == {"task", "ground_truth", "gamma", "learners", "regimes", "run", "family"}
    # copies: a variant changed is not the config changed
    paper["learners"]["pq"]["beta"] = 9
    paper["run"]["seeds"].append(9)
    assert cfg["learners"]["pq"]["beta"] == 0.2 and cfg["run"]["seeds"] == RUN_DEFAULTS["seeds"]


@pytest.mark.parametrize("ablations, message", [
    ({"_x": {"variants": {"a": {}}}}, "ablations._x: not a safe name (letters, digits, _ . + -)"),
    ({"x y": {"variants": {"a": {}}}}, "ablations.x y: not a safe name (letters, digits, _ . + -)"),
    ({"x": {"variants": {"-a": {}}}}, "ablations.x.variants.-a: not a safe name (letters, digits, _ . + -)"),
    ({"x": {"variants": {"a/": {}}}}, "ablations.x.variants.a/: not a safe name (letters, digits, _ . + -)"),
    ({"x": {"variants": {"a": {}}}, "y": {"variants": {"a": {}}}},
     "ablations.y.variants.a: the variant name 'a' is used twice"),
    ({"x": {"variants": {"paper": {}}}}, "ablations.x.variants.paper: the variant name 'paper' is used twice"),
])
def test_a_variant_or_family_name_that_is_no_safe_path_or_is_taken_is_refused(ablations, message):
    assert problem({"ablations": ablations}) == message


def test_a_learner_s_parameters_set_under_its_algo_name_point_to_its_family():
    """learners.q is refused with the block q's parameters live in."""
    from pqrep.workflow import config
    with pytest.raises(config.ConfigError) as e:
        config.load([config.DEFAULT_FILE], {"learners": {"q": {"alpha": 0.3}}})
    assert str(e.value).startswith(
        "learners.q: unknown key (q is a learner of the family qlambda: set learners.qlambda.*)")


def test_yaml_merge_keys_are_read_and_keys_beside_them_win(tmp_path):
    """`<<: *name` (YAML's merge key) brings an anchored mapping's keys in;
    a key written beside it overrides the merged one; a key written twice is
    still refused."""
    from pqrep.workflow.config_files import read
    f = tmp_path / "merge.yaml"
    f.write_text("base: &b {alpha: 0.1, beta: 0.2}\nfamily:\n  <<: *b\n  beta: 0.5\n  gamma: 0.9\n")
    assert read(f) == {"base": {"alpha": 0.1, "beta": 0.2}, "family": {"alpha": 0.1, "beta": 0.5, "gamma": 0.9}}
    f.write_text("base: &b {alpha: 0.1}\nfamily:\n  <<: *b\n  beta: 0.5\n  beta: 0.6\n")
    with pytest.raises(config.ConfigError, match="line 5: the key 'beta' is given twice"):
        read(f)


def test_the_tasks_study_names_its_learners_once():
    """config/studies/tasks.yaml: every task family takes its learners,
    metrics and reference from one anchored block."""
    from pqrep.workflow.config_files import read
    text = (ROOT / "config" / "studies" / "tasks.yaml").read_text()
    assert text.count("algos:") == 1 and text.count("<<: *every_learner") == 5
    families = read(ROOT / "config" / "studies" / "tasks.yaml")["ablations"]
    assert len(families) == 6
    for f in families.values():
        assert f["algos"] == ["pq", "qlambda", "q", "dyna_q", "psweep"] and f["reference"] == []
        assert f["metrics"] == ["pct_learned", "value_error", "acc_semi", "return_gap"]
        assert f["compute_metric"] == "return_gap"


def test_the_schema_names_the_claims_a_config_may_declare():
    """The `claims:` description's ranges of ids are the claims the records
    let a config declare (judge.claims: those told variants, and the tasks')."""
    from pqrep.judge import claims
    text = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    ranges = re.findall(r"(\d+) to (\d+)", text["properties"]["claims"]["description"])
    assert {k for a, b in ranges for k in range(int(a), int(b) + 1)} == set(claims.TOLD) | claims.TASK_IDS


def test_the_schema_names_modules_that_exist():
    """Each pqrep.<module> a description of the config schema names imports."""
    import importlib
    text = (ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text()
    names = {n.rstrip(".") for n in re.findall(r"\bpqrep(?:\.\w+)+\.?", text)}
    assert {"pqrep.tasks.standard", "pqrep.workflow.readings"} <= names
    for name in names:  # a module, or a module's attribute (pqrep.measure.metrics.METRICS)
        module, _, attribute = name.rpartition(".")
        if attribute[:1].isupper():
            assert hasattr(importlib.import_module(module), attribute), name
        else:
            importlib.import_module(name)  # ModuleNotFoundError names a module that moved


@pytest.fixture
def local(tmp_path, monkeypatch):
    """An empty config/local/ of the user's own studies."""
    from pqrep.workflow import config_files
    folder = tmp_path / "local"
    folder.mkdir()
    monkeypatch.setattr(config_files, "LOCAL", folder)
    return folder


MINE = "study: mine\nablations:\n  gamma:\n    algos: [pq]\n    variants: {g95: {gamma: 0.95}}\n"


def test_a_local_study_joins_every_command(local):
    """config/local/*.yaml is read after the files given, and adds to their
    studies: alone (the paper's command) beside the default file's families,
    with the shipped studies beside theirs; given by name too, it is read once."""
    (local / "mine.yaml").write_text(MINE)
    assert config.workflow_files([]) == [config.DEFAULT_FILE, local / "mine.yaml"]
    assert list(config.load(config.workflow_files([]))["ablations"]) == ["beta", "switches", "gamma"]
    with_test = config.load(config.workflow_files([TEST_CONFIG]))
    assert list(with_test["ablations"]) == ["beta", "baselines", "noise", "continuous", "scale", "gamma"]
    assert with_test["ablations"]["gamma"]["study"] == "mine"
    assert config.workflow_files([local / "mine.yaml"]) == [config.DEFAULT_FILE, local / "mine.yaml"]
    (local / "notes.txt").write_text("not a study")  # only .yaml files are studies
    assert config.workflow_files([]) == [config.DEFAULT_FILE, local / "mine.yaml"]


def test_a_local_file_holds_a_study_alone(local):
    (local / "mine.yaml").write_text(MINE + "gamma: 0.5\n")
    with pytest.raises(config.ConfigError) as e:
        config.load(config.workflow_files([]))
    assert str(e.value) == (f"{local / 'mine.yaml'}: gamma: a study of config/local/ holds only study, "
                            "ablations, readings, claims, learner_files (give other values in a file of --configfile)")
