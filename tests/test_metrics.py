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


def test_optimal_within_its_tolerance():
    """A greedy action whose Q* lies OPTIMAL_TOL below V*, exactly, counts as
    optimal; one further below does not."""
    from pqrep.measure.metrics import OPTIMAL_TOL
    Q_true = np.array([[1.0, 1.0 - OPTIMAL_TOL, 0.0, 0.0], [1.0, 1.0 - 2 * OPTIMAL_TOL, 0.0, 0.0]])
    Qh = np.array([[0.0, 1.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]])  # greedy: fwd60 in both
    m = metrics(Qh, Q_true, Q_true.max(axis=1), np.zeros(2, dtype=bool))
    assert m["acc_optimal"] == 0.5 and m["acc_semi"] == 1.0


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


def loop_metrics(Qh, Q_true, V_true, terminal):
    """The measures of docs/method.md, "Metrics", written out state by state
    and action by action (no code shared with pqrep.measure.metrics)."""
    S, A = Q_true.shape
    nonterminal = [s for s in range(S) if not terminal[s]]
    learned = [s for s in nonterminal if max(Qh[s]) > 0]
    greedy = {s: min(a for a in range(A) if Qh[s][a] == max(Qh[s])) for s in range(S)}  # ties: lowest
    errors, errors_all, v_errors, greedy_errors = [], [], [], []
    optimal = semi = 0
    for s in nonterminal:
        for a in range(A):
            if Q_true[s][a] > 0:
                e = abs(Qh[s][a] - Q_true[s][a]) / Q_true[s][a]
                errors_all.append(e)
                if s in learned:
                    errors.append(e)
    for s in learned:
        chosen = Q_true[s][greedy[s]]
        optimal += chosen >= V_true[s] - 1e-9
        semi += chosen >= 0.9 * V_true[s]
        if V_true[s] > 0:
            v_errors.append(abs(max(Qh[s]) - V_true[s]) / V_true[s])
        if chosen > 0:
            greedy_errors.append(abs(Qh[s][greedy[s]] - chosen) / chosen)

    def mean(x):
        return sum(x) / len(x) if x else math.nan
    n = len(learned)
    return {"pct_learned": n / len(nonterminal), "value_error": mean(errors), "value_error_all": mean(errors_all),
            "acc_optimal": optimal / n if n else math.nan, "acc_semi": semi / n if n else math.nan,
            "value_error_v": mean(v_errors), "value_error_greedy": mean(greedy_errors)}


def test_snapshots_measured_as_the_loops_measure_them():
    """snapshot_metrics measures every snapshot of a run at once: the values
    of the loops above, NaN where nothing is learned, on random tables with
    ties, negative values and a state whose V* is not positive."""
    from pqrep.measure.metrics import snapshot_metrics
    rng = np.random.default_rng(3)
    S, A = 60, 4
    Q_true = rng.choice([-1000.0, 0.0, 0.5, 1.0, 50.0, 200.0, 900.0], (S, A))  # values in (0, 1] too
    Q_true[5] = [-1000.0, 0.0, -1000.0, 0.0]  # V* = 0
    Q_true[6] = [0.25, 0.5, 0.0, 0.75]  # V* below 1
    V_true = Q_true.max(axis=1)
    terminal = np.zeros(S, dtype=bool)
    terminal[[0, 17]] = True
    noisy = Q_true + rng.normal(0, 100, (S, A))
    tied = np.round(noisy / 200) * 200  # many ties between actions
    Q = np.stack([np.zeros((S, A)), noisy, tied, Q_true, -np.abs(noisy)])
    together = snapshot_metrics(Q, Q_true, V_true, terminal)
    assert all(math.isnan(x) for x in together["return_gap"])  # no return table given
    for k in range(len(Q)):
        expected = loop_metrics(Q[k], Q_true, V_true, terminal)
        for name, value in expected.items():
            assert together[name][k] == pytest.approx(value, abs=1e-12, nan_ok=True), (k, name)
        assert metrics(Q[k], Q_true, V_true, terminal) == pytest.approx(
            {**expected, "return_gap": math.nan}, abs=1e-12, nan_ok=True)
    assert 0 < together["pct_learned"][1] < 1 and together["acc_optimal"][3] == 1.0
    assert math.isnan(together["value_error"][4])  # nothing learned: every value negative


def test_run_rows_one_per_checkpoint_counters_then_metrics():
    from pqrep.measure.metrics import COUNTERS, METRICS, RUN_COLUMNS, run_rows
    Qh, Q_true, V_true, terminal = hand_case()
    counts = {"steps": [5, 9], "backups": [7, 11], "decreases": [0, 1], "overshoots": [2, 3],
              "successes": [1, 4], "failures": [6, 12], "cuts": [3, 4], "trace_cuts": [0, 5], "visited": [8, 13]}
    run = {"episodes": np.array([10, 20]), "Q": np.stack([np.zeros_like(Qh), Qh]),
           **{name: np.array(values) for name, values in counts.items()},
           "cpu_seconds": np.array([0.25, 0.5]), "memory_bytes": np.array([64, 128])}
    rows = run_rows(run, Q_true, V_true, terminal)
    assert RUN_COLUMNS == ("episode", *COUNTERS, *METRICS) and len(rows) == 2
    assert COUNTERS == (*counts, "cpu_seconds", "memory_bytes")
    assert rows[0][:12] == [10, 5, 7, 0, 2, 1, 6, 3, 0, 8, 0.25, 64]
    assert rows[1][:12] == [20, 9, 11, 1, 3, 4, 12, 4, 5, 13, 0.5, 128]
    assert all(type(x) is int for x in rows[1][:10])  # numpy scalars made Python's
    for row, Q in zip(rows, run["Q"]):
        expected = {**loop_metrics(Q, Q_true, V_true, terminal), "return_gap": math.nan}
        assert dict(zip(METRICS, row[12:])) == pytest.approx(expected, abs=1e-12, nan_ok=True)
    # with a return table, each row's return gap: the two-state task below, greedy fwd30 then fwd60
    from pqrep.measure.metrics import return_table
    two = {"episodes": np.array([10]), "Q": np.array([[[1.0, 0, 0, 0], [0, 1.0, 0, 0]]]),
           **{c: np.zeros(1, dtype=np.int64) for c in COUNTERS}}
    table = return_table(two_state_truth(), 0.0, 0.9, 1000)
    row = run_rows(two, np.zeros((2, 4)), np.zeros(2), np.zeros(2, dtype=bool), table)[0]
    # J = (0.9 x -1000 - 1000) / 2 = -950: a gap of (950 + 950) / 950
    assert row[RUN_COLUMNS.index("return_gap")] == pytest.approx(2.0, abs=1e-12)


def two_state_truth():
    """0 -fwd30-> 1 -fwd30-> success (1000), every other action fails (-1000):
    V* = (900, 1000), both states start an episode."""
    nxt = np.array([[1, -1, -1, -1], [-2, -1, -1, -1]])
    reward = np.array([[0.0, -1000.0, -1000.0, -1000.0], [1000.0, -1000.0, -1000.0, -1000.0]])
    empty = np.zeros((0, 0, 0))
    return {"next": nxt, "reward": reward, "outcome_next": empty.astype(np.int64), "outcome_reward": empty,
            "outcome_prob": empty, "starts": np.array([0, 1]), "V": np.array([900.0, 1000.0])}


@pytest.mark.parametrize("slip, horizon, policy, J", [
    (0.0, 1000, [0, 0], 950.0),  # (900 + 1000) / 2: optimal
    (0.0, 1000, [2, 0], 0.0),  # (-1000 + 1000) / 2
    (0.0, 1, [0, 0], 500.0),  # cut after one step: (0 + 1000) / 2
    (0.0, 1, [0, 3], -500.0),
    # slip 0.3: each other action with 0.1, and each fails. Expected rewards of one step:
    # state 0: 3 x 0.1 x -1000 = -300, state 1: 0.7 x 1000 - 300 = 400
    (0.3, 1, [0, 0], 50.0),  # (-300 + 400) / 2
    (0.3, 2, [0, 0], 176.0),  # state 0 reaches 1 with 0.7: (-300 + 0.9 x 0.7 x 400 + 400) / 2
])
def test_return_gap_by_hand(slip, horizon, policy, J):
    from pqrep.measure.metrics import greedy_return, return_gap, return_table
    table = return_table(two_state_truth(), slip, 0.9, horizon)
    assert table["optimum"] == 950.0
    assert greedy_return(np.array(policy), table) == pytest.approx(J, abs=1e-9)
    assert return_gap(np.array(policy), table) == pytest.approx((950.0 - J) / 950.0, abs=1e-12)
    Q = np.zeros((2, 4))
    Q[[0, 1], policy] = 1.0  # a table whose greedy policy is `policy`
    assert metrics(Q, np.zeros((2, 4)), np.zeros(2), np.zeros(2, dtype=bool), table)["return_gap"] == \
        pytest.approx((950.0 - J) / 950.0, abs=1e-12)


def test_return_gap_of_a_stochastic_table_by_hand():
    """outcomes (next, reward, prob): state 0's fwd30 reaches 1 with 1/2 and
    fails with 1/2; from 1 it succeeds. J of fwd30 everywhere, horizon 2:
    state 0: -500 + 0.9 x 0.5 x 1000 = -50, state 1: 1000; J = 475."""
    from pqrep.measure.metrics import return_gap, return_table
    truth = two_state_truth()
    onext = np.array([[[1, -1], [-1, -1], [-1, -1], [-1, -1]], [[-2, -2], [-1, -1], [-1, -1], [-1, -1]]])
    oreward = np.where(onext == -2, 1000.0, np.where(onext == -1, -1000.0, 0.0))
    oprob = np.zeros((2, 4, 2))
    oprob[0, 0] = [0.5, 0.5]
    oprob[:, 1:, 0] = oprob[1, 0, 0] = 1.0
    table = return_table({**truth, "outcome_next": onext, "outcome_reward": oreward, "outcome_prob": oprob},
                         0.0, 0.9, 2)
    assert return_gap(np.array([0, 0]), table) == pytest.approx((950.0 - 475.0) / 950.0, abs=1e-12)
    # J* 0: no gap defined
    assert math.isnan(return_gap(np.array([0, 0]), {**table, "optimum": 0.0}))


def test_return_of_a_loop_from_one_start():
    """States 0 and 1 swap under fwd30 (0 -> 1 pays 0, 1 -> 0 pays 10), as a
    stochastic table of one outcome each; state 2 is never a start. From 0,
    four steps: 0.9 x 10 + 0.9^3 x 10 = 16.29."""
    from pqrep.measure.metrics import greedy_return, return_table
    S, A = 3, 4
    onext = np.full((S, A, 1), -1)
    onext[0, 0, 0], onext[1, 0, 0] = 1, 0
    oreward = np.where(onext == -1, -1000.0, 0.0)
    oreward[1, 0, 0] = 10.0
    truth = {"next": onext[:, :, 0], "reward": oreward[:, :, 0], "outcome_next": onext, "outcome_reward": oreward,
             "outcome_prob": np.ones((S, A, 1)), "starts": np.array([0]), "V": np.array([100.0, 0.0, 0.0])}
    table = return_table(truth, 0.0, 0.9, 4)
    assert table["optimum"] == 100.0
    assert greedy_return(np.zeros(S, dtype=np.int64), table) == pytest.approx(16.29, abs=1e-12)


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
