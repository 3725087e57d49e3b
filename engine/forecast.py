"""A disk's next events: its best pair, its wall hit and its cell crossing.

Between events a disk moves on a straight line (on a parabola under gravity) from its own
clock TREF.  A prediction scans the disks in the 3 × 3 cells around it (after a crossing
only the row or column that came into view, and always the large disks the cell lists leave
out) and keeps the earliest contact, and the earliest wall hit and cell crossing.

Last partners: when round-off shows a pair touching and approaching (prediction 0) and the
two collided with each other last, the pair is skipped.  Their relative motion between
events is a straight line, |Δx(t)|² is convex, and two disks that just collided cannot meet
again before one of them changes velocity; without this, ξ = 0 (normal relative velocity
0 ± 1 ulp after contact) would collide the same pair again and again.  Under gravity the
rule holds only for two falling disks (their relative motion is straight), not against a
resting one.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .layout import (
    CD,
    CNT,
    CT,
    CX,
    CY,
    LARGE,
    LASTP,
    NXT,
    P_G,
    P_H,
    P_RSMAX,
    P_W,
    P_WX,
    P_WY,
    PC,
    PERIODIC,
    PERIODIC_X,
    PJ,
    PT,
    Q_BOUNDARY,
    Q_GRID,
    Q_NX,
    Q_NY,
    REST,
    TREF,
    VX,
    VY,
    WALLS,
    WK,
    WT,
    R,
    X,
    Y,
)
from .predict import (
    INF,
    cross_time_1d,
    cross_time_gravity,
    floor_ceiling_time,
    pair_time,
    pair_time_accel,
    wall_time_1d,
)


@njit(cache=True, error_model="numpy")
def _move(k, t, g, D, RS):
    """Bring disk k to time t on its own clock (on its parabola when g > 0; a resting disk
    stays where it is)."""
    D[k, X] += D[k, VX] * (t - D[k, TREF])
    if RS is None:
        D[k, Y] += D[k, VY] * (t - D[k, TREF])
    elif RS[k, REST]:
        pass
    else:
        tau = t - D[k, TREF]
        D[k, Y] += (D[k, VY] - 0.5 * g * tau) * tau
        D[k, VY] -= g * tau
    D[k, TREF] = t


@njit(cache=True, inline="always")
def _pair_at(i, j, t, sx, sy, best, g, D, K, RS):
    """Absolute time of the next contact of i (TREF[i] == t) and the image j + (sx, sy), if
    it comes before ``best``; else inf.

    Last partners: a pair touching and approaching by round-off (prediction 0) that
    collided with each other last is skipped (module docstring).

    Under gravity g (``RS`` not None) j is on its parabola at t; two falling disks move on a
    straight line relative to each other (gravity cancels), here inline; a pair with a
    resting disk is :func:`_pair_at_resting`, a call, so that the loop without gravity
    never carries it.
    """
    dtj = t - D[j, TREF]
    dx = D[j, X] + D[j, VX] * dtj + sx - D[i, X]
    if RS is None:
        dy = D[j, Y] + D[j, VY] * dtj + sy - D[i, Y]
        dvy = D[j, VY] - D[i, VY]
    else:
        if RS[i, REST] or RS[j, REST]:
            # indices as int64 at every call of a compiled function: int32 and int64
            # arguments would compile it twice
            return _pair_at_resting(np.int64(i), np.int64(j), t, dtj, dx, sy, best, g, D, RS)
        dy = D[j, Y] + (D[j, VY] - 0.5 * g * dtj) * dtj + sy - D[i, Y]
        dvy = (D[j, VY] - g * dtj) - D[i, VY]
    dt = pair_time(dx, dy, D[j, VX] - D[i, VX], dvy, D[i, R] + D[j, R], best - t)
    if dt == 0.0 and K[i, LASTP] == j and K[j, LASTP] == i:
        return INF
    return t + dt


@njit(cache=True, error_model="numpy")
def _pair_at_resting(i, j, t, dtj, dx, sy, best, g, D, RS):
    """:func:`_pair_at` under gravity g for a pair with a resting disk (fixed; it feels no
    gravity): none if both rest, else the quartic of :func:`pair_time_accel`.  ``dtj`` and
    ``dx`` as :func:`_pair_at` computed them."""
    if RS[j, REST]:
        if RS[i, REST]:
            return INF
        # j fixed, i falling: relative acceleration +g (and the relative motion is curved,
        # so the last-partner rule does not hold)
        dy = D[j, Y] + sy - D[i, Y]
        return t + pair_time_accel(dx, dy, -D[i, VX], -D[i, VY], g, D[i, R] + D[j, R], best - t)
    # i fixed, j on its parabola at the common time t
    dy = D[j, Y] + (D[j, VY] - 0.5 * g * dtj) * dtj + sy - D[i, Y]
    dvy = D[j, VY] - g * dtj
    return t + pair_time_accel(dx, dy, D[j, VX], dvy, -g, D[i, R] + D[j, R], best - t)


@njit(cache=True, inline="always")
def _scan_block(i, cx0, cx1, cy0, cy1, t, best, bj, par, ipar, head, LNK, D, K, RS):
    """Best pair of i among cells [cx0, cx1] × [cy0, cy1], wrapped with their image shift."""
    nx = ipar[Q_NX]
    ny = ipar[Q_NY]
    periodic = ipar[Q_BOUNDARY] == PERIODIC
    periodic_x = periodic or ipar[Q_BOUNDARY] == PERIODIC_X
    g = par[P_G]
    for gx in range(cx0, cx1 + 1):
        kx = 0
        if gx < 0 or gx >= nx:
            if not periodic_x:
                continue
            kx = gx // nx
        sx = kx * par[P_W]
        for gy in range(cy0, cy1 + 1):
            ky = 0
            if gy < 0 or gy >= ny:
                if not periodic:
                    continue
                ky = gy // ny
            # an unsigned index: the cell is never negative, and numba wraps signed ones
            j = head[np.uint64((gx - kx * nx) + nx * (gy - ky * ny))]
            sy = ky * par[P_H]
            while j >= 0:
                if j != i:
                    tj = _pair_at(i, j, t, sx, sy, best, g, D, K, RS)
                    if tj < best:
                        best = tj
                        bj = j
                j = LNK[j, NXT]
    return best, bj


@njit(cache=True, error_model="numpy")
def _scan_large(i, t, best, bj, large, par, ipar, D, K, RS):
    """Best pair of i among the disks in ``large`` (those the cell lists leave out, or every
    disk without a grid), each at its nearest periodic image.  A call, not inlined: most
    runs have no large disk (the caller skips it), and it keeps the loop's compile short."""
    periodic = ipar[Q_BOUNDARY] == PERIODIC
    periodic_x = ipar[Q_BOUNDARY] == PERIODIC_X
    g = par[P_G]
    for k in range(large.shape[0]):
        j = large[k]
        if j == i:
            continue
        sx = 0.0
        sy = 0.0
        dtj = t - D[j, TREF]
        if periodic or periodic_x:
            sx = -par[P_W] * np.rint((D[j, X] + D[j, VX] * dtj - D[i, X]) / par[P_W])
        if periodic:
            sy = -par[P_H] * np.rint((D[j, Y] + D[j, VY] * dtj - D[i, Y]) / par[P_H])
        tj = _pair_at(i, j, t, sx, sy, best, g, D, K, RS)
        if tj < best:
            best = tj
            bj = j
    return best, bj


@njit(cache=True, inline="always")
def _predict(i, t, full, cdir, par, ipar, head, large, D, EV, K, LNK, RS):
    """Predict disk i's events from time t (TREF[i] == t); return its new heap key.

    ``full`` False after a crossing in direction ``cdir`` whose stored best pair is still
    valid: only the row or column of cells that came into view is scanned (and the large
    disks, which do not see a small one entering their reach).
    """
    if ipar[Q_GRID]:
        nx = ipar[Q_NX]
        ny = ipar[Q_NY]
        cx = K[i, CX]
        cy = K[i, CY]
        if full:
            best = INF
            bj = -1
            if K[i, LARGE]:
                rx = int(math.ceil((D[i, R] + par[P_RSMAX]) / par[P_WX]))
                ry = int(math.ceil((D[i, R] + par[P_RSMAX]) / par[P_WY]))
                x0, x1, y0, y1 = cx - rx, cx + rx, cy - ry, cy + ry
            else:
                x0, x1, y0, y1 = cx - 1, cx + 1, cy - 1, cy + 1
        else:
            best = EV[i, PT]
            bj = K[i, PJ]
            # the column (cdir 0, 1) or row (2, 3) ahead, by selects (as in the crossing)
            step = 2 * (cdir & 1) - 1
            horizontal = cdir < 2
            x0 = cx + step if horizontal else cx - 1
            x1 = cx + step if horizontal else cx + 1
            y0 = cy - 1 if horizontal else cy + step
            y1 = cy + 1 if horizontal else cy + step
        best, bj = _scan_block(i, x0, x1, y0, y1, t, best, bj, par, ipar, head, LNK, D, K, RS)
        if large.shape[0] > 0:
            best, bj = _scan_large(np.int64(i), t, best, np.int64(bj), large, par, ipar, D, K, RS)
        tx, sx = cross_time_1d(D[i, X], D[i, VX], cx, par[P_WX])
        if RS is None:
            ty, sy = cross_time_1d(D[i, Y], D[i, VY], cy, par[P_WY])
        else:
            ty, sy = cross_time_gravity(D[i, Y], D[i, VY], par[P_G], cy, par[P_WY])
        # the outer cells have no boundary to cross: the wall comes first (& and |, not the
        # short-circuit and/or: the sign of the speed would be a branch)
        if ipar[Q_BOUNDARY] == WALLS:
            if ((sx > 0) & (cx == nx - 1)) | ((sx < 0) & (cx == 0)):
                tx = INF
        if ipar[Q_BOUNDARY] == WALLS or ipar[Q_BOUNDARY] == PERIODIC_X:
            if ((sy > 0) & (cy == ny - 1)) | ((sy < 0) & (cy == 0)):
                ty = INF
        if RS is not None and RS[i, REST]:
            EV[i, CT] = INF
        else:
            along_x = tx <= ty
            EV[i, CT] = t + (tx if along_x else ty)
            K[i, CD] = (0 if sx < 0 else 1) if along_x else (2 if sy < 0 else 3)
    else:  # no grid: ``large`` holds every disk
        best, bj = _scan_large(np.int64(i), t, INF, np.int64(-1), large, par, ipar, D, K, RS)
        EV[i, CT] = INF
    EV[i, PT] = best
    K[i, PJ] = bj
    K[i, PC] = K[bj, CNT] if bj >= 0 else 0
    if not full:
        pass  # a crossing leaves the velocity, hence the wall hit, as it was
    elif RS is not None and RS[i, REST]:
        EV[i, WT] = INF
    elif ipar[Q_BOUNDARY] == WALLS or ipar[Q_BOUNDARY] == PERIODIC_X:
        if ipar[Q_BOUNDARY] == WALLS:
            tx, sx = wall_time_1d(D[i, X], D[i, VX], D[i, R], 0.0, par[P_W])
        else:
            tx, sx = INF, 0
        if RS is None:
            ty, sy = wall_time_1d(D[i, Y], D[i, VY], D[i, R], 0.0, par[P_H])
        else:
            ty, sy = floor_ceiling_time(D[i, Y], D[i, VY], D[i, R], par[P_G], 0.0, par[P_H])
        if tx <= ty:
            EV[i, WT] = t + tx
            K[i, WK] = sx
        else:
            EV[i, WT] = t + ty
            K[i, WK] = 2 + sy
    else:
        EV[i, WT] = INF
    return min(EV[i, PT], EV[i, WT], EV[i, CT])


@njit(cache=True, _nrt=False, error_model="numpy")
def predict(i, t, full, cdir, par, ipar, head, large, D, EV, K, LNK, RS):
    """:func:`_predict` as a function of its own, for the wake cascade (engine.resting), which
    predicts a disk it wakes outside the event loop's one inlined site."""
    return _predict(i, t, full, cdir, par, ipar, head, large, D, EV, K, LNK, RS)
