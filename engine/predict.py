"""Prediction of event times: pair contact, wall contact, cell crossing.

All functions take positions at a common time and return the delay until the event (``inf``
when there is none); they never return a negative delay, so no event is scheduled in the past.

Pair contact (Bannerman, Strobl, Formella & Pöschel 2014, Comput. Part. Mech. 1, 191,
arXiv:1211.6718).  With Δx = x_j − x_i, Δv = v_j − v_i, σ = r_i + r_j, the contact condition
|Δx + Δv t|² = σ² is a·t² + 2b·t + c = 0 with a = Δv·Δv, b = Δx·Δv, c = Δx·Δx − σ².  A collision
needs b < 0 (approaching) and d = b² − a·c > 0; the earlier root is then written

    t = c / (−b + √d)

which, since −b > 0, has no cancellation (the textbook −(b + √d)/a loses every digit for
grazing and for slow pairs).  A pair that round-off leaves touching or overlapping (c ≤ 0) and
that approaches (b < 0) collides now (t = 0); one that recedes never does.
"""

from __future__ import annotations

import math

from numba import njit

INF = math.inf


@njit(cache=True, inline="always")
def pair_time(dx, dy, dvx, dvy, sigma, horizon):
    """Delay until |Δx + Δv t| = σ when it is below ``horizon`` (pass inf for any), else inf.

    Stable form, see the module docstring. The root satisfies t = c/(−b + √d) ≥ c/(−2b)
    because √d ≤ −b when c > 0, so a pair with c ≥ −2b·horizon cannot beat the best event
    found so far and the square root and the division are skipped. Most candidates in a
    neighbourhood scan end here.
    """
    b = dx * dvx + dy * dvy
    if b >= 0.0:
        return INF
    c = dx * dx + dy * dy - sigma * sigma
    if c <= 0.0:
        return 0.0
    if c >= -2.0 * b * horizon:
        return INF
    a = dvx * dvx + dvy * dvy
    d = b * b - a * c
    if d <= 0.0:
        return INF
    return c / (-b + math.sqrt(d))


@njit(cache=True, inline="always")
def wall_time_1d(x, v, r, lo, hi):
    """Delay until a disk of radius r at x moving at v touches the wall at lo or hi.

    Returns (delay, side) with side 0 for lo, 1 for hi.  A disk already touching (or, by
    round-off, past) the wall it moves into hits it now.
    """
    if v < 0.0:
        gap = x - r - lo
        if gap <= 0.0:
            return 0.0, 0
        return gap / (-v), 0
    if v > 0.0:
        gap = hi - r - x
        if gap <= 0.0:
            return 0.0, 1
        return gap / v, 1
    return INF, 0


@njit(cache=True, inline="always")
def cross_time_1d(x, v, cell, width):
    """Delay until the centre at x leaves cell ``cell`` of the given width, and the direction.

    Returns (delay, dir) with dir −1 or +1.  Clamped at 0: a centre that round-off placed
    just outside its nominal cell crosses now.
    """
    if v > 0.0:
        t = ((cell + 1) * width - x) / v
        return (t if t > 0.0 else 0.0), 1
    if v < 0.0:
        t = (cell * width - x) / v
        return (t if t > 0.0 else 0.0), -1
    return INF, 0
