"""PQ-learning's spatial propagation, figure 1 of the paper (section 2.2;
docs/method.md, "PQ-learning"): a popped (u, b) promotes Q(n, b) to
rho * Q(u, b) in the neighbourhood of u where that is higher, rho the
reducing factor 1 - min(1, beta * distance).  pqrep.learners.pq runs it;
pqrep.learners.pq_figures is the same figure in plain Python, to read beside
the paper.  Its steps are labelled with the figure's lines as there, or `ours:`.
"""
import math
from typing import NamedTuple

import numpy as np
from numba import njit

from pqrep.learners.common import BACKUPS, OVERSHOOTS, STRAYED_STATES, value
from pqrep.tasks.interface import Task


def reducing_factors(beta: float, n_d: int, n_theta: int) -> np.ndarray:
    """Figure 1, lines 2 and 3, at every offset of the neighbourhood: the
    table rho[R + di, R + dj] of the reducing factors 1 - min(1, beta * dist)
    where that is > 0, 0 at the centre and out of reach (ours: the offsets
    and the distance in bins, tabulated once)."""
    R = min(int(math.ceil(1.0 / beta)), max(n_d, n_theta))
    rho = np.zeros((2 * R + 1, 2 * R + 1))
    for di in range(-R, R + 1):
        for dj in range(-R, R + 1):
            if di or dj:
                rho[R + di, R + dj] = max(0.0, reducing_factor(beta, math.sqrt(di * di + dj * dj)))
    while R > 0 and not rho[0].any():  # a border out of reach: fewer rows to scan
        rho, R = rho[1:-1, 1:-1], R - 1
    return np.ascontiguousarray(rho)


def reducing_factor(beta: float, dist: float) -> float:
    """Figure 1, line 3."""
    return 1.0 - min(1.0, beta * dist)


# ours: the values spatial propagation may raise, kept beside Q for its scan: an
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


class Promotable(NamedTuple):
    """The table beside Q and its minima, each flattened per action; the
    minima are empty below a radius of TILED_FROM bins."""
    table: np.ndarray  # float64 [A, height * width]
    segments: np.ndarray  # float64 [A, height * width / SEGMENT]
    tiles: np.ndarray  # float64 [A, height / SEGMENT * width / SEGMENT]


class Spatial(NamedTuple):
    """What spatial propagation reads and keeps."""
    rho: np.ndarray  # float64 [2R + 1, 2R + 1]: the reducing factors by offset (`reducing_factors`)
    cell: np.ndarray  # int64 [S]: where state s sits in one action's table
    state: np.ndarray  # int64 [height * width]: the state at a cell, -1 on borders
    width: int  # cells per row of the table
    open_segments: np.ndarray  # int64: the open segments of one band of tiles
    promotable: Promotable


def padded(n: int) -> int:
    return -(-n // SEGMENT) * SEGMENT


def promotable_width(n_theta: int, R: int) -> int:
    """Cells per row of one action's table: the grid's columns and a border of
    R on each side, padded to whole segments when minima are kept."""
    return padded(n_theta + 2 * R) if R >= TILED_FROM else n_theta + 2 * R


def promotable_layout(task: Task, R: int) -> tuple[np.ndarray, np.ndarray, int, int]:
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


def promotable_table(Q: np.ndarray, terminal: np.ndarray, cell: np.ndarray, height: int, width: int,
                     R: int) -> Promotable:
    """The promotable table of Q with its minima."""
    A = Q.shape[1]
    H, W = height, width
    table = np.full((A, H * W), np.inf)
    table[:, cell] = np.where((Q.T >= 0) & ~terminal, Q.T, np.inf)
    table = table.reshape(A, H, W)
    if R < TILED_FROM:
        return Promotable(table.reshape(A, -1), np.zeros((A, 0)), np.zeros((A, 0)))
    segments = table.reshape(A, H, W // SEGMENT, SEGMENT).min(axis=3)
    tiles = segments.reshape(A, H // SEGMENT, SEGMENT, W // SEGMENT).min(axis=2)
    return Promotable(table.reshape(A, -1), segments.reshape(A, -1), tiles.reshape(A, -1))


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
def spatial_propagation(Q, sp, u, b, threshold, referee, counters, rose, n_rose):
    """Figure 1 for Q(u, b): promote Q(n, b) to rho * Q(u, b) where that is
    higher and Q(n, b) >= 0, neighbours taken row by row.  States whose V
    rose by more than threshold are appended to rose[n_rose:]; returns the
    new n_rose.  A promotion always raises Q(n, b): it overshoots where it
    leaves Q(n, b) above its ceiling, which strays n (learners.common.Referee)."""
    if Q[u, b] <= 0.0:  # ours: a shortcut, rho * q <= 0 <= Q(n, b): nothing can be promoted
        return n_rose
    if sp.promotable.tiles.shape[1] == 0:  # ours: two scans of the same neighbours in the same order
        return scan_every_row(Q, sp, u, b, threshold, referee, counters, rose, n_rose)
    return scan_by_tiles(Q, sp, u, b, threshold, referee, counters, rose, n_rose)


@njit(cache=True, inline="always")
def overshot(n, b, fq, referee, counters):
    """A promotion of Q(n, b) to fq above its ceiling: an overshoot, and n strays (ours: the counters)."""
    over = fq > referee.ceiling[n, b]
    if over:
        counters[STRAYED_STATES] += not referee.strayed[n]
        referee.strayed[n] = True
    return over


@njit(cache=True, inline="always")
def scan_every_row(Q, sp, u, b, threshold, referee, counters, rose, n_rose):
    """Every cell of the neighbourhood, a row at a time (small neighbourhoods)."""
    rho, cell, state, width, table = sp.rho, sp.cell, sp.state, sp.width, sp.promotable.table
    q = Q[u, b]
    w = rho.shape[0]
    R = w // 2
    n_promoted, n_over = 0, 0
    for di in range(w):  # fig. 1, line 1; ours: row by row
        # the row's (di, -R) neighbour; unsigned indices, free of numba's
        # negative-index wraparound, let the scan below run in vector registers
        first = np.uint64(cell[u] + (di - R) * width - R)
        # ours: most rows promote nothing: count first
        n_higher = 0
        for k in range(w):
            n_higher += rho[di, k] * q > table[b, first + np.uint64(k)]
        if n_higher == 0:
            continue
        for k in range(w):  # fig. 1, line 1
            fq = rho[di, k] * q  # fig. 1, lines 2 and 3: rho tabulated
            # fig. 1, line 4: the MAX, and Q(n, b) >= 0 (the table's +inf elsewhere); ours: a MAX
            # that keeps Q(n, b) is no write
            if fq > table[b, first + np.uint64(k)]:
                n = state[first + np.uint64(k)]
                v_before = value(Q, n)
                # a promotion raises Q(n, b): never a decrease, and V(n) rose
                # by fq - v_before where that is above 0
                Q[n, b] = fq  # fig. 1, line 4
                table[b, first + np.uint64(k)] = fq
                n_promoted += 1
                n_over += overshot(n, b, fq, referee, counters)
                if fq - v_before > threshold:  # fig. 2, line 1, tested here
                    rose[n_rose] = n
                    n_rose += 1
    counters[BACKUPS] += n_promoted
    counters[OVERSHOOTS] += n_over
    return n_rose


@njit(cache=True, inline="always")
def scan_by_tiles(Q, sp, u, b, threshold, referee, counters, rose, n_rose):
    """The neighbourhood's rows in the same order, but only the segments of
    the tiles whose minima some factor times Q(u, b) beats (large neighbourhoods)."""
    rho, cell, state, width, open_segments = sp.rho, sp.cell, sp.state, sp.width, sp.open_segments
    table, seg_min, tiles = sp.promotable
    q = Q[u, b]
    R = rho.shape[0] // 2
    n_segments = width >> SHIFT
    ur, uc = cell[u] // width, cell[u] % width
    g_lo, g_hi = (uc - R) >> SHIFT, (uc + R) >> SHIFT
    n_promoted, n_over = 0, 0
    # fig. 1, line 1; ours: band by band of tiles, then row by row, skipping a tile or a segment
    # whose minimum its largest reducing factor times Q(u, b) cannot beat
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
                for c in range(c_lo, c_hi + 1):  # fig. 1, line 1
                    fq = rho[di, c - uc + R] * q  # fig. 1, lines 2 and 3: rho tabulated
                    if fq > table[b, r * width + c]:  # fig. 1, line 4, as in scan_every_row
                        n = state[r * width + c]
                        v_before = value(Q, n)
                        Q[n, b] = fq  # fig. 1, line 4
                        table[b, r * width + c] = fq
                        promoted = True
                        n_promoted += 1
                        n_over += overshot(n, b, fq, referee, counters)
                        if fq - v_before > threshold:  # fig. 2, line 1, tested here
                            rose[n_rose] = n
                            n_rose += 1
                if promoted:  # minima only rise here: exact again below
                    seg_min[b, segment] = segment_min(table, b, segment << SHIFT)
        for o in range(n_open if n_promoted > promoted_before else 0):
            g = open_segments[o]
            tiles[b, band * n_segments + g] = tile_min(seg_min, b, (band << SHIFT) * n_segments + g,
                                                       n_segments)
    counters[BACKUPS] += n_promoted
    counters[OVERSHOOTS] += n_over
    return n_rose
