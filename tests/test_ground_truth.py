import numpy as np
import pytest

from pqrep.ground_truth import policy_iteration, solve, value_iteration


def test_pi_equals_vi(paper_task, paper_truth):
    V_vi = value_iteration(paper_task.next, paper_task.reward, 0.9)
    assert np.max(np.abs(paper_truth["V"] - V_vi)) < 1e-8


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


def test_bad_gamma(paper_task):
    with pytest.raises(ValueError, match="gamma"):
        solve(paper_task, 1.0)
