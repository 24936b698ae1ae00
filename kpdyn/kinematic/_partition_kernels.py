"""Compiled backtracking for `formations._Partitioner`: lanes into at most `m` groups.

The search is the recursive one it replaces, unrolled onto explicit stacks so that it can stop
when it meets a triple of lanes whose common margin is not known yet, hand that triple back (a cone
program, solved in Python), and resume where it stopped. So it visits the same branches in the
same order, counts the same steps, and finds the same groups.

Triple table `tri (n, n, n)`: 1 if the three lanes share a point of margin >= tau, 0 if not,
-1 if not known yet.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["new_state", "place", "FOUND", "FAILED", "NEED"]

FOUND, FAILED, NEED = 1, 0, 2
_T, _GROUPS, _STEPS = 0, 1, 2  # slots of `state`


def new_state(n: int, m: int) -> dict:
    """Fresh stacks for a search over `n` lanes and at most `m` groups."""
    return {"state": np.zeros(3, dtype=np.int64), "phase": np.zeros(n + 1, dtype=np.int64),
            "choice": np.zeros(n + 1, dtype=np.int64), "width": np.zeros(n + 1, dtype=np.int64),
            "members": np.zeros((m, n), dtype=np.int64), "sizes": np.zeros(m, dtype=np.int64),
            "allowed": np.zeros((m, n), dtype=np.bool_), "saved": np.zeros((n + 1, n), dtype=np.bool_),
            "need": np.zeros(3, dtype=np.int64)}


@njit(cache=True)
def _fits(x, g, members, sizes, allowed, tri, need):
    """1 if lane `x` may join group `g`, 0 if not, -1 if a triple is unknown (put in `need`)."""
    if not allowed[g, x]:
        return 0
    size = sizes[g]
    for a in range(size):
        for b in range(a + 1, size):
            v = tri[x, members[g, a], members[g, b]]
            if v == 0:
                return 0
            if v < 0:
                need[0], need[1], need[2] = x, members[g, a], members[g, b]
                return -1
    return 1


@njit(cache=True)
def _room(t, order, allowed, groups):
    """Whether every lane not yet placed still fits some group's pairwise mask."""
    n = order.shape[0]
    for s in range(t, n):
        y = order[s]
        ok = False
        for g in range(groups):
            if allowed[g, y]:
                ok = True
                break
        if not ok:
            return False
    return True


@njit(cache=True)
def _undo(t, order, choice, width, members, sizes, allowed, saved, state):
    g = choice[t]
    if g < width[t]:
        sizes[g] -= 1
        allowed[g, :] = saved[t, :]
    else:  # the lane had opened a group of its own
        state[_GROUPS] -= 1
        sizes[state[_GROUPS]] = 0


@njit(cache=True)
def place(order, ok, tri, m, budget, state, phase, choice, width, members, sizes, allowed, saved, need):
    """Run (or resume) the search; FOUND, FAILED (none, or more than `budget` steps) or NEED."""
    n = order.shape[0]
    while True:
        t = state[_T]
        if t == n:
            return FOUND
        if phase[t] == 0:  # entering this level
            state[_STEPS] += 1
            if state[_STEPS] > budget:
                return FAILED
            phase[t] = 1
            choice[t] = 0
            width[t] = state[_GROUPS]
            if state[_GROUPS] == m and not _room(t, order, allowed, m):
                choice[t] = width[t] + 1  # nothing fits: fall through to backtracking
        x = order[t]
        while choice[t] < width[t]:
            r = _fits(x, choice[t], members, sizes, allowed, tri, need)
            if r < 0:
                return NEED
            if r == 1:
                break
            choice[t] += 1
        if choice[t] < width[t]:
            g = choice[t]
            members[g, sizes[g]] = x
            sizes[g] += 1
            saved[t, :] = allowed[g, :]
            allowed[g, :] &= ok[x, :]
            state[_T] = t + 1
            phase[t + 1] = 0
            continue
        if choice[t] == width[t] and state[_GROUPS] < m:
            g = state[_GROUPS]
            members[g, 0] = x
            sizes[g] = 1
            allowed[g, :] = ok[x, :]
            state[_GROUPS] += 1
            state[_T] = t + 1
            phase[t + 1] = 0
            continue
        # every choice tried: back to the level above, and its next choice
        phase[t] = 0
        if t == 0:
            return FAILED
        state[_T] = t - 1
        _undo(t - 1, order, choice, width, members, sizes, allowed, saved, state)
        choice[t - 1] += 1
