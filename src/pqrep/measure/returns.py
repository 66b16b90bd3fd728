"""The greedy policy's return on a deterministic table (the
return_gap), exactly and at a cost that does not depend on how long its
episodes last: the return over 2^k steps from every state, doubled
k = 0, 1, ..., and summed over the bits of the horizon.  Compiled, and free of
the GIL, so the learn jobs of a workflow measure it in parallel (the same in
numpy cost 3 ms a snapshot of the robot and held the GIL; a start-by-start
rollout, 20 ms when the greedy policy loops)."""
import numpy as np
from numba import njit

from pqrep import numba_cache

numba_cache.use_keyed_cache()  # before the first njit(cache=True) below


@njit(cache=True, nogil=True)
def deterministic_return(policy, nxt, reward, starts, gamma, horizon):
    """The mean over `starts` of sum_{t < horizon} gamma^t r_t under `policy`;
    an outcome code (< 0) ends the episode."""
    S = policy.shape[0]
    ahead = np.empty(S, dtype=np.int64)  # the state 2^k steps on (< 0: ended)
    gain = np.empty(S)  # the return over those 2^k steps
    for s in range(S):
        ahead[s], gain[s] = nxt[s, policy[s]], reward[s, policy[s]]
    at, ret = starts.copy(), np.zeros(starts.shape[0])
    next_ahead, next_gain = np.empty(S, dtype=np.int64), np.empty(S)
    scale, step, H = 1.0, gamma, horizon  # step: gamma^(2^k)
    while H:
        if H & 1:
            for k in range(at.shape[0]):
                if at[k] >= 0:
                    ret[k] += scale * gain[at[k]]
                    at[k] = ahead[at[k]]
            scale *= step
        H >>= 1
        if H:
            for s in range(S):
                n = ahead[s]
                next_gain[s] = gain[s] + step * gain[n] if n >= 0 else gain[s]
                next_ahead[s] = ahead[n] if n >= 0 else n
            ahead, next_ahead = next_ahead, ahead
            gain, next_gain = next_gain, gain
            step *= step
    return ret.sum() / starts.shape[0]


@njit(cache=True, nogil=True)
def carry(d, onext, oprob, size):
    """One step of a stochastic policy's distribution over states:
    `d'[n]` is the sum of `d[s] * oprob[s, k]` over the outcomes with
    `onext[s, k] = n >= 0`, added in the order np.bincount adds them (row by
    row), so that the sums are the same to the bit; free of the GIL."""
    out = np.zeros(size)
    for s in range(onext.shape[0]):
        for k in range(onext.shape[1]):
            n = onext[s, k]
            if n >= 0:
                out[n] += d[s] * oprob[s, k]
    return out
