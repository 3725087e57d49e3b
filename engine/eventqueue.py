"""Indexed 4-ary min-heap: one pending event per disk.

``hk[p]`` is the key (event time) at heap slot p (children 4p+1 … 4p+4, with ``hk[N:N+4] =
+inf`` as a pad), ``hd[p]`` the disk there and ``hpos[i]`` the slot of disk i, so a disk's
key is raised or lowered in place in O(log N) and the heap holds exactly N entries however
long the run: memory stays bounded, unlike a heap of events that grows with every
prediction. Keys sit next to each other in heap order, so a sift touches one cache line per
level instead of chasing disk indices.
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: children per node: a 4-ary heap is half as deep as a binary one, and a node's four
#: children share one or two cache lines
ARITY = 4


@njit(cache=True)
def heap_build(keys, hk, hd, hpos):
    """Fill the heap with disks 0..N−1 and their keys, then heapify (Floyd, O(N))."""
    n = keys.shape[0]
    hk[n:] = np.inf
    for i in range(n):
        hk[i] = keys[i]
        hd[i] = i
        hpos[i] = i
    for p in range((n - 2) // ARITY, -1, -1):
        _sift_down(hk, hd, hpos, p)


@njit(cache=True, inline="always")
def _sift_up(hk, hd, hpos, p):
    k = hk[p]
    d = hd[p]
    while p > 0:
        q = (p - 1) >> 2
        if hk[q] <= k:
            break
        hk[p] = hk[q]
        hd[p] = hd[q]
        hpos[hd[p]] = p
        p = q
    hk[p] = k
    hd[p] = d
    hpos[d] = p


@njit(cache=True, inline="always")
def _sift_down(hk, hd, hpos, p):
    n = hd.shape[0]
    k = hk[p]
    d = hd[p]
    while True:
        c = 4 * p + 1
        if c >= n:
            break
        # hk[n:n + 4] = +inf pads the last parent, so the smallest child is picked without a
        # branch (a mispredicted branch per level was half the cost of an update)
        a = c + np.int64(hk[c + 1] < hk[c])
        b = c + 2 + np.int64(hk[c + 3] < hk[c + 2])
        c = a if hk[a] <= hk[b] else b
        if hk[c] >= k:
            break
        hk[p] = hk[c]
        hd[p] = hd[c]
        hpos[hd[p]] = p
        p = c
    hk[p] = k
    hd[p] = d
    hpos[d] = p


@njit(cache=True, inline="always")
def heap_update(hk, hd, hpos, i, key):
    """Set disk i's key and restore heap order."""
    p = hpos[i]
    old = hk[p]
    hk[p] = key
    if key < old:
        _sift_up(hk, hd, hpos, p)
    elif key > old:
        _sift_down(hk, hd, hpos, p)


def heap_arrays(n):
    """Keys (n + ARITY: the last ARITY are a +inf pad), disks per slot, slot per disk."""
    return np.empty(n + ARITY, np.float64), np.empty(n, np.int32), np.empty(n, np.int32)
