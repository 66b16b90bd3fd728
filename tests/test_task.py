import math

import numpy as np
import pytest

from pqrep.tasks.task import (FAILURE, SUCCESS, bin_of, centre, make_grid, make_task,
                        state_id)


def test_paper_grid_counts(paper_task):
    assert paper_task.next.shape == (10_000, 4)
    assert paper_task.terminal.sum() == 36
    assert (~paper_task.terminal).sum() == 9_964
    assert paper_task.nonterminal.size == 9_964


def sid(i, j, n_theta=100):
    return i * n_theta + j


# (i, j, action) -> (next, reward), worked out by hand from docs/method.md, "The task"
@pytest.mark.parametrize("i, j, a, nxt, reward", [
    # turn left at (102.5 cm, 10.5 deg): theta' = 5.5 -> bin (20, 55)
    (20, 60, 2, sid(20, 55), 0.0),
    # turn right at 45.5 deg: 50.5 >= 50, the goal is out of sight
    (10, 95, 3, FAILURE, -1000.0),
    # forward 30 at (102.5, 0.5): x = 102.5 cos(0.5deg) - 30 = 72.496, y = 0.894,
    # d' = 72.502 -> i = 14, theta' = 0.707 -> j = 50
    (20, 50, 0, sid(14, 50), 0.0),
    # forward 30 at (52.5, 0.5): d' = 22.503 < 30 and theta' = 1.17 < 3: success
    (10, 50, 0, SUCCESS, 1000.0),
    # forward 60 at (32.5, 0.5): overshoots the goal, x < 0, theta' = 179.4: failure
    (6, 50, 1, FAILURE, -1000.0),
    # forward 60 at (497.5, -49.5): theta' = -55.2, the goal slides out of sight
    (99, 0, 1, FAILURE, -1000.0),
    # turn left at (22.5, 10.5): theta' = 5.5, not yet |theta| < 3
    (4, 60, 2, sid(4, 55), 0.0),
])
def test_hand_computed_transitions(paper_task, i, j, a, nxt, reward):
    s = sid(i, j)
    assert paper_task.next[s, a] == nxt
    assert paper_task.reward[s, a] == reward


def test_bin_boundaries():
    g = make_grid(5, 1)
    assert bin_of(g, 5.0, 0.0) == (1, 50)  # lower edges belong to the bin
    assert bin_of(g, 4.999999, -1e-6) == (0, 49)
    assert centre(g, state_id(g, 0, 0)) == (2.5, -49.5)
    # theta_bin = 2: turning left from the centre 1.0 lands on -4.0, the lower
    # edge of bin j = 23 ([-4, -2))
    task = make_task(5, 2)
    s = state_id(task.grid, 20, 25)
    assert centre(task.grid, s) == (102.5, 1.0)
    assert task.next[s, 2] == state_id(task.grid, 20, 23)


def test_forward_move_matches_formula(paper_task):
    d, theta = 102.5, 0.5
    t = math.radians(theta)
    x, y = d * math.cos(t) - 30, d * math.sin(t)
    assert bin_of(paper_task.grid, math.hypot(x, y), math.degrees(math.atan2(y, x))) == (14, 50)


def test_terminal_states_are_the_success_bins(paper_task):
    g = paper_task.grid
    ids = np.flatnonzero(paper_task.terminal)
    for s in ids:
        d, theta = centre(g, s)
        assert d < 30 and abs(theta) < 3
    assert (paper_task.next[ids] == SUCCESS).all() and (paper_task.reward[ids] == 0).all()


@pytest.mark.parametrize("d_bin, theta_bin, n_states", [(10, 2, 2500), (2.5, 0.5, 40_000), (25, 5, 400)])
def test_any_resolution(d_bin, theta_bin, n_states):
    task = make_task(d_bin, theta_bin)
    assert task.next.shape == (n_states, 4)
    assert task.next.max() < n_states and task.next.min() >= SUCCESS


@pytest.mark.parametrize("kw, field", [
    ({"d_bin": 3}, "d_bin"), ({"theta_bin": 0.7}, "theta_bin"), ({"d_bin": 0}, "d_bin"),
    ({"theta_bin": -1}, "theta_bin"), ({"d_bin": "5"}, "d_bin"), ({"max_steps": 0}, "max_steps"),
])
def test_bad_resolution_names_the_field(kw, field):
    with pytest.raises(ValueError, match=field):
        make_task(**kw)


# the continuous dynamics of docs/method.md, "The task", worked out by hand from the
# true situation (102.3 cm, 10.4 deg), off every bin centre, on the 5 cm x 1 deg grid:
# forward L: x = 102.3 cos(10.4 deg) - L, y = 102.3 sin(10.4 deg) = 18.467
CONTINUOUS_STEPS = [
    # (action, next state, d', theta')
    (0, 14 * 100 + 64, 72.994029, 14.654799),  # x = 70.619: d' = hypot(x, y), theta' = atan2(y, x)
    (1, 8 * 100 + 74, 44.620249, 24.448353),  # x = 40.619
    (2, 20 * 100 + 55, 102.3, 5.4),  # turn left: theta - 5
    (3, 20 * 100 + 65, 102.3, 15.4),  # turn right: theta + 5
]


def test_continuous_step_follows_the_dynamics():
    from pqrep.tasks import dynamics
    from pqrep.tasks.dynamics import env_step, start_situation
    task = make_task(5, 1, dynamics="continuous")
    world = dynamics.world(task)
    rng = np.zeros(1, dtype=np.uint64)
    s = state_id(task.grid, 20, 60)
    d, theta = start_situation(s, world, rng)
    assert 100 <= d < 105 and 10 <= theta < 11  # uniform within the bin of s

    def step(s, a, d, theta, task=task):
        return env_step(s, a, d, theta, dynamics.env(task), rng)
    for a, s2, d2, t2 in CONTINUOUS_STEPS:
        got = step(s, a, 102.3, 10.4)
        assert got[:2] == (s2, 0.0) and got[2:] == pytest.approx((d2, t2), abs=1e-6), a
    # fwd60 from (31, 0.2): x = 31 cos(0.2 deg) - 60 < 0, theta' = 179.8: the goal is behind, failure
    assert step(0, 1, 31.0, 0.2)[:2] == (FAILURE, -1000.0)
    # fwd30 from (55, 0.9): d' = 25.008 < 30 and theta' = 1.98 < 3, success (the table, from the
    # centre (57.5, 0.5) of the same bin, says 27.5 cm: also success)
    assert step(0, 0, 55.0, 0.9)[:2] == (SUCCESS, 1000.0)
    # right from 45.5 deg: 50.5 >= 50, out of sight; left from -45.5 likewise
    assert step(0, 3, 200.0, 45.5)[:2] == (FAILURE, -1000.0)
    assert step(0, 2, 200.0, -45.5)[:2] == (FAILURE, -1000.0)
    # left from -44.9 lands on -49.9, still in sight: bin j = 0
    assert step(0, 2, 200.0, -44.9)[:2] == (40 * 100 + 0, 0.0)
    # discrete dynamics read the table and draw nothing
    discrete = make_task(5, 1)
    before = rng.copy()
    assert step(s, 2, 0.0, 0.0, discrete)[:2] == (discrete.next[s, 2], 0.0) == (20 * 100 + 55, 0.0)
    assert rng[0] == before[0]


def test_a_failing_action_under_stay_leaves_the_robot_where_it_was(small_task):
    """failure: stay (docs/method.md, "The task"): the table of `end` with
    each FAILURE replaced by the state itself, its reward still -1000."""
    stay = make_task(25, 5, failure="stay")
    failing = small_task.next == FAILURE
    rows = np.nonzero(failing)[0]
    assert failing.sum() == 260 and np.array_equal(stay.next[failing], rows)
    assert (stay.reward[failing] == -1000.0).all() and np.array_equal(stay.reward, small_task.reward)
    assert np.array_equal(stay.next[~failing], small_task.next[~failing]) and (stay.next != FAILURE).all()
    # state 0, (12.5 cm, -47.5 deg): both forward moves and `left` lose sight of the goal
    assert stay.next[0].tolist() == [0, 0, 0, 1] and small_task.next[0].tolist() == [FAILURE] * 3 + [1]


@pytest.mark.parametrize("kw, message", [
    ({"failure": "wait"}, "failure must be one of end, stay, got 'wait'"),
    ({"failure": "stay", "dynamics": "continuous"},
     "failure: stay applies to the discrete dynamics only, not to dynamics: continuous"),
])
def test_stay_is_the_discrete_table_s_alone(kw, message):
    with pytest.raises(ValueError) as e:
        make_task(25, 5, **kw)
    assert str(e.value) == message
