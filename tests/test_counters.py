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
