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
    assert m["acc_semi"] == 0.5 and m["acc_semi_at_least"] == 0.5  # state 0's 50 is below 90% of 100
    # docs/method.md, "Readings": V of the learned states (50 vs 100, 150 vs 200), and Q at the
    # greedy action (state 0: fwd60, 50 vs 50; state 1: fwd30, 150 vs 200)
    assert m["value_error_v"] == pytest.approx((50 / 100 + 50 / 200) / 2, abs=1e-15)
    assert m["value_error_greedy"] == pytest.approx((0 / 50 + 50 / 200) / 2, abs=1e-15)


def test_every_measure_computed_is_written_and_has_a_record_in_the_tables_order():
    """The measures of a Q table are the columns of a run's table (METRICS:
    a measure not named there would be computed and never written), and each
    has its record for the figures and the summary, in that order."""
    from pqrep.measure.metric_records import RECORDS
    from pqrep.measure.metrics import METRICS
    assert list(metrics(*hand_case())) == list(METRICS) == list(RECORDS)


def test_greedy_error_skips_a_greedy_action_whose_optimum_is_not_positive():
    Qh, Q_true, V_true, terminal = hand_case()
    Qh[1] = [0.0, 0.0, 0.0, 7.0]  # greedy right: Q* = -1000, left out of value_error_greedy
    m = metrics(Qh, Q_true, V_true, terminal)
    assert m["value_error_greedy"] == 0.0  # state 0 alone: 50 vs 50
    assert m["value_error_v"] == pytest.approx((50 / 100 + 193 / 200) / 2, abs=1e-15)


def test_optimal_within_its_tolerance():
    """A greedy action whose Q* lies 1e-9 below V*, exactly, counts as optimal
    (docs/method.md: `Q*(s, a_hat) >= V*(s) - 1e-9`); one further below does not."""
    Q_true = np.array([[1.0, 1.0 - 1e-9, 0.0, 0.0], [1.0, 1.0 - 2e-9, 0.0, 0.0]])
    Qh = np.array([[0.0, 1.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]])  # greedy: fwd60 in both
    m = metrics(Qh, Q_true, Q_true.max(axis=1), np.zeros(2, dtype=bool))
    assert m["acc_optimal"] == 0.5 and m["acc_semi"] == 1.0 and m["acc_semi_at_least"] == 1.0


def test_semi_optimal_threshold():
    Qh, Q_true, V_true, terminal = hand_case()
    Qh[0] = [0.0, 0.0, 0.0, 1.0]  # greedy right: Q* 95 > 0.9 * 100, not optimal
    m = metrics(Qh, Q_true, V_true, terminal)
    assert m["acc_optimal"] == 0.5 and m["acc_semi"] == 1.0 and m["acc_semi_at_least"] == 1.0


@pytest.mark.parametrize("above, strict, at_least", [
    (0.0, 0.5, 1.0),  # exactly 90% of V*: the paper's "exceeded" does not count it
    (0.5e-9, 0.5, 1.0),  # above by less than the tolerance: still a tie
    (2e-9, 1.0, 1.0),
    (-0.5e-9, 0.5, 1.0),
    (-2e-9, 0.5, 0.5),
])
def test_semi_optimal_strictly_above_90_percent_or_at_least(above, strict, at_least):
    """State 0's greedy action is worth 900 + `above` of V* 1000; state 1's
    greedy action is optimal."""
    Q_true = np.array([[1000.0, 900.0 + above, 0.0, 0.0], [1000.0, 0.0, 0.0, 0.0]])
    Qh = np.array([[0.0, 1.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]])
    m = metrics(Qh, Q_true, Q_true.max(axis=1), np.zeros(2, dtype=bool))
    assert (m["acc_optimal"], m["acc_semi"], m["acc_semi_at_least"]) == (0.5, strict, at_least)


def test_a_learned_state_without_positive_optimum_is_optimal_yet_not_strictly_semi_optimal():
    """V* = 0: the optimal action's 0 does not exceed 90% of 0 (counted
    at least 90%); V* = -10: -10 is below -9 under both readings."""
    Q_true = np.array([[0.0, -1000.0, -1000.0, -1000.0], [-10.0, -1000.0, -1000.0, -1000.0]])
    Qh = np.array([[1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]])  # both learned, both greedy-optimal
    m = metrics(Qh, Q_true, Q_true.max(axis=1), np.zeros(2, dtype=bool))
    assert (m["acc_optimal"], m["acc_semi"], m["acc_semi_at_least"]) == (1.0, 0.0, 0.5)


def sign_case():
    """Two states and a terminal one; Q* and Q by hand. State 0's greedy
    fwd60 is worth 90 = 0.9 V* exactly."""
    Q_true = np.array([[100.0, 90.0, -1000.0, 50.0],
                       [200.0, 20.0, -1000.0, -1000.0],
                       [0.0, 0.0, 0.0, 0.0]])
    Qh = np.array([[80.0, 99.0, 10.0, 50.0],
                   [250.0, 10.0, -20.0, 0.0],
                   [500.0, 0.0, 0.0, 0.0]])  # terminal: measured nowhere
    return Qh, Q_true, Q_true.max(axis=1), np.array([False, False, True])


def test_signs_and_map_by_hand():
    m = metrics(*sign_case())
    assert m["pct_learned"] == 1.0 and m["acc_optimal"] == 0.5
    assert m["acc_semi"] == 0.5 and m["acc_semi_at_least"] == 1.0  # state 0: 90 is not above 90
    # pairs with Q* > 0: (0: 80/100, 99/90, 50/50), (1: 250/200, 10/20)
    assert m["value_error"] == pytest.approx(0.21, abs=1e-15)  # (0.2 + 0.1 + 0 + 0.25 + 0.5) / 5
    assert m["value_error_signed"] == pytest.approx(-0.07, abs=1e-15)  # (-0.2 + 0.1 + 0 + 0.25 - 0.5) / 5
    assert m["above_optimum"] == 0.4  # 99 > 90 and 250 > 200; 50 = 50 is not above
    # failing pairs (0, left) 10, (1, left) -20, (1, right) 0: one above 0, one below, one at 0
    assert m["failed_positive"] == 1 / 3 and m["failed_negative"] == 1 / 3
    # gray / 255 with M = 200: Q (0.4, 0.495, 0.05, 0.25 | 1 (250 clipped), 0.05, 0, 0),
    # Q* (0.5, 0.45, 0, 0.25 | 1, 0.1, 0, 0): gaps 0.1 + 0.045 + 0.05 + 0.05 over 8 pairs
    assert m["map_error"] == pytest.approx(0.030625, abs=1e-15)


def test_nothing_learned_leaves_the_pair_measures_defined():
    Qh, Q_true, V_true, terminal = sign_case()
    m = metrics(np.zeros_like(Qh), Q_true, V_true, terminal)
    assert all(math.isnan(m[k]) for k in ("acc_semi", "acc_semi_at_least", "value_error_signed"))
    assert m["above_optimum"] == 0.0 and m["failed_positive"] == 0.0 and m["failed_negative"] == 0.0
    # every gap is Q*'s gray: (0.5 + 0.45 + 0 + 0.25 + 1 + 0.1 + 0 + 0) / 8
    assert m["map_error"] == pytest.approx(0.2875, abs=1e-15)
    # black where Q* > 0, white where Q* fails: Q*'s grays, and 1 for each of the three failing pairs
    swapped = np.where(Q_true > 0, -1.0, 200.0)
    assert metrics(swapped, Q_true, V_true, terminal)["map_error"] == pytest.approx(
        (0.5 + 0.45 + 0.25 + 1 + 0.1 + 3) / 8, abs=1e-15)
    # opposite maps: white where Q* is black (M = 200) and black where it is white
    two = np.array([[200.0, -1000.0, 0.0, 0.0]])
    assert metrics(200.0 - two, two, two.max(axis=1), np.zeros(1, dtype=bool))["map_error"] == 1.0


def test_no_failing_pair_or_no_positive_optimum_gives_nan():
    Qh, Q_true, V_true, terminal = sign_case()
    Q_true = np.abs(Q_true)  # no failing pair
    m = metrics(Qh, Q_true, Q_true.max(axis=1), terminal)
    assert math.isnan(m["failed_positive"]) and math.isnan(m["failed_negative"])
    assert not math.isnan(m["above_optimum"])
    Q_true = -np.abs(Q_true)  # no Q* > 0: nothing to scale the maps to, no optimum to be above
    m = metrics(Qh, Q_true, Q_true.max(axis=1), terminal)
    assert math.isnan(m["above_optimum"]) and math.isnan(m["map_error"]) and math.isnan(m["value_error_signed"])
    assert m["failed_positive"] == 0.75  # every pair fails; Q > 0 at 80, 99, 10, 50, 250, 10: 6 of 8


def test_above_optimum_within_its_relative_tolerance():
    """Q may lie 1e-9 x max(1, Q*) above Q*: 1e-9 above 0.5, 1e-7 above 100."""
    Q_true = np.array([[0.5, 100.0, 100.0, 0.5]])
    Qh = np.array([[0.5 + 1e-9, 100.0 + 1e-7, 100.0 + 2e-7, 0.5 + 2e-9]])
    assert metrics(Qh, Q_true, Q_true.max(axis=1), np.zeros(1, dtype=bool))["above_optimum"] == 0.5


def test_on_the_paper_grid_strictly_semi_optimal_is_optimal(paper_task, paper_truth):
    """Reward only at an episode's end and gamma 0.9: every positive Q* is
    1000 x 0.9^k, so a non-optimal action is worth at most 0.9 V*, and in
    nearly half the states one is worth exactly that. Under the paper's
    strict "exceeded 90%" the semi-optimal actions are the optimal ones;
    at least 90% adds those ties."""
    Q, V = paper_truth["Q"][~paper_task.terminal], paper_truth["V"][~paper_task.terminal]
    assert len(V) == 9964 and V.min() > 0
    optimal = Q >= V[:, None] - 1e-9
    tie = ~optimal & (np.abs(Q - 0.9 * V[:, None]) <= 1e-9)
    assert tie.any(axis=1).sum() == 4734  # 47.5% of the states
    assert not (~optimal & (Q > 0.9 * V[:, None] + 1e-9)).any()  # none strictly semi-optimal
    # a table whose greedy action is the best non-optimal one: never optimal, at least 90% where tied
    second = np.where(paper_truth["Q"] >= paper_truth["V"][:, None] - 1e-9, -1.0, paper_truth["Q"])
    m = metrics(second, paper_truth["Q"], paper_truth["V"], paper_task.terminal)
    learned = (~optimal & (Q > 0)).any(axis=1).sum()
    assert m["acc_optimal"] == 0.0 and m["acc_semi"] == 0.0
    assert m["acc_semi_at_least"] == 4734 / learned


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
    table = return_table({**task_arrays(paper_task), **paper_truth}, paper_task.starts, 0.0, 0.9, paper_task.max_steps)
    m = metrics(paper_truth["Q"], paper_truth["Q"], paper_truth["V"], paper_task.terminal, table)
    assert m == {"pct_learned": 1.0, "value_error": 0.0, "value_error_all": 0.0,
                 "acc_optimal": 1.0, "acc_semi": 1.0, "value_error_v": 0.0, "value_error_greedy": 0.0,
                 "return_gap": pytest.approx(0.0, abs=1e-12), "acc_semi_at_least": 1.0, "value_error_signed": 0.0,
                 "above_optimum": 0.0, "failed_positive": 0.0, "failed_negative": 1.0, "map_error": 0.0}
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
    errors, errors_all, v_errors, greedy_errors, signed = [], [], [], [], []
    optimal = semi = at_least = 0
    above = positive = failing = promoted = kept = 0
    top = max((Q_true[s][a] for s in nonterminal for a in range(A)), default=0.0)
    gaps = []
    for s in nonterminal:
        for a in range(A):
            if Q_true[s][a] > 0:
                e = abs(Qh[s][a] - Q_true[s][a]) / Q_true[s][a]
                errors_all.append(e)
                positive += 1
                above += Qh[s][a] > Q_true[s][a] + 1e-9 * max(1.0, Q_true[s][a])
                if s in learned:
                    errors.append(e)
                    signed.append((Qh[s][a] - Q_true[s][a]) / Q_true[s][a])
            if Q_true[s][a] < 0:
                failing += 1
                promoted += Qh[s][a] > 0
                kept += Qh[s][a] < 0
            if top > 0:
                gray = [255 * min(max(q / top, 0.0), 1.0) for q in (Qh[s][a], Q_true[s][a])]
                gaps.append(abs(gray[0] - gray[1]) / 255)
    for s in learned:
        chosen = Q_true[s][greedy[s]]
        optimal += chosen >= V_true[s] - 1e-9
        semi += chosen > 0.9 * V_true[s] + 1e-9
        at_least += chosen >= 0.9 * V_true[s] - 1e-9
        if V_true[s] > 0:
            v_errors.append(abs(max(Qh[s]) - V_true[s]) / V_true[s])
        if chosen > 0:
            greedy_errors.append(abs(Qh[s][greedy[s]] - chosen) / chosen)

    def mean(x):
        return sum(x) / len(x) if x else math.nan
    n = len(learned)
    def share(count, of):
        return count / of if of else math.nan
    return {"pct_learned": n / len(nonterminal), "value_error": mean(errors), "value_error_all": mean(errors_all),
            "acc_optimal": share(optimal, n), "acc_semi": share(semi, n), "acc_semi_at_least": share(at_least, n),
            "value_error_v": mean(v_errors), "value_error_greedy": mean(greedy_errors),
            "value_error_signed": mean(signed), "above_optimum": share(above, positive),
            "failed_positive": share(promoted, failing), "failed_negative": share(kept, failing),
            "map_error": mean(gaps)}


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
    wild = Q_true + rng.normal(0, 1000, (S, A))  # failing pairs promoted above 0 too
    Q = np.stack([np.zeros((S, A)), noisy, tied, Q_true, -np.abs(noisy), wild])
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
    # the noisy tables' greedy actions fall on every side of 90% of V*: the readings differ
    assert together["acc_semi"][1] < together["acc_semi_at_least"][1]
    assert 0 < together["above_optimum"][1] < 1 and together["failed_negative"][1] == 1.0
    assert 0 < together["failed_positive"][5] < 1 and 0 < together["failed_negative"][5] < 1


def test_optimal_then_strictly_semi_then_at_least_semi_on_random_tables():
    """Where V* > 2e-8, an optimal action (>= V* - 1e-9) exceeds 0.9 V* + 1e-9,
    and exceeding it is at least 0.9 V* - 1e-9: acc_optimal <= acc_semi <=
    acc_semi_at_least, on tables with many exact ties at 0.9 V*."""
    from pqrep.measure.metrics import snapshot_metrics
    rng = np.random.default_rng(5)
    S, A = 200, 4
    strict_gap = at_least_gap = False
    for _ in range(20):
        Q_true = rng.choice([-1000.0, 0.0, 729.0, 810.0, 900.0, 950.0, 1000.0], (S, A))
        Q_true[:, rng.integers(0, A)] = rng.choice([900.0, 1000.0])  # V* > 0 everywhere
        V_true = Q_true.max(axis=1)
        terminal = rng.random(S) < 0.05
        Q = np.stack([Q_true + rng.normal(0, scale, (S, A)) for scale in (1.0, 30.0, 100.0, 1000.0)])
        m = snapshot_metrics(Q, Q_true, V_true, terminal)
        for k in range(len(Q)):
            assert m["acc_optimal"][k] <= m["acc_semi"][k] <= m["acc_semi_at_least"][k], k
            strict_gap |= m["acc_optimal"][k] < m["acc_semi"][k]
            at_least_gap |= m["acc_semi"][k] < m["acc_semi_at_least"][k]
    assert strict_gap and at_least_gap  # neither inequality is an equality on every table


def test_run_rows_one_per_checkpoint_counters_then_metrics():
    from pqrep.measure.metrics import COUNTERS, METRICS, RUN_COLUMNS, run_rows
    Qh, Q_true, V_true, terminal = hand_case()
    counts = {"steps": [5, 9], "backups": [7, 11], "decreases": [0, 1], "overshoots": [2, 3],
              "successes": [1, 4], "failures": [6, 12], "cuts": [3, 4], "trace_cuts": [0, 5], "visited": [8, 13],
              "strayed_states": [2, 6], "negatives_raised": [0, 1]}
    run = {"episodes": np.array([10, 20]), "Q": np.stack([np.zeros_like(Qh), Qh]),
           **{name: np.array(values) for name, values in counts.items()},
           "cpu_seconds": np.array([0.25, 0.5]), "memory_bytes": np.array([64, 128])}
    rows = run_rows(run, Q_true, V_true, terminal)
    assert RUN_COLUMNS == ("episode", *COUNTERS, *METRICS) and len(rows) == 2
    assert COUNTERS == (*counts, "cpu_seconds", "memory_bytes")
    assert rows[0][:14] == [10, 5, 7, 0, 2, 1, 6, 3, 0, 8, 2, 0, 0.25, 64]
    assert rows[1][:14] == [20, 9, 11, 1, 3, 4, 12, 4, 5, 13, 6, 1, 0.5, 128]
    assert all(type(x) is int for x in rows[1][:12])  # numpy scalars made Python's
    for row, Q in zip(rows, run["Q"]):
        expected = {**loop_metrics(Q, Q_true, V_true, terminal), "return_gap": math.nan}
        assert dict(zip(METRICS, row[14:])) == pytest.approx(expected, abs=1e-12, nan_ok=True)
    # with a return table, each row's return gap: the two-state task below, greedy fwd30 then fwd60
    from pqrep.measure.metrics import return_table
    two = {"episodes": np.array([10]), "Q": np.array([[[1.0, 0, 0, 0], [0, 1.0, 0, 0]]]),
           **{c: np.zeros(1, dtype=np.int64) for c in COUNTERS}}
    table = return_table(two_state_truth(), BOTH, 0.0, 0.9, 1000)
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
            "outcome_prob": empty, "V": np.array([900.0, 1000.0])}


BOTH = np.array([0, 1])  # two_state_truth's start states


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
    table = return_table(two_state_truth(), BOTH, slip, 0.9, horizon)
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
                         BOTH, 0.0, 0.9, 2)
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
             "outcome_prob": np.ones((S, A, 1)), "V": np.array([100.0, 0.0, 0.0])}
    table = return_table(truth, np.array([0]), 0.0, 0.9, 4)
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
