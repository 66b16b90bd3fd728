"""SARSA(0) in plain Python: the toy learner's twin (tests/learners/sarsa.py),
driven by the same scripted experience.  It counts what its kernel counts:
steps and the writes (backups, decreases, overshoots); the other counts stay 0."""
from twins.counts import Counts
from twins.rng import SplitMix64
from twins.world import World


def sarsa_twin(task, p, starts, actions, Q_true, seed=0):
    S, A = task.next.shape
    Q = [[0.0] * A for _ in range(S)]
    world = World(task, SplitMix64(seed))
    counts = Counts(task, Q_true)
    for s, acts in zip(starts, actions):
        s = world.start(s)
        length = min(len(acts), task.max_steps)
        for t, a in enumerate(acts[:length]):
            s2, r = world.step(s, a)
            counts.count["steps"] += 1
            end = s2 < 0 or task.terminal[s2]
            if end:
                v2 = 0.0
            elif t + 1 == length:  # the script ends or max_steps: the episode is cut here
                v2 = max(Q[s2])
            else:
                v2 = Q[s2][acts[t + 1]]
            counts.write(Q, s, a, Q[s][a] + p["alpha"] * (r + p["gamma"] * v2 - Q[s][a]))
            if end:
                break
            s = s2
    return Q, counts.count
