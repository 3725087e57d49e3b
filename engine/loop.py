"""The event loop: events in time order, local clocks, and the stop rules.

An event advances only the disks in it (O(1) work plus the event queue's: one pending
event per disk, engine.eventqueue); the paper's "move all particles forward" is O(N) per
event.  ``sync`` brings every disk to one time and ``shift`` moves the time origin there, so
t − TREF never loses digits to a large t.  The arrays and parameters are in engine.layout,
the predictions in engine.forecast, the resting rules under gravity in engine.resting.

Inelastic collapse (McNamara & Young 1994): without the TC model a few disks can collide
infinitely often in finite time.  A disk whose ``collapse_count`` consecutive inelastic
collisions each came within ``collapse_gap`` of the previous one stops the run with reason
R_COLLAPSE instead of spinning.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .cells import cell_of, list_insert, list_remove
from .collide import pair_rule, restitution, wall_rule, wall_rule_normal
from .eventqueue import (
    heap_build,
    heap_update,
    queue_build,
    queue_keys,
    queue_next,
    queue_shift,
    queue_top,
    queue_update,
)
from .forecast import _move, _predict
from .layout import (
    BURST,
    C_CROSS,
    C_EVENTS,
    C_PAIRS,
    C_STALE,
    C_WAKE,
    C_WALLS,
    CD,
    CELL,
    CNT,
    COLL,
    CT,
    CX,
    CY,
    F_DISS,
    F_ENERGY,
    F_HIT_T,
    F_LIFT,
    F_LOW_T,
    F_LOW_Y,
    F_TIME,
    F_VIRIAL,
    LARGE,
    LASTP,
    P_G,
    P_GAP,
    P_H,
    P_TC,
    P_UL,
    P_VR,
    P_W,
    P_WX,
    P_WY,
    P_XI,
    P_XIW,
    PC,
    PERIODIC,
    PERIODIC_X,
    PJ,
    PT,
    Q_BOUNDARY,
    Q_BURST,
    Q_GRID,
    Q_NX,
    Q_NY,
    Q_TRACK,
    R_CHUNK,
    R_COLLAPSE,
    R_ENERGY,
    R_NOEVENTS,
    R_PAIRS,
    R_TIME,
    REST,
    TLAST,
    TREF,
    VX,
    VY,
    WK,
    WT,
    M,
    X,
    Y,
    prefetch_row,
)
from .predict import INF
from .resting import _contacts, _jam_count, _rest_test, _soft_hit


@njit(cache=True, error_model="numpy")
def setup(par, ipar, head, large, D, EV, K, LNK, hk, hd, hpos, ctr, fst, RS):
    """Build the cell lists, predict every disk and build the event queue.  All clocks at 0."""
    n = D.shape[0]
    head[:] = -1
    nx = ipar[Q_NX]
    for i in range(n):
        D[i, TREF] = 0.0
        K[i, LASTP] = -1
        if ipar[Q_GRID]:
            cx, cy = cell_of(D[i, X], D[i, Y], par[P_WX], par[P_WY], nx, ipar[Q_NY])
            K[i, CELL] = cx + nx * cy
            K[i, CX] = cx
            K[i, CY] = cy
            if not K[i, LARGE]:
                list_insert(head, LNK, np.int64(K[i, CELL]), i)
    # Each disk gets a stale pair event at the key -1, before any real event: the loop pops
    # them all first and predicts each disk at t = 0 through its one prediction site, so the
    # inlined prediction is compiled once.  Predictions at t = 0 read only the others'
    # positions, so their order does not matter; the heap is then built from the keys as if
    # they had been computed here.
    for i in range(n):
        EV[i, PT] = -1.0
        EV[i, WT] = INF
        EV[i, CT] = INF
        K[i, PJ] = i
        K[i, PC] = -1
    keys = np.full(n, -1.0)
    # the heap's own calls where the queue is the heap (hpos 1-D, a type: numba drops the
    # other branch), so that such a run compiles no dispatch function
    if hpos.ndim == 2:
        queue_build(keys, hk, hd, hpos)
    else:
        heap_build(keys, hk, hd, hpos)
    # target_pairs as a typed int64, not the literal 1: a literal argument would compile a
    # second specialization of the whole loop
    one = np.int64(1)
    advance(par, ipar, head, large, D, EV, K, LNK, hk, hd, hpos, ctr, fst, RS, 0.0, n, one, -INF)
    ctr[:] = 0
    fst[F_TIME] = 0.0
    if hpos.ndim == 2:
        queue_keys(hk, hd, hpos, keys)
        queue_build(keys, hk, hd, hpos)
    else:
        for i in range(n):
            keys[i] = hk[hpos[i]]
        heap_build(keys, hk, hd, hpos)


@njit(cache=True, _nrt=False)
def relink(ipar, head, K, LNK):
    """Rebuild the cell lists from K[:, CELL] (after a renumbering), each in index order."""
    head[:] = -1
    if ipar[Q_GRID]:
        for i in range(K.shape[0] - 1, -1, -1):
            if not K[i, LARGE]:
                list_insert(head, LNK, np.int64(K[i, CELL]), i)


@njit(cache=True, error_model="numpy")
def _burst(k, t, gap, nburst, D, K):
    """Count an inelastic collision of disk k at t; True when it signals collapse."""
    if t - D[k, TLAST] < gap:
        K[k, BURST] += 1
        return K[k, BURST] >= nburst
    K[k, BURST] = 0
    return False


@njit(cache=True, inline="always")
def _pair_event(
    i, j, t, energy, e_target, par, ipar, head, large, D, EV, K, LNK, hk, hd, hpos, ctr, fst, RS
):
    """Collide i with j at t (both moved there); return (energy, stop code or -1)."""
    _move(j, t, par[P_G], D, RS)
    dx = D[j, X] - D[i, X]
    dy = D[j, Y] - D[i, Y]
    if ipar[Q_BOUNDARY] == PERIODIC:
        dx -= par[P_W] * np.rint(dx / par[P_W])
        dy -= par[P_H] * np.rint(dy / par[P_H])
    elif ipar[Q_BOUNDARY] == PERIODIC_X:
        dx -= par[P_W] * np.rint(dx / par[P_W])
    woken = -1
    if RS is not None and par[P_VR] > 0.0 and (RS[i, REST] or RS[j, REST]):
        if RS[i, REST]:
            a, s, nx_, ny_ = j, i, -dx, -dy
        else:
            a, s, nx_, ny_ = i, j, dx, dy
        un = D[a, VX] * nx_ + D[a, VY] * ny_  # approach speed × |n|
        # s wakes if the collision (e = ξ) would send it off faster than v_r (rule 2)
        q = (1.0 + par[P_XI]) * D[a, M] / (D[a, M] + D[s, M])
        if not (un > 0.0 and q * q * un * un > par[P_VR] * par[P_VR] * (nx_ * nx_ + ny_ * ny_)):
            return _soft_hit(
                a,
                s,
                t,
                energy,
                e_target,
                nx_,
                ny_,
                par,
                ipar,
                head,
                large,
                D,
                EV,
                K,
                LNK,
                hk,
                hd,
                hpos,
                ctr,
                fst,
                RS,
            )
        # a hard hit: s wakes (at rest, from now on under gravity) and it is a collision
        RS[s, REST] = 0
        D[s, TREF] = t
        ctr[C_WAKE] += 1
        woken = s
    e = restitution(t, D[i, TLAST], D[j, TLAST], par[P_XI], par[P_TC])
    vxi, vyi, vxj, vyj, de = pair_rule(
        dx, dy, D[i, VX], D[i, VY], D[j, VX], D[j, VY], D[i, M], D[j, M], e
    )
    # the impulse's virial, for the pressure (engine.theory): dx points from i to j
    fst[F_VIRIAL] -= D[i, M] * ((vxi - D[i, VX]) * dx + (vyi - D[i, VY]) * dy)
    D[i, VX] = vxi
    D[i, VY] = vyi
    D[j, VX] = vxj
    D[j, VY] = vyj
    K[i, CNT] += 1
    K[j, CNT] += 1
    K[i, COLL] += 1
    K[j, COLL] += 1
    K[i, LASTP] = j
    K[j, LASTP] = i
    ctr[C_PAIRS] += 1
    stop = -1
    if e < 1.0:
        energy += de
        fst[F_DISS] -= de
        c1 = _burst(i, t, par[P_GAP], ipar[Q_BURST], D, K)
        c2 = _burst(j, t, par[P_GAP], ipar[Q_BURST], D, K)
        if c1 or c2:
            stop = R_COLLAPSE
        elif energy <= e_target:
            stop = R_ENERGY
    D[i, TLAST] = t
    D[j, TLAST] = t
    if RS is not None and woken >= 0:
        k = np.int64(woken)  # int64, as every caller passes it (one compiled _contacts)
        _contacts(k, True, t, par, ipar, head, large, D, EV, K, LNK, hk, hd, hpos, ctr, RS)
    return energy, stop


@njit(cache=True, inline="always")
def _wall_event(
    i, t, energy, e_target, par, ipar, head, large, D, EV, K, LNK, hk, hd, hpos, ctr, fst, RS
):
    """Disk i hits wall K[i, WK] at t; return (energy, stop code or -1)."""
    w = K[i, WK]
    # under the resting mechanism a wall hit is never made elastic by the TC model (rule 2)
    e = par[P_XIW] if t - D[i, TLAST] >= par[P_TC] or par[P_VR] > 0.0 else 1.0
    if RS is not None and par[P_VR] > 0.0:
        _jam_count(i, t, par, D, RS)
    c = VX if w < 2 else VY
    if RS is not None:  # under gravity the walls are frictionless (engine.collide)
        D[i, c], de = wall_rule_normal(D[i, c], D[i, M], e)
    elif w < 2:
        vn, vt, de = wall_rule(D[i, VX], D[i, VY], D[i, M], e)
        D[i, VX] = vn
        D[i, VY] = vt
    else:
        vn, vt, de = wall_rule(D[i, VY], D[i, VX], D[i, M], e)
        D[i, VY] = vn
        D[i, VX] = vt
    K[i, CNT] += 1
    K[i, LASTP] = -1
    ctr[C_WALLS] += 1
    stop = -1
    if e < 1.0:
        energy += de
        fst[F_DISS] -= de
        if par[P_VR] == 0.0 and _burst(i, t, par[P_GAP], ipar[Q_BURST], D, K):
            stop = R_COLLAPSE  # (under the resting mechanism the rest rules end such series)
        elif energy <= e_target:
            stop = R_ENERGY
    D[i, TLAST] = t
    if RS is not None and par[P_VR] > 0.0:
        energy, rested = _rest_test(
            i, t, energy, par, ipar, head, large, D, EV, K, LNK, hk, hd, hpos, ctr, fst, RS
        )
        if not rested:  # rule 4 for walls: a disk sliding on the floor hops, at least u_min
            away = D[i, c] if w % 2 == 0 else -D[i, c]
            if away < par[P_UL]:
                v2 = D[i, c] * D[i, c]
                D[i, c] = par[P_UL] if w % 2 == 0 else -par[P_UL]
                de = 0.5 * D[i, M] * (D[i, c] * D[i, c] - v2)
                energy += de
                fst[F_LIFT] += de
    return energy, stop


@njit(cache=True, inline="always")
def _cross_event(i, par, ipar, head, D, K, LNK):
    """Disk i enters the next cell in direction K[i, CD] (wrapping a periodic box); return
    whether it needs a full prediction (a large disk, or a stored best pair gone stale)."""
    nx = ipar[Q_NX]
    ny = ipar[Q_NY]
    cdir = K[i, CD]
    c = K[i, CELL]
    cx = K[i, CX]
    cy = K[i, CY]
    large_i = K[i, LARGE] != 0
    if not large_i:
        list_remove(head, LNK, c, i)
    # the step by arithmetic and selects, not a four-way branch (the direction is random)
    step = 2 * (cdir & 1) - 1
    horizontal = cdir < 2
    cx += step if horizontal else 0
    cy += 0 if horizontal else step
    # boxes over (-1, 0, +1) past a periodic box's edge; x - (-1)·W is x + W to the bit
    bx = np.int64(cx >= nx) - np.int64(cx < 0)
    by = np.int64(cy >= ny) - np.int64(cy < 0)
    if bx != 0 or by != 0:
        cx -= bx * nx
        cy -= by * ny
        D[i, X] -= bx * par[P_W]
        D[i, Y] -= by * par[P_H]
    c = cx + nx * cy
    K[i, CELL] = c
    K[i, CX] = cx
    K[i, CY] = cy
    if not large_i:
        list_insert(head, LNK, c, i)
    p = K[i, PJ]
    return large_i or (p >= 0 and K[p, CNT] != K[i, PC])


@njit(cache=True, _nrt=False, error_model="numpy")
def advance(
    par,
    ipar,
    head,
    large,
    D,
    EV,
    K,
    LNK,
    hk,
    hd,
    hpos,
    ctr,
    fst,
    RS,
    t_stop,
    max_events,
    target_pairs,
    e_target,
):
    """Process events in time order until a stop rule holds; return the reason code.

    Stops before any event later than ``t_stop`` (R_TIME), after ``max_events`` events
    (R_CHUNK), once ``ctr[C_PAIRS] >= target_pairs`` (R_PAIRS), once the kinetic energy
    ``fst[F_ENERGY]`` falls to ``e_target`` (R_ENERGY), when no event is left (R_NOEVENTS) or
    on inelastic collapse (R_COLLAPSE).  ``fst[F_TIME]`` is the time of the last event.

    The tracked disk w = ``ipar[Q_TRACK]``: between its events its path is a line or a parabola
    opening downwards, whose lowest point over an interval is at an end, so the least y at its
    events (``fst[F_LOW_Y]``, at ``fst[F_LOW_T]``) is its lowest point up to its last event.
    """
    energy = fst[F_ENERGY]
    done = 0
    reason = R_CHUNK
    w = ipar[Q_TRACK]
    while done < max_events:
        full = True  # full prediction, or only the cells a crossing brought in view
        cdir = 0
        stop = -1
        j = -1  # second disk to predict again, if any
        # the queue's kind is a type (a 2-D hpos: the bounded queue) and numba drops the
        # other branch; the heap's own code here, so that a run with the heap compiles no
        # dispatch function of its own
        if hpos.ndim == 2:
            t, i = queue_top(hk, hd, hpos)
            # at large N the next event's rows come from memory: ask for them now, so that
            # they arrive while this event is worked on
            nxt = queue_next(hk, hd, hpos)
            if nxt >= 0:
                prefetch_row(D, nxt)
                prefetch_row(EV, nxt)
                prefetch_row(K, nxt)
                prefetch_row(hk[0], nxt)
                prefetch_row(hpos, nxt)
        else:
            t = hk[0]
            i = np.int64(hd[0])
        if t > t_stop:
            reason = R_TIME
            break
        if t == INF:
            reason = R_NOEVENTS
            break
        if t < 0.0:
            t = 0.0  # the setup's events (setup)
        done += 1
        fst[F_TIME] = t
        _move(i, t, par[P_G], D, RS)
        if EV[i, PT] <= EV[i, WT] and EV[i, PT] <= EV[i, CT]:
            j = np.int64(K[i, PJ])
            if K[j, CNT] != K[i, PC]:
                ctr[C_STALE] += 1
                j = -1
            else:
                energy, stop = _pair_event(
                    i,
                    j,
                    t,
                    energy,
                    e_target,
                    par,
                    ipar,
                    head,
                    large,
                    D,
                    EV,
                    K,
                    LNK,
                    hk,
                    hd,
                    hpos,
                    ctr,
                    fst,
                    RS,
                )
                if stop < 0 and ctr[C_PAIRS] >= target_pairs:
                    stop = R_PAIRS
        elif EV[i, WT] <= EV[i, CT]:
            energy, stop = _wall_event(
                i, t, energy, e_target, par, ipar, head, large, D, EV, K, LNK, hk, hd, hpos,
                ctr, fst, RS,
            )  # fmt: skip
        else:
            ctr[C_CROSS] += 1
            cdir = K[i, CD]
            full = _cross_event(i, par, ipar, head, D, K, LNK)
        if w >= 0 and (i == w or j == w):
            if D[w, Y] < fst[F_LOW_Y]:
                fst[F_LOW_Y] = D[w, Y]
                fst[F_LOW_T] = t
            if fst[F_HIT_T] == INF and K[w, CNT] > 0:  # its first change of velocity
                fst[F_HIT_T] = t
        # predict the disks of this event again (one site, so the inlined body exists once)
        for q in range(2):
            k = i if q == 0 else j
            if k < 0:
                break
            key = _predict(k, t, full, cdir, par, ipar, head, large, D, EV, K, LNK, RS)
            if hpos.ndim == 2:
                queue_update(hk, hd, hpos, np.int64(k), key)
            else:
                heap_update(hk, hd, hpos, np.int64(k), key)
        if stop >= 0:
            reason = stop
            break
    ctr[C_EVENTS] += done
    fst[F_ENERGY] = energy
    return reason


@njit(cache=True)
def sync(t, g, D, RS):
    """Bring every disk to time t (same trajectories, so pending events stay valid)."""
    for i in range(D.shape[0]):
        _move(i, t, g, D, RS)


@njit(cache=True)
def shift(t0, D, EV, hk, hd, hpos, fst):
    """Move the time origin to t0: every stored time minus t0 (the queue's order stays)."""
    fst[F_LOW_T] -= t0
    fst[F_HIT_T] -= t0
    for i in range(D.shape[0]):
        D[i, TREF] -= t0
        D[i, TLAST] -= t0
        EV[i, PT] -= t0
        EV[i, WT] -= t0
        EV[i, CT] -= t0
    if hpos.ndim == 2:  # the bounded queue (a type, as in setup)
        queue_shift(hk, hd, hpos, t0)
    else:
        for i in range(hd.shape[0]):
            hk[i] -= t0
