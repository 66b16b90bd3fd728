"""A toy learner that lives outside pqrep: SARSA(0), Sutton & Barto (2018)
section 6.4.  It shows what adding a learner takes: this file (its LEARNER
declaration and its kernel), its twin (sarsa_twin.py), and a config that
names the file in `learner_files` and the algo in a family's `algos`
(tests/test_toy_learner.py runs it through the workflow)."""
from pqrep.jit import kernel
from pqrep.learners.common import STEPS, Script, episode_start, next_action, task_inputs, value
from pqrep.learners.model import write
from pqrep.tasks.dynamics import env_step

LEARNER = {
    "family": "sarsa",
    "description": "SARSA(0), Sutton & Barto (2018) 6.4: the toy learner of the tests",
    "params": {
        "alpha": {"type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.5},
    },
    "algos": {"sarsa": {"label": "SARSA", "colour": "tab:olive"}},
}


@kernel
def run_episodes(n_episodes, env, policy, script, Q, referee, counters, rng, alpha, gamma):
    """Q(s, a) <- Q(s, a) + alpha (r + gamma Q(s', a') - Q(s, a)), a' the
    action then taken in s'; 0 after a terminal state, V(s') where the
    episode is cut."""
    for ep in range(n_episodes):
        s, length, d, theta = episode_start(ep, env, rng, script)
        a = next_action(Q, s, ep, 0, policy, rng, script)
        for t in range(length):
            s2, r, d, theta = env_step(s, a, d, theta, env, rng)
            counters[STEPS] += 1
            end = s2 < 0 or env.terminal[s2]
            cut = not end and t + 1 == length
            a2 = 0
            if end:
                v2 = 0.0
            elif cut:
                v2 = value(Q, s2)
            else:
                a2 = next_action(Q, s2, ep, t + 1, policy, rng, script)
                v2 = Q[s2, a2]
            write(Q, s, a, Q[s, a] + alpha * (r + gamma * v2 - Q[s, a]), referee, counters)
            if end or cut:
                break
            s, a = s2, a2


class Learner:
    """SARSA keeps nothing beside Q."""

    def __init__(self, task, params):
        self.task, self.p = task, params

    def episodes(self, n, Q, referee, counters, rng, regime, epsilon, teacher, script):
        p = self.p
        run_episodes(n, *task_inputs(self.task, regime, epsilon, teacher), Script(*script), Q, referee,
                     counters, rng, float(p["alpha"]), float(p["gamma"]))

    def memory_bytes(self):
        return 0
