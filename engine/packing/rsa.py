"""Random sequential addition of disks in a region (see :mod:`engine.packing`)."""

from __future__ import annotations

import time

import numpy as np
from numba import njit

from ..cells import cell_index, plan_cells
from ..errors import InputError
from .request import DEFAULT_TIME_BUDGET, time_left

# RSA candidates per batch: fixed, so that the random stream never depends on timing.
_RSA_BATCH = 1 << 15
# Rejections in a row after which an RSA run counts as jammed (P = (1 − p)^1e6 is negligible
# unless the free area fraction p is below ~1e-5, far past what φ ≤ 0.52 leaves).
_RSA_STALL = 1_000_000


@njit(cache=True)
def _rsa_kernel(u, order, radius, x, y, k, fails, stall, x0, x1, y0, y1, wx, wy, nx, ny, head, nxt):
    """Place disks order[k], order[k+1], ... from the candidates u.

    Candidate c is (u[2c], u[2c+1]) in [0, 1)², mapped to [x0 + r, x1 − r) × [y0 + r, y1 − r).
    It is accepted when every placed disk j in the 3 × 3 cells around it has d² > (r + r_j)²
    (cells are at least as wide as the largest diameter, so no disk further away can touch).
    Placed disks are kept in per-cell linked lists (head, nxt).  Stops early when ``fails``,
    the count of rejections in a row, reaches ``stall``.  Returns (k, candidates used, fails).
    """
    n = order.shape[0]
    m = u.shape[0] // 2
    ix_w = 1.0 / wx
    iy_w = 1.0 / wy
    c = 0
    while c < m and k < n and fails < stall:
        i = order[k]
        r = radius[i]
        xc = x0 + r + u[2 * c] * (x1 - x0 - 2.0 * r)
        yc = y0 + r + u[2 * c + 1] * (y1 - y0 - 2.0 * r)
        c += 1
        # rounding must not carry a centre past the last allowed value
        if xc > x1 - r:
            xc = x1 - r
        if yc > y1 - r:
            yc = y1 - r
        ix = cell_index(xc, x0, ix_w, nx)
        iy = cell_index(yc, y0, iy_w, ny)
        ok = True
        for jy in range(max(iy - 1, 0), min(iy + 2, ny)):
            for jx in range(max(ix - 1, 0), min(ix + 2, nx)):
                j = head[jy * nx + jx]
                while j >= 0:
                    dx = xc - x[j]
                    dy = yc - y[j]
                    s = r + radius[j]
                    if dx * dx + dy * dy <= s * s:
                        ok = False
                        break
                    j = nxt[j]
                if not ok:
                    break
            if not ok:
                break
        if ok:
            x[i] = xc
            y[i] = yc
            cc = iy * nx + ix
            nxt[i] = head[cc]
            head[cc] = i
            k += 1
            fails = 0
        else:
            fails += 1
    return k, c, fails


def rsa_positions(radius, region, rng, time_budget=DEFAULT_TIME_BUDGET, t_start=None):
    """Random sequential addition of disks of the given radii in ``region``; see module doc.

    Disks are placed in order of decreasing radius (stable, so equal disks in index order).
    A run that rejects ``_RSA_STALL`` candidates in a row is taken as jammed (with few disks
    and walls RSA can reach a state with no room left at moderate φ) and starts again from an
    empty region; the result is then RSA conditioned on not jamming.  Returns
    (x, y, info) with info = dict(trials, restarts).  Raises :class:`InputError` when the
    time budget runs out.
    """
    radius = np.ascontiguousarray(radius, dtype=np.float64)
    n = radius.shape[0]
    xa, xb, yc, yd = region
    t_start = time.perf_counter() if t_start is None else t_start
    wx, wy, nx, ny = plan_cells(region, 2.0 * float(radius.max()), n)
    order = np.argsort(-radius, kind="stable").astype(np.int64)
    x = np.full(n, np.nan)
    y = np.full(n, np.nan)
    head = np.full(nx * ny, -1, dtype=np.int64)
    nxt = np.full(n, -1, dtype=np.int64)
    k = 0
    fails = 0
    trials = 0
    restarts = 0
    while k < n:
        u = rng.random(2 * _RSA_BATCH)
        k, used, fails = _rsa_kernel(
            u, order, radius, x, y, k, fails, _RSA_STALL, xa, xb, yc, yd, wx, wy, nx, ny, head, nxt
        )
        trials += int(used)
        if fails >= _RSA_STALL:
            # the rest of this batch is dropped: what is drawn never depends on timing
            restarts += 1
            k = 0
            fails = 0
            head[:] = -1
            x[:] = np.nan
            y[:] = np.nan
        if k < n and time_left(t_start, time_budget) < 0:
            phi_got = float(np.pi * np.sum(radius[order[:k]] ** 2) / ((xb - xa) * (yd - yc)))
            raise InputError(
                f"random sequential addition placed {k} of {n} disks (phi {phi_got:.4g}) in "
                f"{time_budget:g} s ({trials} trials, {restarts} restarts after jamming): it "
                "slows down sharply as phi nears its jamming limit (~0.547, less with walls "
                "and few disks); raise --time-budget, lower --phi, or use --method dense"
            )
    return x, y, {"trials": trials, "restarts": restarts}
