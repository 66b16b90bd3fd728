"""The counts a referee reads of a run (docs/method.md, "Learners"), worked
by hand on scripted episodes of the paper's grid: how episodes end, the
states visited, Q(lambda)'s trace cuts, and the writes above an optimum."""
import numpy as np
import pytest

from pqrep.layout import RUN_COUNTERS
from pqrep.learners.common import BACKUPS, OVERSHOOTS
from pqrep.tasks.task import FAILURE, make_task
from test_learners_vs_twins import chain
from twins.scripts import run_script, scripted_experience

pytestmark = pytest.mark.usefixtures("kernels")  # every test runs a learner

SHIPPED = ["pq", "pq_sp", "pq_tp", "qlambda", "q", "dyna_q", "psweep"]


def counts(task, truth, algo, given, starts, actions):
    return dict(zip(RUN_COUNTERS, run_script(task, truth, algo, given, starts, actions)[1].tolist()))


@pytest.mark.parametrize("algo", SHIPPED)
def test_each_episode_ends_once_in_success_failure_or_cut(paper_task, paper_truth, algo):
    task = make_task(5, 1, max_steps=2)
    A, B, C = chain(task)
    F = int(np.flatnonzero((task.next[:, 2] == FAILURE) & ~task.terminal)[0])  # a left turn fails
    # C -> success; B -> C -> success; A -> B -> C, cut at max_steps (its third
    # action unused); F -> failure; A -> B, cut where its script ends
    c = counts(task, paper_truth, algo, {}, [C, B, A, F, A], [[0], [0, 0], [0, 0, 0], [2], [0]])
    assert (c["successes"], c["failures"], c["cuts"]) == (2, 1, 2)
    assert c["steps"] == 7 and c["visited"] == 4  # C, B, A, F: A and C taken from twice
    assert c["trace_cuts"] == 0  # no exploratory action: every a' was greedy


@pytest.mark.parametrize("algo, given, cuts", [
    ("qlambda", {}, 1), ("qlambda", {"trace": "accumulating"}, 1), ("q", {}, 1),
    ("qlambda", {"naive": True}, 0),  # naive never cuts
    ("pq", {}, 0), ("dyna_q", {}, 0), ("psweep", {}, 0),  # no traces
])
def test_traces_are_cut_after_an_exploratory_action_only(paper_task, paper_truth, algo, given, cuts):
    A, B, C = chain(paper_task)
    # C -> success: Q(C, fwd30) = 500.  B -> C, then fwd60 at C, below
    # V(C) = 500: exploratory, a cut; fwd60 fails there, an end and no cut.
    # A -> left, a state never seen, whose Q ties at 0: fwd30 is greedy there;
    # the script ends after it, no cut either
    c = counts(paper_task, paper_truth, algo, given, [C, B, A], [[0], [0, 1], [2, 0]])
    assert c["trace_cuts"] == cuts
    assert (c["successes"], c["failures"], c["cuts"], c["visited"]) == (1, 1, 1, 4)


def test_pq_overshoots_an_optimum_by_spatial_propagation(paper_task, paper_truth):
    """alpha 1, beta 0.02: one success from C sets Q(C, fwd30) = 1000, its
    optimum; figure 1 then promotes n, 4 bins farther, to 0.92 * 1000 = 920,
    while Q*(n, fwd30) = 900 (fwd30 takes n to a state one step from success)."""
    A, B, C = chain(paper_task)
    n = C + 4 * 100
    Q_true = paper_truth["Q"]
    assert Q_true[C, 0] == 1000.0 and Q_true[n, 0] == pytest.approx(900.0, abs=1e-9)
    Q, counters = run_script(paper_task, paper_truth, "pq", {"alpha": 1.0, "beta": 0.02}, [C], [[0]])
    assert Q[n, 0] == pytest.approx(920.0, abs=1e-9)
    # every pair was raised once from 0 (no predecessor to replay): the values above their optimum
    above = (Q_true > 0) & (Q > Q_true + 1e-9 * np.maximum(1.0, Q_true))
    assert counters[OVERSHOOTS] == above.sum() > 1000 and counters[BACKUPS] > above.sum()


@pytest.mark.parametrize("algo", ["q", "pq_tp", "dyna_q", "psweep"])
def test_one_step_backups_cannot_overshoot_on_a_deterministic_table(small_task, small_truth, algo):
    """Q <- (1 - alpha) Q + alpha (r + gamma V(s')), alpha <= 1, from Q = 0:
    while every Q <= max(Q*, 0), V(s') <= V*(s') (V* > 0 on this task), so
    the target is at most Q* and the new value too (up to rounding, which
    the tolerance takes)."""
    starts, actions = scripted_experience(small_task, small_truth, 60, 30, seed=11)
    Q, counters = run_script(small_task, small_truth, algo, {}, starts, actions)
    assert (Q > 0).sum() > 20 and counters[OVERSHOOTS] == 0


def test_the_states_a_promotion_overshoots_have_strayed(paper_task, paper_truth):
    """The overshoot case above, one success from C: no value is lowered,
    so the strayed states are exactly the states with a value above its
    optimum (a state with two overshot actions counts once)."""
    A, B, C = chain(paper_task)
    Q_true = paper_truth["Q"]
    Q, counters = run_script(paper_task, paper_truth, "pq", {"alpha": 1.0, "beta": 0.02}, [C], [[0]])
    c = dict(zip(RUN_COUNTERS, counters.tolist()))
    above = (Q_true > 0) & (Q > Q_true + 1e-9 * np.maximum(1.0, Q_true))
    assert c["decreases"] == 0
    assert c["strayed_states"] == above.any(axis=1).sum() > 100
    assert c["negatives_raised"] == 0  # figure 1 never promotes a value below 0


def test_a_failing_action_learned_below_zero_is_never_raised(paper_task, paper_truth):
    """F's left turn fails twice: lowered to -500 and then -750 by the
    one-step update (alpha 0.5; Dyna-Q's planning replays it more, further down),
    never raised, and Q*(F, left) < 0: neither a decrease nor a stray."""
    F = int(np.flatnonzero((paper_task.next[:, 2] == FAILURE) & ~paper_task.terminal)[0])
    for algo in ("pq", "qlambda", "dyna_q", "psweep"):
        Q, counters = run_script(paper_task, paper_truth, algo, {}, [F, F], [[2], [2]])
        c = dict(zip(RUN_COUNTERS, counters.tolist()))
        assert Q[F, 2] < -750.0 if algo == "dyna_q" else Q[F, 2] == -750.0
        assert (c["negatives_raised"], c["strayed_states"], c["decreases"]) == (0, 0, 0), algo


@pytest.mark.parametrize("algo", ["q", "pq"])
def test_a_value_below_zero_that_rises_is_counted(algo):
    """With slip, the same chosen action fails once and succeeds or moves on
    later: its value, below 0 after the failure, rises again; counted as the
    Q table's history says (at least one pair went below 0 and ended higher
    than its lowest, which only a raising write can do)."""
    task = make_task(25, 5, slip=0.3)
    from pqrep.tasks.ground_truth import solve
    truth = solve(task, 0.9)
    starts, actions = scripted_experience(task, truth, 200, 30, seed=5)
    Q, counters = run_script(task, truth, algo, {}, starts, actions)
    assert dict(zip(RUN_COUNTERS, counters.tolist()))["negatives_raised"] > 0
