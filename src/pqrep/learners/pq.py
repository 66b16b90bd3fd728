"""PQ-learning, section 2.2 of the paper (figures 1-3; docs/method.md, "PQ-learning").

At every real step: the one-step Q-learning update (eq. 1), the experience is
remembered as a predecessor of the next state, then a FIFO queue of
(state, action) pairs is worked off, each pop doing spatial propagation (fig. 1)
and temporal propagation (fig. 2) and queueing what temporal propagation changed.
"""
import math

import numpy as np
from numba import njit

from pqrep.learners.common import (BACKUPS, STEPS, env_step, episode_start, kernel, next_action,
                                   value, write)


# --- the experience model: every distinct (s, a, r) -> s' ever seen ----------
# One linked list of predecessors per state, in order of first sight.

def new_model(n_states, capacity):
    return {
        "pred_head": np.full(n_states, -1, dtype=np.int64),
        "pred_tail": np.full(n_states, -1, dtype=np.int64),
        "pred_link": np.full(capacity, -1, dtype=np.int64),
        "pred_s": np.zeros(capacity, dtype=np.int64),
        "pred_a": np.zeros(capacity, dtype=np.int64),
        "pred_r": np.zeros(capacity, dtype=np.float64),
        "n_experiences": np.zeros(1, dtype=np.int64),
    }


def model_bytes(model):
    """The model's memory in use: its per-state heads and the experiences stored."""
    per_experience = sum(model[k].itemsize for k in ("pred_link", "pred_s", "pred_a", "pred_r"))
    return (model["pred_head"].nbytes + model["pred_tail"].nbytes
            + per_experience * int(model["n_experiences"][0]))


@njit(cache=True, inline="always")
def remember(s2, s, a, r, head, tail, link, ps, pa, pr, n_exp):
    """Add (s, a, r) to the predecessors of s2 once."""
    k = head[s2]
    while k >= 0:
        if ps[k] == s and pa[k] == a and pr[k] == r:
            return
        k = link[k]
    k = n_exp[0]
    if k >= ps.shape[0]:
        raise RuntimeError("PQ experience model is full")
    ps[k], pa[k], pr[k] = s, a, r
    if head[s2] < 0:
        head[s2] = k
    else:
        link[tail[s2]] = k
    tail[s2] = k
    n_exp[0] = k + 1


# --- figure 1: spatial propagation ------------------------------------------

def reach(beta, n_d, n_theta):
    """Reducing factors of the neighbourhood, as a table rho[R + di, R + dj]
    over offsets in bins: 1 - min(1, beta * dist) where that is > 0, 0 at the
    centre and out of reach (fig. 1)."""
    R = min(int(math.ceil(1.0 / beta)), max(n_d, n_theta))
    rho = np.zeros((2 * R + 1, 2 * R + 1))
    for di in range(-R, R + 1):
        for dj in range(-R, R + 1):
            if di or dj:
                rho[R + di, R + dj] = max(0.0, reducing_factor(beta, math.sqrt(di * di + dj * dj)))
    while R > 0 and not rho[0].any():  # a border out of reach: fewer rows to scan
        rho, R = rho[1:-1, 1:-1], R - 1
    return np.ascontiguousarray(rho)


def reducing_factor(beta, dist):
    return 1.0 - min(1.0, beta * dist)


# The values spatial propagation may raise, kept beside Q for its scan: an
# action-major copy of Q(n, b) where Q(n, b) >= 0 and n is a non-terminal
# state, +inf elsewhere and on a border at least R bins wide around each layer
# of the task's grid (so a neighbourhood never reaches into another layer).
# "rho * Q(u, b) > it" is then the whole test of fig. 1.  Its rows are cut into segments of
# SEGMENT cells and its segment columns into tiles of SEGMENT rows, and the
# minimum of each segment and each tile is kept current on every write: a
# segment (a tile) where even its largest reducing factor times Q(u, b) cannot
# beat its minimum promotes nothing and is skipped whole.  The scan
# still goes row by row, left to right, so it promotes what fig. 1 promotes in
# fig. 1's order.  Every write of Q in PQ goes through `set_promotable`.
SEGMENT = 16  # cells; a power of two, so a cell's segment is cell >> SHIFT
SHIFT = 4
TILED_FROM = 20  # bins of radius (beta <= 0.05); below, every row is scanned


def padded(n):
    return -(-n // SEGMENT) * SEGMENT


def promotable_width(n_theta, R):
    """Cells per row of one action's table: the grid's columns and a border of
    R on each side, padded to whole segments when minima are kept."""
    return padded(n_theta + 2 * R) if R >= TILED_FROM else n_theta + 2 * R


def promotable_layout(task, R):
    """(cell, state, height, width): cell[s], where state s sits in one
    action's flattened table; state[c], the state at cell c (-1 on borders);
    the table's rows and columns.  Layer L of the task's grid takes rows
    R + L (n_d + R) on, columns R on."""
    g = task.grid
    W = promotable_width(g.n_theta, R)
    H = task.layers * (g.n_d + R) + R
    if R >= TILED_FROM:
        H = padded(H)
    layer, i, j = task.coords.T
    cell = ((R + layer * (g.n_d + R) + i) * W + j + R).astype(np.int64)
    state = np.full(H * W, -1, dtype=np.int64)
    state[cell] = np.arange(task.n_states)
    return cell, state, H, W


def promotable_table(Q, terminal, cell, height, width, R):
    """(table, segment minima, tile minima) of Q, each flattened per action;
    the minima are empty below a radius of TILED_FROM bins."""
    A = Q.shape[1]
    H, W = height, width
    table = np.full((A, H * W), np.inf)
    table[:, cell] = np.where((Q.T >= 0) & ~terminal, Q.T, np.inf)
    table = table.reshape(A, H, W)
    if R < TILED_FROM:
        return table.reshape(A, -1), np.zeros((A, 0)), np.zeros((A, 0))
    segments = table.reshape(A, H, W // SEGMENT, SEGMENT).min(axis=3)
    tiles = segments.reshape(A, H // SEGMENT, SEGMENT, W // SEGMENT).min(axis=2)
    return table.reshape(A, -1), segments.reshape(A, -1), tiles.reshape(A, -1)


@njit(cache=True, inline="always")
def segment_min(table, a, first):
    m = table[a, first]
    for k in range(1, SEGMENT):
        m = min(m, table[a, first + k])
    return m


@njit(cache=True, inline="always")
def tile_min(seg_min, a, segment, n_segments):
    """The minimum over the SEGMENT segments of the tile that holds `segment`."""
    top = (segment // n_segments) >> SHIFT << SHIFT  # the tile's first row
    first = top * n_segments + segment % n_segments
    m = seg_min[a, first]
    for r in range(1, SEGMENT):
        m = min(m, seg_min[a, first + r * n_segments])
    return m


@njit(cache=True, inline="always")
def tile_of(segment, n_segments):
    return ((segment // n_segments) >> SHIFT) * n_segments + segment % n_segments


@njit(cache=True, inline="always")
def set_promotable(promotable, a, c, v, n_segments):
    """table[a, c] = v with its segment's and tile's minima kept exact."""
    table, seg_min, tiles = promotable
    old = table[a, c]
    table[a, c] = v
    if tiles.shape[1] == 0:  # no minima kept: a small neighbourhood
        return
    g = c >> SHIFT
    t = tile_of(g, n_segments)
    if v <= seg_min[a, g]:
        seg_min[a, g] = v
        tiles[a, t] = min(tiles[a, t], v)
    elif old == seg_min[a, g]:  # the minimum may have risen
        seg_min[a, g] = segment_min(table, a, g << SHIFT)
        tiles[a, t] = tile_min(seg_min, a, g, n_segments)


@njit(cache=True, inline="always")
def pq_write(Q, promotable, cell, width, s, a, new, positive, counters):
    """A counted write of Q(s, a) (s is never terminal here), mirrored in the
    promotable table."""
    write(Q, s, a, new, positive, counters)
    set_promotable(promotable, a, cell[s], new if new >= 0.0 else np.inf, width >> SHIFT)


@njit(cache=True, inline="always")
def largest_factor(rho, R, dy, dx):
    """An upper bound of the reducing factors at offsets of at least (dy, dx)
    bins: the factor at (dy, dx) itself, 1 at the centre (whose own is 0)."""
    if dy == 0 and dx == 0:
        return 1.0
    return rho[R + dy, R + dx]


@njit(cache=True, inline="always")
def gap(lo, hi, x):
    """Distance in bins from x to the range [lo, hi]."""
    return max(0, lo - x, x - hi)


@njit(cache=True, inline="always")
def spatial_propagation(Q, promotable, cell, state, width, u, b, rho, threshold, counters,
                        rose, n_rose, open_segments):
    """Promote Q(n, b) to rho * Q(u, b) where that is higher and Q(n, b) >= 0,
    neighbours taken row by row.  States whose V rose by more than threshold
    are appended to `rose`."""
    if Q[u, b] <= 0.0:  # rho * q <= 0 <= Q(n, b): nothing can be promoted
        return n_rose
    if promotable[2].shape[1] == 0:
        return scan_every_row(Q, promotable[0], cell, state, width, u, b, rho, threshold,
                              counters, rose, n_rose)
    return scan_by_tiles(Q, promotable, cell, state, width, u, b, rho, threshold, counters,
                         rose, n_rose, open_segments)


@njit(cache=True, inline="always")
def scan_every_row(Q, table, cell, state, width, u, b, rho, threshold, counters, rose, n_rose):
    """Every cell of the neighbourhood, a row at a time (small neighbourhoods)."""
    q = Q[u, b]
    w = rho.shape[0]
    R = w // 2
    n_promoted = 0
    for di in range(w):
        # the row's (di, -R) neighbour; unsigned indices, free of numba's
        # negative-index wraparound, let the scan below run in vector registers
        first = np.uint64(cell[u] + (di - R) * width - R)
        # most rows promote nothing: count first
        n_higher = 0
        for k in range(w):
            n_higher += rho[di, k] * q > table[b, first + np.uint64(k)]
        if n_higher == 0:
            continue
        for k in range(w):
            fq = rho[di, k] * q
            if fq > table[b, first + np.uint64(k)]:
                n = state[first + np.uint64(k)]
                v_before = value(Q, n)
                # a promotion raises Q(n, b): never a decrease, and V(n) rose
                # by fq - v_before when that is positive
                Q[n, b] = fq
                table[b, first + np.uint64(k)] = fq
                n_promoted += 1
                if fq - v_before > threshold:
                    rose[n_rose] = n
                    n_rose += 1
    counters[BACKUPS] += n_promoted
    return n_rose


@njit(cache=True, inline="always")
def scan_by_tiles(Q, promotable, cell, state, width, u, b, rho, threshold, counters,
                  rose, n_rose, open_segments):
    """The neighbourhood's rows in the same order, but only the segments of
    the tiles whose minima some factor times Q(u, b) beats (large neighbourhoods)."""
    table, seg_min, tiles = promotable
    q = Q[u, b]
    R = rho.shape[0] // 2
    n_segments = width >> SHIFT
    ur, uc = cell[u] // width, cell[u] % width
    g_lo, g_hi = (uc - R) >> SHIFT, (uc + R) >> SHIFT
    n_promoted = 0
    for band in range((ur - R) >> SHIFT, ((ur + R) >> SHIFT) + 1):
        r_lo, r_hi = max(band << SHIFT, ur - R), min((band << SHIFT) + SEGMENT - 1, ur + R)
        dy = gap(r_lo, r_hi, ur)
        n_open = 0
        for g in range(g_lo, g_hi + 1):
            dx = gap(g << SHIFT, (g << SHIFT) + SEGMENT - 1, uc)
            if largest_factor(rho, R, dy, min(dx, R)) * q > tiles[b, band * n_segments + g]:
                open_segments[n_open] = g
                n_open += 1
        if n_open == 0:
            continue
        promoted_before = n_promoted
        for r in range(r_lo, r_hi + 1):
            di = r - ur + R
            for o in range(n_open):
                g = open_segments[o]
                c_lo, c_hi = max(g << SHIFT, uc - R), min((g << SHIFT) + SEGMENT - 1, uc + R)
                segment = r * n_segments + g
                bound = largest_factor(rho, R, abs(r - ur), gap(c_lo, c_hi, uc))
                if not bound * q > seg_min[b, segment]:
                    continue
                promoted = False
                base = r * width
                k0 = R - uc
                n_higher = 0
                for c in range(c_lo, c_hi + 1):
                    n_higher += rho[di, np.uint64(k0 + c)] * q > table[b, np.uint64(base + c)]
                if n_higher == 0:
                    continue
                for c in range(c_lo, c_hi + 1):
                    fq = rho[di, c - uc + R] * q
                    if fq > table[b, r * width + c]:
                        n = state[r * width + c]
                        v_before = value(Q, n)
                        Q[n, b] = fq  # as in scan_every_row
                        table[b, r * width + c] = fq
                        promoted = True
                        n_promoted += 1
                        if fq - v_before > threshold:
                            rose[n_rose] = n
                            n_rose += 1
                if promoted:  # minima only rise here: exact again below
                    seg_min[b, segment] = segment_min(table, b, segment << SHIFT)
        for o in range(n_open if n_promoted > promoted_before else 0):
            g = open_segments[o]
            tiles[b, band * n_segments + g] = tile_min(seg_min, b, (band << SHIFT) * n_segments + g,
                                                       n_segments)
    counters[BACKUPS] += n_promoted
    return n_rose


# --- figure 2: temporal propagation -----------------------------------------

@njit(cache=True, inline="always")
def temporal_propagation(Q, promotable, cell, width, m, alpha, gamma, threshold, head, link,
                         ps, pa, pr, positive, counters, queue, q_head, q_tail):
    """Replay every remembered predecessor (p, c, r) of m against the new V(m);
    queue (p, c) when its value moved by more than threshold."""
    k = head[m]
    while k >= 0:
        p, c = ps[k], pa[k]
        old, v_before = Q[p, c], value(Q, p)
        pq_write(Q, promotable, cell, width, p, c,
                 old + alpha * (pr[k] + gamma * value(Q, m) - old), positive, counters)
        if abs(Q[p, c] - old) > threshold:
            # V(p) rose by Q(p, c) - v_before when that is positive (a lower
            # Q(p, c) cannot raise it)
            q_tail = push(queue, q_head, q_tail, p, c, Q[p, c] - v_before > threshold)
        k = link[k]
    return q_tail


@njit(cache=True, inline="always")
def push(queue, q_head, q_tail, s, a, v_rose):
    """Append to the FIFO queue, a ring buffer of 2**k slots indexed by
    ever-growing head and tail counters."""
    mask = queue.shape[0] - 1
    if q_tail - q_head > mask:
        raise RuntimeError("PQ propagation queue overflowed")
    slot = q_tail & mask
    queue[slot, 0], queue[slot, 1], queue[slot, 2] = s, a, v_rose
    return q_tail + 1


# --- figure 3: one real step ------------------------------------------------

@njit(cache=True, inline="always")
def pq_update(Q, s, a, r, s2, alpha, gamma, threshold, spatial, temporal,
              promotable, cell, state, width, rho, head, tail, link, ps, pa, pr, n_exp,
              positive, counters, queue, rose, open_segments, peak_queue):
    # 1. one-step Q-learning, eq. 1
    v_before = value(Q, s)
    pq_write(Q, promotable, cell, width, s, a,
             Q[s, a] + alpha * (r + gamma * value(Q, s2) - Q[s, a]), positive, counters)
    # 2. remember the experience
    if s2 >= 0:
        remember(s2, s, a, r, head, tail, link, ps, pa, pr, n_exp)
    # 3. the propagation queue
    q_head, q_tail = 0, push(queue, 0, 0, s, a, value(Q, s) - v_before > threshold)
    while q_head < q_tail:
        slot = q_head & (queue.shape[0] - 1)
        u, b, u_rose = queue[slot, 0], queue[slot, 1], queue[slot, 2]
        q_head += 1
        n_rose = 0
        if u_rose:
            rose[0] = u
            n_rose = 1
        if spatial:
            n_rose = spatial_propagation(Q, promotable, cell, state, width, u, b, rho,
                                         threshold, counters, rose, n_rose, open_segments)
        if temporal:
            for k in range(n_rose):
                q_tail = temporal_propagation(Q, promotable, cell, width, rose[k], alpha, gamma,
                                             threshold, head, link, ps, pa, pr, positive,
                                             counters, queue, q_head, q_tail)
    # the queue's slots ever used: its memory in use (each step starts at slot 0)
    peak_queue[0] = max(peak_queue[0], min(q_tail, queue.shape[0]))


@kernel
def run_episodes(n_episodes, nxt, reward, outcomes, terminal, starts, max_steps, world,
                 regime, epsilon, teacher, alpha, gamma, threshold, spatial, temporal,
                 rho, promotable, cell, state, width, head, tail, link, ps, pa, pr, n_exp, Q, positive,
                 counters, rng, queue, rose, open_segments, peak_queue, script_starts, script_actions,
                 script_offsets):
    for ep in range(n_episodes):
        s, length, d, theta = episode_start(ep, starts, terminal, world, rng, script_starts,
                                            script_offsets, max_steps)
        for t in range(length):
            a = next_action(Q, s, ep, t, regime, epsilon, teacher, rng,
                            script_actions, script_offsets)
            s2, r, d, theta = env_step(s, a, d, theta, nxt, reward, outcomes, world, rng)
            counters[STEPS] += 1
            pq_update(Q, s, a, r, s2, alpha, gamma, threshold, spatial, temporal,
                      promotable, cell, state, width, rho, head, tail, link, ps, pa, pr,
                      n_exp, positive, counters, queue, rose, open_segments, peak_queue)
            if s2 < 0 or terminal[s2]:
                break
            s = s2


class Learner:
    """The arrays of one PQ learner; `episodes` advances it."""

    def __init__(self, task, params):
        S, A = task.next.shape
        grid = task.grid
        self.task, self.p = task, params
        self.rho = reach(params["beta"], grid.n_d, grid.n_theta)
        R = self.rho.shape[0] // 2
        self.cell, self.state, self.height, self.width = promotable_layout(task, R)
        # the open segments of one band of tiles (none kept below TILED_FROM)
        self.open_segments = np.zeros(self.width // SEGMENT if R >= TILED_FROM else 0,
                                      dtype=np.int64)
        # every distinct (s, a, r, s'): one per (s, a), or one per performed action with slip
        self.model = new_model(S, S * A * task.outcomes_per_pair)
        # 2**k >= 8 S A slots, and at least 2**18: far more than a step has ever
        # queued at once (a small stochastic task's cycles queue 20,000 pairs
        # of its 256: FrozenLake slippery); an overflow raises rather than loses work
        self.queue = np.zeros((1 << max(int(8 * S * A + 1024).bit_length(), 18), 3), dtype=np.int64)
        self.rose = np.zeros(self.rho.size + 1, dtype=np.int64)
        self.peak_queue = np.zeros(1, dtype=np.int64)
        self.promotable = self.promotable_table(np.zeros((S, A)))

    def promotable_table(self, Q):
        return promotable_table(Q, self.task.terminal, self.cell, self.height, self.width,
                                self.rho.shape[0] // 2)

    def episodes(self, n, Q, positive, counters, rng, regime, epsilon, teacher, script):
        t, p, m = self.task, self.p, self.model
        self.promotable = self.promotable_table(Q)  # Q is the caller's: it may have been set
        run_episodes(n, t.next, t.reward, t.kernel_outcomes(), t.terminal, t.starts, t.max_steps,
                     t.world(), regime, epsilon, teacher, p["alpha"], p["gamma"],
                     p["threshold"], p["spatial"], p["temporal"], self.rho,
                     self.promotable, self.cell, self.state, self.width,
                     m["pred_head"], m["pred_tail"], m["pred_link"], m["pred_s"], m["pred_a"],
                     m["pred_r"], m["n_experiences"], Q, positive, counters, rng,
                     self.queue, self.rose, self.open_segments, self.peak_queue, *script)

    def memory_bytes(self):
        """Bytes in use besides Q: the model's per-state heads and the
        experiences stored, the queue's slots ever used, the neighbourhood and
        the promotable table beside Q with its minima."""
        return (model_bytes(self.model) + self.queue[0].nbytes * int(self.peak_queue[0])
                + self.rho.nbytes + self.rose.nbytes + self.cell.nbytes + self.state.nbytes
                + self.open_segments.nbytes + sum(a.nbytes for a in self.promotable))
