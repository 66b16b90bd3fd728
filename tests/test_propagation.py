"""Hand-built cases of spatial (fig. 1) and temporal (fig. 2) propagation,
and the paper's invariants measured on real runs."""
import math

import numpy as np
import pytest

from pqrep.layout import RUN_COUNTERS
from pqrep.learners.common import BACKUPS, DECREASES, DIRECTED, N_COUNTERS, OVERSHOOTS, no_script, referee_of
from pqrep.learners.pq_spatial import TILED_FROM, reducing_factors, spatial_propagation
from pqrep.learners.params import learner_params
from pqrep.learners.run import make_learner, run
from pqrep.tasks.task import make_task
from twins.scripts import run_script


def neighbour_offsets(beta, n_d, n_theta):
    """(di, dj, reducing factor) of the neighbours that `reducing_factors` tabulates."""
    rho = reducing_factors(beta, n_d, n_theta)
    R = rho.shape[0] // 2
    di, dj = np.nonzero(rho > 0)
    return di - R, dj - R, rho[di, dj]


def sp_once(Q, u, b, beta, task, threshold=1e-3, Q_true=None):
    """One spatial propagation from (u, b), its overshoots counted against
    Q_true (by default none: Q* 0 everywhere)."""
    learner = make_learner("pq", task, learner_params("pq", {"beta": beta}))
    promotable = learner.promotable_table(Q)
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    rose = np.zeros(learner.rho.size + 1, dtype=np.int64)
    referee = referee_of(np.zeros_like(Q) if Q_true is None else Q_true)
    n = spatial_propagation(Q, learner.spatial(promotable), u, b, threshold, referee, counters, rose, 0)
    # the table beside Q, and its minima, follow every write
    assert_same_tables(promotable, learner.promotable_table(Q))
    return rose[:n], counters


def assert_same_tables(kept, rebuilt):
    assert len(kept) == len(rebuilt) == 3
    for a, b in zip(kept, rebuilt):
        assert np.array_equal(a, b)


def fig1(Q, u, b, beta, task):
    """Figure 1 cell by cell, row-major: the promoted Q and the states whose V rose."""
    Q = Q.copy()
    n_d, n_theta = task.grid.n_d, task.grid.n_theta
    iu, ju = divmod(u, n_theta)
    rose = []
    for i in range(n_d):
        for j in range(n_theta):
            n = i * n_theta + j
            rho = 1 - min(1, beta * math.hypot(i - iu, j - ju))
            if n == u or task.terminal[n] or rho <= 0 or Q[n, b] < 0 or rho * Q[u, b] <= Q[n, b]:
                continue
            before = Q[n].max()
            Q[n, b] = rho * Q[u, b]
            if Q[n, b] - before > 1e-3:
                rose.append(n)
    return Q, rose


@pytest.mark.parametrize("beta", [0.2, 0.05, 0.02])
def test_spatial_propagation_is_figure_1_at_any_radius(paper_task, beta):
    """On a table of random values (some failed, some unlearned), the kernel
    promotes the cells figure 1 promotes, in the same order, at the paper's
    beta and at the small ones where the neighbourhood covers most of the grid."""
    rng = np.random.default_rng(7)
    Q = rng.uniform(0, 900, size=(paper_task.grid.n_states, 4))
    Q[rng.random(Q.shape) < 0.1] = -5.0
    Q[rng.random(Q.shape) < 0.1] = 0.0
    for u, b in [(5050, 0), (120, 2), (9979, 3)]:
        Q[u, b] = 1000.0
        want, want_rose = fig1(Q, u, b, beta, paper_task)
        got = Q.copy()
        rose, counters = sp_once(got, u, b, beta, paper_task)
        assert np.array_equal(got, want) and rose.tolist() == want_rose
        assert counters[BACKUPS] == np.count_nonzero(got != Q) > 0
        Q = want


def test_offsets_of_beta_0_2():
    di, dj, rho = neighbour_offsets(0.2, 100, 100)
    # every (di, dj) != 0 with distance < 5 bins: 68 of them
    assert di.size == sum(1 for i in range(-5, 6) for j in range(-5, 6)
                          if 0 < i * i + j * j < 25)
    assert di.size == 68
    k = np.flatnonzero((di == 3) & (dj == 4))
    assert k.size == 0  # distance 5: reducing factor 0, not a neighbour
    rho = reducing_factors(0.2, 100, 100)
    assert rho.shape == (9, 9)  # offsets -4..4: the ring at 5 bins is out of reach
    assert (rho > 0).sum(axis=1).tolist() == [5, 7, 9, 9, 8, 9, 9, 7, 5]


def test_spatial_propagation_hand_built():
    task = make_task(5, 1)
    n_theta = 100
    u = 50 * n_theta + 50
    Q = np.zeros((task.grid.n_states, 4))
    Q[u, 1] = 100.0
    Q[u + 1, 1] = 95.0  # already above 0.8 * 100: left alone
    Q[u - 1, 1] = -1000.0  # negative: never promoted
    Q[u + n_theta, 1] = 10.0  # below 80: promoted to 80
    rose, counters = sp_once(Q, u, 1, 0.2, task)
    assert Q[u + 1, 1] == 95.0
    assert Q[u - 1, 1] == -1000.0
    assert Q[u + n_theta, 1] == 80.0
    assert Q[u - n_theta, 1] == 80.0  # distance 1: 1 - 0.2
    assert Q[u + n_theta + 1, 1] == pytest.approx(100 * (1 - 0.2 * math.sqrt(2)), abs=1e-12)
    assert Q[u + 2 * n_theta, 1] == pytest.approx(60.0, abs=1e-12)
    assert Q[u + 4 * n_theta + 2, 1] == pytest.approx(100 * (1 - 0.2 * math.sqrt(20)), abs=1e-12)
    assert Q[u + 5 * n_theta, 1] == 0.0  # distance 5: out of reach
    assert Q[u + 3 * n_theta + 4, 1] == 0.0
    assert (Q[:, [0, 2, 3]] == 0).all()  # only action b moves
    # 68 neighbours, minus the one left alone and the negative one
    assert counters[BACKUPS] == 66
    assert len(rose) == 66 and u + 1 not in rose and u - 1 not in rose
    # no promotion ever exceeds the reducing factor times Q(u, b)
    i, j = np.divmod(np.arange(task.grid.n_states), n_theta)
    dist = np.hypot(i - 50, j - 50)
    promoted = (Q[:, 1] > 0) & (dist > 0) & (Q[:, 1] != 95.0)
    assert np.all(Q[promoted, 1] <= (1 - 0.2 * dist[promoted]) * 100 + 1e-12)


@pytest.mark.parametrize("beta, optimum, overshoots", [
    (0.2, 75.0, 4),  # rho 0.8 > 0.75 at distance 1 only: the four beside u
    (0.2, 80.0, 0),  # rho * 100 <= 80 everywhere: 80 beside u is its optimum (up to rounding)
    (0.02, 97.0, 8),  # rho 0.98 at distance 1, 0.9717 at sqrt 2, 0.96 at 2: the eight around u (by tiles)
])
def test_a_promotion_above_its_optimum_is_an_overshoot(paper_task, beta, optimum, overshoots):
    u = 50 * 100 + 50
    Q = np.zeros((paper_task.grid.n_states, 4))
    Q[u, 1] = 100.0
    _, counters = sp_once(Q, u, 1, beta, paper_task, Q_true=np.full(Q.shape, optimum))
    assert counters[OVERSHOOTS] == overshoots
    assert counters[BACKUPS] == np.count_nonzero(Q[:, 1]) - 1 > overshoots  # every neighbour promoted


def test_spatial_propagation_spares_terminal_states_and_edges(paper_task):
    u = 0 * 100 + 44  # the corner row: neighbours off the grid are skipped
    Q = np.zeros((10_000, 4))
    Q[u, 0] = 50.0
    sp_once(Q, u, 0, 0.2, paper_task)
    assert (Q[paper_task.terminal] == 0).all()  # (0, 47..52) are success bins
    assert Q[1 * 100 + 44, 0] == 40.0


def chain(task, truth):
    """C one forward step from success, B one forward step before C, A before B."""
    C = 10 * 100 + 50
    B = int(np.flatnonzero((task.next[:, 0] == C) & ~task.terminal)[0])
    A = int(np.flatnonzero((task.next[:, 0] == B) & ~task.terminal)[0])
    return A, B, C


@pytest.mark.usefixtures("kernels")
def test_temporal_propagation_chain(paper_task, paper_truth):
    A, B, C = chain(paper_task, paper_truth)
    # one episode A -> B -> C -> success, temporal propagation only
    Q, counters = run_script(paper_task, paper_truth, "pq_tp", {}, [A], [[0, 0, 0]])
    assert Q[C, 0] == 500.0  # 0.5 * 1000
    assert Q[B, 0] == 225.0  # replayed: 0.5 * 0.9 * 500
    assert Q[A, 0] == pytest.approx(101.25, abs=1e-12)  # 0.5 * 0.9 * 225
    # 3 real updates, then one replay each of (B, fwd30) and (A, fwd30)
    assert counters[BACKUPS] == 5
    assert np.count_nonzero(Q) == 3


def overshoot_case(task, truth, beta=0.2):
    """(u, b) one step from success and a neighbour n with Q*(n, b) > 0 that the
    reducing factor over-promotes: rho * 1000 > Q*(n, b)."""
    di, dj, rho = neighbour_offsets(beta, task.grid.n_d, task.grid.n_theta)
    for u in np.flatnonzero(task.reward[:, 0] == 1000.0):
        iu, ju = divmod(int(u), 100)
        for k in np.argsort(-rho):
            i, j = iu + di[k], ju + dj[k]
            if 0 <= i < 100 and 0 <= j < 100:
                n = i * 100 + j
                q = truth["Q"][n, 0]
                if not task.terminal[n] and 0 < q < rho[k] * 900 and task.next[n, 0] >= 0:
                    return int(u), n, rho[k]
    raise AssertionError("no overshoot case")


@pytest.mark.usefixtures("kernels")
def test_spatial_overshoot_comes_down_and_is_counted(paper_task, paper_truth):
    u, n, rho = overshoot_case(paper_task, paper_truth)
    q_star = paper_truth["Q"][n, 0]
    # four successes from u: Q(u, fwd30) = 500, 750, 875, 937.5; then a step at n
    starts, actions = [u] * 4 + [n], [[0]] * 4 + [[0]]
    Q, counters = run_script(paper_task, paper_truth, "pq_sp", {}, starts, actions)
    promoted = rho * 937.5
    assert promoted > q_star
    Q4, c4 = run_script(paper_task, paper_truth, "pq_sp", {}, starts[:4], actions[:4])
    assert c4[DECREASES] == 0  # successes at u only raise values
    assert Q4[n, 0] == pytest.approx(promoted, abs=1e-9)
    # the real step at n pulls its over-promoted value down: exactly one decrease
    n2 = paper_task.next[n, 0]
    assert Q[n2].max() == Q4[n2].max()  # n2 lies out of reach of n's propagation
    assert Q[n, 0] == pytest.approx(promoted + 0.5 * (0.9 * Q4[n2].max() - promoted), abs=1e-9)
    assert Q[n, 0] < q_star < promoted
    assert counters[DECREASES] == 1


@pytest.mark.usefixtures("kernels")
@pytest.mark.parametrize("algo, regime, eps", [("pq", "self", 0.8), ("pq", "directed", 0.4),
                                               ("qlambda", "self", 0.8), ("pq_sp", "directed", 0.4)])
def test_values_stay_in_range_and_negatives_stay_negative(small_task, small_truth, algo, regime, eps):
    out = run(small_task, small_truth, algo, {}, regime, eps, 0, [50, 200])
    Q50, Q = out["Q"]
    assert Q.min() >= -1000 and Q.max() <= 1000
    # a failure once experienced is learned and kept: never promoted again
    failed = (small_task.next == -1) & (Q50 < 0)
    assert failed.sum() > 10 and (Q[failed] < 0).all()
    assert out["backups"][-1] >= out["steps"][-1] > 0


@pytest.mark.usefixtures("kernels")
def test_same_seed_same_bytes(small_task, small_truth):
    a = run(small_task, small_truth, "pq", {}, "self", 0.8, 3, [20, 40])
    b = run(small_task, small_truth, "pq", {}, "self", 0.8, 3, [20, 40])
    c = run(small_task, small_truth, "pq", {}, "self", 0.8, 4, [20, 40])
    for key in ("Q", *RUN_COUNTERS, "episodes"):
        assert a[key].tobytes() == b[key].tobytes()
    assert a["Q"].tobytes() != c["Q"].tobytes()


@pytest.mark.usefixtures("kernels")
def test_chunking_does_not_change_the_run(small_task, small_truth, monkeypatch):
    import pqrep.learners.run as R
    a = run(small_task, small_truth, "qlambda", {}, "directed", 0.4, 1, [300])
    monkeypatch.setattr(R, "PROGRESS_CHUNK", 7)
    seen = []
    b = run(small_task, small_truth, "qlambda", {}, "directed", 0.4, 1, [300],
            progress=lambda done, total, c: seen.append(done))
    for key in ("Q", *RUN_COUNTERS):  # the visited states too, kept from chunk to chunk
        assert a[key].tobytes() == b[key].tobytes()
    assert seen[:3] == [7, 14, 21] and seen[-1] == 300


@pytest.mark.usefixtures("kernels")
def test_a_full_queue_raises_rather_than_loses_work(paper_task, paper_truth):
    learner = make_learner("pq", paper_task, learner_params("pq", {}))
    learner.queue = np.zeros((4, 3), dtype=np.int64)  # room for 4 pairs
    Q = np.zeros((paper_task.grid.n_states, 4))
    with pytest.raises(RuntimeError, match="queue overflowed"):
        learner.episodes(200, Q, referee_of(paper_truth["Q"]), np.zeros(N_COUNTERS, dtype=np.int64),
                         np.zeros(1, dtype=np.uint64), DIRECTED, 0.4, paper_truth["policy"],
                         no_script())


@pytest.mark.usefixtures("kernels")
@pytest.mark.parametrize("beta", [0.2, 0.02])
def test_the_promotable_table_follows_q_through_a_run(paper_task, paper_truth, beta):
    """The table and (at beta 0.02, a radius of 50 bins) its segment and tile
    minima stay exact through every kind of write of a run, decreases included."""
    learner = make_learner("pq", paper_task, learner_params("pq", {"beta": beta}))
    tiled = learner.rho.shape[0] // 2 >= TILED_FROM
    assert tiled == (beta == 0.02)
    Q = np.zeros((paper_task.grid.n_states, 4))
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    learner.episodes(100, Q, referee_of(paper_truth["Q"]), counters, np.zeros(1, dtype=np.uint64),
                     DIRECTED, 0.4, paper_truth["policy"], no_script())
    assert np.count_nonzero(Q) > 1000 and counters[DECREASES] > 0
    # 100 grid rows and columns, a border of 50 each side, padded to 208: 13 x 13 tiles of 16 x 16
    assert learner.promotable[2].size == (13 * 13 * 4 if tiled else 0)
    assert_same_tables(learner.promotable, learner.promotable_table(Q))
