"""Every kernel against its plain-Python twin on the same scripted experience."""
import numpy as np
import pytest

from pqrep.learners.common import BACKUPS, DECREASES, STEPS
from pqrep.learners.run import run_script
from pqrep.twins.dyna_q import dyna_q_twin
from pqrep.twins.pq import pq_twin
from pqrep.twins.psweep import psweep_twin
from pqrep.twins.qlambda import qlambda_twin
from pqrep.learners import params

from pqrep.twins.scripts import scripted_experience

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


def compare(task, truth, algo, given, twin, starts, actions):
    p = params.learner_params(algo, given)
    Q, counters = run_script(task, truth, algo, given, starts, actions)
    Q_twin, count = twin(task, p, starts, actions, (truth["Q"] > 0).tolist())
    assert np.max(np.abs(Q - np.array(Q_twin))) <= 1e-12
    assert counters[STEPS] == count["steps"] == sum(len(a) for a in actions)
    assert counters[BACKUPS] == count["backups"]
    assert counters[DECREASES] == count["decreases"]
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


def test_q_is_qlambda_with_lambda_0(small_task, small_truth):
    starts, actions = scripted_experience(small_task, small_truth, 30, 30, seed=7)
    Q1, c1 = run_script(small_task, small_truth, "q", {}, starts, actions)
    Q2, c2 = run_script(small_task, small_truth, "qlambda", {"lambda": 0.0}, starts, actions)
    assert Q1.tobytes() == Q2.tobytes() and c1.tolist() == c2.tolist()
    # one-step Q-learning writes exactly one value per step
    assert c1[BACKUPS] == c1[STEPS]
