"""PQ-learning as the paper's figures 1 to 3 (section 2.2), in plain Python:
the version to read beside the paper (docs/method.md, "PQ-learning").

It computes what the numba kernel (pqrep.learners.pq and pq_spatial)
computes, bit for bit, Q and every counter, on the same experience
(tests/test_learners_vs_twins.py runs the two side by side), but plainly:
lists, a queue, no numba, none of the kernel's tables.  A comment names the
figure and its line, counted from the figure's first line:

    Figure 1, spatial propagation of Q(s, a):
      1  for each neighbouring state s_i:
      2    the Euclidean distance d_i to s
      3    the reducing factor alpha_i = 1 - MIN(1, beta d_i)
      4    Q(s_i, a) <- MAX[Q(s_i, a), alpha_i Q(s, a)] if Q(s_i, a) >= 0 or s_i = s
    Figure 2, temporal propagation for state s:
      1  if Delta V(s) > threshold:
      2    for each predecessor triplet (s', a', r'):
      3      Q(s', a') <- Q(s', a') + alpha [r' + gamma V(s) - Q(s', a')]
      4      where V(s) = MAX_a Q(s, a)
    Figure 3, PQ-learning:
      1  Q = 0; for each learning episode:
      2    an initial state s
      3    repeat, for each step of the episode:
      4      choose a for s (e.g. epsilon-greedy)
      5      take a, observe r and s'
      6      a queue holding s
      7      repeat:
      8        take the head s of the queue
      9        spatial propagation, s itself included
     10        temporal propagation of every state whose V was updated in it
     11        queue every state whose Q was updated in the temporal propagation
     12      until the queue is empty
     13      s <- s'
     14    until s is terminal

A line marked `ours:` is this replication's choice, where the figures say
nothing or leave it open.
"""
import math
from collections import deque
from collections.abc import Sequence
from typing import Protocol

from pqrep.tasks.interface import Task


class World(Protocol):
    """The task's steps: where an episode starts and what a step gives."""

    def start(self, s: int) -> int: ...

    def step(self, s: int, a: int) -> tuple[int, float]: ...  # (s', r); s' < 0: an outcome code


class Counts(Protocol):
    """The run's counters (docs/method.md, "Learners"); `write` sets Q[s][a] = new and counts it."""

    def step(self, s: int) -> None: ...

    def write(self, Q: list[list[float]], s: int, a: int, new: float) -> None: ...

    def end(self, s2: int) -> None: ...


def reducing_factor(beta: float, distance: float) -> float:
    """Figure 1, line 3."""
    return 1.0 - min(1.0, beta * distance)


def pq_learning(task: Task, p: dict, starts: Sequence[int], actions: Sequence[Sequence[int]], world: World,
                counts: Counts) -> list[list[float]]:
    """Figure 3 over scripted episodes: episode e starts at starts[e] and takes
    the actions actions[e]; `p` the learner's parameters (alpha, gamma, beta,
    threshold, spatial, temporal).  Returns Q, a list of S lists of A values."""
    S, A = task.next.shape
    alpha, gamma, beta, threshold = p["alpha"], p["gamma"], p["beta"], p["threshold"]
    layer, row, col = (task.coords[:, k].tolist() for k in range(3))
    # ours: the neighbours in the grid's row-major order (layer, row, column)
    in_grid_order = sorted(range(S), key=lambda n: (layer[n], row[n], col[n]))
    Q = [[0.0] * A for _ in range(S)]  # fig. 3, line 1
    # ours: the predecessor triplets of s', every distinct (s, a, r) seen before s', in order of first sight
    predecessors = [[] for _ in range(S)]

    def V(s):  # fig. 2, line 4; ours: an outcome code (s < 0) is worth 0
        return 0.0 if s < 0 else max(Q[s])

    def write(s, a, new):  # ours: every write of Q is counted
        counts.write(Q, s, a, new)

    def spatial_propagation(u, b):
        """Figure 1 for Q(u, b); returns the states whose V rose by more than threshold."""
        rose = []
        if Q[u][b] <= 0:  # ours: a shortcut, rho Q(u, b) <= 0 <= every Q(n, b) it may raise
            return rose
        for n in in_grid_order:  # fig. 1, line 1
            # ours: a neighbour lies in u's layer and is not terminal; s_i = u changes nothing
            # (rho = 1): u's own rise comes with its pair from the queue (fig. 3, line 9)
            if n == u or task.terminal[n] or layer[n] != layer[u]:
                continue
            # fig. 1, line 2; ours: in bins
            distance = math.sqrt((row[n] - row[u]) ** 2 + (col[n] - col[u]) ** 2)
            rho = reducing_factor(beta, distance)  # fig. 1, line 3: alpha_i
            if rho <= 0 or Q[n][b] < 0:  # fig. 1, line 4: a negative Q(n, b) is never promoted
                continue
            if rho * Q[u][b] > Q[n][b]:  # fig. 1, line 4: the MAX; ours: a MAX that keeps Q(n, b) is no write
                v_before = V(n)
                write(n, b, rho * Q[u][b])
                if V(n) - v_before > threshold:  # fig. 2, line 1, tested here
                    rose.append(n)
        return rose

    def temporal_propagation(m):
        """Figure 2 for state m (its line 1 tested by the caller); returns the
        entries to queue."""
        queued = []
        for s, a, r in predecessors[m]:  # fig. 2, line 2
            q_before, v_before = Q[s][a], V(s)
            write(s, a, q_before + alpha * (r + gamma * V(m) - q_before))  # fig. 2, line 3
            # ours: "updated" (fig. 3, line 11) is a change of more than threshold
            if abs(Q[s][a] - q_before) > threshold:
                queued.append((s, a, V(s) - v_before > threshold))  # ours: the pair, and whether V(s) rose
        return queued

    for s, episode in zip(starts, actions):  # fig. 3, line 1
        s = world.start(s)  # fig. 3, line 2; ours: the script's start
        # fig. 3, lines 3 and 4; ours: the script's actions, cut at max_steps
        for a in episode[:task.max_steps]:
            s2, r = world.step(s, a)  # fig. 3, line 5
            counts.step(s)  # ours: the counters
            # ours: one step of Q-learning (eq. 1) before the queue, and the experience remembered
            v_before = V(s)
            write(s, a, Q[s][a] + alpha * (r + gamma * V(s2) - Q[s][a]))
            if s2 >= 0 and (s, a, r) not in predecessors[s2]:
                predecessors[s2].append((s, a, r))
            # fig. 3, line 6; ours: of (state, action, whether its write raised V(state) by more than threshold)
            queue = deque([(s, a, V(s) - v_before > threshold)])
            while queue:  # fig. 3, lines 7 and 12
                u, b, raised = queue.popleft()  # fig. 3, line 8
                rose = [u] if raised else []  # fig. 3, line 9: u itself
                if p["spatial"]:  # ours: off for pq_tp
                    rose += spatial_propagation(u, b)  # fig. 3, line 9
                if p["temporal"]:  # ours: off for pq_sp
                    for m in rose:  # fig. 3, line 10; ours: in the order they rose (u first)
                        queue.extend(temporal_propagation(m))  # fig. 3, line 11
            if s2 < 0 or task.terminal[s2]:  # fig. 3, line 14
                break
            s = s2  # fig. 3, line 13
        counts.end(s2)  # ours: the counters
    return Q
