"""The event queue: one pending event per disk, as an indexed 4-ary heap or a bounded
priority queue, chosen by N (:func:`queue_kind`) and told apart by type.

Both hold exactly N entries (disk i's key is the time of its next event), however long the
run: a disk's key is changed in place, and memory stays bounded.  The loop sees three arrays
``hk, hd, hpos`` and the functions ``queue_*`` below; which queue they are is known when
numba compiles them (``hpos`` is 2-D for the bounded queue, and numba drops the branches
under ``hpos.ndim == 2`` or its negation before it compiles), so a run compiles one queue.

**The 4-ary heap.** ``hk[p]`` is the key at heap slot p (children 4p+1 … 4p+4, with
``hk[N:N+4] = +inf`` as a pad), ``hd[p]`` the disk there and ``hpos[i]`` the slot of disk i:
O(log N) per change.  Keys sit next to each other in heap order, so a sift touches one cache
line per level, but at N ≳ 10⁵ the last levels miss the cache.

**The bounded priority queue** (G. Paul, J. Comput. Phys. 221, 615 (2007); the scheduler
``boundedPQ`` of DynamO works the same way).  Time is cut into buckets of width w from a
base time: key k is in bucket B(k) = ⌊(k − base)/w⌋.  The current bucket B = cur is kept
ordered in a small tree (a 4-ary heap of its events); the next nb − 1 buckets are unsorted
doubly linked lists, one per slot of a ring of nb = N slots; an event further ahead waits in
the overflow list, which is refiled once per turn of the ring; a disk with no event (key
+inf) waits in a list of its own that nothing scans.  Popping takes the tree's top; when the
tree is empty the next non-empty slot is moved into it.  B is a non-decreasing function of
k, so every event in a later bucket is later than every event in the tree: the queue pops in
exact key order, ties in any order.  With w a small multiple of the mean time between events
(:data:`BUCKET_EVENTS`), a bucket holds O(1) events and a change costs O(1) whatever N.

``hk = (qk, tk, qf)``: qk[i] disk i's key, tk the tree's keys (heap order, +inf past its
size, capacity N + 4), qf = (base, 1/w).  ``hd = (td, qh, qn)``: the tree's disks, the heads
of the lists (the nb slots, the overflow list at nb, the list without events at nb + 1), the
counters (N_CUR …).  ``hpos = ql`` (N, 3): ql[i] = (where disk i is: a slot 0..nb + 1 or
IN_TREE; the next disk of its list, or its slot in the tree; the previous disk of its list),
one row per disk.  Keys and
base move together when the time origin moves (:func:`queue_shift`), which refiles every
disk from its key with w measured anew.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .layout import permute_rows

#: children per node: a 4-ary heap is half as deep as a binary one, and a node's four
#: children share one or two cache lines
ARITY = 4

#: below this many disks the 4-ary heap, from this many the bounded priority queue
#: (docs/performance.md: where the bounded queue measures faster)
BPQ_MIN_N = 1 << 15

#: the bucket width in mean times between events near the front of the queue: the mean
#: number of events a bucket holds there
BUCKET_EVENTS = 2.0

#: keys sampled (evenly spaced over the disks) to measure the event rate for w
RATE_SAMPLE = 1024

# where a disk is (ql[i, L_WHERE]): a slot 0..nb-1 of the ring, or one of these
IN_TREE = -1
L_WHERE, L_NEXT, L_PREV = range(3)
# the counters qn
N_CUR, N_SLOT, N_REFILE, N_TREE, N_FILED, N_RING = range(6)
Q_BASE, Q_INVW = range(2)


# --- the 4-ary heap (also the bounded queue's tree) ------------------------------------


@njit(cache=True, inline="always")
def _sift_up(hk, hd, hpos, p):
    # slots and disks as unsigned integers: numba wraps a signed index that could be
    # negative (a test and a select at every access, most of a level's instructions), and
    # neither is ever negative here
    s = np.uint64(p)
    k = hk[s]
    d = hd[s]
    while s > 0:
        q = (s - np.uint64(1)) >> np.uint64(2)
        if hk[q] <= k:
            break
        hk[s] = hk[q]
        e = hd[q]
        hd[s] = e
        hpos[np.uint32(e)] = s
        s = q
    hk[s] = k
    hd[s] = d
    hpos[np.uint32(d)] = s


@njit(cache=True, inline="always")
def _sift_down(hk, hd, hpos, p, n):
    """Sift slot p down a heap of n entries (hk[n:n + 4] must be +inf); unsigned slots and
    disks, as in :func:`_sift_up`."""
    s = np.uint64(p)
    m = np.uint64(n)
    one = np.uint64(1)
    k = hk[s]
    d = hd[s]
    while True:
        c = (s << np.uint64(2)) + one
        if c >= m:
            break
        # the +inf pad past the last entry lets the smallest child be picked without a
        # branch (a mispredicted branch per level was half the cost of an update); the
        # least key is kept with its slot, not read again through the slot just chosen
        k0 = hk[c]
        k1 = hk[c + one]
        k2 = hk[c + np.uint64(2)]
        k3 = hk[c + np.uint64(3)]
        a = c + np.uint64(k1 < k0)
        ka = k1 if k1 < k0 else k0
        b = c + np.uint64(2) + np.uint64(k3 < k2)
        kb = k3 if k3 < k2 else k2
        c = a if ka <= kb else b
        kc = ka if ka <= kb else kb
        if kc >= k:
            break
        hk[s] = kc
        e = hd[c]
        hd[s] = e
        hpos[np.uint32(e)] = s
        s = c
    hk[s] = k
    hd[s] = d
    hpos[np.uint32(d)] = s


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
        _sift_down(hk, hd, hpos, p, n)


@njit(cache=True, inline="always")
def heap_update(hk, hd, hpos, i, key):
    """Set disk i's key and restore heap order."""
    p = np.uint32(hpos[np.uint64(i)])  # unsigned, as in _sift_up
    old = hk[p]
    hk[p] = key
    if key < old:
        _sift_up(hk, hd, hpos, p)
    elif key > old:
        _sift_down(hk, hd, hpos, p, hd.shape[0])


def heap_arrays(n):
    """Keys (n + ARITY: the last ARITY are a +inf pad), disks per slot, slot per disk."""
    return np.empty(n + ARITY, np.float64), np.empty(n, np.int32), np.empty(n, np.int32)


# --- the bounded priority queue ----------------------------------------------------------


@njit(cache=True, inline="always")
def _tree_insert(tk, td, ql, qn, i, key):
    p = qn[N_TREE]
    qn[N_TREE] = p + 1
    tk[p] = key
    td[p] = i
    ql[i, L_WHERE] = IN_TREE
    _sift_up(tk, td, ql[:, L_NEXT], p)


@njit(cache=True, inline="always")
def _tree_remove(tk, td, ql, qn, i):
    """Take disk i out of the tree: the last entry fills its slot and is sifted."""
    pos = ql[:, L_NEXT]
    p = pos[i]
    n = qn[N_TREE] - 1
    qn[N_TREE] = n
    if p < n:
        k = tk[n]
        tk[p] = k
        td[p] = td[n]
        pos[td[p]] = p
        tk[n] = np.inf
        if p > 0 and tk[(p - 1) >> 2] > k:
            _sift_up(tk, td, pos, p)
        else:
            _sift_down(tk, td, pos, p, n)
    else:
        tk[n] = np.inf


@njit(cache=True, inline="always")
def _list_push(ql, qh, s, i):
    h = qh[s]
    ql[i, L_WHERE] = s
    ql[i, L_NEXT] = h
    ql[i, L_PREV] = -1
    if h >= 0:
        ql[h, L_PREV] = i
    qh[s] = i


@njit(cache=True, inline="always")
def _list_unlink(ql, qh, i):
    s = ql[i, L_WHERE]
    nx = ql[i, L_NEXT]
    pv = ql[i, L_PREV]
    if pv >= 0:
        ql[pv, L_NEXT] = nx
    else:
        qh[s] = nx
    if nx >= 0:
        ql[nx, L_PREV] = pv


@njit(cache=True, inline="always")
def _file(qk, tk, qf, ql, td, qh, qn, i, key):
    """File disk i (in no list, not in the tree) with its key."""
    qk[i] = key
    nb = qn[N_RING]
    if key == np.inf:
        _list_push(ql, qh, nb + 1, i)
        return
    x = (key - qf[Q_BASE]) * qf[Q_INVW]
    cur = qn[N_CUR]
    if x < cur + 1:  # B <= cur (keys before the current bucket too)
        _tree_insert(tk, td, ql, qn, i, key)
    elif x < cur + nb:
        s = qn[N_SLOT] + (np.int64(x) - cur)
        if s >= nb:
            s -= nb
        _list_push(ql, qh, s, i)
        qn[N_FILED] += 1
    else:
        _list_push(ql, qh, nb, i)


@njit(cache=True)
def _refile(qk, tk, qf, ql, td, qh, qn):
    """Refile the overflow list from the current bucket; the next refile is a turn of the
    ring later, when every event left in it (B >= cur + nb) has a slot."""
    nb = qn[N_RING]
    lim = qn[N_CUR] + nb
    e = qh[nb]
    while e >= 0:
        nxt = ql[e, L_NEXT]
        if (qk[e] - qf[Q_BASE]) * qf[Q_INVW] < lim:
            _list_unlink(ql, qh, e)
            _file(qk, tk, qf, ql, td, qh, qn, e, qk[e])
        e = nxt
    qn[N_REFILE] = lim


@njit(cache=True)
def _jump(qk, tk, qf, ql, td, qh, qn):
    """Only overflow events left (tree and slots empty): the earliest of them becomes the
    base time and its bucket the current one, and the overflow list is refiled."""
    nb = qn[N_RING]
    kmin = np.inf
    e = qh[nb]
    while e >= 0:
        kmin = min(kmin, qk[e])
        e = ql[e, L_NEXT]
    qf[Q_BASE] = kmin
    qn[N_CUR] = 0
    qn[N_SLOT] = 0
    _refile(qk, tk, qf, ql, td, qh, qn)


@njit(cache=True, inline="always")
def _fill(qk, tk, qf, ql, td, qh, qn):
    """Move on to the next non-empty bucket while the tree is empty (and events are left)."""
    while qn[N_TREE] == 0:
        if qn[N_FILED] == 0:
            if qh[qn[N_RING]] < 0:
                return  # nothing but disks without events
            _jump(qk, tk, qf, ql, td, qh, qn)
            continue
        qn[N_CUR] += 1
        s = qn[N_SLOT] + 1
        if s == qn[N_RING]:
            s = 0
        qn[N_SLOT] = s
        if qn[N_CUR] >= qn[N_REFILE]:
            _refile(qk, tk, qf, ql, td, qh, qn)
        # into the tree in the order the disks were filed (the list's tail first): equal
        # keys then pop in the order they were set, as in the heap (a pair's collision is
        # stored on both disks, most often as one key)
        e = qh[s]
        qh[s] = -1
        if e < 0:
            continue
        while ql[e, L_NEXT] >= 0:
            e = ql[e, L_NEXT]
        while e >= 0:
            prv = ql[e, L_PREV]
            _tree_insert(tk, td, ql, qn, e, qk[e])
            qn[N_FILED] -= 1
            e = prv


@njit(cache=True, inline="always")
def _bpq_update(qk, tk, qf, ql, td, qh, qn, i, key):
    """Set disk i's key: in place in the tree if it stays in the current bucket, else out
    of where it was and filed again."""
    w = ql[i, L_WHERE]
    if w == IN_TREE:
        if (key - qf[Q_BASE]) * qf[Q_INVW] < qn[N_CUR] + 1:
            p = ql[i, L_NEXT]
            old = tk[p]
            tk[p] = key
            qk[i] = key
            if key < old:
                _sift_up(tk, td, ql[:, L_NEXT], p)
            elif key > old:
                _sift_down(tk, td, ql[:, L_NEXT], p, qn[N_TREE])
            return
        _tree_remove(tk, td, ql, qn, i)
    else:
        _list_unlink(ql, qh, i)
        if w < qn[N_RING]:
            qn[N_FILED] -= 1
    _file(qk, tk, qf, ql, td, qh, qn, i, key)
    _fill(qk, tk, qf, ql, td, qh, qn)


@njit(cache=True)
def _bpq_build(qk, tk, qf, ql, td, qh, qn):
    """File every disk from qk, the bucket width from the event rate near the front.

    Near the front the pending keys are as dense as the events that will pop, so the
    median m of the finite k − min k over an even sample of the disks, with a fraction f
    of the disks' keys finite, gives the mean time between events ≈ 2m/(f N) (half the keys
    lie within m); w is BUCKET_EVENTS times that.  Keys all equal: one bucket, w = 1.
    """
    n = qk.shape[0]
    kmin = np.inf
    for i in range(n):
        kmin = min(kmin, qk[i])
    step = max(1, n // RATE_SAMPLE)
    m = 0
    finite = 0
    for i in range(0, n, step):
        if qk[i] < np.inf:
            finite += 1
            if qk[i] > kmin:
                tk[m] = qk[i] - kmin  # tk as scratch: the tree is rebuilt below
                m += 1
    w = 1.0
    if m > 0:
        tk[:m].sort()
        med = tk[m // 2]
        frac = finite / ((n + step - 1) // step)
        w = BUCKET_EVENTS * 2.0 * med / (frac * n)
    qf[Q_BASE] = kmin if kmin < np.inf else 0.0
    qf[Q_INVW] = 1.0 / w
    tk[:] = np.inf
    qh[:] = -1
    nb = qh.shape[0] - 2
    qn[N_CUR] = 0
    qn[N_SLOT] = 0
    qn[N_REFILE] = nb
    qn[N_TREE] = 0
    qn[N_FILED] = 0
    qn[N_RING] = nb
    for i in range(n):
        _file(qk, tk, qf, ql, td, qh, qn, i, qk[i])
    _fill(qk, tk, qf, ql, td, qh, qn)


def bpq_arrays(n):
    """The bounded queue's (hk, hd, hpos) for n disks (module doc)."""
    hk = (np.full(n, np.inf), np.full(n + ARITY, np.inf), np.zeros(2))
    hd = (np.zeros(n, np.int32), np.full(n + 2, -1, np.int32), np.zeros(6, np.int64))
    return hk, hd, np.full((n, 3), -1, np.int32)


# --- the queue the loop sees -------------------------------------------------------------


def queue_kind(n):
    """The queue for n disks: "heap" below BPQ_MIN_N, else "bpq" (module doc)."""
    return "heap" if n < BPQ_MIN_N else "bpq"


def queue_arrays(n, kind=None):
    """(hk, hd, hpos) of the queue for n disks: ``kind`` "heap" or "bpq", by default
    :func:`queue_kind`."""
    kind = queue_kind(n) if kind is None else kind
    if kind == "heap":
        return heap_arrays(n)
    if kind == "bpq":
        return bpq_arrays(n)
    raise ValueError(f"queue kind {kind!r}: 'heap' or 'bpq'")


@njit(cache=True, _nrt=False)
def queue_top(hk, hd, hpos):
    """(key, disk) of the earliest event, the disk as int64 (as every compiled function
    takes disk indices); (+inf, any disk or −1) when there is none."""
    if hpos.ndim == 2:
        if hd[2][N_TREE] == 0:
            return np.inf, np.int64(-1)
        return hk[1][0], np.int64(hd[0][0])
    return hk[0], np.int64(hd[0])


@njit(cache=True, _nrt=False)
def queue_next(hk, hd, hpos):
    """The disk whose event comes after the top's, as the queue stands (it may change with
    the top's own update), or −1: for the bounded queue the least child of its tree's root;
    the heap answers −1 (where it is used, N is small and its rows are in the cache)."""
    if hpos.ndim == 2:
        tk = hk[1]
        if hd[2][N_TREE] < 2:
            return np.int64(-1)
        p = 1
        for c in range(2, 5):
            if tk[c] < tk[p]:
                p = c
        return np.int64(hd[0][p])
    return np.int64(-1)


@njit(cache=True, _nrt=False)
def queue_update(hk, hd, hpos, i, key):
    """Set disk i's key."""
    if hpos.ndim == 2:
        _bpq_update(hk[0], hk[1], hk[2], hpos, hd[0], hd[1], hd[2], i, key)
    else:
        heap_update(hk, hd, hpos, i, key)


@njit(cache=True)
def queue_build(keys, hk, hd, hpos):
    """Fill the queue with disks 0..N−1 and their keys."""
    if hpos.ndim == 2:
        hk[0][:] = keys
        _bpq_build(hk[0], hk[1], hk[2], hpos, hd[0], hd[1], hd[2])
    else:
        heap_build(keys, hk, hd, hpos)


@njit(cache=True)
def queue_keys(hk, hd, hpos, out):
    """Every disk's key into out."""
    if hpos.ndim == 2:
        out[:] = hk[0]
    else:
        for i in range(out.shape[0]):
            out[i] = hk[hpos[i]]


@njit(cache=True)
def queue_shift(hk, hd, hpos, t0):
    """Every key minus t0 (the time origin moves to t0; the order stays)."""
    if hpos.ndim == 2:
        qk = hk[0]
        for i in range(qk.shape[0]):
            qk[i] -= t0
        _bpq_build(qk, hk[1], hk[2], hpos, hd[0], hd[1], hd[2])
    else:
        for i in range(hd.shape[0]):
            hk[i] -= t0


@njit(cache=True, _nrt=False)
def _bpq_relabel(ql, td, qh, qn, inv):
    """Disk k of the rows, lists and tree becomes inv[k] (ql's rows already moved): the
    same lists in the same order, the same tree."""
    for j in range(ql.shape[0]):
        if ql[j, L_WHERE] != IN_TREE:  # (in the tree, L_NEXT is a slot of the tree)
            if ql[j, L_NEXT] >= 0:
                ql[j, L_NEXT] = inv[ql[j, L_NEXT]]
            if ql[j, L_PREV] >= 0:
                ql[j, L_PREV] = inv[ql[j, L_PREV]]
    for p in range(qn[N_TREE]):
        td[p] = inv[td[p]]
    for s in range(qh.shape[0]):
        if qh[s] >= 0:
            qh[s] = inv[qh[s]]


def queue_renumber(hk, hd, hpos, perm, inv, done):
    """Disk k becomes disk inv[k] (the loop's new disk j is the old perm[j]); the queue's
    order is unchanged.  ``done``: one zero byte per disk, for
    :func:`engine.layout.permute_rows`."""
    if hpos.ndim == 2:
        permute_rows(hk[0].reshape(-1, 1), perm, done)
        permute_rows(hpos, perm, done)
        _bpq_relabel(hpos, hd[0], hd[1], hd[2], inv)
    else:
        hd[:] = inv[hd]
        permute_rows(hpos.reshape(-1, 1), perm, done)
