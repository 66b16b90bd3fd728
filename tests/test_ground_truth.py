import numpy as np
import pytest

from pqrep.tasks import ground_truth
from pqrep.tasks.ground_truth import backup, policy_iteration, solve, value_iteration
from pqrep.tasks.task import FAILURE, SUCCESS, Grid, Task, make_task


def loop_value_iteration(nxt, reward, gamma, slip=0.0, outcomes=None, tol=1e-12):
    """Value iteration written out with plain loops over the transition table,
    sharing no code with pqrep.tasks.ground_truth: (V*, Q*)."""
    S, A = len(nxt), len(nxt[0])

    def worth(s2, V):
        return 0.0 if s2 < 0 else V[s2]  # outcome codes end the episode with value 0

    def expected(s, c, V):  # r + gamma V(s') of performing c in s
        if outcomes is None:
            return reward[s][c] + gamma * worth(nxt[s][c], V)
        onext, oreward, oprob = outcomes
        return sum(oprob[s][c][k] * (oreward[s][c][k] + gamma * worth(onext[s][c][k], V))
                   for k in range(len(oprob[s][c])))

    V = [0.0] * S
    while True:
        Q = [[0.0] * A for _ in range(S)]
        for s in range(S):
            for a in range(A):
                for c in range(A):  # the action performed: a with 1 - slip, each other with slip / (A - 1)
                    p = 1 - slip if c == a else slip / (A - 1)
                    if p:
                        Q[s][a] += p * expected(s, c, V)
        V_new = [max(row) for row in Q]
        if max(abs(x - y) for x, y in zip(V_new, V)) < tol:
            return np.array(V_new), np.array(Q)
        V = V_new


# a three-state MDP solved by hand (gamma 0.9): 1 -fwd30-> success (1000); 0 -fwd30-> 1,
# 0 -left-> 2 -fwd30-> 1; every other move fails or stays
HAND_NEXT = np.array([[1, FAILURE, 2, 0], [SUCCESS, 0, FAILURE, 1], [1, FAILURE, FAILURE, FAILURE]])
HAND_REWARD = np.where(HAND_NEXT == SUCCESS, 1000.0, np.where(HAND_NEXT == FAILURE, -1000.0, 0.0))
HAND_V = np.array([900.0, 1000.0, 900.0])  # V1 = 1000, V0 = V2 = 0.9 V1
HAND_Q = np.array([[900.0, -1000.0, 810.0, 810.0],  # 0.9 V1, fail, 0.9 V2, 0.9 V0
                   [1000.0, 810.0, -1000.0, 900.0],  # success, 0.9 V0, fail, 0.9 V1
                   [900.0, -1000.0, -1000.0, -1000.0]])


def test_a_hand_solved_mdp():
    V, policy = policy_iteration(HAND_NEXT, HAND_REWARD, 0.9)
    assert np.allclose(V, HAND_V, atol=1e-8) and policy.tolist() == [0, 0, 0]
    assert np.allclose(backup(V, HAND_NEXT, HAND_REWARD, 0.9), HAND_Q, atol=1e-8)
    assert np.allclose(value_iteration(HAND_NEXT, HAND_REWARD, 0.9), HAND_V, atol=1e-10)
    assert np.allclose(loop_value_iteration(HAND_NEXT, HAND_REWARD, 0.9)[1], HAND_Q, atol=1e-10)
    # at gamma 0.5 the detour via state 2 is worth 250 and staying in 1 is 500: same policy
    V, policy = policy_iteration(HAND_NEXT, HAND_REWARD, 0.5)
    assert np.allclose(V, [500.0, 1000.0, 500.0], atol=1e-8) and policy.tolist() == [0, 0, 0]


def test_a_hand_solved_mdp_with_slip():
    # one state: fwd30 succeeds, the other three stay; slip 0.3 (0.1 to each other action).
    # V = 0.7 * 1000 + 0.3 * 0.9 V, so V = 700 / 0.73; a turn: 0.1 * 1000 + 0.9 * 0.9 V
    nxt, reward = np.array([[SUCCESS, 0, 0, 0]]), np.array([[1000.0, 0.0, 0.0, 0.0]])
    V_star = 700 / 0.73
    Q_star = [V_star] + [100 + 0.81 * V_star] * 3
    V, policy = policy_iteration(nxt, reward, 0.9, slip=0.3)
    assert V[0] == pytest.approx(V_star, abs=1e-8) and policy.tolist() == [0]
    assert backup(V, nxt, reward, 0.9, slip=0.3)[0] == pytest.approx(Q_star, abs=1e-8)
    assert value_iteration(nxt, reward, 0.9, slip=0.3)[0] == pytest.approx(V_star, abs=1e-9)
    assert loop_value_iteration(nxt, reward, 0.9, slip=0.3)[0][0] == pytest.approx(V_star, abs=1e-9)


def test_a_hand_solved_stochastic_table():
    # one state: fwd30 succeeds with 1/2 and stays with 1/2; the others fail.
    # V = 0.5 * 1000 + 0.5 * 0.9 V, so V = 500 / 0.55
    onext = np.array([[[SUCCESS, 0], [FAILURE, FAILURE], [FAILURE, FAILURE], [FAILURE, FAILURE]]])
    oreward = np.where(onext == SUCCESS, 1000.0, np.where(onext == FAILURE, -1000.0, 0.0))
    oprob = np.array([[[0.5, 0.5], [1.0, 0.0], [1.0, 0.0], [1.0, 0.0]]])
    outcomes = (onext, oreward, oprob)
    V, policy = policy_iteration(onext[:, :, 0], oreward[:, :, 0], 0.9, outcomes=outcomes)
    assert V[0] == pytest.approx(500 / 0.55, abs=1e-8) and policy.tolist() == [0]
    Q = backup(V, onext[:, :, 0], oreward[:, :, 0], 0.9, outcomes=outcomes)
    assert Q[0] == pytest.approx([500 / 0.55, -1000.0, -1000.0, -1000.0], abs=1e-8)


def hand_task(nxt, reward, outcomes=None):
    """A task of its own table (one layer, one row of cells), every state a start."""
    S = len(nxt)
    coords = np.stack([np.zeros(S, dtype=np.int64), np.zeros(S, dtype=np.int64), np.arange(S)], axis=1)
    return Task(Grid(1.0, 1.0, 1, S), np.asarray(nxt), np.asarray(reward, dtype=float), np.zeros(S, dtype=bool),
                100, name="hand", coords=coords, outcomes=outcomes)


def test_outcomes_decide_the_policy():
    """fwd30 succeeds (1000) with 0.1 and fails with 0.9, fwd60 earns 500
    for sure: fwd60 is best (500 > -800), though fwd30's first outcome is
    worth more; the turns stay, 0 a step."""
    onext = np.array([[[SUCCESS, FAILURE], [SUCCESS, SUCCESS], [0, 0], [0, 0]]])
    oreward = np.array([[[1000.0, -1000.0], [500.0, 500.0], [0.0, 0.0], [0.0, 0.0]]])
    oprob = np.array([[[0.1, 0.9], [1.0, 0.0], [1.0, 0.0], [1.0, 0.0]]])
    truth = solve(hand_task(onext[:, :, 0], oreward[:, :, 0], (onext, oreward, oprob)), 0.9)
    assert truth["policy"].tolist() == [1] and truth["V"][0] == pytest.approx(500.0, abs=1e-8)
    assert truth["Q"][0] == pytest.approx([-800.0, 500.0, 450.0, 450.0], abs=1e-8)
    assert value_iteration(onext[:, :, 0], oreward[:, :, 0], 0.9, outcomes=(onext, oreward, oprob))[0] == \
        pytest.approx(500.0, abs=1e-9)


def test_improvement_keeps_the_current_action_among_the_best():
    from pqrep.tasks.ground_truth import policy_improvement
    Q = np.array([[1.0, 1.0 - 1e-9, 0.0, 0.0], [1.0, 1.0 - 2e-9, 0.0, 0.0], [0.0, 0.0, 3.0, 3.0]])
    # docs/method.md: the best actions are those "within 1e-9 of the best"; state 0: fwd60
    # within 1e-9 of the best, kept; state 1: not within, fwd30; state 2: the lowest of a tie
    assert policy_improvement(np.array([1, 1, 0]), Q).tolist() == [1, 0, 2]
    assert policy_improvement(np.array([0, 0, 3]), Q).tolist() == [0, 0, 3]


@pytest.mark.parametrize("values, refused", [
    ([0.5, 0.0, 0.0, 0.0], False),  # V* = (0.5, 0.45): positive, if below 1
    ([0.0, 0.0, 0.0, 0.0], True),  # V* = 0: the paper's second assumption fails
])
def test_second_assumption_at_zero(values, refused):
    """State 0 succeeds with reward `values[a]` for each action a; state 1
    reaches state 0 (0.9 x its value)."""
    nxt = [[SUCCESS] * 4, [0, 0, 0, 0]]
    task = hand_task(nxt, [values, [0.0] * 4])
    if refused:
        with pytest.raises(ValueError, match=r"^2 non-terminal states have V\* <= 0 \(first: state 0\)"):
            solve(task, 0.9)
    else:
        assert solve(task, 0.9)["V"] == pytest.approx([0.5, 0.45], abs=1e-12)


@pytest.mark.parametrize("slip", [0.0, 0.2])
def test_solve_agrees_with_value_iteration_written_out(slip):
    task = make_task(25, 5, slip=slip)  # 400 states
    truth = solve(task, 0.9)
    V, Q = loop_value_iteration(task.next.tolist(), task.reward.tolist(), 0.9, slip)
    assert np.max(np.abs(truth["V"] - V)) < 1e-8 and np.max(np.abs(truth["Q"] - Q)) < 1e-8
    # the policy is greedy in the loops' Q* (ties: the current action kept, docs/method.md)
    assert (Q[np.arange(len(V)), truth["policy"]] >= V - 1e-9).all()


def test_solve_refuses_when_policy_and_value_iteration_disagree(monkeypatch):
    task = make_task(25, 5)
    real = ground_truth.value_iteration
    monkeypatch.setattr(ground_truth, "value_iteration", lambda *a, **k: real(*a, **k) + 2e-8)
    with pytest.raises(RuntimeError, match="differ by 2e-08"):
        solve(task, 0.9)
    monkeypatch.setattr(ground_truth, "value_iteration", lambda *a, **k: real(*a, **k) + 0.5e-8)
    solve(task, 0.9)  # within AGREE_TOL
    # exactly AGREE_TOL apart, on the terminal states (V* = 0), is still agreement
    monkeypatch.setattr(ground_truth, "value_iteration",
                        lambda *a, **k: real(*a, **k) + np.where(task.terminal, ground_truth.AGREE_TOL, 0.0))
    solve(task, 0.9)


def test_every_nonterminal_state_has_positive_value(paper_task, paper_truth):
    assert (paper_truth["V"][~paper_task.terminal] > 0).all()
    assert (paper_truth["V"][paper_task.terminal] == 0).all()


def test_one_step_from_success_is_1000(paper_truth):
    # forward 30 from (52.5 cm, 0.5 deg) reaches the goal
    assert paper_truth["V"][10 * 100 + 50] == pytest.approx(1000.0, abs=1e-9)
    assert paper_truth["Q"][10 * 100 + 50, 0] == pytest.approx(1000.0, abs=1e-9)


def test_two_turns_from_success_is_900(paper_truth):
    # (22.5 cm, 10.5 deg): left to 5.5, left to 0.5 -> success on the second turn
    assert paper_truth["V"][4 * 100 + 60] == pytest.approx(900.0, abs=1e-9)
    assert paper_truth["policy"][4 * 100 + 60] == 2


def test_q_is_bellman_consistent(paper_task, paper_truth):
    Q, V = paper_truth["Q"], paper_truth["V"]
    assert np.allclose(Q.max(axis=1), V, atol=1e-9)
    nt = ~paper_task.terminal
    assert (Q[np.flatnonzero(nt), paper_truth["policy"][nt]] >= V[nt] - 1e-9).all()


def test_failed_actions_have_value_minus_1000(paper_task, paper_truth):
    failed = paper_task.next == -1
    assert np.all(paper_truth["Q"][failed] == -1000.0)


def test_policy_ties_go_to_the_lowest_action():
    # two states; from state 0 both forward actions reach success, the turns fail
    nxt = np.array([[-2, -2, -1, -1], [-2, -2, -2, -2]])
    reward = np.array([[1000.0, 1000.0, -1000.0, -1000.0], [0, 0, 0, 0]])
    V, policy = policy_iteration(nxt, reward, 0.9)
    assert V[0] == 1000.0 and policy[0] == 0


@pytest.mark.parametrize("gamma", [1.0, 0.0, -0.5])
def test_bad_gamma(small_task, gamma):
    with pytest.raises(ValueError, match=f"gamma must lie in \\(0, 1\\), got {gamma}"):
        solve(small_task, gamma)


def test_slip_ground_truth_is_the_expectation(small_task):
    from pqrep.tasks.task import make_task
    noisy = make_task(25, 5, slip=0.2)
    truth = solve(noisy, 0.9)
    V, Q = truth["V"], truth["Q"]
    # Bellman's equation of the stochastic MDP, written out for every (s, a)
    B = noisy.reward + 0.9 * np.where(noisy.next >= 0, V[np.maximum(noisy.next, 0)], 0.0)
    for a in range(4):
        others = [b for b in range(4) if b != a]
        expected = 0.8 * B[:, a] + 0.2 * B[:, others].mean(axis=1)
        assert np.allclose(Q[:, a], expected, atol=1e-8)
    assert np.allclose(V, value_iteration(noisy.next, noisy.reward, 0.9, slip=0.2), atol=1e-8)
    deterministic = solve(small_task, 0.9)["V"]
    assert (V <= deterministic + 1e-9).all()  # noise never helps here
    assert (V < deterministic - 1e-6).any()


def test_slip_draws_other_actions():
    from pqrep.tasks.dynamics import performed_action
    rng = np.zeros(1, dtype=np.uint64)
    done = [performed_action(1, 0.3, rng, 4) for _ in range(30_000)]
    counts = np.bincount(done, minlength=4) / len(done)
    assert abs(counts[1] - 0.7) < 0.01 and all(abs(counts[b] - 0.1) < 0.01 for b in (0, 2, 3))
    assert performed_action(2, 0.0, rng, 4) == 2


def test_doomed_states_are_refused_unless_allowed():
    # a 20 cm x 5 deg grid: 40 of its 500 states cannot avoid failure
    task = make_task(20, 5)
    truth = solve(task, 0.9, require_positive=False)
    doomed = np.flatnonzero(~task.terminal & (truth["V"] <= 0))
    assert doomed.size == 40
    with pytest.raises(ValueError) as e:
        solve(task, 0.9)
    assert str(e.value) == (f"40 non-terminal states have V* <= 0 (first: state {doomed[0]}): the paper's second "
                            "assumption fails for this task (ground_truth.require_positive: false allows it)")


def test_under_stay_the_ground_truth_passes_its_checks_and_a_failing_pair_costs_1000_and_a_step(small_task):
    """failure: stay on the 25 cm x 5 deg grid: solve's checks (PI = VI, every
    non-terminal V* > 0) pass, and V* is `end`'s, since pi* never fails.  By
    hand, state 0 (12.5 cm, -47.5 deg) turns right 9 times to (12.5, -2.5), a
    success: V* = 0.9^8 1000 = 430.46721; its failing `left` stays in state 0:
    Q* = -1000 + 0.9 V* = -612.579511.  Failing pairs keep Q* < 0 (at most
    -1000 + 0.9 1000 = -100), and are the only pairs with Q* < 0."""
    stay = make_task(25, 5, failure="stay")
    truth, end = solve(stay, 0.9), solve(small_task, 0.9)
    assert (truth["V"][~stay.terminal] > 0).all() and np.allclose(truth["V"], end["V"], rtol=0, atol=1e-9)
    assert truth["V"][0] == pytest.approx(430.46721, abs=1e-9)
    assert truth["Q"][0, 2] == pytest.approx(-612.579511, abs=1e-9) == -1000 + 0.9 * truth["V"][0]
    failing = small_task.next == FAILURE
    assert np.array_equal(truth["Q"] < 0, failing) and truth["Q"][failing].max() == pytest.approx(-100.0)
    assert np.allclose(truth["Q"][failing], -1000 + 0.9 * truth["V"][np.nonzero(failing)[0]], rtol=0, atol=1e-9)
