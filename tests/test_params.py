import numpy as np
import pytest

from pqrep.learners import params
from pqrep.jit import randint, uniform
from pqrep.learners.run import run


@pytest.mark.parametrize("algo, given, field", [
    ("pq", {"gamma": 1.0}, "gamma"), ("pq", {"gamma": 0}, "gamma"), ("pq", {"gamma": "high"}, "gamma"),
    ("pq", {"alpha": 0}, "alpha"), ("qlambda", {"alpha": 1.5}, "alpha"),
    ("pq", {"beta": 0}, "beta"), ("pq", {"beta": -1}, "beta"), ("pq", {"threshold": 0}, "threshold"),
    ("pq", {"spatial": "yes"}, "spatial"), ("qlambda", {"lambda": 1.1}, "lambda"),
    ("qlambda", {"trace": "dutch"}, "trace"), ("qlambda", {"naive": 1}, "naive"),
    ("pq", {"betta": 0.2}, "betta"), ("qlambda", {"beta": 0.2}, "beta"),
    ("td0", {}, "td0"),
])
def test_bad_learner_params(algo, given, field):
    with pytest.raises(ValueError, match=field):
        params.learner_params(algo, given)


@pytest.mark.parametrize("regime, eps, field", [
    ("self", -0.1, "epsilon"), ("self", 1.2, "epsilon"), ("teacher", 0.4, "teacher"),
])
def test_bad_regime(regime, eps, field):
    with pytest.raises(ValueError, match=field):
        params.regime_params(regime, eps)


@pytest.mark.parametrize("ck", [[], [0, 10], [20, 10], [10, 10], [1.5]])
def test_bad_checkpoints(ck):
    with pytest.raises(ValueError, match="checkpoints"):
        params.checkpoints(ck)


def test_run_checks_before_numba(small_task, small_truth):
    with pytest.raises(ValueError, match="seed"):
        run(small_task, small_truth, "pq", {}, "self", 0.8, -1, [10])
    with pytest.raises(ValueError, match="epsilon"):
        run(small_task, small_truth, "pq", {}, "self", 2, 0, [10])


def test_pq_sp_and_pq_tp_fix_their_switch():
    assert params.learner_params("pq_sp", {"temporal": True})["temporal"] is False
    assert params.learner_params("pq_tp", {})["spatial"] is False


def splitmix64(state):
    mask = (1 << 64) - 1
    state = (state + 0x9E3779B97F4A7C15) & mask
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
    return state, z ^ (z >> 31)


def test_random_stream_is_splitmix64():
    # the published first output of splitmix64 seeded with 0
    assert splitmix64(0)[1] == 0xE220A8397B1DCDAF
    rng = np.zeros(1, dtype=np.uint64)
    state = 0
    for _ in range(1000):
        state, z = splitmix64(state)
        assert uniform(rng) == (z >> 11) * 2.0 ** -53
    counts = np.bincount([randint(rng, 3) for _ in range(30_000)], minlength=3)
    assert counts.min() > 9_500


def test_beyond_config_is_the_default_config_with_other_families():
    """config/studies/beyond.yaml gives only its families; every other parameter must
    come out as config/config.yaml's (its values are the schema's defaults)."""
    from pqrep.workflow import config
    from workflow_helpers import ROOT
    paper = config.load(ROOT / "config" / "config.yaml")
    beyond = config.load(ROOT / "config" / "studies" / "beyond.yaml")
    assert {k: v for k, v in paper.items() if k not in ("ablations", "claims")} == \
        {k: v for k, v in beyond.items() if k not in ("ablations", "claims")}
    assert sorted(paper["ablations"]) == ["beta", "switches"]
    assert sorted(beyond["ablations"]) == ["baselines", "continuous", "noise", "psweep_inf", "scale"]


def test_defaults_live_in_the_schema_and_the_learners_alone():
    """config/config.yaml names the defaults in comments only; the schema's
    regime blocks are the regimes the kernels know; the learners' defaults
    are their LEARNER literals'."""
    from pqrep.learners import registry
    from pqrep.workflow import config, schema
    assert set(config.read(config.DEFAULT_FILE)) == {"study", "ablations"}
    s = schema.schema()
    assert tuple(s["properties"]["regimes"]["properties"]) == params.REGIMES == ("self", "directed")
    assert s["$defs"]["regime"]["enum"] == ["self", "directed"]
    # the schema's own: gamma; the literal's: beta, and what pq_tp fixes
    p = params.learner_params("pq_tp", {})
    assert p["gamma"] == s["properties"]["gamma"]["default"] == 0.9
    assert p["beta"] == registry.families()["pq"]["params"]["beta"]["default"] == 0.2 and p["spatial"] is False


def test_the_library_s_defaults_outside_a_config_are_the_schema_s():
    """Called without a config (the tests, the benchmarks), the library's
    keyword defaults are the schema's: the directed regime's exploration and
    teacher, the robot's task (but its start: the library's robot starts
    uniform over the states, the config's on the ground) and the robot
    parameters a standard task must keep."""
    import inspect
    from pqrep.learners import teacher
    from pqrep.tasks import standard, task
    schema = params.config_schema()

    def defaults(f):
        return {k: p.default for k, p in inspect.signature(f).parameters.items() if p.default is not p.empty}

    def schema_defaults(block):
        return {k: p["default"] for k, p in block["properties"].items() if "default" in p}

    directed = schema_defaults(schema["regimes"]["properties"]["directed"])
    for f in (run, params.regime_params):
        assert {k: defaults(f)[k] for k in ("explore", "teacher", "teacher_error")} == \
            {k: directed[k] for k in ("explore", "teacher", "teacher_error")}
    taught = defaults(teacher.teacher_actions)
    assert (taught["teacher"], taught["error"]) == (directed["teacher"], directed["teacher_error"])
    robot = schema_defaults(schema["task"])
    built = defaults(task.robot_task)
    assert {k: v for k, v in built.items() if k != "start"} == {k: robot[k] for k in built if k != "start"}
    assert (built["start"], robot["start"]) == ("states", "ground")
    assert {k: v for k, v in standard.ROBOT.items() if v is not None} == \
        {k: robot[k] for k, v in standard.ROBOT.items() if v is not None}


@pytest.mark.parametrize("given, message", [
    ({"beta": 0}, "beta: 0 is less than or equal to the minimum of 0"),
    ({"gamma": 1}, "gamma: 1 is greater than or equal to the maximum of 1"),
    ({"spatial": "yes"}, "spatial: 'yes' is not of type 'boolean'"),
    ({"betta": 0.2}, "unknown parameter 'betta' for algorithm 'pq'"),
])
def test_a_bad_parameter_is_the_schema_s_one_line(given, message):
    from pqrep.workflow import config
    with pytest.raises(params.ParamError) as e:
        params.learner_params("pq", given)
    assert str(e.value) == message
    # the config says the same, by the same bounds, naming the field in full
    block = {k: v for k, v in given.items() if k != "gamma"}
    raw = {"learners": {"pq": block}} if block else {"gamma": given["gamma"]}
    with pytest.raises(config.ConfigError) as e:
        config.validate(raw)
    where = "gamma" if "gamma" in given else f"learners.pq.{next(iter(given))}"
    assert str(e.value).startswith(where + ":")


def test_a_learner_s_parameters_are_its_defaults_then_the_given_then_what_its_algo_fixes():
    """The defaults of pq.py's and qlambda.py's LEARNER literals, gamma the schema's."""
    assert params.learner_params("pq", {}) == {"gamma": 0.9, "alpha": 0.5, "beta": 0.2, "threshold": 0.001,
                                               "spatial": True, "temporal": True}
    assert params.learner_params("q", {"alpha": 0.3, "lambda": 0.5, "gamma": 0.5}) == {
        "gamma": 0.5, "alpha": 0.3, "lambda": 0.0, "trace": "replacing", "naive": False}


def test_an_unknown_algorithm_names_the_known_ones():
    with pytest.raises(params.ParamError) as e:
        params.learner_params("td0", {})
    assert str(e.value).startswith("unknown algorithm 'td0'; known: dyna_q, pq, pq_sp, pq_tp, psweep, qlambda, q")


def test_parameters_given_as_no_mapping_are_refused_in_one_line():
    with pytest.raises(params.ParamError, match="^: \\['beta'\\] is not of type 'object'$"):
        params.learner_params("pq", ["beta"])


@pytest.mark.parametrize("given, message", [
    ({"threshold": 0, "spatial": "yes"}, "spatial: 'yes' is not of type 'boolean'"),
    ({"temporal": 1, "alpha": 0}, "alpha: 0 is less than or equal to the minimum of 0"),
    ({"zeta": 1, "betta": 1}, "unknown parameter 'betta' for algorithm 'pq'"),
])
def test_of_several_bad_parameters_the_first_by_name_is_told(given, message):
    with pytest.raises(params.ParamError) as e:
        params.learner_params("pq", given)
    assert str(e.value) == message


@pytest.mark.parametrize("regime, explore, code", [
    ("self", "others", 0), ("directed", "others", 1), ("self", "any", 2), ("directed", "any", 3),
])
def test_a_regime_s_code_is_its_index_plus_2_when_exploring_any_action(regime, explore, code):
    """learners.common: SELF 0, DIRECTED 1, the EXPLORE_ANY flag 2."""
    got = params.regime_params(regime, 1, explore)
    assert got == (code, 1.0) and type(got[1]) is float
    assert params.regime_params(regime, 0.4) == (code % 2, 0.4)


@pytest.mark.parametrize("regime, eps, explore, message", [
    ("teacher", 0.4, "others", "unknown regime 'teacher'; known: self, directed"),
    ("directed", 1.5, "others", "epsilon: 1.5 is greater than the maximum of 1"),
    ("self", 0.5, "all", "explore: 'all' is not one of ['others', 'any']"),
])
def test_a_bad_regime_is_one_line_naming_the_field(regime, eps, explore, message):
    with pytest.raises(params.ParamError) as e:
        params.regime_params(regime, eps, explore)
    assert str(e.value) == message


@pytest.mark.parametrize("teacher, error, message", [
    ("oracle", 0, "teacher: 'oracle' is not one of ['optimal', 'random']"),
    ("optimal", 1.5, "teacher_error: 1.5 is greater than the maximum of 1"),
    ("optimal", -0.1, "teacher_error: -0.1 is less than the minimum of 0"),
])
def test_a_bad_teacher_is_one_line_naming_the_field_and_self_learning_has_none(teacher, error, message):
    with pytest.raises(params.ParamError) as e:
        params.regime_params("directed", 0.4, "others", teacher, error)
    assert str(e.value) == message
    assert params.regime_params("self", 0.8, "others", teacher, error) == (0, 0.8)  # ignored
    assert params.regime_params("directed", 0.4, "others", "random", 1) == (1, 0.4)


def test_checkpoints_must_increase_pair_by_pair():
    assert params.checkpoints((10, 20, 40)) == [10, 20, 40]
    with pytest.raises(params.ParamError) as e:
        params.checkpoints([10, 30, 20])
    assert str(e.value) == "checkpoints: must increase, got [10, 30, 20]"
    with pytest.raises(params.ParamError) as e:
        params.checkpoints([0, 10])
    assert str(e.value) == "checkpoints.0: 0 is less than the minimum of 1"


@pytest.mark.parametrize("k, message", [
    (-1, "seed: -1 is less than the minimum of 0"), (1.5, "seed: 1.5 is not of type 'integer'"),
])
def test_a_seed_is_a_natural_number(k, message):
    assert params.seed(7) == 7
    with pytest.raises(params.ParamError) as e:
        params.seed(k)
    assert str(e.value) == message


def test_a_run_keeps_snapshots_at_its_checkpoints_and_its_last_episode():
    assert params.snapshot_episodes({"checkpoints": [10, 40], "episodes": 5}) == [5, 10, 40]
    assert params.snapshot_episodes({"checkpoints": [10, 40], "episodes": 40}) == [10, 40]
