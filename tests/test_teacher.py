"""The directed regime's teacher (pqrep.learners.teacher): pi* with no
error; wrong, at every non-terminal state, with error 1; wrong at about half
of them with error 0.5; each action a quarter of the time when it knows
nothing; the same array from the same seed."""
import numpy as np
import pytest

from pqrep.learners.teacher import teacher_actions

N_PAPER = 9964  # the paper's grid's non-terminal states (docs/method.md, The task)


def test_a_teacher_with_no_error_is_pi_star(paper_task, paper_truth):
    pi = paper_truth["policy"]
    got = teacher_actions(pi, paper_task.terminal, 3, "optimal", 0.0)
    assert got.dtype == np.int64 and np.array_equal(got, pi)


def test_a_teacher_always_wrong_differs_from_pi_star_at_every_non_terminal_state(paper_task, paper_truth):
    pi, terminal = paper_truth["policy"], paper_task.terminal
    got = teacher_actions(pi, terminal, 3, "optimal", 1.0)
    assert (got[~terminal] != pi[~terminal]).all() and np.array_equal(got[terminal], pi[terminal])
    assert set(np.unique(got)) == {0, 1, 2, 3}


def test_a_teacher_wrong_half_the_time_changes_about_half_the_states(paper_task, paper_truth):
    """Changed states ~ Binomial(9,964, 0.5): sd sqrt(9964 / 4) = 49.9 states,
    0.005 of the share; 0.025 is 5 sd (a false alarm below 1e-6)."""
    pi, terminal = paper_truth["policy"], paper_task.terminal
    assert (~terminal).sum() == N_PAPER
    for seed in (0, 1, 2):
        changed = teacher_actions(pi, terminal, seed, "optimal", 0.5)[~terminal] != pi[~terminal]
        assert abs(changed.mean() - 0.5) < 0.025


def test_a_random_teacher_takes_each_action_about_a_quarter_of_the_time(paper_task, paper_truth):
    """Each action's count ~ Binomial(10,000, 1/4): sd sqrt(10000 * 3/16) = 43.3
    states, 0.0043 of the share; 0.022 is 5 sd.  The error is ignored."""
    pi, terminal = paper_truth["policy"], paper_task.terminal
    got = teacher_actions(pi, terminal, 0, "random", 0.3)
    assert np.array_equal(got, teacher_actions(pi, terminal, 0, "random", 0.0))
    shares = np.bincount(got, minlength=4) / len(got)
    assert np.abs(shares - 0.25).max() < 0.022
    # it knows nothing: it agrees with pi* about a quarter of the time, too
    assert abs((got == pi).mean() - 0.25) < 0.022


def test_the_same_seed_gives_the_same_teacher_and_another_seed_another(paper_task, paper_truth):
    pi, terminal = paper_truth["policy"], paper_task.terminal
    for teacher in ("optimal", "random"):
        a, b, other = (teacher_actions(pi, terminal, seed, teacher, 0.5) for seed in (7, 7, 8))
        assert np.array_equal(a, b) and not np.array_equal(a, other)


def test_a_wrong_action_is_one_of_the_three_others_by_k_plus_k_at_least_pi_star():
    """By hand: with error 1, the action is k + (k >= pi*(s)) for the stream's
    k in [0, 3), drawn after the 8 uniforms u."""
    pi, terminal = np.array([0, 1, 2, 3, 3, 2, 1, 0]), np.array([False] * 7 + [True])
    rng = np.random.default_rng([5, int.from_bytes(b"teacher", "big")])
    rng.random(8)
    k = rng.integers(0, 3, size=8)
    want = [k[s] + (k[s] >= pi[s]) for s in range(7)] + [0]  # the terminal state keeps pi*
    assert teacher_actions(pi, terminal, 5, "optimal", 1.0).tolist() == want


@pytest.mark.usefixtures("kernels")
def test_a_run_follows_its_teacher_and_self_learning_ignores_it(small_task, small_truth):
    """The defaults are the paper's runs, bit for bit; a teacher wrong
    everywhere directs other episodes; self-learning reads no teacher."""
    from pqrep.learners.run import run

    def outcome(regime, epsilon, **teacher):
        out = run(small_task, small_truth, "q", {}, regime, epsilon, 0, [20], **teacher)
        return out["Q"].tobytes(), out["steps"].tolist()
    paper = outcome("directed", 0.4)
    assert outcome("directed", 0.4, teacher="optimal", teacher_error=0.0) == paper
    assert outcome("directed", 0.4, teacher_error=1.0) != paper
    assert outcome("directed", 0.4, teacher="random") != paper
    assert outcome("self", 0.8, teacher="random", teacher_error=1.0) == outcome("self", 0.8)
