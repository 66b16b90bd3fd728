import math

import numpy as np
import pytest

from pqrep.measure.metrics import metrics


def hand_case():
    # 4 states, the last terminal; Q* and V* by hand
    Q_true = np.array([[100.0, 50.0, -1000.0, 95.0],
                       [200.0, 200.0, 10.0, -1000.0],
                       [80.0, 40.0, 20.0, 10.0],
                       [0.0, 0.0, 0.0, 0.0]])
    V_true = Q_true.max(axis=1)
    terminal = np.array([False, False, False, True])
    Qh = np.array([[10.0, 50.0, -500.0, 0.0],   # learned, greedy fwd60: 50 < 90% of 100
                   [150.0, 100.0, 0.0, 0.0],    # learned, greedy fwd30: optimal
                   [0.0, 0.0, 0.0, 0.0],        # not learned
                   [0.0, 0.0, 0.0, 0.0]])
    return Qh, Q_true, V_true, terminal


def test_metrics_hand_case():
    m = metrics(*hand_case())
    assert m["pct_learned"] == pytest.approx(2 / 3)
    # learned states 0, 1; actions with Q* > 0: (0: 0, 1, 3), (1: 0, 1, 2)
    errs = [90 / 100, 0 / 50, 95 / 95, 50 / 200, 100 / 200, 10 / 10]
    assert m["value_error"] == pytest.approx(np.mean(errs), abs=1e-15)
    errs_all = errs + [1.0, 1.0, 1.0, 1.0]  # state 2: all four Q* > 0, Qh = 0
    assert m["value_error_all"] == pytest.approx(np.mean(errs_all), abs=1e-15)
    assert m["acc_optimal"] == 0.5  # state 1 only
    assert m["acc_semi"] == 0.5
    # docs/method.md, "Readings": V of the learned states (50 vs 100, 150 vs 200), and Q at the
    # greedy action (state 0: fwd60, 50 vs 50; state 1: fwd30, 150 vs 200)
    assert m["value_error_v"] == pytest.approx((50 / 100 + 50 / 200) / 2, abs=1e-15)
    assert m["value_error_greedy"] == pytest.approx((0 / 50 + 50 / 200) / 2, abs=1e-15)


def test_greedy_error_skips_a_greedy_action_whose_optimum_is_not_positive():
    Qh, Q_true, V_true, terminal = hand_case()
    Qh[1] = [0.0, 0.0, 0.0, 7.0]  # greedy right: Q* = -1000, left out of value_error_greedy
    m = metrics(Qh, Q_true, V_true, terminal)
    assert m["value_error_greedy"] == 0.0  # state 0 alone: 50 vs 50
    assert m["value_error_v"] == pytest.approx((50 / 100 + 193 / 200) / 2, abs=1e-15)


def test_semi_optimal_threshold():
    Qh, Q_true, V_true, terminal = hand_case()
    Qh[0] = [0.0, 0.0, 0.0, 1.0]  # greedy right: Q* 95 >= 0.9 * 100, not optimal
    m = metrics(Qh, Q_true, V_true, terminal)
    assert m["acc_optimal"] == 0.5 and m["acc_semi"] == 1.0


def test_ties_go_to_the_lowest_action():
    Qh, Q_true, V_true, terminal = hand_case()
    Qh[1] = [0.0, 0.0, 5.0, 5.0]  # tie between left and right: left chosen (Q* 10)
    m = metrics(Qh, Q_true, V_true, terminal)
    assert m["acc_semi"] == 0.0


def test_nothing_learned_gives_nan_not_zero():
    Qh, Q_true, V_true, terminal = hand_case()
    m = metrics(np.zeros_like(Qh), Q_true, V_true, terminal)
    assert m["pct_learned"] == 0.0
    assert math.isnan(m["value_error"]) and math.isnan(m["acc_optimal"])
    assert m["value_error_all"] == 1.0


def test_ground_truth_scores_perfectly(paper_task, paper_truth):
    from pqrep.measure.metrics import return_table
    from pqrep.workflow.stages.truth import task_arrays
    table = return_table({**task_arrays(paper_task), **paper_truth}, 0.0, 0.9, paper_task.max_steps)
    m = metrics(paper_truth["Q"], paper_truth["Q"], paper_truth["V"], paper_task.terminal, table)
    assert m == {"pct_learned": 1.0, "value_error": 0.0, "value_error_all": 0.0,
                 "acc_optimal": 1.0, "acc_semi": 1.0, "value_error_v": 0.0, "value_error_greedy": 0.0,
                 "return_gap": pytest.approx(0.0, abs=1e-12)}
    # an unlearned table's greedy policy (always fwd30) is far from the optimum
    unlearned = metrics(np.zeros_like(paper_truth["Q"]), paper_truth["Q"], paper_truth["V"],
                        paper_task.terminal, table)
    assert unlearned["return_gap"] > 0.5


def test_snapshots_measured_at_once_as_one_by_one():
    """run_rows measures all snapshots of a run in one pass: the same values,
    bit for bit, as metrics() on each table, NaN included (an empty snapshot)."""
    from pqrep.measure.metrics import METRICS, snapshot_metrics
    Qh, Q_true, V_true, terminal = hand_case()
    rng = np.random.default_rng(3)
    Q = np.stack([np.zeros_like(Qh), Qh, Qh + rng.normal(0, 30, Qh.shape), Q_true])
    together = snapshot_metrics(Q, Q_true, V_true, terminal)
    for k in range(len(Q)):
        alone = metrics(Q[k], Q_true, V_true, terminal)
        for name in METRICS:
            a, b = together[name][k], alone[name]
            assert (math.isnan(a) and math.isnan(b)) or a == b, (k, name)
    assert math.isnan(together["value_error"][0]) and together["pct_learned"][0] == 0
    assert together["acc_optimal"][3] == 1.0 and together["value_error_all"][3] == 0.0


def test_carry_is_bincount_to_the_bit():
    """A stochastic policy's distribution carried one step by the compiled
    kernel equals numpy's bincount of the same flows, bit for bit."""
    import numpy as np
    from pqrep.measure.returns import carry
    rng = np.random.default_rng(3)
    S, K = 500, 4
    onext = rng.integers(-2, S, (S, K))  # outcome codes < 0 end the episode
    oprob = rng.dirichlet(np.ones(K), S)
    d = rng.dirichlet(np.ones(S))
    flow = d[:, None] * oprob
    going = onext >= 0
    expected = np.bincount(onext[going], weights=flow[going], minlength=S)
    assert np.array_equal(carry(d, onext, oprob, S), expected)
    assert carry(d, np.full((S, K), -1), oprob, S).sum() == 0.0
