"""Every kernel against its plain-Python twin (tests/twins) on the same
scripted experience, bit for bit, Q and every counter: on the table, under
the robot's slip, in its continuous dynamics, and with episodes cut at
max_steps."""
import numpy as np
import pytest

from pqrep.learners import params
from pqrep.layout import RUN_COUNTERS
from pqrep.learners.common import BACKUPS, CUTS, STEPS
from pqrep.tasks.ground_truth import solve
from pqrep.tasks.task import make_task
from twins.dyna_q import dyna_q_twin
from twins.pq import pq_twin
from twins.psweep import psweep_twin
from twins.qlambda import qlambda_twin
from twins.scripts import run_script, scripted_experience

pytestmark = pytest.mark.usefixtures("kernels")  # every test runs a learner

PQ_CASES = [
    ("pq", {}), ("pq", {"beta": 0.5}), ("pq", {"beta": 0.1, "alpha": 1.0}),
    ("pq", {"beta": 0.02}),  # a radius of 20 bins: the scan by tiles
    ("pq_sp", {}), ("pq_tp", {}),
]
QL_CASES = [
    ("qlambda", {}), ("qlambda", {"trace": "accumulating"}), ("qlambda", {"naive": True}),
    ("qlambda", {"lambda": 0.0}), ("q", {}),
]
MODEL_CASES = [
    ("dyna_q", {}, dyna_q_twin), ("dyna_q", {"n": 1, "alpha": 1.0}, dyna_q_twin),
    ("psweep", {}, psweep_twin), ("psweep", {"n": float("inf")}, psweep_twin),
    ("psweep", {"n": 1, "threshold": 0.5}, psweep_twin),
]
# one setting of each learner, for the tasks that slip, move continuously or cut episodes short
EVERY_LEARNER = [("pq", {}, pq_twin), ("pq_sp", {}, pq_twin), ("pq_tp", {}, pq_twin),
                 ("qlambda", {}, qlambda_twin), ("qlambda", {"trace": "accumulating"}, qlambda_twin),
                 ("q", {}, qlambda_twin), ("dyna_q", {}, dyna_q_twin), ("psweep", {}, psweep_twin)]


def compare(task, truth, algo, given, twin, starts, actions, steps=None):
    """The kernel's Q and counters are the twin's, bit for bit; `steps`, the
    steps the episodes take (by default the script's every action)."""
    p = params.learner_params(algo, given)
    Q, counters = run_script(task, truth, algo, given, starts, actions)
    Q_twin, count = twin(task, p, starts, actions, truth["Q"].tolist())
    assert Q.tobytes() == np.array(Q_twin).tobytes()
    assert dict(zip(RUN_COUNTERS, counters.tolist())) == count
    if steps is not False:
        assert count["steps"] == (sum(len(a) for a in actions) if steps is None else steps)
    return Q, counters


@pytest.mark.parametrize("algo, given", PQ_CASES)
def test_pq_kernel_equals_twin_small_grid(small_task, small_truth, algo, given):
    starts, actions = scripted_experience(small_task, small_truth, 40, 30, seed=1)
    Q, counters = compare(small_task, small_truth, algo, given, pq_twin, starts, actions)
    assert (Q > 0).any() and counters[BACKUPS] > counters[STEPS]  # it did propagate


@pytest.mark.parametrize("algo, given", QL_CASES)
def test_qlambda_kernel_equals_twin_small_grid(small_task, small_truth, algo, given):
    starts, actions = scripted_experience(small_task, small_truth, 60, 40, seed=2)
    Q, _ = compare(small_task, small_truth, algo, given, qlambda_twin, starts, actions)
    assert (Q > 0).any()


@pytest.mark.parametrize("beta", [0.2, 0.02])
def test_pq_kernel_equals_twin_paper_grid(paper_task, paper_truth, beta):
    # start near the goal so that successes happen and propagation runs
    near = [s for s in paper_task.nonterminal if s // 100 < 12 and abs(s % 100 - 50) < 6]
    starts, actions = scripted_experience(paper_task, paper_truth, 4, 6, seed=3, teacher_share=1.0,
                                          starts_from=near)
    Q, counters = compare(paper_task, paper_truth, "pq", {"beta": beta}, pq_twin, starts, actions)
    assert (Q > 0).sum() > 50


def test_qlambda_kernel_equals_twin_paper_grid(paper_task, paper_truth):
    starts, actions = scripted_experience(paper_task, paper_truth, 200, 60, seed=4, teacher_share=0.8)
    compare(paper_task, paper_truth, "qlambda", {}, qlambda_twin, starts, actions)


@pytest.mark.parametrize("algo, given, twin", MODEL_CASES)
def test_model_based_kernels_equal_twins_small_grid(small_task, small_truth, algo, given, twin):
    starts, actions = scripted_experience(small_task, small_truth, 40, 30, seed=5)
    Q, counters = compare(small_task, small_truth, algo, given, twin, starts, actions)
    assert (Q > 0).any() and counters[BACKUPS] > counters[STEPS] / 2


@pytest.mark.parametrize("algo, twin", [("dyna_q", dyna_q_twin), ("psweep", psweep_twin)])
def test_model_based_kernels_equal_twins_paper_grid(paper_task, paper_truth, algo, twin):
    starts, actions = scripted_experience(paper_task, paper_truth, 30, 40, seed=6, teacher_share=0.9)
    compare(paper_task, paper_truth, algo, {}, twin, starts, actions)


def near_the_goal(task):
    """Start states a few bins from the goal: episodes that reach it although they slip."""
    return [s for s in task.nonterminal if s // 20 < 5 and abs(s % 20 - 10) < 4]


@pytest.fixture(scope="module", params=[{"slip": 0.2}, {"dynamics": "continuous"}], ids=["slip", "continuous"])
def off_the_table(request):
    """The small grid where the robot slips, or moves by its continuous dynamics."""
    task = make_task(25, 5, **request.param)
    return task, solve(task, 0.9)


@pytest.mark.parametrize("algo, given, twin", EVERY_LEARNER)
def test_kernels_equal_twins_under_slip_and_in_continuous_dynamics(off_the_table, small_task, small_truth,
                                                                   algo, given, twin):
    task, truth = off_the_table
    starts, actions = scripted_experience(task, truth, 40, 30, seed=8, teacher_share=0.9,
                                          starts_from=near_the_goal(task))
    Q, counters = compare(task, truth, algo, given, twin, starts, actions, steps=False)
    # the robot slipped or moved off the bin centres: the same script on the table learns otherwise
    Q_table, _ = run_script(small_task, small_truth, algo, given, starts, actions)
    assert (Q > 0).any() and not np.array_equal(Q, Q_table)


@pytest.mark.parametrize("algo, given, twin", EVERY_LEARNER)
def test_kernels_equal_twins_with_episodes_cut_at_max_steps(small_truth, algo, given, twin):
    task = make_task(25, 5, max_steps=4)
    starts, actions = scripted_experience(task, small_truth, 60, 30, seed=10, teacher_share=0.8)
    assert max(len(a) for a in actions) > 4  # some episodes would run on
    _, counters = compare(task, small_truth, algo, given, twin, starts, actions,
                          steps=sum(min(len(a), 4) for a in actions))
    assert counters[CUTS] == sum(len(a) > 4 for a in actions) > 0  # the others reached an ending


def chain(task):
    """C one forward step from success, B one forward step before C, A before B."""
    C = 10 * 100 + 50
    B = int(np.flatnonzero((task.next[:, 0] == C) & ~task.terminal)[0])
    A = int(np.flatnonzero((task.next[:, 0] == B) & ~task.terminal)[0])
    return A, B, C


def test_qlambda_bootstraps_at_the_cut(paper_truth):
    """docs/method.md, "The task": an episode cut at max_steps earns no
    terminal reward; its last update bootstraps from V(s') and the traces
    end with it.  Worked by hand with alpha 0.5, gamma 0.9, lambda 0.9."""
    task = make_task(5, 1, max_steps=2)
    A, B, C = chain(task)
    # C -> success; B -> C -> success; A -> B -> C, cut there (the script's third step unused)
    Q, counters = run_script(task, paper_truth, "qlambda", {}, [C, B, A], [[0], [0, 0], [0, 0, 0]])
    assert Q[C, 0] == 750.0  # 500, then 500 + 0.5 (1000 - 500); the cut spares it a third update
    # B: 0.5 * 0.9 * 500 = 225, then + 0.5 * 500 * 0.81 (its decayed trace) = 427.5;
    # at the cut + 0.5 (0.9 * 750 - 427.5) = 551.25, not + 0.5 (0 - 427.5) as a terminal step would
    assert Q[B, 0] == pytest.approx(551.25, abs=1e-9)
    # A: 0.5 * 0.9 * 427.5 = 192.375, then + 0.5 * 247.5 * 0.81 at the cut
    assert Q[A, 0] == pytest.approx(192.375 + 0.5 * 247.5 * 0.81, abs=1e-9)
    assert counters[STEPS] == 5 and counters[BACKUPS] == 7
    Q_twin, _ = qlambda_twin(task, params.learner_params("qlambda", {}), [C, B, A], [[0], [0, 0], [0, 0, 0]],
                             paper_truth["Q"].tolist())
    assert Q.tobytes() == np.array(Q_twin).tobytes()


def test_q_is_qlambda_with_lambda_0(small_task, small_truth):
    starts, actions = scripted_experience(small_task, small_truth, 30, 30, seed=7)
    Q1, c1 = run_script(small_task, small_truth, "q", {}, starts, actions)
    Q2, c2 = run_script(small_task, small_truth, "qlambda", {"lambda": 0.0}, starts, actions)
    assert Q1.tobytes() == Q2.tobytes() and c1.tolist() == c2.tolist()
    # one-step Q-learning writes exactly one value per step
    assert c1[BACKUPS] == c1[STEPS]
